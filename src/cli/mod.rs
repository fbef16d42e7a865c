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
