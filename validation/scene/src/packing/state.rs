//! A packing's complete state between two steps: what a packing file holds and what a later
//! run resumes from exactly.

use crate::detection::{detector, Detector};
use dem_kernel::SavedContacts;
use dem_kernel::{
    DissipativeCoulomb, EnergyLedger, ExternalForces, Material, NoExternal, NoLedger, PairDetector,
    Particles, SchemeOptions, Setup, Simulation, TangentialLaw, Vec2, Wall,
};

/// The tangential law of the settling runs: the Coulomb limit with the energy-consistent
/// sliding split (thesis 3.5 is silent on the split; see [`DissipativeCoulomb`]).
pub type SettlingLaw = DissipativeCoulomb;

/// The settling composition: NBS contact detection, [`SettlingLaw`], no ledger.
pub type PackingSim<E> = Simulation<Detector, SettlingLaw, E, NoLedger>;

/// A fresh settling simulation of `setup` with the external forces `external`.
pub fn settling_sim<E: ExternalForces>(setup: Setup, external: E) -> PackingSim<E> {
    let skin = detector(&setup.particles.radius);
    Simulation::builder(setup)
        .detector(skin)
        .law(SettlingLaw::default())
        .external(external)
        .build()
}

/// Everything needed to resume a run exactly: particles (positions at `steps_done * dt`,
/// half-step velocities `V^{T - dT/2}` of the next step), walls, material, gravity, the time
/// step and the contact history of the last step taken (thesis sign: force on i, compression
/// `f_n < 0`).
#[derive(Clone, Debug, PartialEq)]
pub struct PackingState {
    /// Particles; `vel` and `omega` are half-step values.
    pub particles: Particles,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Material.
    pub material: Material,
    /// Gravity, m/s^2.
    pub gravity: Vec2,
    /// Time step, s.
    pub dt: f64,
    /// The contact history of the last step taken.
    pub contacts: SavedContacts,
}

impl PackingState {
    /// Captures a running simulation's state after its last step.
    pub fn capture<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger>(
        sim: &Simulation<D, T, E, L>,
        gravity: Vec2,
    ) -> Self {
        PackingState {
            particles: sim.particles().clone(),
            walls: sim.walls().to_vec(),
            material: *sim.material(),
            gravity,
            dt: sim.dt(),
            contacts: sim.saved_contacts(),
        }
    }

    /// A simulation that continues from this state, its clock restarted at t = 0 (thesis
    /// scheme options; the history is loaded so the next step adds its spring increment).
    pub fn resume(&self) -> PackingSim<NoExternal> {
        self.resume_with(NoExternal)
    }

    /// As [`Self::resume`], with external forces.
    pub fn resume_with<E: ExternalForces>(&self, external: E) -> PackingSim<E> {
        let setup = Setup {
            particles: self.particles.clone(),
            walls: self.walls.clone(),
            material: self.material,
            gravity: self.gravity,
            dt: self.dt,
            options: SchemeOptions::default(),
        };
        let mut sim = settling_sim(setup, external);
        sim.load_history(0, &self.contacts);
        sim
    }
}

/// The settling box: a floor `y = 0` and side walls `x = 0` and `x = width`.
pub fn box_walls(width: f64) -> Vec<Wall> {
    let wall = |p: Vec2, n: Vec2| Wall::new(p, n).expect("non-zero normal");
    vec![
        wall(Vec2::new(0.0, 0.0), Vec2::new(0.0, 1.0)),
        wall(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)),
        wall(Vec2::new(width, 0.0), Vec2::new(-1.0, 0.0)),
    ]
}

/// Particles at rest from centres and radii, masses from the material's mass model.
pub fn particles_at_rest(disks: impl IntoIterator<Item = (Vec2, f64)>, m: &Material) -> Particles {
    let mut p = Particles::new();
    for (c, r) in disks {
        p.push(c, Vec2::zeros(), 0.0, r, m.density, m.mass_model);
    }
    p
}
