//! Stage 4, implicit schemes ([`crate::Damping::Trapezoidal`], [`crate::Damping::LStable`]): the
//! contacts' dashpots and the global damping are solved over the contact graph
//! ([`crate::implicit`]), and each contact's statuses (no-tension clamp, Coulomb sliding),
//! predicted at the lagged velocity in stage 2, are corrected at the velocity the dashpots
//! acted at and re-solved until they stand ([`MAX_STATUS_ROUNDS`] at most).
//!
//! Inputs: [`ImplicitStep`], the deferred contacts of stage 2 (in
//! [`ImplicitDamping::contacts`]). Outputs: the half-step velocities, the final forces of each
//! contact (booked in the ledger), the sliding contacts' tangential springs in the histories,
//! and the non-dashpot force and torque sums.

use crate::contact::apply::{apply, Other};
use crate::contact::law::limits;
use crate::contact::store::Histories;
use crate::contact::tangential::TangentialLaw;
use crate::contact::{ContactForces, ContactGeometry, RelativeVelocity};
use crate::external::ExternalForces;
use crate::implicit::{ImplicitDamping, Solve, INCREMENT_TOLERANCE, MAX_STATUS_ROUNDS, WALL};
use crate::ledger::EnergyLedger;
use crate::material::ContactPhysics;
use crate::math::Vec2;
use crate::particles::Particles;
use crate::scheme::Damping;

/// What the implicit update reads besides the particles and contacts.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ImplicitStep<'a> {
    /// External forces, N (empty without external forces).
    pub external: &'a [Vec2],
    /// Gravitational acceleration, m/s^2.
    pub gravity: Vec2,
    /// Stiffnesses, dashpots and limits.
    pub physics: &'a ContactPhysics,
    /// Global damping alpha, 1/s.
    pub alpha: f64,
    /// The velocity step, s.
    pub h: f64,
    /// The implicit method.
    pub damping: Damping,
}

/// Updates the velocities of `p` with implicit dashpots; `force` and `torque` are the
/// non-dashpot sums of the last round on return.
pub(crate) fn implicit_velocities<T: TangentialLaw, E: ExternalForces, L: EnergyLedger>(
    step: &ImplicitStep,
    p: &mut Particles,
    implicit: &mut ImplicitDamping,
    force: &mut [Vec2],
    torque: &mut Vec<f64>,
    histories: &mut Histories,
    ledger: &mut L,
) {
    let n = p.len();
    let physics = step.physics;
    torque.resize(n, 0.0);
    for round in 0..MAX_STATUS_ROUNDS {
        // Non-dashpot forces with the current statuses' springs.
        for i in 0..n {
            force[i] = p.mass[i] * step.gravity
                + if E::ACTIVE {
                    step.external[i]
                } else {
                    Vec2::zeros()
                };
            torque[i] = 0.0;
        }
        for c in &implicit.contacts {
            // A sliding contact's tangential force is fixed by the limit: its spring plus
            // whatever dashpot part the law assigns (none for `Coulomb`); only a sticking
            // contact's tangential dashpot is solved for.
            let f_t = if c.forces.sliding {
                c.forces.spring_t + c.forces.dashpot_t
            } else {
                c.forces.spring_t
            };
            let other = if c.j == WALL {
                Other::Wall
            } else {
                Other::Particle(c.j as usize, c.rj)
            };
            apply(
                force,
                torque,
                (c.i as usize, c.ri),
                other,
                (c.n, c.t),
                (c.forces.spring_n, f_t),
            );
        }
        let solve = Solve {
            mass: &p.mass,
            inertia: &p.inertia,
            vel: &p.vel,
            omega: &p.omega,
            force,
            torque,
            alpha: step.alpha,
            h: step.h,
            cn: physics.cn,
            ct: if T::ACTIVE { physics.ct } else { 0.0 },
        };
        implicit.solve(&solve, step.damping, round > 0);
        // Correct the statuses from the dashpots at the velocity they acted at.
        let last = round + 1 == MAX_STATUS_ROUNDS;
        let mut changed = false;
        let (contacts, effective) = implicit.contacts_and_effective();
        for c in contacts {
            let (normal, tangential) = c.relative(effective);
            // The limits on the forces the step applies: the dashpots weighted as applied.
            let dv = RelativeVelocity {
                normal: normal * c.weight,
                tangential: tangential * c.weight,
            };
            let mut f = limits::<T>(physics, c.f_n, c.f_t, dv);
            let kept = f.clamped == c.forces.clamped
                && f.sliding == c.forces.sliding
                && !(round == 0 && f.sliding && sliding_force_moved(&f, &c.forces));
            if last || kept {
                // Final: the forces the solve used (statuses and springs of this round).
                f.clamped = c.forces.clamped;
                f.sliding = c.forces.sliding;
                f.spring_n = c.forces.spring_n;
                f.spring_t = c.forces.spring_t;
                f.dashpot_n = if f.clamped {
                    0.0
                } else {
                    c.weight * physics.cn * normal
                };
                f.dashpot_t = if !T::ACTIVE {
                    0.0
                } else if f.sliding {
                    // The fixed part the solve applied (see the force sum above).
                    c.forces.dashpot_t
                } else {
                    c.weight * physics.ct * tangential
                };
                // The spring energy the slide removed, for the applied spring (not for the
                // corrected limit this round would have chosen).
                f.slip_loss = if f.sliding && physics.kt > 0.0 {
                    f.spring_t * (c.f_t - f.spring_t) / physics.kt
                } else {
                    0.0
                };
            } else {
                changed = true;
            }
            c.forces = f;
        }
        if !changed {
            break;
        }
    }
    for c in &implicit.contacts {
        let (store, other) = if c.j == WALL {
            (&mut histories.walls, Other::Wall)
        } else {
            (&mut histories.pairs, Other::Particle(c.j as usize, c.rj))
        };
        store.active_mut(c.slot).f_t = c.forces.spring_t;
        let geo = ContactGeometry {
            n: c.n,
            t: c.t,
            overlap: c.overlap,
        };
        match other {
            Other::Wall => ledger.wall(c.i as usize, &geo, &c.forces, c.ri),
            Other::Particle(j, rj) => ledger.pair(c.i as usize, j, &geo, &c.forces, c.ri, rj),
        }
    }
    for ((v, w), q) in p.vel.iter_mut().zip(&mut p.omega).zip(implicit.next()) {
        *v = Vec2::new(q[0], q[1]);
        *w = q[2];
    }
}

/// Whether a sliding contact's tangential force at the solved velocity differs from the one
/// the solve held fixed, `predicted` (beyond [`INCREMENT_TOLERANCE`] of it).
///
/// The Coulomb limit of a sliding contact is `|F_n + D_n| tan(phi) + c`, so its force moves
/// with the normal dashpot, but the solve holds it fixed at the status prediction's lagged
/// velocity `V^(n-1/2)`: an O(c_n dV_n' dT) force error on every sliding step, first order in
/// dT (oblique impact in gross sliding: v_t and omega of order 1.0). One correction at the
/// solved velocity, re-solved, leaves an O(dT^2) error: order 2.1 on the same impact.
fn sliding_force_moved(corrected: &ContactForces, predicted: &ContactForces) -> bool {
    let (new, old) = (corrected.tangential(), predicted.tangential());
    (new - old).abs() > INCREMENT_TOLERANCE * new.abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::tangential::Coulomb;
    use crate::cycle::pairs;
    use crate::external::NoExternal;
    use crate::testing::{input, two_disks, Scratch};

    /// Two disks closing head-on, without gravity or global damping: the update conserves
    /// their momentum to round-off and slows their approach (spring and dashpot both push them
    /// apart), for either implicit method, and leaves the velocities the solve found.
    #[test]
    fn head_on_pair_keeps_momentum_and_slows() {
        for damping in [Damping::Trapezoidal, Damping::LStable] {
            let (mut p, physics) = two_disks(0.0199);
            p.vel[0] = Vec2::new(0.1, 0.0);
            p.vel[1] = Vec2::new(-0.1, 0.0);
            let at_t = p.clone();
            let inp = input(&at_t, &physics);
            let mut s = Scratch::new(2);
            pairs::pass::<Coulomb, _, true>(&inp, &[(0, 1)], None, &mut s.output());
            let mut implicit = ImplicitDamping::default();
            implicit.contacts = std::mem::take(&mut s.deferred);
            let step = ImplicitStep {
                external: &[],
                gravity: Vec2::zeros(),
                physics: &physics,
                alpha: 0.0,
                h: 1e-5,
                damping,
            };
            implicit_velocities::<Coulomb, NoExternal, _>(
                &step,
                &mut p,
                &mut implicit,
                &mut s.force,
                &mut s.torque,
                &mut s.histories,
                &mut s.ledger,
            );
            let momentum = p.vel[0] * p.mass[0] + p.vel[1] * p.mass[1];
            assert!(
                momentum.norm() < 1e-15 * p.mass[0],
                "{damping:?}: {momentum}"
            );
            assert!(
                p.vel[0].x < 0.1 && p.vel[0].x > 0.0,
                "{damping:?}: {}",
                p.vel[0]
            );
            assert_eq!(p.vel[0].y, 0.0);
            let q = implicit.next()[0];
            assert_eq!(p.vel[0], Vec2::new(q[0], q[1]));
        }
    }
}
