//! Parameter sweeps of the section 5.1 scenes (issue 3): time step, contact damping beta,
//! global damping alpha, mass model and scheme option, run in parallel over cases with rayon and
//! collected in input order, so results do not depend on the thread count.
//!
//! A run that goes unstable (the kernel's `step()` returns a [`dem_kernel::Failure`]) is kept
//! as such, with its failure, rather than stopping the sweep.

pub mod collision;
pub mod discrete;
pub mod grid;
pub mod restitution;
pub mod runner;
pub mod schemes;
pub mod summary;
pub mod wall;

use dem_kernel::Failure;

/// What one case of a sweep produced: its metrics, or the failure that stopped it.
pub type Outcome<M> = Result<M, Failure>;
