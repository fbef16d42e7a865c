//! What a settling scene runs (its `[settle]` and `[body_force]` tables): the horizontal body
//! force that flattens a heap ([`body_force`]) and when a settling run is at rest
//! ([`criterion`]).

pub mod body_force;
pub mod criterion;

pub use body_force::HorizontalBodyForce;
pub use criterion::{residual, Criterion, Residual, SettleError, Settled, Verdict};
