//! The parametric study of thesis 5.2 as a list of runs, run in parallel over runs (rayon),
//! each run sequential and deterministic, so results do not depend on the thread count.
//!
//! Sets (the thesis's figures they redraw):
//! - `random` (5.2.1, Figs. 5-13 to 5-21): the ten packings (a)-(j), unreinforced and with
//!   the four patterns, H = 4.0 N/m, K_r = 0.2 K_n breakable, linear rule fixed at t = 0.
//! - `identical-linear` (5.2.2 first set, Figs. 5-23 to 5-26): the three identical-particle
//!   packings (8.7, 12.9, 16.5 degrees), five cases, H = 4.0 and 4.4 N/m, linear rule every
//!   step, K_r = 0.2 K_n breakable.
//! - `identical-envelope` (5.2.2 second set, Figs. 5-27 to 5-32): the same packings, five
//!   cases, H = 3.2 and 4.0 N/m, envelope rule every 0.01 s, K_r = 100 K_n unbreakable.
//! - `dt-check`: the time-step check (stability and accuracy) on packing (j).
//!
//! Resumable: a finished run is a file `runs/<id>.json` in the output directory and is not
//! run again; a run in progress writes `checkpoints/<id>.json` every [`CHECKPOINT_EVERY`] and
//! restarts from it. `--shard i/n` runs the runs whose index in [`runs`] is `i - 1` modulo `n`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use dem_scene::packing::PackingState;
use dem_scene::scene::Scheme;
use dem_scene::slope::pattern::Pattern;
use dem_scene::slope::run::{run, Checkpointing, RunError};
use dem_scene::slope::spec::{Perturbation, RunResult, RunSpec, SPECIMEN_PREFIX};
use dem_scene::slope::surface::SurfaceRule;

/// Time step of the study, s: the measured stability limit of the stiffest run (K_r = 100 K_n
/// net) with the second-order scheme divided by the safety factor (see the report).
pub const DT: f64 = 1e-4;
/// Run length, s (thesis 5.2.1: drag ramped over 1 s and held to 3 s).
pub const T_END: f64 = 3.0;
/// Run length in quick mode, s (ramp, then 0.5 s held).
pub const T_END_QUICK: f64 = 1.5;
/// Checkpoint interval, s of simulated time.
pub const CHECKPOINT_EVERY: f64 = 0.5;
/// The ten random packings (thesis Fig. 4-3 (a)-(j)).
pub const RANDOM: [&str; 10] = [
    "packing_a",
    "packing_b",
    "packing_c",
    "packing_d",
    "packing_e",
    "packing_f",
    "packing_g",
    "packing_h",
    "packing_i",
    "packing_j",
];
/// The identical-particle packings, lowest slope first (8.7, 12.9, 16.5 degrees).
pub const IDENTICAL: [&str; 3] = ["packing_j_bf057", "packing_j_bf025", "packing_j"];
/// Multiples of [`DT`] probed by the `dt-check` set.
pub const DT_FACTORS: [f64; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
/// Perturbed copies per step in the accuracy part of `dt-check`.
pub const DT_COPIES: u64 = 3;
/// Amplitude of the perturbations, m.
pub const PERTURBATION: f64 = 1e-9;

#[allow(clippy::too_many_arguments)]
fn spec(
    set: &str,
    packing: &str,
    rule: SurfaceRule,
    pattern: Pattern,
    stiff: bool,
    h: f64,
    t_end: f64,
    dt: f64,
) -> RunSpec {
    RunSpec {
        id: format!("{set}_{packing}_{}_H{h:.1}", pattern.name()),
        set: set.into(),
        packing: packing.into(),
        rule,
        pattern,
        kr_over_kn: if stiff { 100.0 } else { 0.2 },
        breakable: !stiff,
        resists_compression: false,
        h,
        t_end,
        dt,
        scheme: Scheme::SecondOrder,
        perturbation: None,
        sliding: Default::default(),
        readings: Default::default(),
        specimen: None,
    }
}

/// The runs of the study (quick: packings (a) and (j), shorter runs, fewer cases).
pub fn runs(quick: bool) -> Vec<RunSpec> {
    let mut out = Vec::new();
    let t = if quick { T_END_QUICK } else { T_END };
    let random: Vec<&str> = if quick {
        vec![RANDOM[0], RANDOM[9]]
    } else {
        RANDOM.to_vec()
    };
    for p in &random {
        for pat in Pattern::ALL {
            out.push(spec(
                "random",
                p,
                SurfaceRule::LinearFixed,
                pat,
                false,
                4.0,
                t,
                DT,
            ));
        }
    }
    if quick {
        for h in [3.2, 4.0] {
            for pat in [Pattern::None, Pattern::Deep25] {
                let s = spec(
                    "identical-envelope",
                    "packing_j",
                    SurfaceRule::Envelope,
                    pat,
                    true,
                    h,
                    t,
                    DT,
                );
                out.push(s);
            }
        }
        return out;
    }
    for (set, rule, stiff, hs) in [
        (
            "identical-linear",
            SurfaceRule::LinearEveryStep,
            false,
            [4.0, 4.4],
        ),
        (
            "identical-envelope",
            SurfaceRule::Envelope,
            true,
            [3.2, 4.0],
        ),
    ] {
        for h in hs {
            for p in IDENTICAL {
                for pat in Pattern::ALL {
                    out.push(spec(set, p, rule, pat, stiff, h, t, DT));
                }
            }
        }
    }
    out.extend(dt_check());
    out
}

/// The set name of the time-step check ([`dt_check`]), whose perturbed copies are the study's
/// own.
pub const DT_CHECK_SET: &str = "dt-check";

/// The time-step check: packing (j), envelope rule, K_r = 100 K_n net (the stiffest case),
/// H = 4.0, 1 s; at each of [`DT_FACTORS`] x [`DT`] one run (stability), and at DT/4 and DT
/// [`DT_COPIES`] perturbed copies each (accuracy against the chaotic spread).
pub fn dt_check() -> Vec<RunSpec> {
    let mut out = Vec::new();
    let base = |f: f64, copy: u64| {
        let mut s = spec(
            DT_CHECK_SET,
            "packing_j",
            SurfaceRule::Envelope,
            Pattern::Net,
            true,
            4.0,
            1.0,
            DT * f,
        );
        s.id = format!("dt-check_dt{:.0}us_copy{copy}", DT * f * 1e6);
        s.perturbation = (copy > 0).then_some(Perturbation {
            seed: copy,
            amplitude: PERTURBATION,
        });
        s
    };
    for f in DT_FACTORS {
        out.push(base(f, 0));
    }
    for f in [0.25, 1.0] {
        for c in 1..=DT_COPIES {
            out.push(base(f, c));
        }
    }
    out
}

/// Perturbed copies of each study run behind the findings' uncertainties (issue "The 5.2
/// reproduction, explained", item 1): five, the fewest whose standard error is itself known
/// to about 35 % (sd of a sample sd ~ 1/sqrt(2 (n - 1))), at the cost of five studies.
pub const UNCERTAINTY_COPIES: u64 = 5;
/// Their perturbation, m: the settled yardstick for chaotic slope flows (a tenth of a typical
/// overlap), under which the copies are independent draws; 1e-9 m copies share their early
/// evolution and would understate the spread.
pub const UNCERTAINTY_AMPLITUDE: f64 = 1e-4;

/// Copy `seed` of `spec`: the same run on its packing with every centre moved by up to
/// `amplitude` per coordinate, id `<id>_a<amplitude>_copy<seed>`.
pub fn perturbed_copy(spec: &RunSpec, seed: u64, amplitude: f64) -> RunSpec {
    let mut c = spec.clone();
    c.id = format!("{}_a{amplitude:e}_copy{seed}", spec.id);
    c.perturbation = Some(Perturbation { seed, amplitude });
    c
}

/// Copy `seed` of `spec` for the uncertainty ensembles ([`UNCERTAINTY_AMPLITUDE`]).
pub fn uncertainty_copy(spec: &RunSpec, seed: u64) -> RunSpec {
    perturbed_copy(spec, seed, UNCERTAINTY_AMPLITUDE)
}

/// The uncertainty copies of the runs of `sets` (every set but the dt-check, which has copies
/// of its own, when `sets` is empty), grouped by copy: all runs' copy 1 first, then copy 2, so
/// that each realisation of the study is complete before the next begins.
pub fn uncertainty_copies(specs: &[RunSpec], sets: &[String]) -> Vec<Vec<RunSpec>> {
    (1..=UNCERTAINTY_COPIES)
        .map(|seed| {
            specs
                .iter()
                .filter(|s| s.set != DT_CHECK_SET && s.perturbation.is_none())
                .filter(|s| sets.is_empty() || sets.contains(&s.set))
                .map(|s| uncertainty_copy(s, seed))
                .collect()
        })
        .collect()
}

/// Whether `spec` is an uncertainty copy ([`uncertainty_copy`]) rather than a run of the
/// study itself (the dt-check's perturbed copies are the study's own).
pub fn is_uncertainty_copy(spec: &RunSpec) -> bool {
    spec.set != DT_CHECK_SET && spec.perturbation.is_some()
}

/// Prefix of an ablation rerun's set name (`ablation-<name>`) and suffix of its id
/// (`<id>_ablation-<name>`, [`super::ablation`]), so no table of the study's own runs takes it
/// for one.
pub const ABLATION_PREFIX: &str = "ablation-";

/// Whether `spec` is an ablation rerun rather than a run of the study.
pub fn is_rerun(spec: &RunSpec) -> bool {
    spec.set.starts_with(ABLATION_PREFIX)
}

/// The base seeds of the other specimen sets (issue 33, item 2): the same generation and
/// settling as `packings/` (base seed 1, [`crate::packing::study::Options::seed`]), the same
/// targets, other random draws; each set is `packings-specimens/seed<s>/`, made by `dem
/// slopes --packings-only --seed <s> --out packings-specimens/seed<s>`. Four, so that with the
/// study's own specimens the spread over specimens rests on five heaps of every packing.
pub const SPECIMEN_SEEDS: [u64; 4] = [101, 201, 301, 401];

/// The study's run `spec` on the packing of the same name of specimen set `seed`
/// ([`SPECIMEN_SEEDS`]), id `<id>_seed<seed>`.
pub fn on_specimen(spec: &RunSpec, seed: u64) -> RunSpec {
    let mut s = spec.clone();
    s.id = format!("{}_{SPECIMEN_PREFIX}{seed}", spec.id);
    s.specimen = Some(seed);
    s
}

/// The runs of the study's sets (not the dt-check) on every other specimen set, one specimen
/// set after another, so an interrupted run leaves whole specimen sets behind.
pub fn specimen_runs(specs: &[RunSpec]) -> Vec<RunSpec> {
    SPECIMEN_SEEDS
        .iter()
        .flat_map(|&seed| {
            specs
                .iter()
                .filter(|s| s.set != DT_CHECK_SET && s.perturbation.is_none())
                .filter(|s| s.specimen.is_none() && !is_rerun(s))
                .map(move |s| on_specimen(s, seed))
        })
        .collect()
}

/// Whether `spec` is a run of the study itself: neither an uncertainty copy, an ablation
/// rerun ([`is_rerun`]) nor a run on another specimen set ([`specimen_runs`]).
pub fn is_study_run(spec: &RunSpec) -> bool {
    !is_uncertainty_copy(spec) && !is_rerun(spec) && spec.specimen.is_none()
}

/// Parses `i/n` (1 <= i <= n).
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s.split_once('/').ok_or("expected i/n, e.g. 1/2")?;
    let (i, n): (usize, usize) = (
        i.trim()
            .parse()
            .map_err(|_| format!("bad shard index {i:?}"))?,
        n.trim()
            .parse()
            .map_err(|_| format!("bad shard count {n:?}"))?,
    );
    if n == 0 || i == 0 || i > n {
        return Err(format!("shard {i}/{n}: need 1 <= i <= n"));
    }
    Ok((i, n))
}

/// The runs of shard `i` of `n` (round-robin over the list, deterministic).
pub fn shard(all: Vec<RunSpec>, shard: Option<(usize, usize)>) -> Vec<RunSpec> {
    match shard {
        None => all,
        Some((i, n)) => all
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % n == i - 1)
            .map(|(_, s)| s)
            .collect(),
    }
}

/// Result file of a run.
pub fn result_path(dir: &Path, id: &str) -> PathBuf {
    dir.join("runs").join(format!("{id}.json"))
}

/// Checkpoint file of a run.
pub fn checkpoint_path(dir: &Path, id: &str) -> PathBuf {
    dir.join("checkpoints").join(format!("{id}.json"))
}

/// Reads a finished run, if its file exists and holds this very spec run on this very packing
/// (`key` = [`RunSpec::key`]).
pub fn read_result(dir: &Path, spec: &RunSpec, key: u64) -> Option<RunResult> {
    let text = std::fs::read_to_string(result_path(dir, &spec.id)).ok()?;
    let r: RunResult = serde_json::from_str(&text).ok()?;
    (r.spec == *spec && r.key == key).then_some(r)
}

/// The packing of each spec (an error names a spec whose packing is not loaded) and its key.
pub(super) fn keyed<'a>(
    specs: &'a [RunSpec],
    packings: &'a BTreeMap<String, PackingState>,
) -> Result<Vec<(&'a RunSpec, &'a PackingState, u64)>, String> {
    specs
        .iter()
        .map(|s| {
            let p = packings
                .get(&s.packing_key())
                .ok_or_else(|| format!("run {}: packing {} not loaded", s.id, s.packing_key()))?;
            Ok((s, p, s.key(p)))
        })
        .collect()
}

fn write_result(dir: &Path, r: &RunResult) -> Result<(), String> {
    let path = result_path(dir, &r.spec.id);
    let d = path.parent().expect("runs/");
    std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    let text = serde_json::to_string_pretty(r).map_err(|e| e.to_string())?;
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, &path))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let _ = std::fs::remove_file(checkpoint_path(dir, &r.spec.id));
    Ok(())
}

/// Runs what is not finished yet of `specs` into `dir`, in parallel; `progress` is told each
/// finished run id. Returns the number of runs computed now.
pub fn execute(
    specs: &[RunSpec],
    packings: &BTreeMap<String, PackingState>,
    dir: &Path,
    progress: &(dyn Fn(&RunResult) + Sync),
) -> Result<usize, String> {
    let mut order: Vec<_> = keyed(specs, packings)?
        .into_iter()
        .filter(|&(s, _, key)| read_result(dir, s, key).is_none())
        .collect();
    // Longest first (small dt), so the last runs to start are short ones.
    order.sort_by(|(a, ..), (b, ..)| b.steps().cmp(&a.steps()).then(a.id.cmp(&b.id)));
    order
        .par_iter()
        .map(|&(s, packing, _)| {
            let ck = checkpoint_path(dir, &s.id);
            let r = run(
                s,
                packing,
                Checkpointing {
                    path: Some(&ck),
                    every: CHECKPOINT_EVERY,
                    stop_after: None,
                },
            )
            .map_err(|e: RunError| format!("run {}: {e}", s.id))?;
            write_result(dir, &r)?;
            progress(&r);
            Ok(())
        })
        .collect::<Result<Vec<()>, String>>()?;
    Ok(order.len())
}

/// Collects the finished results of `specs`, run on `packings`, from one or more directories
/// (the merge step). Errors name the runs that are missing.
pub fn collect(
    specs: &[RunSpec],
    packings: &BTreeMap<String, PackingState>,
    dirs: &[PathBuf],
) -> Result<Vec<RunResult>, String> {
    let mut out = Vec::new();
    let mut missing = Vec::new();
    for (s, _, key) in keyed(specs, packings)? {
        match dirs.iter().find_map(|d| read_result(d, s, key)) {
            Some(r) => out.push(r),
            None => missing.push(s.id.clone()),
        }
    }
    if missing.is_empty() {
        Ok(out)
    } else {
        Err(format!(
            "{} of {} runs missing (first: {})",
            missing.len(),
            specs.len(),
            missing[0]
        ))
    }
}

/// The packings the runs need, by [`RunSpec::packing_key`].
pub fn needed_packings(specs: &[RunSpec]) -> Vec<String> {
    let mut v: Vec<String> = specs.iter().map(|s| s.packing_key()).collect();
    v.sort();
    v.dedup();
    v
}
