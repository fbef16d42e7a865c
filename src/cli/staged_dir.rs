//! An output directory that appears whole or not at all (DESIGN.md: "Output is written to a
//! temporary directory and renamed into place, so DIR never holds half a result; an existing
//! DIR is replaced").
//!
//! The files go into `DIR.tmp-<pid>` beside `DIR`; [`StagedDir::commit`] removes an existing
//! `DIR` and renames the temporary directory into place. Dropped uncommitted (an error on the
//! way), the temporary directory is removed.

use std::fs;
use std::path::{Path, PathBuf};

use super::error::CliError;

/// A temporary directory that becomes `target` on [`StagedDir::commit`].
#[derive(Debug)]
pub struct StagedDir {
    staging: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Creates the empty staging directory for `target`. A target that names no directory
    /// (`/`, `..`) is bad input; a failure to create it is an I/O error.
    pub fn create(target: &Path) -> Result<Self, CliError> {
        let target: PathBuf = target.components().collect();
        let Some(name) = target.file_name() else {
            return Err(CliError::bad_input(format!(
                "--out {}: must name a directory",
                target.display()
            )));
        };
        let mut staged_name = name.to_owned();
        staged_name.push(format!(".tmp-{}", std::process::id()));
        let staging = target.with_file_name(staged_name);
        if staging.exists() {
            fs::remove_dir_all(&staging)
                .map_err(|e| CliError::io("removing stale", &staging, e))?;
        }
        fs::create_dir_all(&staging).map_err(|e| CliError::io("creating", &staging, e))?;
        Ok(StagedDir {
            staging,
            target,
            committed: false,
        })
    }

    /// The staging directory to write into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Replaces `target` with the staging directory.
    pub fn commit(mut self) -> Result<(), CliError> {
        if self.target.exists() {
            fs::remove_dir_all(&self.target)
                .map_err(|e| CliError::io("replacing", &self.target, e))?;
        }
        fs::rename(&self.staging, &self.target)
            .map_err(|e| CliError::io("moving into place", &self.staging, e))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            // Best effort: the error being reported matters more than the leftover.
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}
