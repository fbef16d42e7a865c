//! Reading and validating a scene file for a subcommand.

use std::path::Path;

use dem_validation::scenes::scene::Scene;

use super::error::CliError;

/// The validated scene at `path`. An unreadable file is an I/O error (status 1); a file that is
/// not UTF-8 (the message names the line and column of the first invalid byte) or not a valid
/// scene is bad input (status 2), with a message naming the file and the key or particle
/// concerned. Warnings are printed on stderr.
pub fn load(path: &Path) -> Result<Scene, CliError> {
    let bytes = std::fs::read(path).map_err(|e| CliError::io("reading", path, e))?;
    let scene = Scene::from_toml_bytes(&bytes)
        .map_err(|e| CliError::bad_input(format!("{}: {e}", path.display())))?;
    for warning in scene.warnings() {
        eprintln!("dem: warning: {}: {warning}", path.display());
    }
    Ok(scene)
}
