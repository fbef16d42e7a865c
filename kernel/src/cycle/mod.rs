//! The stages of one Cundall cycle (thesis 3.2), each a function of explicit inputs and
//! outputs (as rapier's pipeline passes its sets); [`crate::Simulation::step`] wires them and
//! does nothing else:
//!
//! 0. [`start`]: the contacts present at t = 0, once, when a simulation is built;
//! 1. detection: [`crate::detect::PairDetector::lend`] (`detect.rs`, `nbs.rs`, `skin.rs`);
//! 2. contact forces: [`pairs`] (on the calling thread or a pool) and [`walls`]; each contact is
//!    resolved once and committed to the force sum or deferred to the implicit solve by
//!    [`record`];
//! 3. external forces: [`crate::external::ExternalForces::accumulate`];
//! 4. velocities: [`explicit_velocities`] (the closed-form update of section 3.7) or
//!    [`implicit_velocities`] (implicit dashpots with status rounds, [`crate::implicit`]);
//! 5. positions and the guard rails on the new state: [`positions`];
//!
//! with a pool and enough particles, stages 4 and 5 of the explicit scheme run together by
//! ranges of particles on it ([`threaded_update`]).

pub(crate) mod explicit_velocities;
pub(crate) mod implicit_velocities;
pub(crate) mod pairs;
pub(crate) mod positions;
pub(crate) mod record;
pub(crate) mod start;
pub(crate) mod threaded_update;
pub(crate) mod walls;
