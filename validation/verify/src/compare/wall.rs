//! The settling disk against the continuous oracle.
//!
//! Global damping `-alpha m V` is a linear viscous force on the absolute velocity, and on the
//! wall the absolute velocity is minus the overlap rate, so with global damping the overlap still
//! obeys a linear ODE, `m delta'' = -k delta - (beta k + alpha m) delta' + m g`: the oracle with
//! `beta_eff = beta + alpha m / k`. (The thesis, section 5.1.1, says results with global damping
//! "cannot be directly compared with analytical solutions"; for this scene they can.)

use crate::cases::{wall, CaseOptions, OverlapSeries};
use dem_oracles::wall::WallSettling;
use dem_pages::fit::max_abs_diff;

/// The continuous oracle for a wall case, global damping folded into the dashpot.
pub fn oracle(opt: &CaseOptions) -> WallSettling {
    let m = wall::mass(opt);
    let kn = dem_kernel::Material::table_4_1().kn;
    WallSettling {
        mass: m,
        kn,
        beta: opt.beta + opt.alpha * m / kn,
        gravity: wall::GRAVITY,
    }
}

/// Max-norm errors of a recorded run against the continuous oracle, made dimensionless with
/// the static deflection `delta_s = m g / k` (overlap) and with `g / omega` (overlap rate, the
/// undamped peak rate). Well posed where the thesis's pointwise percent error is not (it divides
/// by an overlap that starts at zero).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallErrors {
    /// `max_n |delta_n - delta(t_n)| / delta_s`.
    pub overlap: f64,
    /// `max_n |vbar_n - delta'(t_n)| / (g / omega)`, with the synchronous rate `vbar_n`.
    pub rate: f64,
}

/// Errors of `series` against the oracle of `opt`.
pub fn errors(opt: &CaseOptions, series: &OverlapSeries) -> WallErrors {
    let o = oracle(opt);
    let exact_overlap: Vec<f64> = (0..series.len())
        .map(|n| o.overlap(series.time(n)))
        .collect();
    let exact_rate: Vec<f64> = (0..series.len())
        .map(|n| o.overlap_rate(series.time(n)))
        .collect();
    WallErrors {
        overlap: max_abs_diff(&series.overlap, &exact_overlap) / o.static_deflection(),
        rate: max_abs_diff(&series.rate, &exact_rate) / (wall::GRAVITY / o.omega()),
    }
}

/// Runs the case to `t_end` (rounded to whole steps) and returns its errors.
pub fn run_errors(opt: &CaseOptions, t_end: f64) -> WallErrors {
    let steps = dem_kernel::steps_in(t_end, opt.dt) as usize;
    errors(opt, &wall::run(opt, steps))
}
