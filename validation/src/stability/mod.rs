//! Stability of the thesis's explicit scheme: predicted limits (closed forms for one degree of
//! freedom, and the eigenvalues of the linearised contact network of a scene or packing),
//! measured limits by bisection on dt, the energy-growth guard of a run, and the report page.
//!
//! * [`closed_form`] — `dt < 2/omega`, `dt < (2/omega)(sqrt(1 + zeta^2) - zeta)` with the lagged
//!   dashpot, and the global-damping accuracy limit `alpha dt < 2`, derived.
//! * [`network`] — `M`, `K` of the contact network and its modes (faer).
//! * [`linearised`] — the kernel's cycle linearised about a packing, geometric terms included:
//!   exact flow and each method's one-step map (dense).
//! * [`predict`] — the scene's predicted limit (what `dem check` prints).
//! * [`measure`] — bisection on dt for the wall, the collision and a settled packing.
//! * [`packing`] — a small settled polydisperse packing.
//! * [`guard`] — energy growth in a run that can only lose energy.
//! * [`page`] — `reports/stability.md`.

pub mod closed_form;
pub mod guard;
pub mod linearised;
pub mod measure;
pub mod network;
pub mod packing;
pub mod page;
pub mod predict;

pub use predict::{predict_scene, Prediction, SAFETY_FACTOR};
