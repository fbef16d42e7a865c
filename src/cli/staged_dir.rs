//! An output directory that appears whole or not at all (docs/command-line.md: output is
//! written to a staging directory and renamed into place, so DIR never holds half a result), and that
//! never replaces a directory of the user's.
//!
//! The files go into `DIR.tmp-<pid>` beside `DIR`; [`StagedDir::commit`] removes an existing
//! `DIR` and renames the temporary directory into place. Every directory made here holds a
//! marker file, [`MARKER`], so an existing `DIR` is replaced only when this program wrote it
//! (or it is empty); any other `DIR` is refused as bad input before anything is written, unless
//! the caller forces it ([`StagedDir::create_with`]).
//!
//! The staging directory is removed when the [`StagedDir`] is dropped uncommitted (an error on
//! the way), when the process gets SIGINT or SIGTERM ([`clean_up_on_signals`]), and, for a
//! process that died without either (SIGKILL, power loss), by the next
//! [`StagedDir::create_with`] for the same `DIR`, which removes marked `DIR.tmp-<pid>` siblings
//! whose process is gone.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

use super::error::CliError;

/// The marker file in every directory this program writes: its presence is what allows the
/// directory to be replaced.
pub const MARKER: &str = ".dem-output";

/// What [`MARKER`] says to a person who finds it.
const MARKER_TEXT: &str = "Written by dem. dem replaces a directory holding this file (and \
                           only such a directory) when given it as an output directory.\n";

/// The staging directories of this process not yet committed or removed: what the signal
/// handler removes. Held while a staging directory is made, committed or removed, so the
/// handler never races a commit.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic while holding the lock leaves the list itself consistent.
    LIVE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// A temporary directory that becomes `target` on [`StagedDir::commit`].
#[derive(Debug)]
pub struct StagedDir {
    staging: PathBuf,
    target: PathBuf,
    force: bool,
    committed: bool,
}

/// Whether `dir` was written by this program (it holds [`MARKER`]).
pub fn is_dem_output(dir: &Path) -> bool {
    dir.join(MARKER).is_file()
}

/// Whether the existing `target` may be replaced without `--force`: a directory this program
/// wrote, or an empty one.
fn replaceable(target: &Path) -> bool {
    target.is_dir()
        && (is_dem_output(target)
            || fs::read_dir(target).is_ok_and(|mut entries| entries.next().is_none()))
}

impl StagedDir {
    /// Creates the empty staging directory for `target` (with its [`MARKER`]), after removing
    /// stale staging directories of dead processes beside it. Bad input, with nothing
    /// written: a target that names no directory (`/`, `..`); one that holds any of `reads`
    /// (the files the command reads: its scene) or the working directory, whatever `force`
    /// says; and an existing `target` that is not a directory this program wrote (nor an
    /// empty one) unless `force`. A failure to create the directory is an I/O error.
    pub fn create_with(target: &Path, force: bool, reads: &[&Path]) -> Result<Self, CliError> {
        let target: PathBuf = target.components().collect();
        let Some(name) = target.file_name() else {
            return Err(CliError::bad_input(format!(
                "--out {}: must name a directory",
                target.display()
            )));
        };
        if let Some(held) = held_inside(&target, reads) {
            return Err(CliError::bad_input(format!(
                "--out {}: holds {}, which this command reads; replacing it would delete                  it (--force included): name another directory",
                target.display(),
                held.display()
            )));
        }
        if target.exists() && !force && !replaceable(&target) {
            return Err(CliError::bad_input(format!(
                "--out {}: exists and was not written by dem (it has no {MARKER}); refusing \
                 to replace it: name another directory, remove it, or give --force",
                target.display()
            )));
        }
        let prefix = format!("{}.tmp-", name.to_string_lossy());
        remove_stale_siblings(&target, &prefix);
        let staging = target.with_file_name(format!("{prefix}{}", std::process::id()));
        {
            let mut live = live();
            if is_dem_output(&staging) {
                // Left by an earlier process with this pid.
                fs::remove_dir_all(&staging)
                    .map_err(|e| CliError::io("removing stale", &staging, e))?;
            } else if staging.exists() {
                return Err(CliError::bad_input(format!(
                    "--out {}: {} is in the way and was not written by dem",
                    target.display(),
                    staging.display()
                )));
            }
            fs::create_dir_all(&staging).map_err(|e| CliError::io("creating", &staging, e))?;
            live.push(staging.clone());
        }
        // From here on a failure drops `staged`, which removes the directory again.
        let staged = StagedDir {
            staging,
            target,
            force,
            committed: false,
        };
        let marker = staged.staging.join(MARKER);
        fs::write(&marker, MARKER_TEXT).map_err(|e| CliError::io("writing", &marker, e))?;
        Ok(staged)
    }

    /// The staging directory to write into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Replaces `target` with the staging directory. A `target` that became something other
    /// than a directory this program wrote while the command ran (made by the user meanwhile)
    /// is not replaced unless `force`: the result is kept beside it, as `DIR.result-<pid>`
    /// without the marker (so nothing removes it), and that is bad input.
    pub fn commit(mut self) -> Result<(), CliError> {
        let mut live = live();
        if self.target.exists() && !self.force && !replaceable(&self.target) {
            let kept = self.target.with_file_name(format!(
                "{}.result-{}",
                self.target
                    .file_name()
                    .unwrap_or_default()
                    .to_string_lossy(),
                std::process::id()
            ));
            let _ = fs::remove_file(self.staging.join(MARKER));
            fs::rename(&self.staging, &kept)
                .map_err(|e| CliError::io("moving aside", &self.staging, e))?;
            live.retain(|d| *d != self.staging);
            self.committed = true;
            return Err(CliError::bad_input(format!(
                "--out {}: appeared during the run and was not written by dem (it has no \
                 {MARKER}); left as it is: the result is in {}",
                self.target.display(),
                kept.display()
            )));
        }
        if self.target.is_dir() {
            fs::remove_dir_all(&self.target)
                .map_err(|e| CliError::io("replacing", &self.target, e))?;
        } else if self.target.exists() {
            // Only with `force`: a file where the directory goes.
            fs::remove_file(&self.target)
                .map_err(|e| CliError::io("replacing", &self.target, e))?;
        }
        fs::rename(&self.staging, &self.target)
            .map_err(|e| CliError::io("moving into place", &self.staging, e))?;
        live.retain(|d| *d != self.staging);
        self.committed = true;
        Ok(())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let mut live = live();
            // Best effort: the error being reported matters more than the leftover.
            let _ = fs::remove_dir_all(&self.staging);
            live.retain(|d| *d != self.staging);
        }
    }
}

/// Removes the staging directory `dir` while other threads may still be writing into it (the
/// signal handler's case: a VTK frame being written): it is first renamed to
/// `<dir>-removing`, atomically, so that a file created by its old path afterwards fails
/// instead of landing in a directory `remove_dir_all` has already emptied (which then cannot
/// be removed and is left without its marker). Best effort.
fn remove_under_writers(dir: &Path) {
    let mut removing = dir.as_os_str().to_owned();
    removing.push("-removing");
    let removing = PathBuf::from(removing);
    match fs::rename(dir, &removing) {
        Ok(()) => {
            let _ = fs::remove_dir_all(&removing);
        }
        Err(_) => {
            let _ = fs::remove_dir_all(dir);
        }
    }
}

/// The first of `reads` that lies inside `target` (or is it), or the working directory if
/// `target` is it or a folder above it: what replacing `target` must not delete. Paths are
/// compared canonical (links resolved); a path that does not exist yet holds nothing.
fn held_inside(target: &Path, reads: &[&Path]) -> Option<PathBuf> {
    let target = fs::canonicalize(target).ok()?;
    let cwd = std::env::current_dir()
        .ok()
        .and_then(|d| fs::canonicalize(d).ok());
    reads
        .iter()
        .filter_map(|r| fs::canonicalize(r).ok())
        .chain(cwd)
        .find(|r| r.starts_with(&target))
}

/// Whether process `pid` is alive, where the system can tell (`/proc`); `true` where it
/// cannot, so that nothing is removed on a guess.
fn alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}

/// Removes the siblings of `target` named `<prefix><pid>` (`DIR.tmp-<pid>`) that hold
/// [`MARKER`] and whose process is gone: staging directories of a run killed without a chance
/// to clean up. Best effort: what cannot be read or removed is left alone.
fn remove_stale_siblings(target: &Path, prefix: &str) {
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let pid = name
            .to_str()
            .and_then(|n| n.strip_prefix(prefix))
            .and_then(|p| p.parse::<u32>().ok());
        let path = entry.path();
        if pid.is_some_and(|p| p != std::process::id() && !alive(p)) && is_dem_output(&path) {
            let _ = fs::remove_dir_all(&path);
        }
    }
}

/// Starts a thread that, on SIGINT or SIGTERM, removes this process's uncommitted staging
/// directories and exits with status 128 + the signal's number (130, 143). Call it once, at
/// start-up; an error means the handler could not be installed (the signals then keep their
/// default action).
pub fn clean_up_on_signals() -> std::io::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
    std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                // Held until exit: no staging directory is committed or made after this.
                let live = live();
                for dir in live.iter() {
                    remove_under_writers(dir);
                }
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory for one test.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir()
            .join(format!("dem_staged_dir_{}", std::process::id()))
            .join(name);
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn staging_of(target: &Path) -> PathBuf {
        let name = target.file_name().unwrap().to_string_lossy();
        target.with_file_name(format!("{name}.tmp-{}", std::process::id()))
    }

    #[test]
    fn a_user_directory_is_refused_unless_forced() {
        let dir = scratch("refuse");
        let out = dir.join("out");
        fs::create_dir_all(&out).unwrap();
        fs::write(out.join("mine.txt"), "keep").unwrap();
        let e = StagedDir::create_with(&out, false, &[]).unwrap_err();
        assert_eq!(e.status, super::super::error::Status::BadInput);
        assert!(e.message.contains("--force"), "{}", e.message);
        assert!(!staging_of(&out).exists());
        assert_eq!(fs::read_to_string(out.join("mine.txt")).unwrap(), "keep");

        let staged = StagedDir::create_with(&out, true, &[]).unwrap();
        fs::write(staged.path().join("new.txt"), "new").unwrap();
        staged.commit().unwrap();
        assert!(!out.join("mine.txt").exists());
        assert!(is_dem_output(&out) && out.join("new.txt").is_file());
    }

    #[test]
    fn own_and_empty_directories_and_forced_files_are_replaced() {
        let dir = scratch("replace");
        let out = dir.join("out");
        fs::create_dir_all(&out).unwrap();
        StagedDir::create_with(&out, false, &[])
            .unwrap()
            .commit()
            .unwrap();
        fs::write(out.join("old.txt"), "old").unwrap();
        StagedDir::create_with(&out, false, &[])
            .unwrap()
            .commit()
            .unwrap();
        assert!(is_dem_output(&out) && !out.join("old.txt").exists());

        let file = dir.join("file");
        fs::write(&file, "a file").unwrap();
        assert!(StagedDir::create_with(&file, false, &[]).is_err());
        StagedDir::create_with(&file, true, &[])
            .unwrap()
            .commit()
            .unwrap();
        assert!(is_dem_output(&file));
    }

    #[test]
    fn a_dropped_stage_is_removed_and_unregistered() {
        let dir = scratch("drop");
        let out = dir.join("out");
        let staged = StagedDir::create_with(&out, false, &[]).unwrap();
        let staging = staged.path().to_path_buf();
        assert!(live().contains(&staging));
        drop(staged);
        assert!(!staging.exists() && !out.exists());
        assert!(!live().contains(&staging));
    }

    #[test]
    fn stale_stages_of_dead_processes_are_removed() {
        let dir = scratch("stale");
        let out = dir.join("out");
        // No pid reaches u32::MAX - 1 (Linux caps them at 2^22).
        let dead = dir.join(format!("out.tmp-{}", u32::MAX - 1));
        let parent = dir.join(format!("out.tmp-{}", std::os::unix::process::parent_id()));
        let users = dir.join("out.tmp-12345678x");
        for d in [&dead, &parent, &users] {
            fs::create_dir_all(d).unwrap();
            fs::write(d.join(MARKER), MARKER_TEXT).unwrap();
        }
        let unmarked = dir.join(format!("out.tmp-{}", u32::MAX - 2));
        fs::create_dir_all(&unmarked).unwrap();
        drop(StagedDir::create_with(&out, false, &[]).unwrap());
        assert!(!dead.exists(), "the dead process's stage is left");
        assert!(parent.exists() && users.exists() && unmarked.exists());
        // A directory under this process's own staging name is reused only if dem wrote it.
        let own = staging_of(&out);
        fs::create_dir_all(&own).unwrap();
        fs::write(own.join("mine.txt"), "keep").unwrap();
        assert!(StagedDir::create_with(&out, false, &[]).is_err());
        assert!(own.join("mine.txt").exists());
        fs::write(own.join(MARKER), MARKER_TEXT).unwrap();
        drop(StagedDir::create_with(&out, false, &[]).unwrap());
        assert!(!own.exists());
    }
}
