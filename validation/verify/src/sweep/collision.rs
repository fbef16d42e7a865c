//! Sweep of the two-disk collision (thesis 5.1.2): every (mass model, beta, dt) of
//! [`super::grid`], no global damping, against the no-tension oracle (the kernel's contact
//! model), the thesis's pulling-dashpot oracle and the discrete-exact solution.

use rayon::prelude::*;

use super::discrete::{collision_check, DiscreteCheck};
use super::grid::{collision_betas, dts, MASS_MODELS};
use super::{runner, Outcome};
use crate::cases::collision::{CollisionSeries, V0};
use crate::cases::CaseOptions;
use crate::compare::collision::{evaluate, oracle, CollisionResult};
use dem_kernel::{MassModel, NormalLaw, SchemeOptions};
use dem_oracles::collision::ContactModel;

/// Run length in undamped contact durations `pi / omega` (the disks separate and drift).
pub const CONTACT_DURATIONS: f64 = 3.0;

/// Run length of the collision sweep for a mass model, s (31.8 ms sphere, 0.318 s disk).
pub fn duration(mass_model: MassModel) -> f64 {
    let opt = CaseOptions::thesis(1e-4, 0.0, 0.0).with_mass_model(mass_model);
    CONTACT_DURATIONS * std::f64::consts::PI / oracle(&opt, ContactModel::NoTension).omega()
}

/// What a stable collision run measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionMetrics {
    /// Max velocity error, restitution, momentum and energy change, contact duration, against
    /// the no-tension oracle ([`evaluate`]).
    pub result: CollisionResult,
    /// `|v1_N - v1(t_N)| / v0` at the last step (no-tension oracle).
    pub final_velocity_error: f64,
    /// The pulling-dashpot oracle's restitution (`None`: the disks never part, zeta >= 1).
    pub restitution_pulling: Option<f64>,
    /// The pulling-dashpot oracle's contact duration, s.
    pub duration_pulling: Option<f64>,
    /// Agreement with the discrete-exact solution, where it applies.
    pub discrete: Option<DiscreteCheck>,
}

impl CollisionMetrics {
    /// `|e - e_no_tension| / e_no_tension`.
    pub fn restitution_error(&self) -> f64 {
        (self.result.restitution - self.result.restitution_oracle).abs()
            / self.result.restitution_oracle
    }

    /// `e - e_pulling` (absolute, since e_pulling may be 0 or undefined); `None` where the
    /// pulling-dashpot contact never ends.
    pub fn restitution_minus_pulling(&self) -> Option<f64> {
        self.restitution_pulling
            .map(|e| self.result.restitution - e)
    }
}

/// One case of the sweep and its outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionPoint {
    /// The case.
    pub case: CaseOptions,
    /// Metrics, or the failure that stopped the run.
    pub outcome: Outcome<CollisionMetrics>,
}

fn metrics(opt: &CaseOptions, s: &CollisionSeries) -> CollisionMetrics {
    let n = s.v1.len() - 1;
    let nt = oracle(opt, ContactModel::NoTension);
    let pulling = oracle(opt, ContactModel::PullingDashpot);
    CollisionMetrics {
        result: evaluate(opt, s),
        final_velocity_error: (s.v1[n] - nt.v1(s.overlap.time(n))).abs() / V0,
        restitution_pulling: pulling.restitution(),
        duration_pulling: pulling.contact_duration(),
        discrete: collision_check(opt, &s.overlap),
    }
}

/// Runs one case for [`duration`] (whole steps) and measures it.
pub fn measure(opt: &CaseOptions) -> CollisionPoint {
    let steps = dem_kernel::steps_in(duration(opt.mass_model), opt.dt) as usize;
    CollisionPoint {
        case: *opt,
        outcome: runner::collision(opt, steps)
            .map(|s| metrics(opt, &s))
            .map_err(|u| u.failure),
    }
}

/// Measures every case in parallel; the result is in the order of `cases`.
pub fn sweep(cases: &[CaseOptions]) -> Vec<CollisionPoint> {
    cases.par_iter().map(measure).collect()
}

/// The collision grid of issue 3 under the given scheme: both mass models, {0, 0.001, 0.01,
/// critical, 0.05, 0.1} s, alpha = 0, every dt of [`dts`].
pub fn grid(scheme: SchemeOptions) -> Vec<CaseOptions> {
    let mut v = Vec::new();
    for mass_model in MASS_MODELS {
        for beta in collision_betas(mass_model) {
            for dt in dts() {
                v.push(CaseOptions {
                    dt,
                    beta,
                    alpha: 0.0,
                    mass_model,
                    scheme,
                    normal_law: NormalLaw::NoTension,
                });
            }
        }
    }
    v
}
