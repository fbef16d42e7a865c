//! Packings as a run reads them: the state that resumes exactly ([`state`]), its file
//! ([`file`]: a scene with a saved contact history) and measurements of a state ([`measure`]).
//! How a packing is settled is [`crate::settle`].

pub mod file;
pub mod measure;
pub mod state;

pub use state::{
    box_walls, particles_at_rest, settling_sim, PackingSim, PackingState, SettlingLaw,
};
