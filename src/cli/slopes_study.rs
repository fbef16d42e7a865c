//! The parametric study of `dem slopes` (thesis 5.2; docs/command-line.md):
//! `dem slopes [--quick] [--shard i/n] [--threads N] [--packings DIR] [--study-out DIR]`
//! runs the study's runs that are not finished yet into the study directory (default
//! `slopes/`, with `--quick` `slopes-quick/`): `runs/<id>.json` per finished run,
//! `checkpoints/<id>.json` for runs in progress (a stopped study resumes from them). Without
//! `--shard` it then writes the report: `reports/slopes.md`, `reports/slopes.csv` and
//! `reports/figures/slopes_*.svg` (with `--quick`: under `slopes-quick/report/`, never
//! `reports/`). With `--shard i/n` it runs only the runs whose index is `i - 1` modulo `n` and
//! writes no report; `dem slopes --merge DIR... [--quick]` then assembles the report from the
//! run files of the given study directories (e.g. one per shard, or one shared directory).
//! Packing files are read from `--packings DIR` (default `packings/`); missing ones are made
//! first by the packings step. `dem slopes --ensemble-check [--quick]` runs only the ensemble
//! check of the implicit scheme ([`ensemble`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use dem_pages::page::Provenance;
use dem_scene::packing::file;
use dem_scene::packing::PackingState;
use dem_scene::scene::SlidingSplit;
use dem_scene::slope::{RunResult, RunSpec};
use dem_study::packing::study as packing_study;
use dem_study::slope::{ablation, catalog, ensemble as check, page, study};

use super::error::CliError;
use super::report::{revision, write_page};

/// What the study part of `dem slopes` was asked to do.
pub struct StudyArgs {
    /// Quick mode.
    pub quick: bool,
    /// Run the uncertainty copies of these sets (`Some(empty)`: all sets).
    pub uncertainty: Option<Vec<String>>,
    /// Run the ablation reruns of these choices (`Some(empty)`: all).
    pub ablation: Option<Vec<String>>,
    /// Run the study's runs on the other specimen sets.
    pub specimens: bool,
    /// Shard `(i, n)`.
    pub shard: Option<(usize, usize)>,
    /// Directories to merge (merge mode when non-empty).
    pub merge: Vec<PathBuf>,
    /// Packing files directory.
    pub packings: PathBuf,
    /// Study directory.
    pub out: PathBuf,
    /// Reports directory (full mode).
    pub reports: PathBuf,
}

/// Loads the packings the runs need.
pub fn load_packings(
    dir: &Path,
    names: &[String],
) -> Result<BTreeMap<String, PackingState>, CliError> {
    let mut out = BTreeMap::new();
    for n in names {
        let path = packing_study::packing_file(dir, n);
        let text = std::fs::read_to_string(&path).map_err(|e| CliError::io("reading", &path, e))?;
        let state = file::from_toml(&text)
            .map_err(|e| CliError::bad_input(format!("{}: {e}", path.display())))?;
        out.insert(n.clone(), state);
    }
    Ok(out)
}

/// Whether every packing file the runs need exists.
pub fn packings_present(dir: &Path, quick: bool) -> bool {
    study::needed_packings(&study::runs(quick))
        .iter()
        .all(|n| packing_study::packing_file(dir, n).exists())
}

/// The packings the ablation reruns need that the study's runs do not (the disk-mass
/// packings), sorted.
fn rerun_packings(specs: &[RunSpec], names: &[String]) -> Vec<String> {
    extra_packings(specs, &ablation::reruns(specs, names))
}

/// The packings `more` runs need that the study's `specs` do not, sorted.
fn extra_packings(specs: &[RunSpec], more: &[RunSpec]) -> Vec<String> {
    let own = study::needed_packings(specs);
    let mut extra = study::needed_packings(more);
    extra.retain(|n| !own.contains(n));
    extra
}

/// The specimen sets ([`study::SPECIMEN_SEEDS`]) with a packing missing beside the packing
/// directory `dir`.
pub fn missing_specimen_sets(quick: bool, dir: &Path) -> Vec<u64> {
    let specs = study::runs(quick);
    study::SPECIMEN_SEEDS
        .into_iter()
        .filter(|&seed| {
            let on: Vec<RunSpec> = specs.iter().map(|s| study::on_specimen(s, seed)).collect();
            extra_packings(&specs, &on)
                .iter()
                .any(|n| !packing_study::packing_file(dir, n).exists())
        })
        .collect()
}

/// Whether `--ablation NAMES` asks for reruns on packings of their own (the disk-mass
/// packings, beside the packing directory `dir`) that are missing.
pub fn reruns_need(quick: bool, names: Option<&[String]>, dir: &Path) -> bool {
    let Some(names) = names else { return false };
    rerun_packings(&study::runs(quick), names)
        .iter()
        .any(|n| !packing_study::packing_file(dir, n).exists())
}

/// The study's packings (all must be there) and those of the ablation reruns that are
/// present (a rerun on a packing not made yet is shown as not run).
pub fn load_all_packings(
    dir: &Path,
    specs: &[RunSpec],
) -> Result<BTreeMap<String, PackingState>, CliError> {
    let mut packings = load_packings(dir, &study::needed_packings(specs))?;
    let mut more = ablation::reruns(specs, &[]);
    more.extend(study::specimen_runs(specs));
    let present: Vec<String> = extra_packings(specs, &more)
        .into_iter()
        .filter(|n| packing_study::packing_file(dir, n).exists())
        .collect();
    packings.extend(load_packings(dir, &present)?);
    Ok(packings)
}

/// Runs the study (or merges) and writes the report.
pub fn main(a: StudyArgs) -> Result<(), CliError> {
    // Read before the runs: the pages name the revision that computed them.
    let revision = revision();
    let clock = Instant::now();
    let specs = study::runs(a.quick);
    let packings = load_all_packings(&a.packings, &specs)?;
    let dirs = if a.merge.is_empty() {
        let mine = study::shard(specs.clone(), a.shard);
        let total = mine.len();
        let done = std::sync::atomic::AtomicUsize::new(0);
        let bar = indicatif::ProgressBar::new(total as u64);
        let computed = study::execute(&mine, &packings, &a.out, &|r| {
            let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            bar.set_message(format!("{} ({:.1} s)", r.spec.id, r.wall_s));
            bar.set_position(k as u64);
        })
        .map_err(|e| CliError::unstable(format!("slopes: {e}")))?;
        bar.finish_and_clear();
        eprintln!(
            "slopes: {computed} runs computed, {} already finished, in {:.1} s",
            total - computed,
            clock.elapsed().as_secs_f64()
        );
        if let Some(sets) = &a.uncertainty {
            run_copies(&specs, sets, a.shard, &packings, &a.out)?;
        }
        if a.specimens {
            run_on_specimens(&specs, a.shard, &packings, &a.out)?;
        }
        if let Some(names) = &a.ablation {
            run_ablations(&specs, names, a.shard, &packings, &a.out)?;
        }
        if a.shard.is_some() {
            println!(
                "shard done: results in {}; assemble with `dem slopes --merge DIR...`",
                a.out.display()
            );
            return Ok(());
        }
        vec![a.out.clone()]
    } else {
        a.merge.clone()
    };
    let results = catalog::collect_with_copies(&specs, &packings, &dirs)
        .map_err(|e| CliError::bad_input(format!("slopes: {e}")))?;
    let mut command = String::from("cargo run --release -- slopes");
    if a.quick {
        command.push_str(" --quick");
    }
    let prov = Provenance { command, revision };
    let page = page::page(&results, &packings, &prov, a.quick);
    let target = if a.quick {
        a.out.join("report")
    } else {
        a.reports.clone()
    };
    write_page(&target, &page)?;
    let cpu: f64 = results.iter().map(|r| r.wall_s).sum();
    println!(
        "wrote {} ({} runs; {:.1} s of run time in total, {:.1} s wall now)",
        target.join("slopes.md").display(),
        results.len(),
        cpu,
        clock.elapsed().as_secs_f64()
    );
    Ok(())
}

/// An error naming a set of `--uncertainty` or an ablation of `--ablation` that the study
/// does not have; checked before anything is made (the packings step included).
pub fn check_names(
    quick: bool,
    uncertainty: Option<&[String]>,
    ablation: Option<&[String]>,
) -> Result<(), CliError> {
    if let Some(sets) = uncertainty {
        check_sets(&study::runs(quick), sets)?;
    }
    if let Some(names) = ablation {
        check_ablations(names)?;
    }
    Ok(())
}

/// An error naming a set of `--uncertainty` that the study does not have.
fn check_sets(specs: &[RunSpec], sets: &[String]) -> Result<(), CliError> {
    let known: std::collections::BTreeSet<&str> = specs
        .iter()
        .filter(|s| s.set != study::DT_CHECK_SET)
        .map(|s| s.set.as_str())
        .collect();
    match sets.iter().find(|s| !known.contains(s.as_str())) {
        Some(bad) => Err(CliError::bad_input(format!(
            "--uncertainty {bad}: no such set (the study's sets: {})",
            known.into_iter().collect::<Vec<_>>().join(", ")
        ))),
        None => Ok(()),
    }
}

/// An error naming an ablation of `--ablation` that does not exist or needs no runs.
fn check_ablations(names: &[String]) -> Result<(), CliError> {
    let known: Vec<&str> = ablation::ablations()
        .into_iter()
        .filter(|ab| ab.reruns())
        .map(|ab| ab.name)
        .collect();
    match names.iter().find(|n| !known.contains(&n.as_str())) {
        Some(bad) => Err(CliError::bad_input(format!(
            "--ablation {bad}: no such ablation with runs (the ablations: {})",
            known.join(", ")
        ))),
        None => Ok(()),
    }
}

/// `--ablation NAME...`: the reruns of the named ablations (all when empty); with `shard`,
/// only that shard of them.
fn run_ablations(
    specs: &[RunSpec],
    names: &[String],
    shard: Option<(usize, usize)>,
    packings: &BTreeMap<String, PackingState>,
    out: &Path,
) -> Result<(), CliError> {
    let mine = study::shard(ablation::reruns(specs, names), shard);
    execute_told(&mine, (packings, out), "--ablation", "ablations", &|r| {
        format!("ablation {}", r.spec.id)
    })
}

/// Runs what is not finished of `mine` into `out`, printing each finished run (`done` names
/// it) and then `<summary>: N computed, M already finished, in T s`; a failed run is an error
/// of `flag`.
fn execute_told(
    mine: &[RunSpec],
    (packings, out): (&BTreeMap<String, PackingState>, &Path),
    flag: &str,
    summary: &str,
    done: &(dyn Fn(&RunResult) -> String + Sync),
) -> Result<(), CliError> {
    let clock = Instant::now();
    let computed = study::execute(mine, packings, out, &|r| {
        eprintln!("slopes: {} done ({:.1} s)", done(r), r.wall_s);
    })
    .map_err(|e| CliError::unstable(format!("slopes {flag}: {e}")))?;
    eprintln!(
        "slopes: {summary}: {computed} computed, {} already finished, in {:.1} s",
        mine.len() - computed,
        clock.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `--specimens`: the study's runs on the other specimen sets, one set after another; with
/// `shard`, only that shard of each set.
fn run_on_specimens(
    specs: &[RunSpec],
    shard: Option<(usize, usize)>,
    packings: &BTreeMap<String, PackingState>,
    out: &Path,
) -> Result<(), CliError> {
    let all = study::specimen_runs(specs);
    for seed in study::SPECIMEN_SEEDS {
        let set: Vec<RunSpec> = all
            .iter()
            .filter(|s| s.specimen == Some(seed))
            .cloned()
            .collect();
        let mine = study::shard(set, shard);
        execute_told(
            &mine,
            (packings, out),
            "--specimens",
            &format!("specimen set {seed}"),
            &|r| format!("specimen {seed} {}", r.spec.id),
        )?;
    }
    Ok(())
}

/// `--uncertainty SET...`: the perturbed copies of the runs of `sets` (all when empty), one
/// realisation (copy k of every run) after another, so an interrupted run leaves whole
/// realisations behind; with `shard`, only that shard of each realisation.
fn run_copies(
    specs: &[RunSpec],
    sets: &[String],
    shard: Option<(usize, usize)>,
    packings: &BTreeMap<String, PackingState>,
    out: &Path,
) -> Result<(), CliError> {
    for (k, copies) in study::uncertainty_copies(specs, sets)
        .into_iter()
        .enumerate()
    {
        let mine = study::shard(copies, shard);
        let copy = k + 1;
        execute_told(
            &mine,
            (packings, out),
            "--uncertainty",
            &format!("copy {copy} of every run"),
            &|r| format!("copy {copy} {}", r.spec.id),
        )?;
    }
    Ok(())
}

/// What `dem slopes --ensemble-check` was asked for.
pub struct EnsembleArgs {
    /// The shortened check (`--quick`).
    pub quick: bool,
    /// Copies per arm instead of the default (`--copies`).
    pub copies: Option<u64>,
    /// Sliding split of every run (`--sliding`).
    pub sliding: SlidingSplit,
    /// Perturbation amplitude instead of the default 1e-9 m (`--amplitude`).
    pub amplitude: Option<f64>,
}

/// `dem slopes --ensemble-check [--quick]`: the ensemble check of issue 7
/// ([`dem_study::slope::ensemble`]), all runs in parallel, each kept in `out/ensemble/runs/`
/// and reused there under the same key; writes `ensemble.md` (a page
/// name with the non-default options) and its figure to `reports` (with `quick`: the
/// shortened check, to `out/report/`).
pub fn ensemble(
    args: &EnsembleArgs,
    packings: &Path,
    out: &Path,
    reports: &Path,
) -> Result<(), CliError> {
    let revision = revision();
    let clock = Instant::now();
    let quick = args.quick;
    let mut config = if quick {
        check::Config::short()
    } else {
        check::Config::full()
    };
    if let Some(n) = args.copies {
        config.copies = n;
    }
    config.sliding = args.sliding;
    if let Some(a) = args.amplitude {
        if !(a.is_finite() && a > 0.0) {
            return Err(CliError::bad_input(format!(
                "--amplitude {a}: must be a positive number of metres"
            )));
        }
        config.amplitude = a;
    }
    let loaded = load_packings(packings, std::slice::from_ref(&config.packing))?;
    let packing = &loaded[&config.packing];
    let total = config.specs().len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let store = out.join("ensemble");
    let outcome = check::check(&config, packing, Some(&store), &|r| {
        let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        eprintln!(
            "ensemble: {k} computed of {total}: {} ({:.1} s)",
            r.spec.id, r.wall_s
        );
    })
    .map_err(|e| CliError::unstable(format!("slopes --ensemble-check: {e}")))?;
    let mut command = String::from("cargo run --release -- slopes --ensemble-check");
    if quick {
        command.push_str(" --quick");
    }
    if let Some(n) = args.copies {
        command.push_str(&format!(" --copies {n}"));
    }
    if args.sliding == SlidingSplit::Spring {
        command.push_str(" --sliding spring");
    }
    if let Some(a) = args.amplitude {
        command.push_str(&format!(" --amplitude {a:e}"));
    }
    let prov = Provenance { command, revision };
    let page = check::page(&outcome, &prov);
    let target = if quick {
        out.join("report")
    } else {
        reports.to_path_buf()
    };
    write_page(&target, &page)?;
    println!(
        "wrote {} ({total} runs, {:.1} s)\n{}",
        target.join(&page.file).display(),
        clock.elapsed().as_secs_f64(),
        check::conclusion(&outcome)
    );
    Ok(())
}
