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
/// parsed as such, which is also where the errors of a bad file come from; such a file is
/// read to at most [`MAX_WHOLE_BYTES`] (`dem run /dev/zero` read until memory ran out).
pub fn load(path: &Path) -> Result<Scene, CliError> {
    let file = std::fs::File::open(path).map_err(|e| CliError::io("reading", path, e))?;
    let streamed = Scene::from_plain_reader(std::io::BufReader::new(file));
    let scene = match streamed {
        Some(scene) => scene,
        None => Scene::from_toml_bytes(&read_bounded(path)?),
    }
    .map_err(|e| CliError::bad_input(format!("{}: {e}", path.display())))?;
    for warning in scene.warnings() {
        eprintln!("dem: warning: {}: {warning}", path.display());
    }
    Ok(scene)
}

/// The largest scene file read whole, bytes: a hand-written scene of 10^5 disks is about 5 MB;
/// packing files as dem writes them (465 bytes per disk) are streamed instead.
pub const MAX_WHOLE_BYTES: u64 = 256 * 1024 * 1024;

/// The bytes of `path`, bad input when there are more than [`MAX_WHOLE_BYTES`].
fn read_bounded(path: &Path) -> Result<Vec<u8>, CliError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| CliError::io("reading", path, e))?;
    let mut bytes = Vec::new();
    file.take(MAX_WHOLE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| CliError::io("reading", path, e))?;
    if bytes.len() as u64 > MAX_WHOLE_BYTES {
        return Err(CliError::bad_input(format!(
            "{}: larger than the {} MiB a scene file may have unless it is a packing file in \
             the form dem writes (read a line at a time)",
            path.display(),
            MAX_WHOLE_BYTES >> 20
        )));
    }
    Ok(bytes)
}
