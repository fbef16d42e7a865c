//! Reading and validating a scene file for a subcommand.

use std::path::Path;

use dem_scene::scene::Scene;

use super::error::CliError;

/// The validated scene at `path`. An unreadable file is an I/O error (status 1); a file that is
/// not UTF-8 (the message names the line and column of the first invalid byte) or not a valid
/// scene is bad input (status 2), with a message naming the file and the key or particle
/// concerned. Warnings are printed on stderr.
///
/// A file in the form `dem` writes packing files in is read as a stream (never held whole:
/// the text of a 10^6-disk packing is about 465 bytes per disk); any other is read whole and
/// parsed as such, which is also where the errors of a bad file come from.
pub fn load(path: &Path) -> Result<Scene, CliError> {
    let file = std::fs::File::open(path).map_err(|e| CliError::io("reading", path, e))?;
    let streamed = Scene::from_plain_reader(std::io::BufReader::new(file));
    let scene = match streamed {
        Some(scene) => scene,
        None => {
            let bytes = std::fs::read(path).map_err(|e| CliError::io("reading", path, e))?;
            Scene::from_toml_bytes(&bytes)
        }
    }
    .map_err(|e| CliError::bad_input(format!("{}: {e}", path.display())))?;
    for warning in scene.warnings() {
        eprintln!("dem: warning: {}: {warning}", path.display());
    }
    Ok(scene)
}
