//! The central-difference update of thesis section 3.7 with global damping.
//!
//! With the damping force `-alpha m V^T` evaluated at the mean `V^T = (V^{T-dT/2} + V^{T+dT/2})/2`,
//! solving `V^{T+dT/2} = V^{T-dT/2} + (F - alpha m V^T) dT / m` for `V^{T+dT/2}` gives
//!
//! `V^{T+dT/2} = ((1 - alpha dT/2) V^{T-dT/2} + F dT / m) / (1 + alpha dT/2)`
//!
//! and likewise for omega with the torque and I. Then `P^{T+dT} = P^T + V^{T+dT/2} dT`.

use crate::math::Vec2;

/// The two factors of the damped update for a step `h`: `(1 - alpha h/2)/(1 + alpha h/2)` and
/// `h/(1 + alpha h/2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedUpdate {
    /// Factor on the previous velocity.
    pub keep: f64,
    /// Factor on the acceleration.
    pub kick: f64,
}

impl DampedUpdate {
    /// Factors for global damping `alpha` over a velocity step `h`.
    pub fn new(alpha: f64, h: f64) -> Self {
        let half = 0.5 * alpha * h;
        DampedUpdate {
            keep: (1.0 - half) / (1.0 + half),
            kick: h / (1.0 + half),
        }
    }

    /// New translational velocity from the old one and the resultant force over mass.
    #[inline(always)]
    pub fn velocity(&self, v: Vec2, accel: Vec2) -> Vec2 {
        v * self.keep + accel * self.kick
    }

    /// New angular velocity from the old one and the resultant torque over inertia.
    #[inline(always)]
    pub fn spin(&self, omega: f64, alpha_dot: f64) -> f64 {
        omega * self.keep + alpha_dot * self.kick
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form must satisfy the implicit relation it was solved from,
    /// `v+ = v- + h (a - alpha (v- + v+)/2)`, to round-off.
    #[test]
    fn closed_form_solves_the_implicit_midpoint_damping() {
        for &(alpha, h) in &[(0.0, 1e-4), (3.0, 1e-4), (10.0, 1e-3), (1e3, 1e-3)] {
            let u = DampedUpdate::new(alpha, h);
            let (vm, a) = (Vec2::new(0.3, -1.2), Vec2::new(-9.81, 2.0));
            let vp = u.velocity(vm, a);
            let residual = vp - vm - (a - (vm + vp) * (0.5 * alpha)) * h;
            let scale = vm.norm() + vp.norm() + a.norm() * h;
            assert!(
                residual.norm() <= 8.0 * f64::EPSILON * scale * (1.0 + alpha * h),
                "{residual}"
            );
        }
    }
}
