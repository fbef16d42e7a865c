//! The slope model of thesis sections 4.3, 4.4 and 5.2, as a `[slope]` scene runs it: surface
//! particles ([`surface`]), the flow-generated drag ([`drag`]), reinforcement springs
//! ([`springs`]) and their patterns ([`pattern`]), composed as the scene's external forces
//! ([`forces`]); one run with its measurements and energy ledger ([`run`], [`spec`]),
//! resumable from checkpoints ([`checkpoint`]); a run as a scene file and back ([`scene`]).
//!
//! The kernel stays unaware of all of it: drag and springs enter through
//! [`dem_kernel::ExternalForces`], the measurements read the state between steps.

pub mod checkpoint;
pub mod drag;
pub mod forces;
pub mod pattern;
pub mod run;
pub mod scene;
pub mod spec;
pub mod springs;
pub mod surface;

pub use drag::{flow_velocity, Drag};
pub use forces::SlopeForces;
pub use pattern::Pattern;
pub use run::{run, Checkpointing, RunError, Start};
pub use spec::{EnergyBook, Perturbation, RunResult, RunSpec};
pub use springs::{SpringLaw, Springs};
pub use surface::SurfaceRule;
