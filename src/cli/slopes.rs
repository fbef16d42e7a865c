//! `dem slopes --packings-only [--quick] [--stiff | --disk-mass] [--seed N] [--threads N]
//! [--out DIR] [--force] [--reports DIR]`: makes the twelve packings of thesis section 4.1
//! (docs/command-line.md), writes them as packing files to `DIR` (default `packings/`,
//! replaced whole if dem wrote it; any other existing `DIR` is refused before the settling
//! runs unless `--force`) with a VTK series of packing (j)'s settling under `DIR/vtk/`, and
//! writes the packings page `packings.md` and its figures to `reports/` (`packings_stiff.md`
//! with `--stiff`; with `--quick` the page goes to `DIR/report/` instead, so a smoke run never
//! touches `reports/`). With `--disk-mass`, only packing (j) and its two body-force packings,
//! settled with disk mass for the `disk-mass` ablation, to `packings-disk/` and
//! `packings_disk.md`. Same bytes for the same seed at any thread count (timings are printed,
//! not written).

use std::path::{Path, PathBuf};
use std::time::Instant;

use dem_pages::page::Provenance;
use dem_scene::packing::file;
use dem_scene::scene::SlidingSplit;
use dem_study::packing::study::{self, Options};
use dem_study::packing::{page, vtk};

use super::error::CliError;
use super::report::{revision, write_atomically, write_page};
use super::staged_dir::StagedDir;

/// The base seed of the study's own specimens (`packings/`).
const DEFAULT_SEED: u64 = 1;

/// Arguments of `dem slopes`.
#[derive(clap::Args)]
pub struct Args {
    /// Make the packings only (without it: the packings if missing, then the study).
    #[arg(long)]
    packings_only: bool,
    /// Packings (a) and (j) only, one try each, no body-force packings, no stability probe.
    #[arg(long)]
    quick: bool,
    /// The stiffness of the thesis's static-deflection claim instead of Table 4-1's K_n.
    #[arg(long)]
    stiff: bool,
    /// Only packing (j) and its body-force packings, settled with disk mass at the thickness
    /// that keeps (j)'s weight (the `disk-mass` ablation's packings; default --out
    /// `packings-disk`).
    #[arg(long, requires = "packings_only", conflicts_with_all = ["quick", "stiff"])]
    disk_mass: bool,
    /// Base seed of the specimen generation (packing k uses seed + k). With another seed than
    /// the default the packings page goes to `DIR/report/` beside the packings, not to
    /// `reports/` (the other specimen sets, `packings-specimens/seed<S>/`).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    seed: u64,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=super::MAX_THREADS))]
    threads: Option<u32>,
    /// Where the packing files go (default `packings`; replaced whole if dem wrote it; see
    /// --force). With --scene: the scene file to write.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Write the scene file of one study run (ID from the `id` column of reports/slopes.csv,
    /// e.g. random_packing_j_none_H4.0) to --out FILE, read from the packings of `packings/`;
    /// `dem run FILE --out DIR` reproduces the run. No run is made.
    #[arg(long, value_name = "ID", requires = "out",
          conflicts_with_all = ["packings_only", "shard", "merge", "ensemble_check"])]
    scene: Option<String>,
    /// Replace --out even if it is not a directory dem wrote (without it such a directory is
    /// refused, exit 2, nothing written).
    #[arg(long)]
    force: bool,
    /// Where the packings page goes (ignored with --quick).
    #[arg(long, value_name = "DIR", default_value = "reports")]
    reports: PathBuf,
    /// Study: run only shard i of n (1 <= i <= n) and write no report (see --merge).
    #[arg(long, value_name = "i/n", value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Study: assemble the report from the run files of these study directories (no runs).
    #[arg(long, value_name = "DIR", num_args = 1..)]
    merge: Vec<PathBuf>,
    /// Study: where run results and checkpoints go (default `slopes`, `slopes-quick` with --quick).
    #[arg(long, value_name = "DIR")]
    study_out: Option<PathBuf>,
    /// Run only the ensemble check of the implicit scheme (issue 7) and write `ensemble.md`
    /// (with --quick: the shortened check, page under the study directory's `report/`).
    #[arg(long, conflicts_with_all = ["packings_only", "shard", "merge"])]
    ensemble_check: bool,
    /// Study: also run the perturbed copies behind the findings' uncertainties (five per run,
    /// 1e-4 m) of the named sets (`random`, `identical-linear`, `identical-envelope`; every set
    /// when none is named), one copy of every run after another, resumable like the study; the
    /// page shows the copies present in the study directory whether or not this is given.
    #[arg(long, value_name = "SET", num_args = 0..,
          conflicts_with_all = ["packings_only", "merge", "ensemble_check", "scene"])]
    uncertainty: Option<Vec<String>>,
    /// Study: also run the ablation reruns of the named silent choices (the names of the
    /// page's ablation table and docs/command-line.md, e.g. `linear-rule`, `dashpot-pulls`,
    /// `shorter-run`; every one when none is named): the runs of the sets each reading
    /// touches made again with the alternative, resumable like the study; the page's
    /// ablation table shows the reruns present in the study directory.
    #[arg(long, value_name = "NAME", num_args = 0..,
          conflicts_with_all = ["packings_only", "merge", "ensemble_check", "scene"])]
    ablation: Option<Vec<String>>,
    /// Study: also run the study's runs (every set but the dt-check) on the other specimen
    /// sets, `packings-specimens/seed<S>/` for S = 101, 201, 301, 401 (made first where
    /// missing, about 2 min each), one set after another, resumable like the study; the page
    /// reads the runs present whether or not this is given.
    #[arg(long, conflicts_with_all = ["packings_only", "merge", "ensemble_check", "scene", "quick"])]
    specimens: bool,
    /// Ensemble check: perturbed copies per arm (default 15, 5 with --quick).
    #[arg(long, value_name = "N", requires = "ensemble_check",
          value_parser = clap::value_parser!(u64).range(2..))]
    copies: Option<u64>,
    /// Ensemble check: the sliding split of every run (`dissipative`, the default: the
    /// energy-consistent split; `spring`: the Cundall-Strack split, written to
    /// `ensemble_spring.md`).
    #[arg(long, value_name = "SPLIT", requires = "ensemble_check", value_parser = ["spring", "dissipative"])]
    sliding: Option<String>,
    /// Ensemble check: the largest displacement per coordinate of the perturbed copies, m
    /// (default 1e-9; written to `ensemble_a<M>.md`).
    #[arg(long, value_name = "M", requires = "ensemble_check")]
    amplitude: Option<f64>,
}

impl Args {
    /// The packing directory: `--out`, default `packings` (`packings-disk` with
    /// `--disk-mass`).
    fn packing_dir(&self) -> PathBuf {
        let default = PathBuf::from("packings");
        match &self.out {
            Some(dir) => dir.clone(),
            None if self.disk_mass => study::disk_dir(&default),
            None => default,
        }
    }
}

/// `--scene ID --out FILE`: the scene file of one run of the study (of the quick study with
/// `--quick`; its own runs, their uncertainty copies and the ablation reruns), its packing
/// read from `packings/`. An existing FILE is replaced only with `--force`; the file is
/// written whole or not at all.
fn scene(id: &str, quick: bool, file: &Path, force: bool) -> Result<(), CliError> {
    let specs = dem_study::slope::catalog::every_run(quick);
    let Some(spec) = specs.iter().find(|s| s.id == id) else {
        return Err(CliError::bad_input(format!(
            "--scene {id}: no such run in the {}study (ids are the `id` column of \
             reports/slopes.csv, e.g. {}, and the file stems of slopes/runs/: copies \
             `<id>_a1e-4_copy<k>`, ablation reruns `<id>_ablation-<name>`)",
            if quick { "quick " } else { "" },
            specs[0].id
        )));
    };
    if file.is_dir() {
        return Err(CliError::bad_input(format!(
            "--out {}: is a directory; --scene writes a file (--force replaces a file, never \
             a directory)",
            file.display()
        )));
    }
    if file.exists() && !force {
        return Err(CliError::bad_input(format!(
            "--out {}: exists; give --force to replace it",
            file.display()
        )));
    }
    let packings = super::slopes_study::load_packings(
        Path::new("packings"),
        std::slice::from_ref(&spec.packing),
    )?;
    let text = dem_scene::slope::scene::scene_text(spec, &packings[&spec.packing]);
    write_atomically(file, &text)?;
    println!("dem slopes: wrote the scene of {id} to {}", file.display());
    Ok(())
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    dem_study::slope::study::parse_shard(s)
}

/// Runs the subcommand: the packings (made first if their files are missing), then the study.
pub fn main(args: Args) -> Result<(), CliError> {
    if let Some(id) = &args.scene {
        let file = args.out.as_deref().expect("clap: --scene requires --out");
        return scene(id, args.quick, file, args.force);
    }
    if args.packings_only {
        return packings(args);
    }
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build_global()
            .map_err(|e| CliError::bad_input(format!("--threads {n}: {e}")))?;
    }
    if args.ensemble_check {
        let quick = args.quick;
        let options = super::slopes_study::EnsembleArgs {
            quick,
            copies: args.copies,
            sliding: match args.sliding.as_deref() {
                Some("spring") => SlidingSplit::Spring,
                _ => SlidingSplit::Dissipative,
            },
            amplitude: args.amplitude,
        };
        return super::slopes_study::ensemble(
            &options,
            &args.packing_dir(),
            &args
                .study_out
                .unwrap_or_else(|| PathBuf::from(if quick { "slopes-quick" } else { "slopes" })),
            &args.reports,
        );
    }
    super::slopes_study::check_names(
        args.quick,
        args.uncertainty.as_deref(),
        args.ablation.as_deref(),
    )?;
    if args.merge.is_empty()
        && !super::slopes_study::packings_present(&args.packing_dir(), args.quick)
    {
        make_first(&args, false, args.packing_dir())?;
    }
    if args.merge.is_empty()
        && super::slopes_study::reruns_need(
            args.quick,
            args.ablation.as_deref(),
            &args.packing_dir(),
        )
    {
        make_first(&args, true, study::disk_dir(&args.packing_dir()))?;
    }
    if args.specimens {
        for seed in super::slopes_study::missing_specimen_sets(args.quick, &args.packing_dir()) {
            let out = study::specimens_dir(&args.packing_dir())
                .join(format!("{}{seed}", dem_scene::slope::spec::SPECIMEN_PREFIX));
            make_first(
                &Args {
                    seed,
                    ..args_clone(&args)
                },
                false,
                out,
            )?;
        }
    }
    let quick = args.quick;
    let packings = args.packing_dir();
    super::slopes_study::main(super::slopes_study::StudyArgs {
        quick,
        uncertainty: args.uncertainty,
        ablation: args.ablation,
        specimens: args.specimens,
        shard: args.shard,
        merge: args.merge,
        packings,
        out: args
            .study_out
            .unwrap_or_else(|| PathBuf::from(if quick { "slopes-quick" } else { "slopes" })),
        reports: args.reports,
    })
}

/// The packings step before the study, the study's packings or (`disk_mass`) the disk-mass
/// ablation's, into `out`.
fn make_first(args: &Args, disk_mass: bool, out: PathBuf) -> Result<(), CliError> {
    let what = if disk_mass {
        "the disk-mass packings"
    } else {
        "packing files"
    };
    eprintln!(
        "slopes: {what} missing in {}; making them first",
        out.display()
    );
    packings(Args {
        packings_only: true,
        disk_mass,
        out: Some(out),
        threads: None,
        merge: Vec::new(),
        shard: None,
        study_out: None,
        ..args_clone(args)
    })
}

fn args_clone(a: &Args) -> Args {
    Args {
        packings_only: a.packings_only,
        quick: a.quick,
        stiff: a.stiff,
        disk_mass: a.disk_mass,
        seed: a.seed,
        threads: a.threads,
        out: a.out.clone(),
        force: a.force,
        scene: a.scene.clone(),
        reports: a.reports.clone(),
        shard: a.shard,
        merge: a.merge.clone(),
        study_out: a.study_out.clone(),
        ensemble_check: a.ensemble_check,
        copies: a.copies,
        uncertainty: a.uncertainty.clone(),
        ablation: a.ablation.clone(),
        specimens: a.specimens,
        sliding: a.sliding.clone(),
        amplitude: a.amplitude,
    }
}

/// The packings step (`--packings-only`).
fn packings(args: Args) -> Result<(), CliError> {
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build_global()
            .map_err(|e| CliError::bad_input(format!("--threads {n}: {e}")))?;
    }
    let mut command = String::from("cargo run --release -- slopes --packings-only");
    for (on, flag) in [
        (args.quick, " --quick"),
        (args.stiff, " --stiff"),
        (args.disk_mass, " --disk-mass"),
    ] {
        if on {
            command.push_str(flag);
        }
    }
    if args.seed != 1 {
        command.push_str(&format!(" --seed {}", args.seed));
    }
    // The revision is read before anything is written: the staged output directory would
    // otherwise show as an untracked change and mark every page dirty.
    let prov = Provenance {
        command,
        revision: revision(),
    };
    // Before the settling runs: a refused --out costs nothing.
    let out = args.packing_dir();
    let staged = StagedDir::create_with(&out, args.force, &[])?;
    let clock = Instant::now();
    let options = Options {
        seed: args.seed,
        stiff: args.stiff,
        quick: args.quick,
        disk_mass: args.disk_mass,
    };
    let study = study::run(options, &|name| {
        eprintln!(
            "slopes: {name} settled ({:.0} s)",
            clock.elapsed().as_secs_f64()
        )
    })
    .map_err(|e| CliError::unstable(format!("slopes: {e}")))?;
    for p in &study.packings {
        let comment = format!(
            "Packing {} made by `{}` (seed {}): {} disks, surface slope {:.2} deg, settled \
             at t = {:.2} s.\nA saved state (format_version 2, README \"Packing files\"): velocities \
             are half-step values, contacts the spring history of the last step.",
            p.label,
            prov.command,
            args.seed,
            p.measured.count,
            p.measured.line.angle_deg(),
            p.settled.t
        );
        let path = staged.path().join(format!("{}.toml", p.name));
        write_atomically(&path, &file::to_toml(&p.state, &comment))?;
    }
    for (k, frame) in study.frames.iter().enumerate() {
        let path = staged.path().join(format!("vtk/settling_j_{k:04}.vtk"));
        let text = vtk::polydata(frame.t, &frame.pos, &study.frame_radius, &frame.vel);
        write_atomically(&path, &text)?;
    }
    let (file, prefix) = if args.stiff {
        ("packings_stiff.md", "packing_stiff_")
    } else if args.disk_mass {
        ("packings_disk.md", "packing_disk_")
    } else {
        ("packings.md", "packing_")
    };
    let page = page::page(&study, &prov, file, prefix);
    // A smoke run's page, or that of another specimen set, stays beside its packings.
    let beside = args.quick || args.seed != DEFAULT_SEED;
    let reports = if beside {
        staged.path().join("report")
    } else {
        args.reports.clone()
    };
    if beside {
        write_page(&reports, &page)?;
    }
    staged.commit()?;
    if !beside {
        write_page(&reports, &page)?;
    }
    println!(
        "wrote {} packings to {} and {} ({:.1} s)",
        study.packings.len(),
        out.display(),
        if beside {
            out.join("report").join(file)
        } else {
            reports.join(file)
        }
        .display(),
        clock.elapsed().as_secs_f64()
    );
    Ok(())
}
