//! The slope model (thesis 4.3, 4.4, 5.2): drag, springs, surface rules, Delta-S, the energy
//! books, resumable runs, shards, and a snapshot of a small study's results table, on a small
//! synthetic heap (the study's packings come from `dem slopes --packings-only`).

use std::sync::OnceLock;

use dem_scene::packing::PackingState;
use dem_scene::scene::Scheme;
use dem_scene::slope::*;
use dem_study::slope::page::runs_table;
use dem_study::slope::study::{parse_shard, runs, shard};
use dem_study::slope::{study, synthetic};
use dem_study::stats::mean_sd;

fn heap() -> &'static PackingState {
    static HEAP: OnceLock<PackingState> = OnceLock::new();
    HEAP.get_or_init(|| synthetic::heap(170, 9.0, 5, 1.0).expect("synthetic heap"))
}

fn spec(pattern: Pattern, rule: SurfaceRule, stiff: bool, t_end: f64) -> RunSpec {
    RunSpec {
        id: format!("test_{}_{}", rule.name(), pattern.name()),
        set: "test".into(),
        packing: "synthetic".into(),
        rule,
        pattern,
        kr_over_kn: if stiff { 100.0 } else { 0.2 },
        breakable: !stiff,
        resists_compression: false,
        h: 4.0,
        t_end,
        dt: study::DT,
        scheme: Scheme::SecondOrder,
        perturbation: None,
        sliding: Default::default(),
        readings: Default::default(),
        specimen: None,
    }
}

#[test]
fn drag_velocity_from_the_drag_equation() {
    // V = sqrt(H / (rho C_d)): 0.0730 m/s for H = 4 N/m; the thesis's 0.73 m/s is H in N/cm.
    assert!((flow_velocity(4.0) - 0.073030).abs() < 1e-5);
    assert!((flow_velocity(400.0) - 0.73030).abs() < 1e-4);
    let stated = dem_oracles::thesis_quotes::STATED_FLOW_VELOCITY;
    for (h, v) in dem_oracles::thesis_quotes::DRAG_H.iter().zip(stated) {
        assert!((flow_velocity(100.0 * h) - v).abs() < 0.01, "H = {h}");
    }
}

#[test]
fn envelope_is_one_layer_and_linear_rule_takes_the_side_particles() {
    let p = &heap().particles;
    let env = SurfaceRule::Envelope.select(&p.pos, &p.radius, 0.52);
    let lin = SurfaceRule::LinearFixed.select(&p.pos, &p.radius, 0.52);
    assert!(env.len() > 15 && !lin.is_empty());
    // Every envelope disk has no disk centre directly above it within its radius band.
    for &i in &env {
        let covered = (0..p.len()).any(|j| {
            j != i
                && (p.pos[j].x - p.pos[i].x).abs() < 0.1 * p.radius[i]
                && p.pos[j].y > p.pos[i].y + p.radius[i]
        });
        assert!(!covered, "envelope disk {i} is buried");
    }
}

#[test]
fn patterns_follow_their_rules() {
    let p = &heap().particles;
    let s = SurfaceRule::Envelope.select(&p.pos, &p.radius, 0.52);
    let n = s.len();
    let sh25 = Pattern::Shallow25.pairs(&s, &p.pos, &p.radius);
    let d25 = Pattern::Deep25.pairs(&s, &p.pos, &p.radius);
    let sh50 = Pattern::Shallow50.pairs(&s, &p.pos, &p.radius);
    assert_eq!(sh25.len(), (0.25 * n as f64).round() as usize);
    assert_eq!(sh50.len(), (0.5 * n as f64).round() as usize);
    // Same surface particles, deeper anchors; anchors are not surface particles.
    for (a, b) in sh25.iter().zip(&d25) {
        assert_eq!(a.0, b.0);
        assert!(p.pos[b.1].y <= p.pos[a.1].y + 1e-12);
        assert!(s.binary_search(&a.1).is_err() && s.binary_search(&b.1).is_err());
    }
    assert!(!Pattern::Net.pairs(&s, &p.pos, &p.radius).is_empty());
}

#[test]
fn books_close_and_delta_s_is_a_path_length() {
    let r = run(
        &spec(Pattern::Deep25, SurfaceRule::Envelope, true, 0.6),
        heap(),
        Checkpointing::none(),
    )
    .unwrap();
    assert!(r.failure.is_none());
    let e = r.energy;
    // The kernel's kinetic-energy identity, with our split of the external work.
    let books = e.drag_work + e.gravity_work + e.contact_spring_work + e.reinforcement_work
        - e.dashpot
        - e.global
        - e.kinetic_change;
    assert!(
        books.abs() < 1e-9 * e.drag_work.abs().max(1e-12),
        "books {books}"
    );
    assert!(e.drag_work > 0.0 && e.dashpot > 0.0 && e.global > 0.0);
    // Delta-S is non-decreasing and its time average below its end value.
    assert!(r.series.windows(2).all(|w| w[1][1] >= w[0][1]));
    assert!(r.ds_time_avg <= r.ds_end && r.ds_end > 0.0);
    assert!(r.max_tension > 0.0 && r.broken == 0);
}

#[test]
fn a_stopped_run_resumes_bit_for_bit() {
    let dir = std::env::temp_dir().join(format!("slope_resume_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let ck = dir.join("ck.json");
    let s = spec(Pattern::Shallow50, SurfaceRule::LinearEveryStep, false, 0.4);
    let whole = run(&s, heap(), Checkpointing::none()).unwrap();
    let stopped = run(
        &s,
        heap(),
        Checkpointing {
            path: Some(&ck),
            every: 0.1,
            stop_after: Some(2500),
        },
    );
    assert!(matches!(stopped, Err(RunError::Stopped(2500))));
    let resumed = run(
        &s,
        heap(),
        Checkpointing {
            path: Some(&ck),
            every: 0.1,
            stop_after: None,
        },
    )
    .unwrap();
    assert_eq!(resumed.ds_end.to_bits(), whole.ds_end.to_bits());
    assert_eq!(resumed.series, whole.series);
    assert_eq!(resumed.max_tension.to_bits(), whole.max_tension.to_bits());
    assert_eq!(resumed.broken, whole.broken);
    // The ledger is summed in two legs: equal to round-off, not bit for bit.
    let (a, b) = (resumed.energy.drag_work, whole.energy.drag_work);
    assert!((a - b).abs() <= 1e-12 * b.abs());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A checkpoint left under a run's id by another spec (here: the other sliding split) is not
/// resumed, and a finished result is not reused for a changed packing.
#[test]
fn saved_runs_are_reused_only_for_the_same_spec_and_packing() {
    let dir = std::env::temp_dir().join(format!("slope_key_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let ck = dir.join("ck.json");
    let s = spec(Pattern::None, SurfaceRule::LinearEveryStep, false, 0.3);
    let keep = |stop_after| Checkpointing {
        path: Some(&ck),
        every: 0.1,
        stop_after,
    };
    assert!(matches!(
        run(&s, heap(), keep(Some(2500))),
        Err(RunError::Stopped(2500))
    ));
    let other = RunSpec {
        sliding: dem_scene::scene::SlidingSplit::Spring,
        readings: Default::default(),
        specimen: None,
        ..s.clone()
    };
    let fresh = run(&other, heap(), Checkpointing::none()).unwrap();
    let from_ck = run(&other, heap(), keep(None)).unwrap();
    assert_eq!(
        from_ck.series, fresh.series,
        "the other spec's checkpoint was resumed"
    );

    let short = RunSpec { t_end: 0.02, ..s };
    let mut packings =
        std::collections::BTreeMap::from([("synthetic".to_string(), heap().clone())]);
    let specs = std::slice::from_ref(&short);
    assert_eq!(study::execute(specs, &packings, &dir, &|_| {}).unwrap(), 1);
    let dirs = std::slice::from_ref(&dir);
    assert!(study::collect(specs, &packings, dirs).is_ok());
    packings.get_mut("synthetic").unwrap().particles.pos[0].x += 1e-9;
    assert!(study::collect(specs, &packings, dirs).is_err());
    assert_eq!(study::execute(specs, &packings, &dir, &|_| {}).unwrap(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shards_partition_the_study() {
    let all = runs(false);
    let (a, b) = (
        shard(all.clone(), Some((1, 2))),
        shard(all.clone(), Some((2, 2))),
    );
    assert_eq!(a.len() + b.len(), all.len());
    assert!(a.iter().all(|s| !b.iter().any(|t| t.id == s.id)));
    let mut ids: Vec<&str> = all.iter().map(|s| s.id.as_str()).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), all.len(), "run ids are unique");
    assert!(parse_shard("0/2").is_err() && parse_shard("3/2").is_err());
    assert_eq!(parse_shard("2/3"), Ok((2, 3)));
}

#[test]
fn small_study_table_snapshot() {
    let results: Vec<RunResult> = [Pattern::None, Pattern::Net, Pattern::Deep25]
        .iter()
        .map(|&p| {
            run(
                &spec(p, SurfaceRule::Envelope, true, 0.3),
                heap(),
                Checkpointing::none(),
            )
            .unwrap()
        })
        .collect();
    insta::assert_snapshot!("slope_small_study_table", runs_table(&results));
}

/// Ensemble statistics over perturbed copies (1e-9 m): the time-averaged Delta-S of the
/// unreinforced and 25 % deep runs, judged against the copies' spread. Long (#[ignore]).
#[test]
#[ignore]
fn ensemble_statistics_of_perturbed_copies() {
    for pattern in [Pattern::None, Pattern::Deep25] {
        let v: Vec<f64> = (0..5)
            .map(|seed| {
                let mut s = spec(pattern, SurfaceRule::Envelope, true, 1.5);
                s.perturbation = (seed > 0).then_some(Perturbation {
                    seed,
                    amplitude: 1e-9,
                });
                run(&s, heap(), Checkpointing::none()).unwrap().ds_time_avg
            })
            .collect();
        let (m, sd) = mean_sd(&v);
        // The ensemble is tight (chaos amplifies 1e-9 m to a few per cent at most) and each
        // copy lies within 4 sd of the mean (a refactor that reorders a sum moves a run within
        // this spread; a change of physics moves the mean by more).
        assert!(sd < 0.1 * m, "{pattern:?}: spread {sd} of mean {m}");
        for x in &v {
            assert!((x - m).abs() <= 4.0 * sd + 1e-12 * m);
        }
    }
}
