//! The kernel against the exact solution of its own discrete scheme.
//!
//! For the wall and the head-on collision the thesis cycle (section 3.7) is, while the contact
//! holds and pushes, the affine recurrence of [`dem_oracles::discrete::LinearRecurrence`] on the
//! overlap. The contact phase ends at the first step whose state has no overlap (`x_n <= 0`) or
//! whose total normal force would pull (`k x_n + c u_n < 0`, the kernel's no-tension clamp; the
//! spring equals `k x` exactly here because both scenes start touching, so the incremental
//! spring's onset adds nothing). From that step on no force acts and the state drifts: `u`
//! constant, `x` linear. The kernel must reproduce this to round-off, which shows it computes the
//! scheme it claims, independently of how accurate the scheme is.

use crate::cases::{collision, wall, CaseOptions, OverlapSeries};
use dem_kernel::{Material, StartVelocity};
use dem_oracles::discrete::{LinearRecurrence, Start, State};
use dem_pages::fit::{max_abs, max_abs_diff};

/// The exact discrete trajectory of the overlap, `(x_n, u_n)` for `n = 0..=steps`, from the
/// state `s1` at n = 1 (`s0` at n = 0), with the no-tension drift after the contact phase.
/// Returns the trajectory and the first step of the drift (`steps + 1` if the contact holds).
pub fn exact_trajectory(
    rec: &LinearRecurrence,
    kn: f64,
    c: f64,
    s0: State,
    s1: State,
    steps: u64,
) -> (Vec<State>, u64) {
    let mut out = vec![s0];
    let mut end = steps + 1;
    for n in 1..=steps {
        if n < end {
            let s = rec.state_at(1, s1, n);
            if s.x <= 0.0 || kn * s.x + c * s.u < 0.0 {
                end = n;
            } else {
                out.push(s);
                continue;
            }
        }
        let at_end = rec.state_at(1, s1, end);
        let drift = (n - end) as f64 * rec.dt * at_end.u;
        out.push(State {
            x: at_end.x + drift,
            u: at_end.u,
        });
    }
    (out, end)
}

/// Derived round-off bounds `(overlap, rate)` on the relative differences after `steps` steps.
///
/// Round-off in a stable linear recurrence grows at most linearly with the step count: each
/// step rounds the state with a relative error of a few eps (c = 4 operations per quantity), so
/// after N steps the relative difference is about `c N eps`. The kernel holds disk positions of
/// magnitude `position` rather than the overlap itself, whose largest value is `max_overlap`: the
/// overlap, a difference of positions, carries their round-off amplified by position/overlap.
pub fn roundoff_bounds(steps: usize, position: f64, max_overlap: f64) -> (f64, f64) {
    let base = 4.0 * steps as f64 * f64::EPSILON;
    (base * (1.0 + position / max_overlap), base)
}

/// Agreement of a kernel run with the discrete-exact trajectory: `max |kernel - exact| /
/// max |exact|` for the overlap and for the half-step rate, over the window compared.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteAgreement {
    /// Relative max difference of the overlap.
    pub overlap: f64,
    /// Relative max difference of the half-step overlap rate.
    pub rate: f64,
    /// Largest |overlap| of the exact trajectory over the window, m.
    pub max_overlap: f64,
    /// Steps compared.
    pub steps: usize,
    /// First step of the force-free drift (or steps + 1).
    pub drift_from: u64,
}

fn agreement(series: &OverlapSeries, exact: &[State], drift_from: u64) -> DiscreteAgreement {
    let x: Vec<f64> = exact.iter().map(|s| s.x).collect();
    let u: Vec<f64> = exact.iter().map(|s| s.u).collect();
    DiscreteAgreement {
        overlap: max_abs_diff(&series.overlap, &x) / max_abs(&x),
        rate: max_abs_diff(&series.rate_half, &u) / max_abs(&u),
        max_overlap: max_abs(&x),
        steps: exact.len() - 1,
        drift_from,
    }
}

fn start(opt: &CaseOptions) -> Start {
    match opt.scheme.start {
        StartVelocity::Thesis => Start::Thesis,
        StartVelocity::HalfStep => Start::HalfStep,
    }
}

/// The wall case: recurrence on the overlap with `f = m g`, from rest at touch.
/// The half-step start is compared only without global damping: the kernel applies the
/// damping closed form over the half step, the oracle's half-step start the explicit rate.
pub fn wall_agreement(opt: &CaseOptions, steps: u64) -> DiscreteAgreement {
    let m = wall::mass(opt);
    let kn = Material::table_4_1().kn;
    let c = opt.beta * kn;
    let rec = LinearRecurrence {
        omega2: kn / m,
        c_over_m: c / m,
        alpha: opt.alpha,
        f_over_m: wall::GRAVITY,
        dt: opt.dt,
    };
    let s1 = rec.start(start(opt), 0.0);
    let (exact, drift_from) = exact_trajectory(&rec, kn, c, State { x: 0.0, u: 0.0 }, s1, steps);
    agreement(&wall::run(opt, steps as usize), &exact, drift_from)
}

/// The collision case: recurrence on the overlap with the reduced mass and no force. At n = 0
/// the disks only touch, so no force acts and `s1 = (v0 dT, v0)` whatever the start convention.
pub fn collision_agreement(opt: &CaseOptions, steps: u64) -> DiscreteAgreement {
    let m = collision::mass(opt);
    let mu = 0.5 * m;
    let kn = Material::table_4_1().kn;
    let c = opt.beta * kn;
    let rec = LinearRecurrence {
        omega2: kn / mu,
        c_over_m: c / mu,
        alpha: opt.alpha,
        f_over_m: 0.0,
        dt: opt.dt,
    };
    let v0 = collision::V0;
    let s0 = State { x: 0.0, u: v0 };
    let s1 = State {
        x: v0 * opt.dt,
        u: v0,
    };
    let (exact, drift_from) = exact_trajectory(&rec, kn, c, s0, s1, steps);
    agreement(
        &collision::run(opt, steps as usize).overlap,
        &exact,
        drift_from,
    )
}
