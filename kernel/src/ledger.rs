//! The energy ledger: where the energy of a run goes, step by step.
//!
//! For the leapfrog update `m (V+ - V-) = h (F - alpha m Vbar)` with `Vbar = (V- + V+)/2`
//! (thesis 3.7), multiplying by `Vbar` gives the exact identity
//!
//! `1/2 m V+^2 - 1/2 m V-^2 = h F . Vbar - h alpha m Vbar^2`,
//!
//! so the half-step kinetic energy changes by exactly the work `h F . Vbar` of each force plus the
//! global-damping loss `h alpha m Vbar^2` (and likewise for rotation). The ledger accumulates each
//! force's share: body force, external forces, the contact springs, the contact dashpots (their
//! negated work is the dashpot loss) and global damping. The books close to round-off:
//!
//! `K - K_0 = W_body + W_external + W_spring - D_dashpot - D_global`.
//!
//! The elastic energy stored in the springs, `F_n^2/(2 K_n) + F_t^2/(2 K_t)` over the contacts
//! ([`crate::Simulation::stored_spring_energy`]), matches `-W_spring - D_friction` only to the
//! scheme's accuracy: the incremental spring and the staggered work differ by boundary terms of
//! the telescoping sum (`F dV dT / 2` at the first and last step of each contact).
//!
//! A scene that does not switch the ledger on uses [`NoLedger`], whose methods are empty.

use crate::contact::apply::{apply, Other};
use crate::contact::law::CarriedChange;
use crate::contact::{ContactForces, ContactGeometry};
use crate::material::ContactPhysics;
use crate::math::Vec2;
use crate::particles::Particles;

/// Running totals of the ledger, J. Losses are positive numbers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LedgerTotals {
    /// Half-step kinetic energy (translation and rotation) after the last step.
    pub kinetic: f64,
    /// Kinetic energy before the first step.
    pub kinetic_initial: f64,
    /// Work of body forces (gravity).
    pub work_body: f64,
    /// Work of external forces.
    pub work_external: f64,
    /// Work of the contact springs on the particles.
    pub work_spring: f64,
    /// Energy dissipated by the contact dashpots.
    pub dissipated_dashpot: f64,
    /// Energy dissipated by global damping.
    pub dissipated_global: f64,
    /// Elastic energy removed from tangential springs by Coulomb sliding.
    pub dissipated_friction: f64,
    /// Stored energy the springs gained by carrying their history onto the turned contact
    /// frame ([`crate::contact::law::carried_energy`]; not the work of any force).
    pub carried: f64,
}

impl LedgerTotals {
    /// `K - K_0 - (W_body + W_external + W_spring - D_dashpot - D_global)`: zero up to round-off.
    pub fn kinetic_residual(&self) -> f64 {
        self.kinetic
            - self.kinetic_initial
            - (self.work_body + self.work_external + self.work_spring
                - self.dissipated_dashpot
                - self.dissipated_global)
    }
}

/// Energy bookkeeping hooks called by the time step.
pub trait EnergyLedger: Send {
    /// Whether the ledger records anything.
    const ACTIVE: bool;
    /// Whether [`Self::pair`] and [`Self::wall`] record anything (without, only
    /// [`Self::carried`] reads the contacts: the threaded pass then keeps no more of them).
    const BOOKS_CONTACTS: bool = Self::ACTIVE;
    /// Called before the step's forces, with the state at the start of the step.
    fn begin_step(&mut self, particles: &Particles);
    /// The applied forces of a disk-disk contact (forces on i; j receives the opposite).
    fn pair(
        &mut self,
        i: usize,
        j: usize,
        geo: &ContactGeometry,
        f: &ContactForces,
        ri: f64,
        rj: f64,
    );
    /// The applied forces of a disk-wall contact on disk i.
    fn wall(&mut self, i: usize, geo: &ContactGeometry, f: &ContactForces, ri: f64);
    /// What carrying one contact's history onto its new frame changed (its stored energy,
    /// [`CarriedChange::energy`], is the carried term).
    fn carried(&mut self, change: CarriedChange, physics: &ContactPhysics);
    /// Called after the velocity update over `h` with the new half-step velocities.
    fn end_step(
        &mut self,
        particles: &Particles,
        external: &[Vec2],
        gravity: Vec2,
        global: GlobalDamping,
        h: f64,
    );
    /// The totals so far.
    fn totals(&self) -> LedgerTotals;

    /// Bytes it uses and reserves on the heap ([`crate::HeapBytes::ledger`]); none (the
    /// default) for a ledger that keeps nothing per particle.
    fn heap_bytes(&self) -> crate::memory::Bytes {
        crate::memory::Bytes::default()
    }
}

/// The global damping of a step: `-alpha M q` acting at the mean of the two half-step
/// velocities, or at the velocities `at` (`(v_x, v_y, omega)` per disk) where the implicit
/// solve says so ([`crate::implicit`]).
#[derive(Clone, Copy, Debug)]
pub struct GlobalDamping<'a> {
    /// alpha, 1/s.
    pub alpha: f64,
    /// The velocities the damping acted at, when not the mean.
    pub at: Option<&'a [[f64; 3]]>,
}

/// The ledger that records nothing and costs nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoLedger;

impl EnergyLedger for NoLedger {
    const ACTIVE: bool = false;
    #[inline(always)]
    fn begin_step(&mut self, _: &Particles) {}
    #[inline(always)]
    fn pair(&mut self, _: usize, _: usize, _: &ContactGeometry, _: &ContactForces, _: f64, _: f64) {
    }
    #[inline(always)]
    fn wall(&mut self, _: usize, _: &ContactGeometry, _: &ContactForces, _: f64) {}
    #[inline(always)]
    fn carried(&mut self, _: CarriedChange, _: &ContactPhysics) {}
    #[inline(always)]
    fn end_step(&mut self, _: &Particles, _: &[Vec2], _: Vec2, _: GlobalDamping, _: f64) {}
    fn totals(&self) -> LedgerTotals {
        LedgerTotals::default()
    }
}

/// Per-particle spring and dashpot force/torque accumulators for one step.
#[derive(Clone, Debug, Default)]
struct SplitForces {
    force: Vec<Vec2>,
    torque: Vec<f64>,
}

impl SplitForces {
    fn reset(&mut self, n: usize) {
        self.force.clear();
        self.force.resize(n, Vec2::zeros());
        self.torque.clear();
        self.torque.resize(n, 0.0);
    }

    /// Work `h (F . Vbar + tau omegabar)` summed over particles.
    fn work(&self, vbar: &[Vec2], wbar: &[f64], h: f64) -> f64 {
        let mut w = 0.0;
        for i in 0..vbar.len() {
            w += self.force[i].dot(&vbar[i]) + self.torque[i] * wbar[i];
        }
        h * w
    }
}

/// The books of a run: every term with `CONTACT_WORK` ([`Ledger`]), or only what the
/// run-layer energy guard reads ([`GuardLedger`]).
#[derive(Clone, Debug, Default)]
pub struct Books<const CONTACT_WORK: bool> {
    totals: LedgerTotals,
    started: bool,
    old_vel: Vec<Vec2>,
    old_omega: Vec<f64>,
    spring: SplitForces,
    dashpot: SplitForces,
    vbar: Vec<Vec2>,
    wbar: Vec<f64>,
    /// Without `CONTACT_WORK`: the carried changes summed since the start (or the resume),
    /// with the stiffnesses that turn them into energy once, when the totals are read.
    carried_sum: Option<(CarriedChange, ContactPhysics)>,
}

/// The ledger that records every term (the books close: [`LedgerTotals::kinetic_residual`]).
pub type Ledger = Books<true>;

/// The ledger of what the run-layer energy guard reads: the work of body and external forces
/// and the carried energy, in one pass over the particles per step; the carried changes are
/// summed and divided by the stiffnesses once, when the totals are read (two divisions per
/// contact and step saved, about a tenth of a `dem run` step; the sum then differs from
/// [`Ledger`]'s in its last bits). The contact springs' and
/// dashpots' work (two more force sums per contact, about a fifth of a `dem run` step on a
/// dense packing), the losses (global damping, friction), which the guard needs only to be
/// losses, and the current kinetic energy, which the guard computes when it checks, are left
/// out: those terms stay 0, so its books do not close.
pub type GuardLedger = Books<false>;

impl<const CONTACT_WORK: bool> Books<CONTACT_WORK> {
    /// Adds a contact's spring and dashpot forces to their accumulators ([`apply`]).
    #[inline(always)]
    fn contact_work(
        &mut self,
        i: (usize, f64),
        other: Other,
        geo: &ContactGeometry,
        f: &ContactForces,
    ) {
        for (acc, fn_, ft) in [
            (&mut self.spring, f.spring_n, f.spring_t),
            (&mut self.dashpot, f.dashpot_n, f.dashpot_t),
        ] {
            apply(
                &mut acc.force,
                &mut acc.torque,
                i,
                other,
                (geo.n, geo.t),
                (fn_, ft),
            );
        }
    }

    /// A ledger that goes on from the running sums `totals` of an earlier leg of a run (a
    /// checkpoint's): every term is added to them exactly as it would have been without the
    /// interruption, so a resumed run's totals are bit for bit those of the run in one piece.
    pub fn resume(totals: LedgerTotals) -> Self {
        Books {
            totals,
            started: true,
            ..Books::default()
        }
    }
}

fn kinetic(p: &Particles) -> f64 {
    let mut k = 0.0;
    for i in 0..p.len() {
        k += 0.5 * (p.mass[i] * p.vel[i].norm_squared() + p.inertia[i] * p.omega[i] * p.omega[i]);
    }
    k
}

impl<const CONTACT_WORK: bool> EnergyLedger for Books<CONTACT_WORK> {
    const ACTIVE: bool = true;
    const BOOKS_CONTACTS: bool = CONTACT_WORK;

    fn begin_step(&mut self, p: &Particles) {
        if !self.started {
            self.totals.kinetic_initial = kinetic(p);
            self.started = true;
        }
        self.old_vel.clone_from(&p.vel);
        if CONTACT_WORK {
            self.old_omega.clone_from(&p.omega);
            self.spring.reset(p.len());
            self.dashpot.reset(p.len());
        }
    }

    fn pair(
        &mut self,
        i: usize,
        j: usize,
        geo: &ContactGeometry,
        f: &ContactForces,
        ri: f64,
        rj: f64,
    ) {
        if CONTACT_WORK {
            self.contact_work((i, ri), Other::Particle(j, rj), geo, f);
            self.totals.dissipated_friction += f.slip_loss;
        }
    }

    fn wall(&mut self, i: usize, geo: &ContactGeometry, f: &ContactForces, ri: f64) {
        if CONTACT_WORK {
            self.contact_work((i, ri), Other::Wall, geo, f);
            self.totals.dissipated_friction += f.slip_loss;
        }
    }

    #[inline(always)]
    fn carried(&mut self, change: CarriedChange, physics: &ContactPhysics) {
        if CONTACT_WORK {
            self.totals.carried += change.energy(physics);
        } else {
            self.carried_sum
                .get_or_insert_with(|| (CarriedChange::default(), *physics))
                .0
                .add(change);
        }
    }

    fn end_step(
        &mut self,
        p: &Particles,
        external: &[Vec2],
        gravity: Vec2,
        global_damping: GlobalDamping,
        h: f64,
    ) {
        if !CONTACT_WORK {
            // The guard's terms only: the work of gravity and of the external forces over the
            // mean velocity, as below (the same sums in the same order, so the same bits).
            let (mut body, mut ext) = (0.0, 0.0);
            for i in 0..p.len() {
                let vb = (self.old_vel[i] + p.vel[i]) * 0.5;
                body += p.mass[i] * gravity.dot(&vb);
                if let Some(fe) = external.get(i) {
                    ext += fe.dot(&vb);
                }
            }
            self.totals.work_body += h * body;
            self.totals.work_external += h * ext;
            return;
        }
        let alpha = global_damping.alpha;
        let n = p.len();
        self.vbar.clear();
        self.wbar.clear();
        for i in 0..n {
            self.vbar.push((self.old_vel[i] + p.vel[i]) * 0.5);
            self.wbar.push(0.5 * (self.old_omega[i] + p.omega[i]));
        }
        let t = &mut self.totals;
        t.work_spring += self.spring.work(&self.vbar, &self.wbar, h);
        t.dissipated_dashpot -= self.dashpot.work(&self.vbar, &self.wbar, h);
        let (mut body, mut ext, mut global) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let vb = self.vbar[i];
            body += p.mass[i] * gravity.dot(&vb);
            if let Some(fe) = external.get(i) {
                ext += fe.dot(&vb);
            }
            let (va, wa) = match global_damping.at {
                Some(q) => (Vec2::new(q[i][0], q[i][1]), q[i][2]),
                None => (vb, self.wbar[i]),
            };
            global += alpha * (p.mass[i] * va.dot(&vb) + p.inertia[i] * wa * self.wbar[i]);
        }
        t.work_body += h * body;
        t.work_external += h * ext;
        t.dissipated_global += h * global;
        t.kinetic = kinetic(p);
    }

    fn totals(&self) -> LedgerTotals {
        let mut t = self.totals;
        if let Some((change, physics)) = &self.carried_sum {
            t.carried += change.energy(physics);
        }
        t
    }

    /// The start-of-step velocities, and with `CONTACT_WORK` the spins, the spring and
    /// dashpot accumulators and the mean velocities.
    fn heap_bytes(&self) -> crate::memory::Bytes {
        use crate::memory::of;
        let split = |s: &SplitForces| of(&s.force) + of(&s.torque);
        of(&self.old_vel)
            + of(&self.old_omega)
            + split(&self.spring)
            + split(&self.dashpot)
            + of(&self.vbar)
            + of(&self.wbar)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::on_floor;
    use crate::{AllPairs, Coulomb, Simulation};

    /// Three disks dropping onto a floor with friction and global damping: the guard's
    /// ledger books every term it keeps bit for bit as the full ledger does (the carried
    /// energy to rounding), and leaves the contact work and the losses at zero.
    #[test]
    fn the_guard_ledger_keeps_the_full_ledgers_terms() {
        let disks: Vec<(Vec2, Vec2, f64)> = [(0.0, 0.0105), (0.0195, 0.0099), (0.01, 0.028)]
            .into_iter()
            .enumerate()
            .map(|(k, (x, y))| (Vec2::new(x, y), Vec2::new(0.05 * k as f64, -0.2), 1.0))
            .collect();
        let setup = on_floor(&disks);
        let mut full = Simulation::builder(setup.clone())
            .detector(AllPairs)
            .law(Coulomb)
            .ledger(Ledger::default())
            .build();
        let mut guard = Simulation::builder(setup)
            .detector(AllPairs)
            .law(Coulomb)
            .ledger(GuardLedger::default())
            .build();
        for _ in 0..2000 {
            full.step().unwrap();
            guard.step().unwrap();
        }
        let (f, g) = (full.ledger(), guard.ledger());
        assert!(f.work_spring != 0.0 && f.dissipated_dashpot > 0.0 && f.dissipated_global > 0.0);
        assert!(f.work_body != 0.0 && f.carried != 0.0);
        // The carried energy is summed in another order (the changes first, divided once):
        // the same to rounding.
        assert!(
            (g.carried - f.carried).abs() <= 1e-12 * f.carried.abs(),
            "{g:?} {f:?}"
        );
        assert_eq!(
            LedgerTotals {
                work_spring: 0.0,
                dissipated_dashpot: 0.0,
                dissipated_global: 0.0,
                dissipated_friction: 0.0,
                kinetic: 0.0,
                carried: g.carried,
                ..f
            },
            g
        );
        assert_eq!(
            full.particles(),
            guard.particles(),
            "a ledger never acts on the run"
        );
    }
}
