//! The stable step a scene is checked against, predicted, and the guard of a running one:
//!
//! * [`closed_form`] — `dt < 2/omega`, `dt < (2/omega)(sqrt(1 + zeta^2) - zeta)` with the lagged
//!   dashpot, and the global-damping accuracy limit `alpha dt < 2`, derived.
//! * [`network`] — `M`, `K` of the contact network and its modes (faer).
//! * [`predict`] — the scene's predicted limit (what `dem check` prints).
//! * [`guard`] — the energy-growth guard of a run.
//! * [`restitution`] — the restitution a scene's step gives a normal impact, against the
//!   no-tension closed form (the accuracy of impacts, and the energy an onset adds).
//! * [`advice`] — what to do about a failed run: the time step to retry with, or the cause
//!   when it is not the step.
//!
//! The measured limits and the stability page are in [`dem_verify::stability`].

pub mod advice;
pub mod closed_form;
pub mod guard;
pub mod network;
pub mod predict;
pub mod restitution;

pub use advice::{advice, Advice};
pub use predict::{predict_scene, Prediction, SAFETY_FACTOR};
