//! One time step as one visible function over explicit state: the Cundall cycle of thesis
//! section 3.2 (detect contacts, contact forces, sum with body/external/damping forces,
//! integrate).

use std::marker::PhantomData;
use std::time::{Duration, Instant};

use crate::clock::StepClock;
use crate::contact::store::{pair_key, unpack_key, wall_key, Histories};
use crate::contact::tangential::TangentialLaw;
use crate::contact::SpringHistory;
use crate::cycle::explicit_velocities::{explicit_velocities, Loads};
use crate::cycle::implicit_velocities::{implicit_velocities, ImplicitStep};
use crate::cycle::pairs::{self, PairPool, PoolError};
use crate::cycle::positions::advance_positions;
use crate::cycle::record::{ContactInput, ContactOutput};
use crate::cycle::start::start_contacts;
use crate::cycle::threaded_update::{update_and_advance, MIN_THREADED_PARTICLES};
use crate::cycle::walls::{self, WallCandidates};
use crate::detect::PairDetector;
use crate::external::ExternalForces;
use crate::guard::Failure;
use crate::implicit::ImplicitDamping;
use crate::integrate::DampedUpdate;
use crate::ledger::{EnergyLedger, GlobalDamping, LedgerTotals};
use crate::material::{ContactPhysics, Material};
use crate::math::Vec2;
use crate::memory::HeapBytes;
use crate::particles::Particles;
use crate::saved::SavedContacts;
use crate::scheme::{SchemeOptions, StartVelocity};
use crate::wall::Wall;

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
    histories: Histories,
    candidates: Vec<(u32, u32)>,
    wall_candidates: WallCandidates,
    force: Vec<Vec2>,
    torque: Vec<f64>,
    external_force: Vec<Vec2>,
    implicit: ImplicitDamping,
    /// The damped update's factors for a full step, formed once (two divisions per step saved;
    /// with the skipped 0 / I below, a one-disk step went from 471 to 452 instructions).
    full_step: DampedUpdate,
    pool: Option<PairPool>,
    _law: PhantomData<T>,
}

impl<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger> Simulation<D, T, E, L> {
    /// The simulation of `setup` with its composition (the tangential law `T` is a type
    /// only), what [`crate::builder::Builder::build`] makes. Contacts that exist at t = 0
    /// start with `F_n = -K_n overlap` (compression) and `F_t = 0` (docs/files.md, Scene files).
    /// With `history`, the simulation resumes from it at step 0 ([`Self::load_history`]) and
    /// the contacts of t = 0 are only counted.
    pub(crate) fn compose(
        setup: Setup,
        (detector, external, ledger): (D, E, L),
        history: Option<SavedContacts>,
    ) -> Self {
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
            histories: Histories::default(),
            candidates: Vec::new(),
            wall_candidates: WallCandidates::default(),
            force: vec![Vec2::zeros(); n],
            torque: if T::ACTIVE { vec![0.0; n] } else { Vec::new() },
            external_force: if E::ACTIVE {
                vec![Vec2::zeros(); n]
            } else {
                Vec::new()
            },
            implicit: ImplicitDamping::default(),
            full_step: DampedUpdate::new(setup.material.alpha, setup.dt),
            pool: None,
            _law: PhantomData,
        };
        sim.initial_contacts = start_contacts(
            &mut sim.detector,
            &sim.particles,
            &sim.walls,
            sim.physics.kn,
            &mut sim.candidates,
            history.is_none().then_some(&mut sim.histories),
        );
        // A detector that lends its list ([`crate::Skin`]) copied it here; the steps swap
        // the kept list in, so the copy would stay behind as dead scratch (8 bytes per
        // candidate pair, about 20 per disk of a dense packing).
        sim.candidates = Vec::new();
        if let Some(saved) = history {
            sim.load_history_owned(0, saved);
        }
        sim
    }

    /// Sets the contact pass's thread count ([`crate::Builder::threads`], which documents
    /// why the results do not depend on it), at most one worker per disk: a pool of more does
    /// no more work and its start costs (5000 threads took 22 s of CPU for one disk).
    pub(crate) fn with_threads(mut self, threads: usize) -> Result<Self, PoolError> {
        self.pool = PairPool::new(threads.min(self.particles.len()))?;
        Ok(self)
    }

    /// The threads of the contact pass: [`crate::Builder::threads`]'s count, at most one per
    /// disk.
    pub fn threads(&self) -> usize {
        self.pool.as_ref().map_or(1, PairPool::threads)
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

    /// The Cundall cycle, wired from the stages of [`crate::cycle`].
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
        if implicit {
            self.implicit.contacts.clear();
        }
        // 1. + 2. Contact detection and contact forces (with implicit damping: the springs and
        // the predicted statuses; the dashpots are solved in 4.).
        let mut detection = Duration::ZERO;
        let too_deep = if implicit {
            self.contact_forces_stage::<true, TIMED>(increment_dt, &mut detection)
        } else {
            self.contact_forces_stage::<false, TIMED>(increment_dt, &mut detection)
        };
        let forces_done = clock();
        if let Some(particle) = too_deep {
            return Err(Failure::at_step(
                "overlap",
                particle,
                "contact depth (beyond the smaller radius)",
                self.steps_done,
                self.dt,
            ));
        }
        // 3. External forces (body force and damping enter the update below).
        if E::ACTIVE {
            self.external_force.fill(Vec2::zeros());
            let now = StepClock::at(self.steps_done, self.dt);
            self.external
                .accumulate(now, &self.particles, &mut self.external_force);
        }
        // 4. Newton's law, central difference with global damping.
        // With a pool and enough particles, the explicit scheme's stages 4 and 5 run together
        // on it.
        let pooled = match &self.pool {
            Some(pool) if !implicit && self.particles.len() >= MIN_THREADED_PARTICLES => Some(pool),
            _ => None,
        };
        if implicit {
            let step = ImplicitStep {
                external: &self.external_force,
                gravity: self.gravity,
                physics: &self.physics,
                alpha: self.material.alpha,
                h,
                damping: self.options.damping,
            };
            implicit_velocities::<T, E, L>(
                &step,
                &mut self.particles,
                &mut self.implicit,
                &mut self.force,
                &mut self.torque,
                &mut self.histories,
                &mut self.ledger,
            );
        } else {
            let update = if h == self.dt {
                self.full_step
            } else {
                DampedUpdate::new(self.material.alpha, h)
            };
            let loads = Loads {
                force: &self.force,
                torque: &self.torque,
                external: &self.external_force,
                gravity: self.gravity,
            };
            match pooled {
                Some(pool) => {
                    let step = (update, self.dt, self.steps_done + 1);
                    update_and_advance::<T, E>(pool, &mut self.particles, &loads, step)?;
                }
                None => explicit_velocities::<T, E>(&mut self.particles, &loads, update),
            }
        }
        // 5. Positions and the guard rails (done above when pooled).
        if pooled.is_none() {
            advance_positions(&mut self.particles, self.dt, self.steps_done + 1)?;
        }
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

    /// Stages 1 and 2: detection, then the pair and wall contact passes; returns the first
    /// particle of a contact deeper than allowed.
    fn contact_forces_stage<const DEFERRED: bool, const TIMED: bool>(
        &mut self,
        increment_dt: f64,
        detection: &mut Duration,
    ) -> Option<usize> {
        let p = &self.particles;
        let input = ContactInput {
            particles: p,
            physics: &self.physics,
            options: self.options,
            increment_dt,
        };
        let mut out = ContactOutput {
            force: &mut self.force,
            torque: &mut self.torque,
            histories: &mut self.histories,
            ledger: &mut self.ledger,
            deferred: &mut self.implicit.contacts,
        };
        let mut too_deep = None;
        if D::ACTIVE {
            let start = TIMED.then(Instant::now);
            self.detector.lend(&p.pos, &p.radius, &mut self.candidates);
            if let Some(start) = start {
                *detection += start.elapsed();
            }
            too_deep = pairs::pass::<T, L, DEFERRED>(
                &input,
                &self.candidates,
                self.pool.as_mut(),
                &mut out,
            );
            self.detector.give_back(&mut self.candidates);
        }
        if !self.walls.is_empty() {
            let walls = (
                &self.walls[..],
                &mut self.wall_candidates,
                self.detector.kept_since(),
            );
            too_deep = too_deep.or(walls::pass::<T, L, DEFERRED>(&input, walls, &mut out));
        }
        too_deep
    }

    /// Replaces the contact history with one saved from a running simulation (a packing file's
    /// or a checkpoint's contacts, [`Self::saved_contacts`]), so the run resumes exactly. The
    /// saved history is the one of the last step taken, i.e. it lags the saved positions by one
    /// step, so the next step adds its spring increment (unlike the first step of a fresh
    /// simulation, whose history describes the initial positions). The particles must carry
    /// the saved half-step velocities. `steps_done` sets the step counter (0 to restart the
    /// clock at t = 0).
    pub fn load_history(&mut self, steps_done: u64, saved: &SavedContacts) {
        self.resume_at(steps_done);
        self.histories
            .pairs
            .load(saved.pairs.iter().map(|&(i, j, h)| (pair_key(i, j), h)));
        self.histories
            .walls
            .load(saved.walls.iter().map(|&(w, i, h)| (wall_key(w, i), h)));
    }

    /// As [`Self::load_history`], taking the saved history by value: its memory is given
    /// back while it is loaded, so a large one is not held twice at once
    /// ([`crate::contact::ContactStore::load_draining`]). The same state as
    /// [`Self::load_history`].
    fn load_history_owned(&mut self, steps_done: u64, mut saved: SavedContacts) {
        self.resume_at(steps_done);
        self.histories
            .pairs
            .load_draining(&mut saved.pairs, |(i, j, h)| (pair_key(i, j), h));
        self.histories
            .walls
            .load_draining(&mut saved.walls, |(w, i, h)| (wall_key(w, i), h));
    }

    /// The step count after a history load: `steps_done`, and the history lags the positions
    /// by one step (the next step adds its spring increment).
    fn resume_at(&mut self, steps_done: u64) {
        self.steps_done = steps_done;
        self.history_describes_positions = false;
    }

    /// The contact history after the last step, for [`Self::load_history`].
    pub fn saved_contacts(&self) -> SavedContacts {
        SavedContacts {
            pairs: self.pair_contacts().map(|(i, j, h)| (i, j, *h)).collect(),
            walls: self
                .wall_contact_list()
                .map(|(w, i, h)| (w, i, *h))
                .collect(),
        }
    }

    /// The contact force (springs and dashpots) on each particle in the last step, N; zero
    /// before the first step. External forces and gravity are not included.
    pub fn contact_forces(&self) -> &[Vec2] {
        &self.force
    }

    /// What the implicit steps did so far (all zero under the lagged scheme).
    pub fn solver_stats(&self) -> crate::implicit::SolverStats {
        self.implicit.stats
    }

    /// The implicit solver's state between steps ([`crate::implicit::SolverHistory`]): what a
    /// checkpoint saves, besides the particles and the contact history, for a resumed run to
    /// take the steps an uninterrupted one takes (empty under the lagged scheme).
    pub fn solver_history(&self) -> &crate::implicit::SolverHistory {
        self.implicit.history()
    }

    /// Resumes the implicit solver from a saved state ([`Self::solver_history`] of the run at
    /// the same step); one that does not fit is dropped at the next step, which then starts
    /// its solves cold.
    pub fn load_solver_history(&mut self, history: crate::implicit::SolverHistory) {
        self.implicit.load_history(history);
    }

    /// Time of the current positions, `steps * dT`.
    pub fn time(&self) -> f64 {
        StepClock::at(self.steps_done, self.dt).t
    }

    /// Steps taken so far.
    pub fn steps_done(&self) -> u64 {
        self.steps_done
    }

    /// The particles: positions at [`Self::time`], half-step velocities before the next step.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// The particles, moved out of a simulation its caller is done with (as
    /// [`Self::particles`] holds them).
    pub fn into_particles(self) -> Particles {
        self.particles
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
        self.histories.pairs.iter().map(|(k, h)| {
            let (i, j) = unpack_key(k);
            (i, j, h)
        })
    }

    /// Active disk-wall contacts `(wall, particle, history)` in key order.
    pub fn wall_contact_list(&self) -> impl Iterator<Item = (usize, usize, &SpringHistory)> {
        self.histories.walls.iter().map(|(k, h)| {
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
        self.histories
            .pairs
            .iter()
            .map(|(_, h)| spring(h))
            .sum::<f64>()
            + self
                .histories
                .walls
                .iter()
                .map(|(_, h)| spring(h))
                .sum::<f64>()
    }

    /// What its state uses and reserves on the heap, by part (each buffer's length and
    /// capacity, [`HeapBytes`]).
    pub fn heap_bytes(&self) -> HeapBytes {
        use crate::memory::of;
        HeapBytes {
            particles: self.particles.heap_bytes(),
            force_sums: of(&self.force) + of(&self.torque) + of(&self.external_force),
            contacts: self.histories.heap_bytes(),
            detection: self.detector.heap_bytes() + of(&self.candidates),
            ledger: self.ledger.heap_bytes(),
            other: self.wall_candidates.heap_bytes()
                + self.implicit.heap_bytes()
                + self
                    .pool
                    .as_ref()
                    .map(PairPool::heap_bytes)
                    .unwrap_or_default(),
        }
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
