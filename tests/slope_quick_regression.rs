//! Regression of the quick slope study (issue 5, "Regression"): the quick packings (a) and (j)
//! are made in-process exactly as `dem slopes --quick` makes them (seed 1, Table 4-1 material,
//! written to and read back from the packing-file format), the quick study's runs are executed
//! into a temporary study directory, and
//! - `quick_study_table_snapshot` (default tier) snapshots its results table, numbers to three
//!   significant digits (deterministic for a given build: seeds fixed, each run sequential);
//! - `quick_study_ensemble_statistics` (opt-in, `#[ignore]`) runs three perturbed copies
//!   (positions moved by up to 1e-9 m, see [`COPIES`]) of every quick run and judges each run
//!   and the
//!   unreinforced-vs-reinforced ordering by the copies' spread, so a refactor that only reorders
//!   a sum (and so moves the chaotic flow) is judged by physics, not by a blind snapshot update.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::OnceLock;

use dem_pages::markdown::{sig, Table};
use dem_scene::packing::{file, PackingState};
use dem_scene::slope::{Pattern, RunResult, RunSpec};
use dem_study::packing::study as packing_study;
use dem_study::slope::analysis::{baseline, change_vs_unreinforced};
use dem_study::slope::study::{self, PERTURBATION};
use dem_study::stats::mean_sd;

/// The quick packings, by name, as the `--quick` packings step writes them (TOML round trip).
fn quick_packings() -> &'static BTreeMap<String, PackingState> {
    static PACKINGS: OnceLock<BTreeMap<String, PackingState>> = OnceLock::new();
    PACKINGS.get_or_init(|| {
        let options = packing_study::Options {
            seed: 1,
            stiff: false,
            quick: true,
            disk_mass: false,
        };
        let made = packing_study::run(options, &|_| {}).expect("quick packings settle");
        made.packings
            .iter()
            .map(|p| {
                let text = file::to_toml(&p.state, "quick regression");
                let state = file::from_toml(&text).expect("packing file round trip");
                (p.name.clone(), state)
            })
            .collect()
    })
}

struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let d = std::env::temp_dir().join(format!("slope_quick_{tag}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        TempDir(d)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `specs` through the study's own executor into a fresh directory and collects them.
fn execute(specs: &[RunSpec], tag: &str) -> Vec<RunResult> {
    let packings = quick_packings();
    for n in study::needed_packings(specs) {
        assert!(packings.contains_key(&n), "quick packings lack {n}");
    }
    let dir = TempDir::new(tag);
    study::execute(specs, packings, &dir.0, &|_| {}).expect("quick study runs");
    study::collect(specs, packings, std::slice::from_ref(&dir.0)).expect("all runs finished")
}

/// The results table, every number to three significant digits (SI units).
fn table(all: &[RunResult]) -> String {
    let mut t = Table::new(&[
        "run",
        "slope (deg)",
        "N",
        "N_s(0)",
        "springs",
        "broken",
        "dS(T) (m)",
        "<dS> (m)",
        "change (%)",
        "max T (N)",
        "failure",
    ]);
    for r in all {
        t.row(vec![
            r.spec.id.clone(),
            sig(r.slope_deg, 3),
            r.particles.to_string(),
            r.surface_initial.to_string(),
            r.springs.to_string(),
            r.broken.to_string(),
            sig(r.ds_end, 3),
            sig(r.ds_time_avg, 3),
            change_vs_unreinforced(all, r)
                .filter(|_| r.spec.pattern != Pattern::None)
                .map_or("–".into(), |c| sig(c, 3)),
            if r.springs > 0 {
                sig(r.max_tension, 3)
            } else {
                "–".into()
            },
            r.failure.clone().unwrap_or_else(|| "–".into()),
        ]);
    }
    t.render()
}

#[test]
fn quick_study_table_snapshot() {
    let specs = study::runs(true);
    let results = execute(&specs, "table");
    assert_eq!(results.len(), specs.len());
    assert!(results.iter().all(|r| r.failure.is_none()));
    insta::assert_snapshot!("slope_quick_study_table", table(&results));
}

/// Perturbed copies per quick run, positions moved by up to the study's [`PERTURBATION`]
/// (1e-9 m). The test asks whether a change that only moves round-off (a reordered sum) keeps
/// the run inside the flow's spread, and round-off is a perturbation far below 1e-9 m: these
/// copies share the unperturbed run's early evolution as such a change would, so they are the
/// population it is one more draw of. The settled yardstick's 1e-4 m copies (a tenth of a
/// typical overlap) are not: each starts with its overlaps moved by up to a tenth, and at
/// 1e-4 m the three copies of every packing (a) run sat 22-27 % below the unperturbed run in all five patterns (own sd
/// 6-13 %), a shift of the population, not noise, where the 1e-9 m copies agree with it to
/// 0.13-0.26 % (measured on this test at 2026-12-18).
const COPIES: u64 = 3;
/// Tolerance in spreads (see the test's comment).
const K: f64 = 4.0;

fn copy(s: &RunSpec, seed: u64) -> RunSpec {
    study::perturbed_copy(s, seed, PERTURBATION)
}

#[test]
#[ignore = "opt-in tier: 4 x the quick study's runs (about 4 x its run time)"]
fn quick_study_ensemble_statistics() {
    let clock = std::time::Instant::now();
    let base = study::runs(true);
    let mut specs = base.clone();
    for s in &base {
        specs.extend((1..=COPIES).map(|seed| copy(s, seed)));
    }
    let all = execute(&specs, "ensemble");
    assert!(all.iter().all(|r| r.failure.is_none()));
    let of = |id: &str| all.iter().find(|r| r.spec.id == id).expect("run present");
    // Per run: the unperturbed <dS> and its copies' mean and sample sd.
    let stats: Vec<(&RunResult, f64, f64, (f64, f64))> = base
        .iter()
        .map(|s| {
            let r = of(&s.id);
            let copies: Vec<f64> = (1..=COPIES)
                .map(|seed| of(&copy(s, seed).id).ds_time_avg)
                .collect();
            let with: Vec<f64> = std::iter::once(r.ds_time_avg)
                .chain(copies.clone())
                .collect();
            let (m, sd) = mean_sd(&copies);
            (r, m, sd, mean_sd(&with))
        })
        .collect();
    // The tolerance: the unperturbed run is one more draw of the copies' ensemble, so
    // (x - m) / (sd sqrt(1 + 1/n)) is Student-t with n - 1 = 2 degrees of freedom if sd is the
    // run's own; that tail is heavy (P(|t| > 4) = 6 %), so sd is pooled as a relative spread
    // (the copies' sd over their mean) over the runs of one packing in one set: 2 x 5 = 10
    // degrees of freedom for each `random` packing, 2 x 4 = 8 for `identical-envelope`, and
    // K = 4 of it times sqrt(1 + 1/n) (P(|t_8| > 4) = 0.4 %, P(|t_10| > 4) = 0.25 %). The pool
    // is per packing, not per set, because the spread is the packing's: the reinforcement
    // patterns of one packing share its flow, while packings (a) and (j) differ in relative
    // spread by an order of magnitude (0.05-0.26 % against 2-7 % at 1e-9 m), so a pool over
    // both would hold (j) to (a)'s spread. Each run's own sd must be > 0, so the copies do
    // differ and the test can fail.
    let pool_of = |r: &RunResult| (r.spec.set.clone(), r.spec.packing.clone());
    let mut pooled: BTreeMap<(String, String), (f64, usize)> = BTreeMap::new();
    for (r, m, sd, _) in &stats {
        assert!(*sd > 0.0, "{}: the copies do not differ", r.spec.id);
        let e = pooled.entry(pool_of(r)).or_default();
        e.0 += (sd / m).powi(2);
        e.1 += 1;
    }
    let n = COPIES as f64;
    let mut worst: f64 = 0.0;
    for (r, m, sd, _) in &stats {
        let (ss, k) = pooled[&pool_of(r)];
        let rel = (ss / k as f64).sqrt();
        let tol = K * rel * m * (1.0 + 1.0 / n).sqrt();
        let dev = (r.ds_time_avg - m).abs();
        worst = worst.max(dev / tol);
        eprintln!(
            "{:45} <dS> {:.4e}  copies {:.4e} ± {:.2e} ({:.2} %), pooled {:.2} %, |dev|/tol {:.2}",
            r.spec.id,
            r.ds_time_avg,
            m,
            sd,
            100.0 * sd / m,
            100.0 * rel,
            dev / tol
        );
        assert!(
            dev <= tol,
            "{}: <dS> {} outside {} ± {}",
            r.spec.id,
            r.ds_time_avg,
            m,
            tol
        );
    }
    // The ordering the report states (the sign of each reinforced run's change against its
    // unreinforced run), on the ensemble means (unperturbed run and copies, 4 runs) wherever the
    // difference exceeds 2 combined standard errors.
    let (mut clear, mut unclear) = (0, 0);
    for (r, _, _, (m, s)) in &stats {
        if r.spec.pattern == Pattern::None {
            continue;
        }
        let b = baseline(&all, r).expect("unreinforced run");
        let (_, _, _, (mb, sb)) = stats
            .iter()
            .find(|x| x.0.spec.id == b.spec.id)
            .expect("baseline stats");
        let stated = r.ds_time_avg - b.ds_time_avg;
        let diff = m - mb;
        let se = ((s * s + sb * sb) / (n + 1.0)).sqrt();
        eprintln!(
            "{:45} stated change {:+.2} %, ensemble {:+.2} % ({:.1} SE)",
            r.spec.id,
            100.0 * stated / b.ds_time_avg,
            100.0 * diff / mb,
            diff / se
        );
        if diff.abs() > 2.0 * se {
            clear += 1;
            assert_eq!(
                diff.signum(),
                stated.signum(),
                "{}: the report's ordering against {} is not the ensemble's",
                r.spec.id,
                b.spec.id
            );
        } else {
            unclear += 1;
        }
    }
    eprintln!(
        "worst |dev|/tol {worst:.2}; ordering: {clear} clear, {unclear} within 2 SE; {:.0} s",
        clock.elapsed().as_secs_f64()
    );
}
