//! Stage 4, implicit schemes ([`crate::Damping::Trapezoidal`], [`crate::Damping::LStable`]):
//! the velocity the contacts' dashpots and the global damping act at over the step, `qeff`,
//! is found over the contact graph ([`crate::implicit`]: the explicit midpoint rule where the
//! damping is resolved, else the solves with their status rounds), each contact's forces are
//! those of its law at `qeff`, and the velocities follow from the impulse balance
//! `M (q+ - q-) = h (F - K qeff)`.
//!
//! Inputs: [`ImplicitStep`], the deferred contacts of stage 2 (in
//! [`ImplicitDamping::contacts`], their statuses predicted at the lagged velocity). Outputs:
//! the half-step velocities, the contact forces and torques of the step (springs and dashpots;
//! gravity and external forces apart, as the explicit scheme leaves them), each contact's
//! forces booked in the ledger, the sliding contacts' tangential springs in the histories.

use crate::contact::apply::{apply, Other};
use crate::contact::law::limits;
use crate::contact::store::Histories;
use crate::contact::tangential::TangentialLaw;
use crate::contact::{ContactForces, ContactGeometry};
use crate::external::ExternalForces;
use crate::implicit::{
    DampedContact, ImplicitDamping, SolveInput, ETA, FLOOR, MAX_STATUS_ROUNDS, RESOLVED, WALL,
};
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

/// Updates the velocities of `p` with implicit dashpots; `force` and `torque` are the contact
/// forces and torques of the step on return.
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
    torque.resize(n, 0.0);
    implicit.begin(p);
    let input = SolveInput {
        particles: p,
        alpha: step.alpha,
        h: step.h,
        cn: step.physics.cn,
        ct: if T::ACTIVE { step.physics.ct } else { 0.0 },
    };
    let bound = implicit.damping_bound(&input);
    if step.damping == Damping::LStable && !implicit.direct() && bound <= RESOLVED {
        midpoint::<T, E>(step, p, implicit, (&mut *force, &mut torque[..]));
    } else {
        solved::<T, E>(step, &input, implicit, bound);
    }
    // The law's forces at qeff, applied, booked and kept.
    force.fill(Vec2::zeros());
    torque.fill(0.0);
    for c in &implicit.contacts {
        let store = if c.j == WALL {
            &mut histories.walls
        } else {
            &mut histories.pairs
        };
        store.active_mut(c.slot).f_t = c.forces.spring_t;
        let f = &c.forces;
        apply_contact(c, f, force, torque);
        let geo = ContactGeometry {
            n: c.n,
            t: c.t,
            overlap: c.overlap,
        };
        match other(c) {
            Other::Wall => ledger.wall(c.i as usize, &geo, f, c.ri),
            Other::Particle(j, rj) => ledger.pair(c.i as usize, j, &geo, f, c.ri, rj),
        }
    }
    // The impulse balance at qeff.
    let mut q_plus = std::mem::take(&mut implicit.force);
    accelerate::<E>(
        step,
        p,
        (&*force, &torque[..]),
        implicit,
        step.h,
        &mut q_plus,
    );
    for ((v, w), q) in p.vel.iter_mut().zip(&mut p.omega).zip(&q_plus) {
        *v = Vec2::new(q[0], q[1]);
        *w = q[2];
    }
    implicit.end_step(&q_plus);
    implicit.force = q_plus;
}

/// `out = q- + h' (M^-1 (F_contact + m g + F_ext) - alpha qeff)` with `qeff` the implicit
/// state's [`ImplicitDamping::effective`] (the impulse balance over `h' = h`), or with `q-`
/// itself when `effective` is empty (the midpoint rule's predictor over `h' = h/2`).
fn accelerate<E: ExternalForces>(
    step: &ImplicitStep,
    p: &Particles,
    (force, torque): (&[Vec2], &[f64]),
    implicit: &ImplicitDamping,
    h: f64,
    out: &mut Vec<[f64; 3]>,
) {
    let (q0, inverse_mass) = (&implicit.q0, &implicit.inverse_mass);
    let at = if implicit.effective.is_empty() {
        q0
    } else {
        &implicit.effective
    };
    out.resize(p.len(), [0.0; 3]);
    let (a, g) = (step.alpha, step.gravity);
    for (k, ((o, (f, tau)), ((m, q0), (w, at)))) in out
        .iter_mut()
        .zip(force.iter().zip(torque))
        .zip(p.mass.iter().zip(q0).zip(inverse_mass.iter().zip(at)))
        .enumerate()
    {
        let mut f = f + g * *m;
        if E::ACTIVE {
            f += step.external[k];
        }
        *o = [
            q0[0] + h * (f.x * w[0] - a * at[0]),
            q0[1] + h * (f.y * w[1] - a * at[1]),
            q0[2] + h * (tau * w[2] - a * at[2]),
        ];
    }
}

/// The other body of a contact.
#[inline(always)]
fn other(c: &DampedContact) -> Other {
    if c.j == WALL {
        Other::Wall
    } else {
        Other::Particle(c.j as usize, c.rj)
    }
}

/// Adds the forces `f` of contact `c` to the force and torque sums ([`apply`]).
#[inline(always)]
fn apply_contact(c: &DampedContact, f: &ContactForces, force: &mut [Vec2], torque: &mut [f64]) {
    apply(
        force,
        torque,
        (c.i as usize, c.ri),
        other(c),
        (c.n, c.t),
        (f.normal(), f.tangential()),
    );
}

/// Each contact's law at the generalised velocities `q` (its relative velocity weighted,
/// [`DampedContact::weighted_relative`]), passed to `each` with the contact.
#[inline(always)]
fn laws_at<T: TangentialLaw>(
    physics: &ContactPhysics,
    contacts: &mut [DampedContact],
    q: &[[f64; 3]],
    mut each: impl FnMut(&mut DampedContact, ContactForces),
) {
    for c in contacts {
        let f = limits::<T>(physics, c.f_n, c.f_t, c.weighted_relative(q));
        each(c, f);
    }
}

/// The explicit midpoint rule ([`crate::implicit`], "where the damping is resolved"): the
/// contact forces at `q-`, the predictor `qeff = q- + h/2 M^-1 (F - K q-)`, and each contact's
/// law at `qeff` kept as its forces. `loads` is scratch (the predictor's contact forces).
fn midpoint<T: TangentialLaw, E: ExternalForces>(
    step: &ImplicitStep,
    p: &Particles,
    implicit: &mut ImplicitDamping,
    (force, torque): (&mut [Vec2], &mut [f64]),
) {
    force.fill(Vec2::zeros());
    torque.fill(0.0);
    let q0 = std::mem::take(&mut implicit.q0);
    laws_at::<T>(step.physics, &mut implicit.contacts, &q0, |c, f| {
        apply_contact(c, &f, force, torque)
    });
    implicit.q0 = q0;
    implicit.effective.clear();
    let mut effective = std::mem::take(&mut implicit.effective);
    accelerate::<E>(
        step,
        p,
        (&*force, &*torque),
        implicit,
        0.5 * step.h,
        &mut effective,
    );
    laws_at::<T>(step.physics, &mut implicit.contacts, &effective, |c, f| {
        c.forces = f
    });
    implicit.effective = effective;
}

/// The solves: each round holds the contacts' statuses, solves for `qeff` and evaluates each
/// law there; the round's statuses stand when the forces the law gives differ from those the
/// solve assumed by at most the solve's tolerance (the impulse of the differences in the
/// `M^-1` norm), else they are corrected and the step solved again from the last round's
/// solutions. The contacts' forces are the law's at the last `qeff`. `bound` is the damping
/// bound of the step, which scales the floor of the tolerance (the stiffer the system, the
/// larger the round-off of its residual).
fn solved<T: TangentialLaw, E: ExternalForces>(
    step: &ImplicitStep,
    input: &SolveInput,
    implicit: &mut ImplicitDamping,
    bound: f64,
) {
    // The statuses of the laws at the predicted qeff, when the history gives one: an O(h^3)
    // guess instead of the lagged velocity's O(h).
    let mut predicted = std::mem::take(&mut implicit.effective);
    if implicit.predict_effective(&mut predicted) {
        laws_at::<T>(step.physics, &mut implicit.contacts, &predicted, |c, f| {
            c.forces = f
        });
    }
    implicit.effective = predicted;
    let mut tolerance = 0.0;
    for round in 0..MAX_STATUS_ROUNDS {
        let terms = fixed_forces::<E>(step, input.particles, implicit);
        if round == 0 {
            tolerance = implicit.tolerance(FLOOR * (1.0 + bound) * terms);
        }
        implicit.solve(input, step.damping, round, tolerance);
        let effective = std::mem::take(&mut implicit.effective);
        let inverse_mass = std::mem::take(&mut implicit.inverse_mass);
        let mut mismatch = 0.0;
        laws_at::<T>(step.physics, &mut implicit.contacts, &effective, |c, f| {
            mismatch += impulse_squared(c, &f, &effective, input, &inverse_mass);
            c.forces = f;
        });
        implicit.effective = effective;
        implicit.inverse_mass = inverse_mass;
        if mismatch.sqrt() * step.h <= tolerance / ETA {
            break;
        }
    }
}

/// `|F(f) - F_solve|^2` in the `M^-1` norm, over the step's `h^2` (the caller multiplies): the
/// difference between the law's forces `f` at `q` and those the solve applied with the
/// contact's statuses (its spring, the fixed force of a sliding contact, the dashpots at `q`
/// where they acted).
#[inline(always)]
fn impulse_squared(
    c: &DampedContact,
    f: &ContactForces,
    q: &[[f64; 3]],
    input: &SolveInput,
    inverse_mass: &[[f64; 3]],
) -> f64 {
    let dv = c.weighted_relative(q);
    let held = &c.forces;
    let normal = if held.clamped {
        0.0
    } else {
        held.spring_n + input.cn * dv.normal
    };
    let tangential = if held.sliding {
        held.spring_t + held.dashpot_t
    } else {
        held.spring_t + input.ct * dv.tangential
    };
    let (dn, dt) = (f.normal() - normal, f.tangential() - tangential);
    let push = dn * dn + dt * dt;
    let i = &inverse_mass[c.i as usize];
    let mut sum = push * i[0] + (dt * c.ri).powi(2) * i[2];
    if c.j != WALL {
        let j = &inverse_mass[c.j as usize];
        sum += push * j[0] + (dt * c.rj).powi(2) * j[2];
    }
    sum
}

/// Fills the implicit state's fixed forces F with the non-dashpot forces of the contacts'
/// current statuses (springs; a sliding contact's whole tangential force, fixed by its limit),
/// gravity and the external forces; returns the size of the step's terms for the floor of the
/// tolerance, `sqrt(sum m |q-|^2 + h^2 sum g^2 / m)` with `g` the sum of the magnitudes of the
/// forces on a disk (the scale of the round-off of their sum).
fn fixed_forces<E: ExternalForces>(
    step: &ImplicitStep,
    p: &Particles,
    implicit: &mut ImplicitDamping,
) -> f64 {
    let n = p.len();
    let force = &mut implicit.force;
    force.clear();
    let gross = &mut implicit.scratch;
    gross.clear();
    for k in 0..n {
        let mut f = step.gravity * p.mass[k];
        if E::ACTIVE {
            f += step.external[k];
        }
        force.push([f.x, f.y, 0.0]);
        gross.push(f.norm());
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
        let f_n = c.forces.spring_n;
        let on_i = c.n * f_n + c.t * f_t;
        let size = f_n.abs() + f_t.abs();
        let i = c.i as usize;
        force[i] = [
            force[i][0] + on_i.x,
            force[i][1] + on_i.y,
            force[i][2] - f_t * c.ri,
        ];
        gross[i] += size;
        if c.j != WALL {
            let j = c.j as usize;
            force[j] = [
                force[j][0] - on_i.x,
                force[j][1] - on_i.y,
                force[j][2] - f_t * c.rj,
            ];
            gross[j] += size;
        }
    }
    let mut terms = 0.0;
    for ((m, q), g) in implicit.mass.iter().zip(&implicit.q0).zip(gross.iter()) {
        terms += m[0] * (q[0] * q[0] + q[1] * q[1]) + m[2] * q[2] * q[2];
        terms += (step.h * g).powi(2) / m[0];
    }
    terms.sqrt()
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
    /// apart), for either implicit method and for the L-stable step resolved (the explicit
    /// midpoint rule, at a small step) and not.
    #[test]
    fn head_on_pair_keeps_momentum_and_slows() {
        for (damping, h) in [
            (Damping::Trapezoidal, 1e-5),
            (Damping::LStable, 1e-5),
            (Damping::LStable, 1e-8),
        ] {
            let (mut p, physics) = two_disks(0.0199);
            p.vel[0] = Vec2::new(0.1, 0.0);
            p.vel[1] = Vec2::new(-0.1, 0.0);
            let at_t = p.clone();
            let inp = input(&at_t, &physics);
            let mut s = Scratch::new(2);
            s.histories.pairs.begin();
            pairs::pass::<Coulomb, _, true>(&inp, &[(0, 1)], None, &mut s.output());
            s.histories.pairs.finish();
            let mut implicit = ImplicitDamping::default();
            implicit.contacts = std::mem::take(&mut s.deferred);
            let step = ImplicitStep {
                external: &[],
                gravity: Vec2::zeros(),
                physics: &physics,
                alpha: 0.0,
                h,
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
                "{damping:?} {h}: {momentum}"
            );
            assert!(
                p.vel[0].x < 0.1 && p.vel[0].x > 0.0,
                "{damping:?} {h}: {}",
                p.vel[0]
            );
            assert_eq!(p.vel[0].y, 0.0);
            assert_eq!(s.force[0], -s.force[1], "the contact forces of the step");
            assert!(s.force[0].x < 0.0, "the contact pushes disk 0 back");
        }
    }
}
