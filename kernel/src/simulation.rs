//! One time step as one visible function over explicit state: the Cundall cycle of thesis
//! section 3.2 (detect contacts, contact forces, sum with body/external/damping forces,
//! integrate).

use std::marker::PhantomData;

use crate::contact::store::{pair_key, unpack_key};
use crate::contact::tangential::TangentialLaw;
use crate::contact::{
    resolve, ContactForces, ContactGeometry, ContactStore, RelativeVelocity, SpringHistory,
};
use crate::detect::PairDetector;
use crate::external::ExternalForces;
use crate::guard::{Failure, MAX_OVERLAP_FRACTION, MAX_STEP_FRACTION};
use crate::integrate::DampedUpdate;
use crate::ledger::{EnergyLedger, LedgerTotals};
use crate::material::{ContactPhysics, Material};
use crate::math::Vec2;
use crate::particles::Particles;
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
    _law: PhantomData<T>,
}

impl<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger> Simulation<D, T, E, L> {
    /// Builds a simulation from its setup and its composition (detector, tangential law,
    /// external forces, ledger; the law is a zero-sized marker). Contacts that exist at t = 0 start with `F_n = -K_n overlap`
    /// (compression) and `F_t = 0` (DESIGN.md, Contacts).
    pub fn new(setup: Setup, detector: D, law: T, external: E, ledger: L) -> Self {
        let _ = law;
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

    /// Advances one step from `T` to `T + dT`: the Cundall cycle.
    pub fn step(&mut self) -> Result<(), Failure> {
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
        // 1. + 2. Contact detection and contact forces.
        let mut too_deep = None;
        if D::ACTIVE {
            too_deep = self.pair_forces(increment_dt);
        }
        if !self.walls.is_empty() {
            too_deep = too_deep.or(self.wall_forces(increment_dt));
        }
        if let Some(particle) = too_deep {
            return Err(self.failure("overlap", particle, "overlap", self.steps_done));
        }
        // 3. External forces (body force and damping enter the update below).
        if E::ACTIVE {
            self.external_force.fill(Vec2::zeros());
            let t = self.time();
            self.external
                .accumulate(t, &self.particles, &mut self.external_force);
        }
        // 4. Newton's law, central difference with global damping.
        self.integrate(h)?;
        self.ledger.end_step(
            &self.particles,
            &self.external_force,
            self.gravity,
            self.material.alpha,
            h,
        );
        self.steps_done += 1;
        Ok(())
    }

    /// Pair contact forces; returns the first particle (in key order) of a contact deeper than
    /// [`MAX_OVERLAP_FRACTION`] of the smaller radius.
    fn pair_forces(&mut self, increment_dt: f64) -> Option<usize> {
        let p = &self.particles;
        let mut too_deep = None;
        self.detector
            .candidates(&p.pos, &p.radius, &mut self.candidates);
        self.pairs.begin();
        for &(i, j) in &self.candidates {
            let (i, j) = (i as usize, j as usize);
            let (ri, rj) = (p.radius[i], p.radius[j]);
            let Some(geo) = ContactGeometry::disks(p.pos[i], ri, p.pos[j], rj) else {
                continue;
            };
            if too_deep.is_none() && geo.overlap >= MAX_OVERLAP_FRACTION * ri.min(rj) {
                too_deep = Some(if ri <= rj { i } else { j });
            }
            let dv_lin = p.vel[j] - p.vel[i];
            let dv = RelativeVelocity {
                normal: dv_lin.dot(&geo.n),
                tangential: if T::ACTIVE {
                    dv_lin.dot(&geo.t) + p.omega[i] * ri + p.omega[j] * rj
                } else {
                    0.0
                },
            };
            let key = pair_key(i, j);
            let previous = self.pairs.previous(key);
            let (f, hist) = resolve::<T>(
                &self.physics,
                &geo,
                dv,
                previous,
                increment_dt,
                self.options.history,
            );
            self.pairs.keep(key, hist);
            let on_i = geo.n * f.normal() + geo.t * f.tangential();
            self.force[i] += on_i;
            self.force[j] -= on_i;
            if T::ACTIVE {
                self.torque[i] -= f.tangential() * ri;
                self.torque[j] -= f.tangential() * rj;
            }
            self.ledger.pair(i, j, &geo, &f, ri, rj);
        }
        self.pairs.finish();
        too_deep
    }

    /// Wall contact forces; returns the first particle whose centre reached a wall.
    fn wall_forces(&mut self, increment_dt: f64) -> Option<usize> {
        let p = &self.particles;
        let mut too_deep = None;
        self.wall_contacts.begin();
        for (w, wall) in self.walls.iter().enumerate() {
            for i in 0..p.len() {
                let r = p.radius[i];
                let Some(geo) = ContactGeometry::wall(p.pos[i], r, wall) else {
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
                let (f, hist): (ContactForces, _) = resolve::<T>(
                    &self.physics,
                    &geo,
                    dv,
                    previous,
                    increment_dt,
                    self.options.history,
                );
                self.wall_contacts.keep(key, hist);
                self.force[i] += geo.n * f.normal() + geo.t * f.tangential();
                if T::ACTIVE {
                    self.torque[i] -= f.tangential() * r;
                }
                self.ledger.wall(i, &geo, &f, r);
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

    fn integrate(&mut self, h: f64) -> Result<(), Failure> {
        let update = DampedUpdate::new(self.material.alpha, h);
        let dt = self.dt;
        let p = &mut self.particles;
        // Checked per particle with two compares; the first offender (lowest index) is reported.
        let mut non_finite = None;
        let mut too_fast = None;
        for i in 0..p.len() {
            let mut f = self.force[i];
            if E::ACTIVE {
                f += self.external_force[i];
            }
            let v = update.velocity(p.vel[i], f / p.mass[i] + self.gravity);
            p.vel[i] = v;
            p.pos[i] += v * dt;
            let torque = if T::ACTIVE { self.torque[i] } else { 0.0 };
            let w = update.spin(p.omega[i], torque / p.inertia[i]);
            p.omega[i] = w;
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
