//! `dem check SCENE.toml`: prints the predicted stable time step of the scene on its first line
//! (`predicted_max_dt = <seconds>`), then human-readable detail (which mode or contact binds,
//! omega, zeta, the rule of thumb, the global-damping accuracy limit), and the warnings of
//! its time step for its scheme: beyond the stable limit, or below it where the run stays
//! bounded but leaves the exact behaviour (docs/command-line.md). Bad input
//! exits with status 2, as in `run`; a warning is not an error (status 0).

use std::path::PathBuf;

use dem_scene::limits::predict_scene;

use super::error::CliError;
use super::scene_file;

/// Arguments of `dem check`.
#[derive(clap::Args)]
#[command(
    after_help = "Exit status: 0 success (also when dt exceeds the prediction: that is \
                        a warning); 1 I/O error; 2 bad input."
)]
pub struct Args {
    /// The scene file (TOML; see README.md, "Scene files").
    scene: PathBuf,
}

/// Runs the subcommand.
pub fn main(args: Args) -> Result<(), CliError> {
    let scene = scene_file::load(&args.scene)?;
    let prediction = predict_scene(&scene);
    if let Some(why) = prediction.unresolvable() {
        return Err(CliError::bad_input(format!(
            "{}: {why}",
            args.scene.display()
        )));
    }
    println!("predicted_max_dt = {}", prediction.max_dt);
    print!("{}", prediction.detail(scene.dt()));
    for w in prediction.warnings(scene.dt()) {
        eprintln!("dem: warning: {}: {w}", args.scene.display());
    }
    Ok(())
}
