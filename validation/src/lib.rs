//! Scenes, sweeps, error norms, plots and report writing for the DEM kernel.

pub mod bench;
pub mod cases;
pub mod compare;
pub mod detection;
pub mod fit;
pub mod heap;
pub mod markdown;
pub mod packing;
pub mod plot;
pub mod report;
pub mod run;
pub mod scene;
pub mod slope;
pub mod stability;
pub mod sweep;
pub mod timing;
