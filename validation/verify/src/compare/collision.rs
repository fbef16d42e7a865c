//! The two-disk collision against the continuous no-tension oracle (Schwager & Pöschel 2007),
//! the model the kernel implements: the interaction ends when the total normal force reaches
//! zero and the disks then drift apart.

use crate::cases::collision::{self, CollisionSeries};
use crate::cases::CaseOptions;
use dem_oracles::collision::{ContactModel, HeadOnCollision};
use dem_pages::fit::max_abs_diff;

/// The oracle of a collision case under the given contact model.
pub fn oracle(opt: &CaseOptions, model: ContactModel) -> HeadOnCollision {
    let m = collision::mass(opt);
    HeadOnCollision {
        m1: m,
        m2: m,
        kn: dem_kernel::Material::table_4_1().kn,
        beta: opt.beta,
        v0: collision::V0,
        model,
    }
}

/// What a collision run measured, and its errors against the no-tension oracle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionResult {
    /// `max_n |v1_n - v1(t_n)| / v0` (synchronous velocities).
    pub velocity_error: f64,
    /// Restitution measured after separation, `-(v1 - v2)/v0`.
    pub restitution: f64,
    /// The no-tension oracle's restitution.
    pub restitution_oracle: f64,
    /// Relative change of total momentum, `|p_end - p_0| / p_0`.
    pub momentum_change: f64,
    /// Relative change of kinetic energy, `(K_end - K_0)/K_0`.
    pub kinetic_change: f64,
    /// Steps during which the total normal force pushed (the kernel's contact duration, in s).
    pub duration: f64,
    /// The oracle's contact duration, s.
    pub duration_oracle: f64,
}

/// Runs the collision for `t_end` (long enough for the disks to separate) and measures it.
pub fn measure(opt: &CaseOptions, t_end: f64) -> CollisionResult {
    let steps = dem_kernel::steps_in(t_end, opt.dt) as usize;
    let s = collision::run(opt, steps);
    evaluate(opt, &s)
}

/// Measures a recorded collision.
pub fn evaluate(opt: &CaseOptions, s: &CollisionSeries) -> CollisionResult {
    let o = oracle(opt, ContactModel::NoTension);
    let n = s.v1.len();
    let exact_v1: Vec<f64> = (0..n).map(|k| o.v1(s.overlap.time(k))).collect();
    let m = collision::mass(opt);
    let (u1, u2) = (s.v1_half[n - 1], s.v2_half[n - 1]);
    let p0 = m * collision::V0;
    let k0 = 0.5 * m * collision::V0 * collision::V0;
    let k_end = 0.5 * m * (u1 * u1 + u2 * u2);
    let pushing = s.overlap.overlap.iter().zip(&s.overlap.rate_half).skip(1);
    let kn = dem_kernel::Material::table_4_1().kn;
    let duration_steps = pushing
        .take_while(|(x, u)| **x > 0.0 && kn * **x + opt.beta * kn * **u >= 0.0)
        .count();
    CollisionResult {
        velocity_error: max_abs_diff(&s.v1, &exact_v1) / collision::V0,
        restitution: -(u1 - u2) / collision::V0,
        restitution_oracle: o.restitution().expect("the no-tension contact always ends"),
        momentum_change: (m * (u1 + u2) - p0).abs() / p0,
        kinetic_change: (k_end - k0) / k0,
        duration: dem_kernel::StepClock::at(duration_steps as u64, opt.dt).t,
        duration_oracle: o
            .contact_duration()
            .expect("the no-tension contact always ends"),
    }
}
