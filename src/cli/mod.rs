//! The subcommands of `dem`, one file each, and what they share: exit statuses, loading a scene
//! file, and writing an output directory atomically.

pub mod bench;
pub mod check;
pub mod error;
pub mod report;
pub mod run;
pub mod scene_file;
pub mod slopes;
pub mod slopes_study;
pub mod staged_dir;

/// The most threads any `--threads` takes: far above the cores of any machine this runs on,
/// and a bound on the pool a typo could start (`--threads 99999` built 99999 threads).
pub const MAX_THREADS: i64 = 256;
