//! One time step as one visible function over explicit state: the Cundall cycle of thesis
//! section 3.2 (detect contacts, contact forces, sum with body/external/damping forces,
//! integrate).

use std::marker::PhantomData;
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::contact::apply::{apply, Other};
use crate::contact::law::{carried_energy, limits, resolve, Resolved};
use crate::contact::store::{pair_key, unpack_key};
use crate::contact::tangential::TangentialLaw;
use crate::contact::{
    ContactForces, ContactGeometry, ContactStore, RelativeVelocity, SpringHistory,
};
use crate::detect::PairDetector;
use crate::external::ExternalForces;
use crate::guard::{Failure, MAX_OVERLAP_FRACTION, MAX_STEP_FRACTION};
use crate::implicit::{
    onset_weight, DampedContact, ImplicitDamping, Solve, MAX_STATUS_ROUNDS, WALL,
};
use crate::integrate::DampedUpdate;
use crate::ledger::{EnergyLedger, GlobalDamping, LedgerTotals};
use crate::material::{ContactPhysics, Material};
use crate::math::Vec2;
use crate::particles::Particles;
use crate::scheme::{Onset, SchemeOptions, StartVelocity};
use crate::wall::Wall;
use rayon::prelude::*;

/// Everything a run starts from: state, boundaries, material and the time step.
#[derive(Clone, Debug)]
pub struct Setup {
    /// Particles with their initial velocities `v(0)`.
    pub particles: Particles,
    /// Rigid walls.
    pub walls: Vec<Wall>,
    /// Material and damping (one material for all contacts).
    pub material: Material,
    /// Gravitational acceleration, m/s^2.
    pub gravity: Vec2,
    /// Time step dT, s.
    pub dt: f64,
    /// Scheme options where the thesis is silent.
    pub options: SchemeOptions,
}

/// Wall-clock time spent in each phase of the steps taken with [`Simulation::step_timed`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Contact detection (the pair detector's call).
    pub detection: Duration,
    /// Contact forces: geometry, force law and history of the pair and wall contacts.
    pub forces: Duration,
    /// External forces, the velocity update, positions and the guard rails.
    pub integration: Duration,
    /// Steps timed.
    pub steps: u64,
}

impl PhaseTimes {
    /// Total time over all phases.
    pub fn total(&self) -> Duration {
        self.detection + self.forces + self.integration
    }
}

/// A running simulation. The type parameters choose at compile time what a scene pays for:
/// the pair detector `D`, the tangential law `T`, the external forces `E` and the ledger `L`.
pub struct Simulation<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger> {
    particles: Particles,
    walls: Vec<Wall>,
    material: Material,
    physics: ContactPhysics,
    gravity: Vec2,
    dt: f64,
    options: SchemeOptions,
    steps_done: u64,
    history_describes_positions: bool,
    initial_contacts: usize,
    detector: D,
    external: E,
    ledger: L,
    pairs: ContactStore,
    wall_contacts: ContactStore,
    candidates: Vec<(u32, u32)>,
    force: Vec<Vec2>,
    torque: Vec<f64>,
    external_force: Vec<Vec2>,
    implicit: ImplicitDamping,
    /// The damped update's factors for a full step, formed once (two divisions per step saved;
    /// with the skipped 0 / I below, a one-disk step went from 471 to 452 instructions).
    full_step: DampedUpdate,
    threads: usize,
    pool: Option<Arc<rayon::ThreadPool>>,
    chunks: Vec<PairChunk>,
    _law: PhantomData<T>,
}

/// Chunks of the candidate list per thread in the parallel pair pass (load balance against the
/// cost of starting each chunk's history cursor, a binary search).
const CHUNKS_PER_THREAD: usize = 8;

/// One pair contact of the parallel pair pass, resolved on a worker and applied on the calling
/// thread in candidate order.
#[derive(Clone, Copy, Debug)]
struct PairOut {
    key: u64,
    geo: ContactGeometry,
    resolved: ResolvedContact,
}

/// The contacts one worker found in its contiguous range of candidates, in candidate order.
#[derive(Clone, Debug, Default)]
struct PairChunk {
    out: Vec<PairOut>,
    too_deep: Option<usize>,
}

/// One contact resolved from the previous state by [`resolve`] (the same for the serial pass,
/// the parallel pass and either scheme) and, for the energy ledger, the stored energy its
/// history gained by being carried onto the current frame ([`carried_energy`]).
#[derive(Clone, Copy, Debug)]
struct ResolvedContact {
    contact: Resolved,
    /// `Some` for a contact with a history when a ledger records it.
    carried: Option<f64>,
}

impl ResolvedContact {
    /// Resolves the contact of geometry `geo` at relative velocity `dv` from its `previous`
    /// history; the carried energy only when `ledger` is set.
    #[inline(always)]
    fn new<T: TangentialLaw>(
        physics: &ContactPhysics,
        options: SchemeOptions,
        geo: &ContactGeometry,
        dv: RelativeVelocity,
        previous: Option<SpringHistory>,
        increment_dt: f64,
        ledger: bool,
    ) -> Self {
        let carried = match &previous {
            Some(h) if ledger => Some(carried_energy::<T>(physics, h, geo, options.history)),
            _ => None,
        };
        let contact = resolve::<T>(
            physics,
            geo,
            dv,
            previous,
            increment_dt,
            options.history,
            options.onset,
        );
        ResolvedContact { contact, carried }
    }
}

impl<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger> Simulation<D, T, E, L> {
    /// The simulation of `setup` with its composition (the tangential law `T` is a type
    /// only), what [`crate::builder::Builder::build`] makes. Contacts that exist at t = 0
    /// start with `F_n = -K_n overlap` (compression) and `F_t = 0` (DESIGN.md, Contacts).
    pub(crate) fn compose(setup: Setup, detector: D, external: E, ledger: L) -> Self {
        let n = setup.particles.len();
        let mut sim = Simulation {
            physics: setup.material.contact_physics(),
            particles: setup.particles,
            walls: setup.walls,
            material: setup.material,
            gravity: setup.gravity,
            dt: setup.dt,
            options: setup.options,
            steps_done: 0,
            history_describes_positions: true,
            initial_contacts: 0,
            detector,
            external,
            ledger,
            pairs: ContactStore::new(),
            wall_contacts: ContactStore::new(),
            candidates: Vec::new(),
            force: vec![Vec2::zeros(); n],
            torque: if T::ACTIVE { vec![0.0; n] } else { Vec::new() },
            external_force: if E::ACTIVE {
                vec![Vec2::zeros(); n]
            } else {
                Vec::new()
            },
            implicit: ImplicitDamping::default(),
            full_step: DampedUpdate::new(setup.material.alpha, setup.dt),
            threads: 1,
            pool: None,
            chunks: Vec::new(),
            _law: PhantomData,
        };
        sim.start_initial_contacts();
        sim
    }

    fn start_initial_contacts(&mut self) {
        let kn = self.physics.kn;
        let initial = |geo: &ContactGeometry| SpringHistory {
            f_n: -kn * geo.overlap,
            f_t: 0.0,
            n: geo.n,
        };
        let p = &self.particles;
        if D::ACTIVE {
            self.detector
                .candidates(&p.pos, &p.radius, &mut self.candidates);
            self.pairs.begin();
            for &(i, j) in &self.candidates {
                let (i, j) = (i as usize, j as usize);
                if let Some(geo) =
                    ContactGeometry::disks(p.pos[i], p.radius[i], p.pos[j], p.radius[j])
                {
                    self.pairs.keep(pair_key(i, j), initial(&geo));
                }
            }
            self.pairs.finish();
        }
        self.wall_contacts.begin();
        for (w, wall) in self.walls.iter().enumerate() {
            for i in 0..p.len() {
                if let Some(geo) = ContactGeometry::wall(p.pos[i], p.radius[i], wall) {
                    self.wall_contacts.keep(wall_key(w, i), initial(&geo));
                }
            }
        }
        self.wall_contacts.finish();
        self.initial_contacts = self.pairs.len() + self.wall_contacts.len();
    }

    /// Sets the contact pass's thread count ([`crate::Builder::threads`], which documents
    /// why the results do not depend on it).
    pub(crate) fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads.max(1);
        self.pool = (self.threads > 1)
            .then(|| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(self.threads)
                    .build()
                    .ok()
            })
            .flatten()
            .map(Arc::new);
        self
    }

    /// The thread count of [`crate::Builder::threads`].
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Advances one step from `T` to `T + dT`: the Cundall cycle.
    pub fn step(&mut self) -> Result<(), Failure> {
        self.step_phases::<false>(&mut PhaseTimes::default())
    }

    /// As [`Self::step`], adding the time spent in each phase to `times` (for benchmarks; the
    /// clock reads cost some tens of nanoseconds per step).
    pub fn step_timed(&mut self, times: &mut PhaseTimes) -> Result<(), Failure> {
        self.step_phases::<true>(times)
    }

    fn step_phases<const TIMED: bool>(&mut self, times: &mut PhaseTimes) -> Result<(), Failure> {
        let clock = || TIMED.then(Instant::now);
        let start = clock();
        // On the first step of a fresh run the history of contacts present at t = 0 already
        // describes the initial positions, so no spring increment is added, and the velocities
        // are the scene's v(0), so the half-step start applies (not after a history load).
        let fresh = std::mem::replace(&mut self.history_describes_positions, false);
        let increment_dt = if fresh { 0.0 } else { self.dt };
        let h = if fresh && self.options.start == StartVelocity::HalfStep {
            0.5 * self.dt
        } else {
            self.dt
        };
        self.ledger.begin_step(&self.particles);
        self.force.fill(Vec2::zeros());
        if T::ACTIVE {
            self.torque.fill(0.0);
        }
        let implicit = self.options.damping.is_implicit();
        let mut detection = Duration::ZERO;
        // 1. + 2. Contact detection and contact forces (with implicit damping: the springs and
        // the predicted statuses; the dashpots are solved in 4.).
        let too_deep = if implicit {
            self.implicit.contacts.clear();
            self.contact_passes::<true, TIMED>(increment_dt, &mut detection)
        } else {
            self.contact_passes::<false, TIMED>(increment_dt, &mut detection)
        };
        let forces_done = clock();
        if let Some(particle) = too_deep {
            return Err(self.failure(
                "overlap",
                particle,
                "contact depth (beyond the smaller radius)",
                self.steps_done,
            ));
        }
        // 3. External forces (body force and damping enter the update below).
        if E::ACTIVE {
            self.external_force.fill(Vec2::zeros());
            let t = self.time();
            self.external
                .accumulate(t, &self.particles, &mut self.external_force);
        }
        // 4. Newton's law, central difference with global damping.
        if implicit {
            self.implicit_velocities(h);
        } else {
            self.explicit_velocities(h);
        }
        self.advance_positions()?;
        self.ledger.end_step(
            &self.particles,
            &self.external_force,
            self.gravity,
            GlobalDamping {
                alpha: self.material.alpha,
                at: implicit.then(|| self.implicit.effective()),
            },
            h,
        );
        self.steps_done += 1;
        if let (Some(start), Some(forces_done)) = (start, forces_done) {
            times.detection += detection;
            times.forces += (forces_done - start).saturating_sub(detection);
            times.integration += forces_done.elapsed();
            times.steps += 1;
        }
        Ok(())
    }

    /// Both contact passes; returns the first particle of a contact deeper than allowed.
    fn contact_passes<const DEFERRED: bool, const TIMED: bool>(
        &mut self,
        increment_dt: f64,
        detection: &mut Duration,
    ) -> Option<usize> {
        let mut too_deep = None;
        if D::ACTIVE {
            too_deep = self.pair_forces::<DEFERRED, TIMED>(increment_dt, detection);
        }
        if !self.walls.is_empty() {
            too_deep = too_deep.or(self.wall_forces::<DEFERRED>(increment_dt));
        }
        too_deep
    }

    /// Resolves one contact and applies its forces (explicit scheme) or records it for the
    /// implicit solve. `j = None` is a wall.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn apply_contact<const DEFERRED: bool>(
        &mut self,
        i: usize,
        j: Option<usize>,
        geo: &ContactGeometry,
        dv: RelativeVelocity,
        previous: Option<SpringHistory>,
        increment_dt: f64,
        key: u64,
    ) {
        let o = self.options;
        let resolved =
            ResolvedContact::new::<T>(&self.physics, o, geo, dv, previous, increment_dt, L::ACTIVE);
        if !DEFERRED {
            self.commit_contact(i, j, geo, &resolved, key);
            return;
        }
        if let Some(e) = resolved.carried {
            self.ledger.carried(e);
        }
        let (ri, rj) = (
            self.particles.radius[i],
            j.map_or(0.0, |j| self.particles.radius[j]),
        );
        let store = if j.is_some() {
            &mut self.pairs
        } else {
            &mut self.wall_contacts
        };
        self.implicit.contacts.push(DampedContact {
            i: i as u32,
            j: j.map_or(WALL, |j| j as u32),
            n: geo.n,
            t: geo.t,
            overlap: geo.overlap,
            ri,
            rj,
            f_n: resolved.contact.f_n,
            f_t: resolved.contact.f_t,
            slot: store.kept(),
            weight: match previous {
                None if o.onset == Onset::Overlap => {
                    onset_weight(geo.overlap, dv.normal, increment_dt)
                }
                _ => 1.0,
            },
            forces: resolved.contact.forces,
        });
        store.keep(key, resolved.contact.history(geo));
    }

    /// Keeps a resolved contact's history and applies its force and torque to i and j (the
    /// opposite force; `j = None` is a wall), and books it in the ledger: the one place where
    /// the explicit scheme's contact forces enter the force sum, for both passes.
    #[inline(always)]
    fn commit_contact(
        &mut self,
        i: usize,
        j: Option<usize>,
        geo: &ContactGeometry,
        resolved: &ResolvedContact,
        key: u64,
    ) {
        if let Some(e) = resolved.carried {
            self.ledger.carried(e);
        }
        let f = &resolved.contact.forces;
        let ri = self.particles.radius[i];
        let other = j.map_or(Other::Wall, |j| {
            Other::Particle(j, self.particles.radius[j])
        });
        apply(
            &mut self.force,
            &mut self.torque,
            (i, ri),
            other,
            (geo.n, geo.t),
            (f.normal(), f.tangential()),
        );
        match other {
            Other::Particle(j, rj) => {
                self.pairs.keep(key, resolved.contact.history(geo));
                self.ledger.pair(i, j, geo, f, ri, rj);
            }
            Other::Wall => {
                self.wall_contacts.keep(key, resolved.contact.history(geo));
                self.ledger.wall(i, geo, f, ri);
            }
        }
    }

    /// Pair contact forces; returns the first particle (in key order) of a contact deeper than
    /// [`MAX_OVERLAP_FRACTION`] of the smaller radius.
    fn pair_forces<const DEFERRED: bool, const TIMED: bool>(
        &mut self,
        increment_dt: f64,
        detection: &mut Duration,
    ) -> Option<usize> {
        let p = &self.particles;
        let start = TIMED.then(Instant::now);
        self.detector.lend(&p.pos, &p.radius, &mut self.candidates);
        if let Some(start) = start {
            *detection += start.elapsed();
        }
        self.pairs.begin();
        let mut candidates = std::mem::take(&mut self.candidates);
        let too_deep = if !DEFERRED && self.pool.is_some() {
            self.parallel_pairs(&candidates, increment_dt)
        } else {
            self.serial_pairs::<DEFERRED>(&candidates, increment_dt)
        };
        self.detector.give_back(&mut candidates);
        self.candidates = candidates;
        self.pairs.finish();
        too_deep
    }

    /// The pair contacts of `candidates` on the calling thread.
    fn serial_pairs<const DEFERRED: bool>(
        &mut self,
        candidates: &[(u32, u32)],
        increment_dt: f64,
    ) -> Option<usize> {
        let mut too_deep = None;
        for &(i, j) in candidates {
            let (i, j) = (i as usize, j as usize);
            let Some((geo, dv)) = pair_contact::<T>(&self.particles, i, j) else {
                continue;
            };
            too_deep = too_deep.or_else(|| too_deep_member(&self.particles, i, j, &geo));
            let key = pair_key(i, j);
            let previous = self.pairs.previous(key);
            self.apply_contact::<DEFERRED>(i, Some(j), &geo, dv, previous, increment_dt, key);
        }
        too_deep
    }

    /// The pair contacts of `candidates` on the thread pool (explicit scheme); see
    /// [`Self::with_threads`]. Returns what [`Self::serial_pairs`] returns, bitwise: each
    /// contact is resolved on a worker and committed here in candidate order.
    fn parallel_pairs(&mut self, candidates: &[(u32, u32)], increment_dt: f64) -> Option<usize> {
        let pool = Arc::clone(self.pool.as_ref().expect("a thread pool"));
        let per = candidates
            .len()
            .div_ceil(self.threads * CHUNKS_PER_THREAD)
            .max(1);
        // Exactly one chunk per slice of candidates: a chunk left over from a step with more
        // candidates would otherwise be applied again with its stale contacts.
        self.chunks
            .resize_with(candidates.len().div_ceil(per), PairChunk::default);
        let (p, physics, o, pairs) = (&self.particles, &self.physics, self.options, &self.pairs);
        pool.install(|| {
            self.chunks
                .par_iter_mut()
                .zip(candidates.par_chunks(per))
                .for_each(|(chunk, cands)| {
                    chunk.out.clear();
                    chunk.too_deep = None;
                    let Some(&(i0, j0)) = cands.first() else {
                        return;
                    };
                    let mut history = pairs.reader_from(pair_key(i0 as usize, j0 as usize));
                    for &(i, j) in cands {
                        let (i, j) = (i as usize, j as usize);
                        let Some((geo, dv)) = pair_contact::<T>(p, i, j) else {
                            continue;
                        };
                        chunk.too_deep = chunk.too_deep.or_else(|| too_deep_member(p, i, j, &geo));
                        let key = pair_key(i, j);
                        let previous = history.previous(key);
                        let resolved = ResolvedContact::new::<T>(
                            physics,
                            o,
                            &geo,
                            dv,
                            previous,
                            increment_dt,
                            L::ACTIVE,
                        );
                        chunk.out.push(PairOut { key, geo, resolved });
                    }
                });
        });
        let mut too_deep = None;
        let chunks = std::mem::take(&mut self.chunks);
        for chunk in &chunks {
            too_deep = too_deep.or(chunk.too_deep);
            for c in &chunk.out {
                let (i, j) = unpack_key(c.key);
                self.commit_contact(i, Some(j), &c.geo, &c.resolved, c.key);
            }
        }
        self.chunks = chunks;
        too_deep
    }

    /// Wall contact forces; returns the first particle whose centre reached a wall.
    fn wall_forces<const DEFERRED: bool>(&mut self, increment_dt: f64) -> Option<usize> {
        let mut too_deep = None;
        self.wall_contacts.begin();
        for w in 0..self.walls.len() {
            let wall = self.walls[w];
            for i in 0..self.particles.len() {
                let p = &self.particles;
                let r = p.radius[i];
                let Some(geo) = ContactGeometry::wall(p.pos[i], r, &wall) else {
                    continue;
                };
                if too_deep.is_none() && geo.overlap >= MAX_OVERLAP_FRACTION * r {
                    too_deep = Some(i);
                }
                // The wall is body j, at rest.
                let dv = RelativeVelocity {
                    normal: -p.vel[i].dot(&geo.n),
                    tangential: if T::ACTIVE {
                        -p.vel[i].dot(&geo.t) + p.omega[i] * r
                    } else {
                        0.0
                    },
                };
                let key = wall_key(w, i);
                let previous = self.wall_contacts.previous(key);
                self.apply_contact::<DEFERRED>(i, None, &geo, dv, previous, increment_dt, key);
            }
        }
        self.wall_contacts.finish();
        too_deep
    }

    /// A failure of the state at `steps` steps.
    fn failure(
        &self,
        reason: &'static str,
        particle: usize,
        quantity: &'static str,
        steps: u64,
    ) -> Failure {
        Failure {
            reason,
            particle,
            t: steps as f64 * self.dt,
            quantity,
        }
    }

    /// The explicit update of section 3.7 over a velocity step `h`.
    fn explicit_velocities(&mut self, h: f64) {
        let update = if h == self.dt {
            self.full_step
        } else {
            DampedUpdate::new(self.material.alpha, h)
        };
        let p = &mut self.particles;
        for i in 0..p.len() {
            let mut f = self.force[i];
            if E::ACTIVE {
                f += self.external_force[i];
            }
            p.vel[i] = update.velocity(p.vel[i], f / p.mass[i] + self.gravity);
            // Without a tangential law there is no torque (0 / I = 0: no division needed).
            let spin = if T::ACTIVE {
                self.torque[i] / p.inertia[i]
            } else {
                0.0
            };
            p.omega[i] = update.spin(p.omega[i], spin);
        }
    }

    /// The update with implicit dashpots and global damping (see [`crate::implicit`]).
    fn implicit_velocities(&mut self, h: f64) {
        let n = self.particles.len();
        self.torque.resize(n, 0.0);
        for round in 0..MAX_STATUS_ROUNDS {
            // Non-dashpot forces with the current statuses' springs.
            let p = &self.particles;
            for i in 0..n {
                self.force[i] = p.mass[i] * self.gravity
                    + if E::ACTIVE {
                        self.external_force[i]
                    } else {
                        Vec2::zeros()
                    };
                self.torque[i] = 0.0;
            }
            for c in &self.implicit.contacts {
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
                    &mut self.force,
                    &mut self.torque,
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
                force: &self.force,
                torque: &self.torque,
                alpha: self.material.alpha,
                h,
                cn: self.physics.cn,
                ct: if T::ACTIVE { self.physics.ct } else { 0.0 },
            };
            self.implicit.solve(&solve, self.options.damping, round > 0);
            // Correct the statuses from the dashpots at the velocity they acted at.
            let last = round + 1 == MAX_STATUS_ROUNDS;
            let mut changed = false;
            let (contacts, effective) = self.implicit.contacts_and_effective();
            for c in contacts {
                let (normal, tangential) = c.relative(effective);
                // The limits on the forces the step applies: the dashpots weighted as applied.
                let dv = RelativeVelocity {
                    normal: normal * c.weight,
                    tangential: tangential * c.weight,
                };
                let mut f = limits::<T>(&self.physics, c.f_n, c.f_t, dv);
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
                        c.weight * self.physics.cn * normal
                    };
                    f.dashpot_t = if !T::ACTIVE {
                        0.0
                    } else if f.sliding {
                        // The fixed part the solve applied (see the force sum above).
                        c.forces.dashpot_t
                    } else {
                        c.weight * self.physics.ct * tangential
                    };
                    // The spring energy the slide removed, for the applied spring (not for the
                    // corrected limit this round would have chosen).
                    f.slip_loss = if f.sliding && self.physics.kt > 0.0 {
                        f.spring_t * (c.f_t - f.spring_t) / self.physics.kt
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
        for c in &self.implicit.contacts {
            let store = if c.j == WALL {
                &mut self.wall_contacts
            } else {
                &mut self.pairs
            };
            store.active_mut(c.slot).f_t = c.forces.spring_t;
            let geo = ContactGeometry {
                n: c.n,
                t: c.t,
                overlap: c.overlap,
            };
            if c.j == WALL {
                self.ledger.wall(c.i as usize, &geo, &c.forces, c.ri);
            } else {
                self.ledger
                    .pair(c.i as usize, c.j as usize, &geo, &c.forces, c.ri, c.rj);
            }
        }
        let p = &mut self.particles;
        for ((v, w), q) in p.vel.iter_mut().zip(&mut p.omega).zip(self.implicit.next()) {
            *v = Vec2::new(q[0], q[1]);
            *w = q[2];
        }
    }

    /// `P += V dT`, `theta += omega dT`, and the guard rails on the new state.
    fn advance_positions(&mut self) -> Result<(), Failure> {
        let dt = self.dt;
        let p = &mut self.particles;
        // Checked per particle with two compares; the first offender (lowest index) is reported.
        let mut non_finite = None;
        let mut too_fast = None;
        for i in 0..p.len() {
            let (v, w) = (p.vel[i], p.omega[i]);
            p.pos[i] += v * dt;
            p.theta[i] += w * dt;
            let reach = MAX_STEP_FRACTION * p.radius[i];
            if !(p.pos[i].x + p.pos[i].y + v.x + v.y + w + p.theta[i]).is_finite() {
                non_finite = non_finite.or(Some(i));
            } else if v.norm_squared() * (dt * dt) > reach * reach {
                too_fast = too_fast.or(Some(i));
            }
        }
        if let Some(i) = non_finite {
            let p = &self.particles;
            let quantity = if (p.vel[i].x + p.vel[i].y + p.omega[i]).is_finite() {
                "position"
            } else {
                "velocity"
            };
            return Err(self.failure("non_finite", i, quantity, self.steps_done + 1));
        }
        match too_fast {
            Some(i) => {
                Err(self.failure("too_fast", i, "displacement per step", self.steps_done + 1))
            }
            None => Ok(()),
        }
    }

    /// Replaces the contact history with one saved from a running simulation (a packing file's
    /// or a checkpoint's contacts), so the run resumes exactly. The saved history is the one of
    /// the last step taken, i.e. it lags the saved positions by one step, so the next step adds
    /// its spring increment (unlike the first step after [`Self::new`], whose history describes
    /// the initial positions). The particles must carry the saved half-step velocities. Entries
    /// are `(i, j, history)` with `i < j` for pairs and `(wall, particle, history)` for walls,
    /// each list sorted and without duplicates. `steps_done` sets the step counter (0 to restart
    /// the clock at t = 0).
    pub fn load_history(
        &mut self,
        steps_done: u64,
        pairs: impl IntoIterator<Item = (usize, usize, SpringHistory)>,
        walls: impl IntoIterator<Item = (usize, usize, SpringHistory)>,
    ) {
        self.steps_done = steps_done;
        self.history_describes_positions = false;
        self.pairs
            .load(pairs.into_iter().map(|(i, j, h)| (pair_key(i, j), h)));
        self.wall_contacts
            .load(walls.into_iter().map(|(w, i, h)| (wall_key(w, i), h)));
    }

    /// The contact force (springs and dashpots) on each particle in the last step, N; zero
    /// before the first step. External forces and gravity are not included.
    pub fn contact_forces(&self) -> &[Vec2] {
        &self.force
    }

    /// Time of the current positions, `steps * dT`.
    pub fn time(&self) -> f64 {
        self.steps_done as f64 * self.dt
    }

    /// Steps taken so far.
    pub fn steps_done(&self) -> u64 {
        self.steps_done
    }

    /// The particles: positions at [`Self::time`], half-step velocities before the next step.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// The walls.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// The time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The material.
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// Number of contacts that existed at t = 0 (started at `F_n = -K_n overlap`).
    pub fn initial_contacts(&self) -> usize {
        self.initial_contacts
    }

    /// Active disk-disk contacts `(i, j, history)` in key order.
    pub fn pair_contacts(&self) -> impl Iterator<Item = (usize, usize, &SpringHistory)> {
        self.pairs.iter().map(|(k, h)| {
            let (i, j) = unpack_key(k);
            (i, j, h)
        })
    }

    /// Active disk-wall contacts `(wall, particle, history)` in key order.
    pub fn wall_contact_list(&self) -> impl Iterator<Item = (usize, usize, &SpringHistory)> {
        self.wall_contacts.iter().map(|(k, h)| {
            let (w, i) = unpack_key(k);
            (w, i, h)
        })
    }

    /// Elastic energy in the contact springs, `sum F_n^2/(2 K_n) + F_t^2/(2 K_t)`, J.
    pub fn stored_spring_energy(&self) -> f64 {
        let (kn, kt) = (self.physics.kn, self.physics.kt);
        let spring = |h: &SpringHistory| {
            0.5 * h.f_n * h.f_n / kn
                + if kt > 0.0 {
                    0.5 * h.f_t * h.f_t / kt
                } else {
                    0.0
                }
        };
        self.pairs.iter().map(|(_, h)| spring(h)).sum::<f64>()
            + self
                .wall_contacts
                .iter()
                .map(|(_, h)| spring(h))
                .sum::<f64>()
    }

    /// The energy ledger's totals (all zero with [`crate::NoLedger`]).
    pub fn ledger(&self) -> LedgerTotals {
        self.ledger.totals()
    }

    /// The pair detector.
    pub fn detector(&self) -> &D {
        &self.detector
    }

    /// The external-force provider (for scenes that inspect their own state).
    pub fn external(&self) -> &E {
        &self.external
    }
}

/// Key of a disk-wall contact.
#[inline(always)]
fn wall_key(w: usize, i: usize) -> u64 {
    ((w as u64) << 32) | i as u64
}

/// Geometry and relative velocity (j with respect to i, at the half-step velocities) of disks
/// i and j, or `None` when they do not overlap.
#[inline(always)]
fn pair_contact<T: TangentialLaw>(
    p: &Particles,
    i: usize,
    j: usize,
) -> Option<(ContactGeometry, RelativeVelocity)> {
    let (ri, rj) = (p.radius[i], p.radius[j]);
    let geo = ContactGeometry::disks(p.pos[i], ri, p.pos[j], rj)?;
    let dv_lin = p.vel[j] - p.vel[i];
    let dv = RelativeVelocity {
        normal: dv_lin.dot(&geo.n),
        tangential: if T::ACTIVE {
            dv_lin.dot(&geo.t) + p.omega[i] * ri + p.omega[j] * rj
        } else {
            0.0
        },
    };
    Some((geo, dv))
}

/// Whether a sliding contact's tangential force at the solved velocity differs from the one
/// the solve held fixed, `predicted` (beyond [`crate::implicit::INCREMENT_TOLERANCE`] of it).
///
/// The Coulomb limit of a sliding contact is `|F_n + D_n| tan(phi) + c`, so its force moves
/// with the normal dashpot, but the solve holds it fixed at the status prediction's lagged
/// velocity `V^(n-1/2)`: an O(c_n dV_n' dT) force error on every sliding step, first order in
/// dT (oblique impact in gross sliding: v_t and omega of order 1.0). One correction at the
/// solved velocity, re-solved, leaves an O(dT^2) error: order 2.1 on the same impact.
fn sliding_force_moved(corrected: &ContactForces, predicted: &ContactForces) -> bool {
    let (new, old) = (corrected.tangential(), predicted.tangential());
    (new - old).abs() > crate::implicit::INCREMENT_TOLERANCE * new.abs()
}

/// The smaller disk of a contact deeper than [`MAX_OVERLAP_FRACTION`] of its radius, if any.
#[inline(always)]
fn too_deep_member(p: &Particles, i: usize, j: usize, geo: &ContactGeometry) -> Option<usize> {
    let (ri, rj) = (p.radius[i], p.radius[j]);
    (geo.overlap >= MAX_OVERLAP_FRACTION * ri.min(rj)).then_some(if ri <= rj { i } else { j })
}
