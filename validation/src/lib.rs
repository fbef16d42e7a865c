//! Scenes, sweeps, error norms, plots and report writing for the DEM kernel.

pub mod cases;
