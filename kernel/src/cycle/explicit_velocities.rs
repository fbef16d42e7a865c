//! Stage 4, explicit scheme: the closed-form central-difference update of thesis 3.7 with
//! global damping ([`DampedUpdate`]), `V^{T+dT/2} = keep V^{T-dT/2} + kick (F/m + g)` and the
//! same for omega with the torque over I.
//!
//! Inputs: [`Loads`] (contact and external forces, torques, gravity) and the update's factors.
//! Output: the particles' half-step velocities.

use crate::contact::tangential::TangentialLaw;
use crate::external::ExternalForces;
use crate::integrate::DampedUpdate;
use crate::math::Vec2;
use crate::particles::Particles;

/// The resultant loads of a step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Loads<'a> {
    /// Contact forces, N.
    pub force: &'a [Vec2],
    /// Contact torques, N m (empty without a tangential law).
    pub torque: &'a [f64],
    /// External forces, N (empty without external forces).
    pub external: &'a [Vec2],
    /// Gravitational acceleration, m/s^2.
    pub gravity: Vec2,
}

/// Updates the velocities of `p` over one velocity step with `update`'s factors; a law
/// without torques (`T::ACTIVE = false`) or a composition without external forces skips
/// their terms at compile time.
pub(crate) fn explicit_velocities<T: TangentialLaw, E: ExternalForces>(
    p: &mut Particles,
    loads: &Loads,
    update: DampedUpdate,
) {
    let inertial = Inertial {
        mass: &p.mass,
        inertia: &p.inertia,
    };
    update_range::<T, E>(&mut p.vel, &mut p.omega, &inertial, loads, update, 0);
}

/// The masses and moments of inertia, indexed by particle.
pub(crate) struct Inertial<'a> {
    pub mass: &'a [f64],
    pub inertia: &'a [f64],
}

/// The update of the particles `first..first + vel.len()` (`vel` and `omega` their slices;
/// `inertial` and `loads` indexed by particle).
#[inline(always)]
pub(crate) fn update_range<T: TangentialLaw, E: ExternalForces>(
    vel: &mut [Vec2],
    omega: &mut [f64],
    inertial: &Inertial,
    loads: &Loads,
    update: DampedUpdate,
    first: usize,
) {
    for (k, (v, w)) in vel.iter_mut().zip(omega.iter_mut()).enumerate() {
        let i = first + k;
        let mut f = loads.force[i];
        if E::ACTIVE {
            f += loads.external[i];
        }
        *v = update.velocity(*v, f / inertial.mass[i] + loads.gravity);
        // Without a tangential law there is no torque (0 / I = 0: no division needed).
        let spin = if T::ACTIVE {
            loads.torque[i] / inertial.inertia[i]
        } else {
            0.0
        };
        *w = update.spin(*w, spin);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::tangential::{Coulomb, Frictionless};
    use crate::external::NoExternal;
    use crate::testing::two_disks;

    /// Without damping, one update is `V + h (F/m + g)` and `omega + h tau / I`; a
    /// frictionless law ignores the torques.
    #[test]
    fn undamped_update_adds_the_impulse() {
        let (mut p, _) = two_disks(0.05);
        p.vel[1] = Vec2::new(0.2, -0.1);
        let (force, torque) = ([Vec2::new(1.0, 0.0), Vec2::new(0.0, -2.0)], [1e-3, -2e-3]);
        let loads = Loads {
            force: &force,
            torque: &torque,
            external: &[],
            gravity: Vec2::new(0.0, -9.81),
        };
        let h = 1e-4;
        let mut q = p.clone();
        explicit_velocities::<Coulomb, NoExternal>(&mut q, &loads, DampedUpdate::new(0.0, h));
        for i in 0..2 {
            let expected = p.vel[i] + (force[i] / p.mass[i] + loads.gravity) * h;
            assert!((q.vel[i] - expected).norm() < 1e-15, "{i}");
            assert!(
                (q.omega[i] - h * torque[i] / p.inertia[i]).abs() < 1e-12,
                "{i}"
            );
        }
        let mut q = p.clone();
        explicit_velocities::<Frictionless, NoExternal>(&mut q, &loads, DampedUpdate::new(0.0, h));
        assert_eq!(q.omega, p.omega);
    }
}
