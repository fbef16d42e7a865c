//! Sweep of the wall-settling scene (thesis 5.1.1): every (mass model, beta, alpha, dt) of
//! [`super::grid`], thesis scheme, against the continuous oracle (global damping folded into the
//! dashpot, [`crate::compare::wall::oracle`]) and the discrete-exact solution. The weight is the
//! sphere's under both mass models ([`super::grid::wall_gravity`]).

use rayon::prelude::*;

use super::discrete::{wall_check, DiscreteCheck};
use super::grid::{dts, to_standard_gravity, wall_betas, ALPHAS, MASS_MODELS};
use super::{runner, Outcome};
use crate::cases::{CaseOptions, OverlapSeries};
use crate::compare::wall::{errors, oracle, WallErrors};
use dem_kernel::{MassModel, NormalLaw, SchemeOptions};

/// Length of each run in undamped periods `2 pi / omega` of its mass model.
pub const PERIODS: f64 = 4.0;

/// Run length of the wall sweep for a mass model, s (0.12 s sphere, 1.19 s disk).
pub fn duration(mass_model: MassModel) -> f64 {
    let o = oracle(&CaseOptions::thesis(1e-4, 0.0, 0.0).with_mass_model(mass_model));
    PERIODS * std::f64::consts::TAU / o.omega()
}

/// What a stable wall run measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallMetrics {
    /// Max-norm errors over the run against the continuous oracle (overlap / (m g / k), rate /
    /// (g / omega)).
    pub errors: WallErrors,
    /// `|delta_N - delta(t_N)| / (m g / k)` at the last step.
    pub final_overlap_error: f64,
    /// Agreement with the discrete-exact solution, where it applies.
    pub discrete: Option<DiscreteCheck>,
    /// Steps run.
    pub steps: usize,
}

/// One case of the sweep and its outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct WallPoint {
    /// The case.
    pub case: CaseOptions,
    /// Metrics, or the failure that stopped the run.
    pub outcome: Outcome<WallMetrics>,
}

fn metrics(opt: &CaseOptions, raw: &OverlapSeries) -> WallMetrics {
    let s = to_standard_gravity(opt.mass_model, raw);
    let n = s.len() - 1;
    let o = oracle(opt);
    WallMetrics {
        errors: errors(opt, &s),
        final_overlap_error: (s.overlap[n] - o.overlap(s.time(n))).abs() / o.static_deflection(),
        discrete: wall_check(opt, raw),
        steps: n,
    }
}

/// Runs one case for [`duration`] (whole steps) and measures it.
pub fn measure(opt: &CaseOptions) -> WallPoint {
    let steps = dem_kernel::steps_in(duration(opt.mass_model), opt.dt) as usize;
    WallPoint {
        case: *opt,
        outcome: runner::wall(opt, steps)
            .map(|s| metrics(opt, &s))
            .map_err(|u| u.failure),
    }
}

/// Measures every case in parallel; the result is in the order of `cases`.
pub fn sweep(cases: &[CaseOptions]) -> Vec<WallPoint> {
    cases.par_iter().map(measure).collect()
}

/// The wall grid of issue 3 under the given scheme: both mass models, {0, 0.001, 0.01,
/// critical, 0.05, 0.1} s, alpha in {0, 0.5, 1, 3, 10} 1/s, every dt of [`dts`].
pub fn grid(scheme: SchemeOptions) -> Vec<CaseOptions> {
    let mut v = Vec::new();
    for mass_model in MASS_MODELS {
        for beta in wall_betas(mass_model) {
            for alpha in ALPHAS {
                for dt in dts() {
                    v.push(CaseOptions {
                        dt,
                        beta,
                        alpha,
                        mass_model,
                        scheme,
                        normal_law: NormalLaw::NoTension,
                    });
                }
            }
        }
    }
    v
}
