//! `dem run SCENE.toml --out DIR [--threads N]`: runs one scene and writes `DIR/trajectory.csv`
//! and `DIR/summary.json` (DESIGN.md, "Command line contract").
//!
//! Bad input (status 2) is detected before anything is written. A run that goes unstable
//! (status 3) leaves `summary.json` with `stable = false` and its `failure`, and the rows before
//! the failure as `trajectory.partial.csv`, but no `trajectory.csv`.

mod summary;
mod trajectory;

use std::fs;
use std::path::PathBuf;

use dem_validation::run::run;

use super::error::CliError;
use super::scene_file;
use super::staged_dir::StagedDir;
use summary::Summary;
use trajectory::TrajectoryWriter;

/// Arguments of `dem run`.
#[derive(clap::Args)]
#[command(
    after_help = "Exit status: 0 success; 1 I/O or internal error; 2 bad input \
                        (nothing written); 3 the run went unstable (summary.json with \
                        stable = false, trajectory.partial.csv, no trajectory.csv)."
)]
pub struct Args {
    /// The scene file (TOML; see README.md, "Scene files").
    scene: PathBuf,
    /// The output directory; replaced if it exists.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Worker threads. Accepted for a uniform command line; the kernel step is single-threaded
    /// for now, and results never depend on this value.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    threads: Option<u32>,
}

/// Runs the subcommand.
pub fn main(args: Args) -> Result<(), CliError> {
    // The kernel step is single-threaded: `--threads` has nothing to configure yet.
    let Args {
        scene,
        out,
        threads: _,
    } = args;
    let path = scene;
    let scene = scene_file::load(&path)?;
    // The warning of `dem check`, repeated before the run.
    if let Some(w) = dem_validation::stability::predict_scene(&scene).warning(scene.dt()) {
        eprintln!("dem: warning: {}: {w}", path.display());
    }
    let staged = StagedDir::create(&out)?;
    let csv = staged.path().join("trajectory.csv");
    let mut writer =
        TrajectoryWriter::create(&csv).map_err(|e| CliError::io("creating", &csv, e))?;
    let outcome =
        run(&scene, |frame| writer.frame(frame)).map_err(|e| CliError::io("writing", &csv, e))?;
    writer
        .finish()
        .map_err(|e| CliError::io("writing", &csv, e))?;
    if !outcome.stable() {
        let partial = staged.path().join("trajectory.partial.csv");
        fs::rename(&csv, &partial).map_err(|e| CliError::io("renaming", &csv, e))?;
    }
    let summary_path = staged.path().join("summary.json");
    fs::write(&summary_path, Summary::new(&scene, &outcome).to_json())
        .map_err(|e| CliError::io("writing", &summary_path, e))?;
    staged.commit()?;
    match outcome.failure {
        None => Ok(()),
        Some(failure) => Err(CliError::unstable(format!(
            "{failure}; summary in {} (suggested dt = {} s)",
            out.display(),
            scene.suggested_dt()
        ))),
    }
}
