//! Agreement of a swept run with the exact solution of the discrete scheme
//! ([`crate::compare::discrete`]), over a window of the first [`WINDOW`] steps, where it applies:
//! the lagged dashpot with the other options at their defaults, and with the half-step start
//! only without global damping (see [`crate::compare::discrete::wall_agreement`]). On the wall
//! only the contact phase is compared (after the disk leaves the wall gravity acts on the flight,
//! which the force-free drift of the exact trajectory does not model); in the collision the
//! drift after the contact is compared too.

use super::grid::wall_gravity;
use crate::cases::{collision, wall, CaseOptions, OverlapSeries};
use crate::compare::discrete::{exact_trajectory, roundoff_bounds};
use dem_kernel::{Material, SchemeOptions, StartVelocity};
use dem_oracles::discrete::{LinearRecurrence, Start, State};
use dem_pages::fit::{max_abs, max_abs_diff};

/// Steps compared with the discrete-exact solution (the exact trajectory costs `O(N log N)`).
pub const WINDOW: usize = 10_000;

/// Relative max differences `max|kernel - exact| / max|exact|` over the compared steps, beside
/// the round-off bounds of [`roundoff_bounds`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteCheck {
    /// Overlap difference.
    pub overlap: f64,
    /// Half-step overlap-rate difference.
    pub rate: f64,
    /// Round-off bound on the overlap difference.
    pub overlap_bound: f64,
    /// Round-off bound on the rate difference.
    pub rate_bound: f64,
    /// Steps compared.
    pub steps: usize,
}

impl DiscreteCheck {
    /// Whether both differences are within their round-off bounds.
    pub fn within_bounds(&self) -> bool {
        self.overlap <= self.overlap_bound && self.rate <= self.rate_bound
    }
}

/// Whether the discrete-exact oracle describes this case's scheme.
pub fn applies(opt: &CaseOptions) -> bool {
    let plain = SchemeOptions {
        start: opt.scheme.start,
        ..SchemeOptions::thesis()
    };
    opt.scheme == plain && (opt.scheme.start == StartVelocity::Thesis || opt.alpha == 0.0)
}

fn start(s: StartVelocity) -> Start {
    match s {
        StartVelocity::Thesis => Start::Thesis,
        StartVelocity::HalfStep => Start::HalfStep,
    }
}

fn check(series: &OverlapSeries, exact: &[State], position: f64) -> DiscreteCheck {
    let n = exact.len().min(series.len());
    let x: Vec<f64> = exact[..n].iter().map(|s| s.x).collect();
    let u: Vec<f64> = exact[..n].iter().map(|s| s.u).collect();
    let max_overlap = max_abs(&x);
    let (overlap_bound, rate_bound) = roundoff_bounds(n - 1, position, max_overlap);
    DiscreteCheck {
        overlap: max_abs_diff(&series.overlap[..n], &x) / max_overlap,
        rate: max_abs_diff(&series.rate_half[..n], &u) / max_abs(&u),
        overlap_bound,
        rate_bound,
        steps: n - 1,
    }
}

fn recurrence(opt: &CaseOptions, mass: f64, f_over_m: f64) -> LinearRecurrence {
    let kn = Material::table_4_1().kn;
    LinearRecurrence {
        omega2: kn / mass,
        c_over_m: opt.beta * kn / mass,
        alpha: opt.alpha,
        f_over_m,
        dt: opt.dt,
    }
}

/// The wall run `series` against the discrete-exact overlap over its contact phase within the
/// window (at the gravity of [`wall_gravity`]); `None` where the oracle does not apply.
pub fn wall_check(opt: &CaseOptions, series: &OverlapSeries) -> Option<DiscreteCheck> {
    if !applies(opt) || series.len() < 2 {
        return None;
    }
    let rec = recurrence(opt, wall::mass(opt), wall_gravity(opt.mass_model));
    let kn = Material::table_4_1().kn;
    let steps = WINDOW.min(series.len() - 1) as u64;
    let s1 = rec.start(start(opt.scheme.start), 0.0);
    let s0 = State { x: 0.0, u: 0.0 };
    let (mut exact, end) = exact_trajectory(&rec, kn, opt.beta * kn, s0, s1, steps);
    exact.truncate(end as usize);
    (exact.len() >= 2).then(|| check(series, &exact, wall::RADIUS))
}

/// The collision's overlap against the discrete-exact trajectory (contact and drift) within the
/// window; `None` where the oracle does not apply.
pub fn collision_check(opt: &CaseOptions, series: &OverlapSeries) -> Option<DiscreteCheck> {
    if !applies(opt) || series.len() < 2 {
        return None;
    }
    let rec = recurrence(opt, 0.5 * collision::mass(opt), 0.0);
    let kn = Material::table_4_1().kn;
    let steps = WINDOW.min(series.len() - 1) as u64;
    let v0 = collision::V0;
    let s0 = State { x: 0.0, u: v0 };
    let s1 = State {
        x: v0 * opt.dt,
        u: v0,
    };
    let (exact, _) = exact_trajectory(&rec, kn, opt.beta * kn, s0, s1, steps);
    Some(check(series, &exact, 2.0 * collision::RADIUS))
}
