//! Stability of the thesis's explicit scheme, measured: limits by bisection on dt beside the
//! predicted ones of [`dem_scene::limits`] (closed forms, the contact network's modes),
//! the linearised cycle, and the report page.
//!
//! * [`linearised`] — the kernel's cycle linearised about a packing, geometric terms included:
//!   exact flow and each method's one-step map (dense).
//! * [`measure`] — bisection on dt for the wall, the collision and a settled packing.
//! * [`packing`] — a small settled polydisperse packing.
//! * [`page`] — `reports/stability.md`.

pub mod linearised;
pub mod measure;
pub mod packing;
pub mod page;
