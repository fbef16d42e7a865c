//! Packings as a run reads them: the state that resumes exactly ([`state`]), its file
//! ([`file`]: a scene with a saved contact history), measurements of a state ([`measure`]) and
//! the horizontal body force that flattens a heap ([`body_force`]), and when a settling run is
//! at rest ([`settle`]).

pub mod body_force;
pub mod file;
pub mod measure;
pub mod settle;
pub mod state;

pub use body_force::HorizontalBodyForce;
pub use settle::{residual, Criterion, Residual, SettleError, Settled, Verdict};
pub use state::{
    box_walls, particles_at_rest, settling_sim, PackingSim, PackingState, SettlingLaw,
};
