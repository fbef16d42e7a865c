//! A minimal 2D discrete element kernel: disks, rigid half-plane walls, the Cundall–Strack
//! contact model of thesis section 3.5, global damping and the central-difference cycle of
//! section 3.7.
//!
//! One time step is the Cundall cycle, [`Simulation::step`], which wires the stages of the
//! `cycle` module, one file each with its inputs, outputs and tests:
//! 1. detect contacts ([`detect`]: none, all pairs, or a cell search, [`nbs`], behind a
//!    [`skin`]),
//! 2. contact forces (`cycle/pairs.rs`, `cycle/walls.rs`, `cycle/record.rs` over [`contact`]:
//!    geometry, relative velocity, the force law, the history merge),
//! 3. external forces ([`external`]),
//! 4. velocities (`cycle/explicit_velocities.rs`: the closed-form global-damping update of
//!    section 3.7, [`integrate`]; or `cycle/implicit_velocities.rs` over [`implicit`]),
//! 5. positions and the guard rails (`cycle/positions.rs`, [`guard`]).
//!
//! What a scene uses is composed at compile time through the type parameters of
//! [`Simulation`]: the pair detector, the tangential law, the external forces and the energy
//! ledger. A frictionless disk on a wall uses [`NoPairs`], [`Frictionless`], [`NoExternal`]
//! and [`NoLedger`], and its step does no pair, tangential, external or bookkeeping work.

pub mod builder;
pub mod clock;
pub mod contact;
mod cycle;
pub mod detect;
pub mod external;
pub mod guard;
pub mod implicit;
pub mod integrate;
pub mod ledger;
pub mod material;
pub mod math;
pub mod memory;
pub mod nbs;
pub mod particles;
pub mod saved;
pub mod scheme;
pub mod simulation;
pub mod skin;
#[cfg(test)]
mod testing;
pub mod wall;

pub use builder::Builder;
pub use clock::{interval_steps, steps_covering, steps_in, whole_steps, StepClock, StepsError};
pub use contact::tangential::{Coulomb, DissipativeCoulomb, Frictionless, TangentialLaw};
pub use cycle::pairs::PoolError;
pub use detect::{AllPairs, NoPairs, PairDetector};
pub use external::{ExternalForces, NoExternal};
pub use guard::Failure;
pub use ledger::{Books, EnergyLedger, GlobalDamping, GuardLedger, Ledger, LedgerTotals, NoLedger};
pub use material::{ContactPhysics, MassModel, Material, NormalLaw};
pub use math::Vec2;
pub use memory::{Bytes, HeapBytes};
pub use nbs::Nbs;
pub use particles::Particles;
pub use saved::SavedContacts;
pub use scheme::{
    Damping, HistoryUpdate, Named, Onset, SchemeOptions, StartVelocity, EXPLICIT_NUMERICS, NUMERICS,
};
pub use simulation::{PhaseTimes, Setup, Simulation};
pub use skin::Skin;
pub use wall::Wall;
