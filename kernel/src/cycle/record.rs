//! Stage 2's last step for every contact: resolve it from its previous history, then commit
//! it (explicit scheme: keep its history, apply its force and torque, book it in the ledger)
//! or defer it (implicit scheme: keep its trial springs for the velocity solve).
//!
//! Inputs: [`ContactInput`] (the state at T and the scheme). Outputs: [`ContactOutput`] (force
//! and torque sums, the histories, the ledger, the deferred contacts). The pair and wall passes
//! and both schemes go through [`ContactOutput::record`], so a contact is resolved by one
//! function, [`resolve`], whichever path the step takes.

use crate::contact::apply::{apply, Other};
use crate::contact::law::{carried_change, resolve, CarriedChange, Resolved};
use crate::contact::store::Histories;
use crate::contact::tangential::TangentialLaw;
use crate::contact::{ContactGeometry, RelativeVelocity, SpringHistory};
use crate::implicit::{onset_weight, DampedContact, WALL};
use crate::ledger::EnergyLedger;
use crate::material::ContactPhysics;
use crate::math::Vec2;
use crate::particles::Particles;
use crate::scheme::{Onset, SchemeOptions};

/// What the contact passes read: the state at T and how contacts are resolved.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ContactInput<'a> {
    /// Positions at T and the half-step velocities `V^{T - dT/2}`.
    pub particles: &'a Particles,
    /// Stiffnesses, dashpots and limits.
    pub physics: &'a ContactPhysics,
    /// The scheme's choices (history update, onset).
    pub options: SchemeOptions,
    /// The time over which springs are incremented: dT, or 0 on a fresh run's first step.
    pub increment_dt: f64,
}

/// What the contact passes write.
pub(crate) struct ContactOutput<'a, L: EnergyLedger> {
    /// Contact force on each particle (explicit scheme).
    pub force: &'a mut [Vec2],
    /// Contact torque on each particle (empty without a tangential law).
    pub torque: &'a mut [f64],
    /// Histories: the previous step's read, this step's kept (a merge, [`Histories`]).
    pub histories: &'a mut Histories,
    /// The energy ledger.
    pub ledger: &'a mut L,
    /// Contacts left for the implicit solve (implicit scheme).
    pub deferred: &'a mut Vec<DampedContact>,
}

/// One contact resolved by [`resolve`] and, for the energy ledger, what carrying its history
/// onto the current frame changed ([`carried_change`]; its stored energy is the ledger's
/// carried term).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ResolvedContact {
    /// Forces, statuses and the new spring history.
    pub contact: Resolved,
    /// `Some` for a contact with a history when a ledger records it.
    pub carried: Option<CarriedChange>,
}

impl ResolvedContact {
    /// Resolves the contact of geometry `geo` at relative velocity `dv` from its `previous`
    /// history; the carried energy only when `ledger` is set.
    #[inline(always)]
    pub fn new<T: TangentialLaw>(
        input: &ContactInput,
        geo: &ContactGeometry,
        dv: RelativeVelocity,
        previous: Option<SpringHistory>,
        ledger: bool,
    ) -> Self {
        let o = input.options;
        let carried = match &previous {
            Some(h) if ledger => Some(carried_change::<T>(h, geo, o.history)),
            _ => None,
        };
        let contact = resolve::<T>(
            input.physics,
            geo,
            dv,
            previous,
            input.increment_dt,
            o.history,
            o.onset,
        );
        ResolvedContact { contact, carried }
    }
}

impl<L: EnergyLedger> ContactOutput<'_, L> {
    /// Resolves the contact of particle `i` with `other` (key `key`, `previous` history) and
    /// commits it (`DEFERRED = false`) or defers it to the implicit solve.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn record<T: TangentialLaw, const DEFERRED: bool>(
        &mut self,
        input: &ContactInput,
        i: usize,
        other: Other,
        geo: &ContactGeometry,
        dv: RelativeVelocity,
        previous: Option<SpringHistory>,
        key: u64,
    ) {
        let resolved = ResolvedContact::new::<T>(input, geo, dv, previous, L::ACTIVE);
        if !DEFERRED {
            self.commit(input, i, other, geo, &resolved, key);
            return;
        }
        if let Some(change) = resolved.carried {
            self.ledger.carried(change, input.physics);
        }
        let (j, rj) = match other {
            Other::Particle(j, rj) => (j as u32, rj),
            Other::Wall => (WALL, 0.0),
        };
        let store = self.histories.with(other);
        self.deferred.push(DampedContact {
            i: i as u32,
            j,
            n: geo.n,
            t: geo.t,
            overlap: geo.overlap,
            ri: input.particles.radius[i],
            rj,
            f_n: resolved.contact.f_n,
            f_t: resolved.contact.f_t,
            slot: store.kept(),
            weight: match previous {
                None if input.options.onset == Onset::Overlap => {
                    onset_weight(geo.overlap, dv.normal, input.increment_dt)
                }
                _ => 1.0,
            },
            forces: resolved.contact.forces,
        });
        store.keep(key, resolved.contact.history(geo));
    }

    /// Keeps a resolved contact's history, applies its force and torque to `i` and `other`
    /// ([`apply`]) and books it in the ledger ([`Self::book`]): the one place where the
    /// serial explicit pass's contact forces enter the force sum (the threaded pass loads the
    /// same two halves of [`apply`] per range of particles).
    #[inline(always)]
    pub fn commit(
        &mut self,
        input: &ContactInput,
        i: usize,
        other: Other,
        geo: &ContactGeometry,
        resolved: &ResolvedContact,
        key: u64,
    ) {
        let f = &resolved.contact.forces;
        apply(
            self.force,
            self.torque,
            (i, input.particles.radius[i]),
            other,
            (geo.n, geo.t),
            (f.normal(), f.tangential()),
        );
        self.histories
            .with(other)
            .keep(key, resolved.contact.history(geo));
        self.book(input, i, other, geo, resolved);
    }

    /// Books a committed contact in the ledger: the stored energy its history carried onto
    /// the current frame, and its spring, dashpot and slip work.
    #[inline(always)]
    pub fn book(
        &mut self,
        input: &ContactInput,
        i: usize,
        other: Other,
        geo: &ContactGeometry,
        resolved: &ResolvedContact,
    ) {
        if let Some(change) = resolved.carried {
            self.ledger.carried(change, input.physics);
        }
        let f = &resolved.contact.forces;
        let ri = input.particles.radius[i];
        match other {
            Other::Particle(j, rj) => self.ledger.pair(i, j, geo, f, ri, rj),
            Other::Wall => self.ledger.wall(i, geo, f, ri),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::store::pair_key;
    use crate::contact::tangential::Coulomb;
    use crate::testing::{input, two_disks, Scratch};

    /// A committed pair contact applies equal and opposite forces, equal torques `-F_t r`
    /// (equal radii), and keeps its history; a deferred one applies nothing and leaves the
    /// same trial springs for the solve, at the slot its history was kept in.
    #[test]
    fn commit_applies_and_keeps_defer_only_keeps() {
        let (p, physics) = two_disks(0.0199);
        let geo = ContactGeometry::disks(p.pos[0], p.radius[0], p.pos[1], p.radius[1]).unwrap();
        let dv = RelativeVelocity {
            normal: -0.1,
            tangential: 0.05,
        };
        let inp = input(&p, &physics);
        let other = Other::Particle(1, p.radius[1]);
        let key = pair_key(0, 1);
        let mut committed = Scratch::new(2);
        committed.histories.pairs.begin();
        committed
            .output()
            .record::<Coulomb, false>(&inp, 0, other, &geo, dv, None, key);
        committed.histories.pairs.finish();
        let (f0, f1) = (committed.force[0], committed.force[1]);
        assert!(
            f0.x < 0.0,
            "the compressed contact pushes disk 0 away: {f0}"
        );
        assert_eq!(f0, -f1);
        assert_eq!(committed.torque[0], committed.torque[1]);
        assert_ne!(
            committed.torque[0], 0.0,
            "the tangential force turns both disks"
        );
        assert_eq!(committed.histories.pairs.len(), 1);
        assert!(committed.deferred.is_empty());

        let mut deferred = Scratch::new(2);
        deferred.histories.pairs.begin();
        deferred
            .output()
            .record::<Coulomb, true>(&inp, 0, other, &geo, dv, None, key);
        deferred.histories.pairs.finish();
        assert_eq!(deferred.force, vec![Vec2::zeros(); 2]);
        assert_eq!(deferred.deferred.len(), 1);
        let c = &deferred.deferred[0];
        assert_eq!((c.i, c.j, c.slot), (0, 1, 0));
        assert_eq!(
            c.f_n,
            committed.histories.pairs.iter().next().unwrap().1.f_n,
            "the deferred trial spring is the committed history"
        );
        assert_eq!(
            committed.histories.pairs.iter().next(),
            deferred.histories.pairs.iter().next()
        );
    }
}
