//! Settling under gravity until the packing is at rest, by a stated criterion instead of the
//! thesis's fixed 4 s: what a scene's `[settle]` table asks for (the packings of thesis 4.1
//! are settled as such scenes; [`crate::run`] checks the criterion).
//!
//! Criterion, checked every `check_every` of simulated time once `t >= t_min`: both
//! - the unbalanced-force ratio `R = sum_i |F_c(i) + m(i) g| / sum_i m(i) |g|` (the resultant of
//!   the contact forces of the last step and gravity, relative to the total weight), and
//! - the largest particle speed `max_i |V(i)|` (half-step velocities)
//!
//! are below their thresholds. A run that has not met it by `t_max` (the scene's `t_end`) says
//! how far it was; a kernel failure (blow-up, a centre inside another disk) is passed on.

use dem_kernel::Vec2;
use dem_kernel::{EnergyLedger, ExternalForces, Failure, PairDetector, Simulation, TangentialLaw};

/// When a packing counts as settled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Criterion {
    /// Interval between checks, s.
    pub check_every: f64,
    /// Threshold on the unbalanced-force ratio R (dimensionless).
    pub force_ratio: f64,
    /// Threshold on the largest speed, m/s.
    pub max_speed: f64,
    /// No check before this time, s (e.g. while a body force acts).
    pub t_min: f64,
    /// Give up at this time, s.
    pub t_max: f64,
}

impl Criterion {
    /// The criterion of the packings: checks every 0.01 s, R < 1e-3 and max speed < 1e-4 m/s
    /// (0.1 mm/s: a disk of 5 mm radius moves 2 % of its radius per second), between
    /// `t_min` and `t_max`.
    pub fn packing(t_min: f64, t_max: f64) -> Self {
        Criterion {
            check_every: 0.01,
            force_ratio: 1e-3,
            max_speed: 1e-4,
            t_min,
            t_max,
        }
    }
}

/// The residuals at one check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residual {
    /// Time of the check, s.
    pub t: f64,
    /// Unbalanced-force ratio R.
    pub force_ratio: f64,
    /// Largest speed, m/s.
    pub max_speed: f64,
}

/// A settled run: when the criterion held and the residual history.
#[derive(Clone, Debug, PartialEq)]
pub struct Settled {
    /// Simulated time at which the criterion first held, s.
    pub t: f64,
    /// Residuals at every check, in time order.
    pub history: Vec<Residual>,
}

/// Why settling stopped without a settled packing.
#[derive(Clone, Debug, PartialEq)]
pub enum SettleError {
    /// The kernel stopped the run.
    Unstable(Failure),
    /// The criterion did not hold by `t_max`.
    NotSettled(Residual),
}

impl std::fmt::Display for SettleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SettleError::Unstable(failure) => write!(f, "settling: {failure}"),
            SettleError::NotSettled(r) => write!(
                f,
                "settling: not at rest by t = {} s (unbalanced-force ratio {:.3e}, max speed \
                 {:.3e} m/s)",
                r.t, r.force_ratio, r.max_speed
            ),
        }
    }
}

impl std::error::Error for SettleError {}

/// The residuals of the simulation's current state.
pub fn residual<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger>(
    sim: &Simulation<D, T, E, L>,
    gravity: Vec2,
) -> Residual {
    let p = sim.particles();
    let mut unbalanced = 0.0;
    let mut weight = 0.0;
    for (i, f) in sim.contact_forces().iter().enumerate() {
        unbalanced += (f + gravity * p.mass[i]).norm();
        weight += p.mass[i] * gravity.norm();
    }
    let max_speed = p.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
    Residual {
        t: sim.time(),
        force_ratio: unbalanced / weight,
        max_speed,
    }
}

/// What a check of the criterion decides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// At rest: the run stops here.
    Settled,
    /// Not yet; go on.
    Continue,
    /// Not at rest by `t_max`.
    GiveUp,
}

impl Criterion {
    /// Whether a check at time `t` counts (`t >= t_min`, to half a step `dt`).
    pub fn due(&self, t: f64, dt: f64) -> bool {
        t >= self.t_min - 0.5 * dt
    }

    /// The verdict of residual `r` at a check of a run with time step `dt`.
    pub fn judge(&self, r: &Residual, dt: f64) -> Verdict {
        if self.due(r.t, dt) && r.force_ratio < self.force_ratio && r.max_speed < self.max_speed {
            Verdict::Settled
        } else if r.t >= self.t_max - 0.5 * dt {
            Verdict::GiveUp
        } else {
            Verdict::Continue
        }
    }
}
