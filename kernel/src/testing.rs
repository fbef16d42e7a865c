//! Small states and scratch outputs for the kernel's tests.

use crate::contact::store::Histories;
use crate::cycle::record::{ContactInput, ContactOutput};
use crate::implicit::DampedContact;
use crate::ledger::NoLedger;
use crate::material::{ContactPhysics, Material};
use crate::math::Vec2;
use crate::particles::Particles;
use crate::scheme::SchemeOptions;
use crate::simulation::Setup;
use crate::wall::Wall;

/// Two Table 4-1 disks of radius 1 cm at rest, centres `distance` apart on the x axis.
pub(crate) fn two_disks(distance: f64) -> (Particles, ContactPhysics) {
    let m = Material::table_4_1();
    let mut p = Particles::new();
    for x in [0.0, distance] {
        p.push(
            Vec2::new(x, 0.0),
            Vec2::zeros(),
            0.0,
            0.01,
            m.density,
            m.mass_model,
        );
    }
    (p, m.contact_physics())
}

/// `n` Table 4-1 disks of radius 1 cm on a grid of 8 columns at 1.9 cm spacing (every
/// neighbour overlaps by 1 mm), each with its own velocity and spin.
pub(crate) fn cluster(n: usize) -> (Particles, ContactPhysics) {
    let m = Material::table_4_1();
    let mut p = Particles::new();
    for k in 0..n {
        let s = k as f64;
        let pos = Vec2::new(0.019 * (k % 8) as f64, 0.019 * (k / 8) as f64);
        let vel = Vec2::new(0.01 * s.sin(), 0.01 * s.cos());
        p.push(
            pos,
            vel,
            (k % 3) as f64 - 1.0,
            0.01,
            m.density,
            m.mass_model,
        );
    }
    (p, m.contact_physics())
}

/// Table 4-1 disks of radius 1 cm at `(position, velocity, omega)` above a floor at y = 0,
/// under gravity, dT = 1e-5 s, the thesis scheme.
pub(crate) fn on_floor(disks: &[(Vec2, Vec2, f64)]) -> Setup {
    let material = Material::table_4_1();
    let mut particles = Particles::new();
    for &(pos, vel, omega) in disks {
        particles.push(pos, vel, omega, 0.01, material.density, material.mass_model);
    }
    Setup {
        particles,
        walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).expect("a floor")],
        material,
        gravity: Vec2::new(0.0, -9.81),
        dt: 1e-5,
        options: SchemeOptions::default(),
    }
}

/// The input of a contact pass over `p` at the default scheme and a 1e-5 s increment.
pub(crate) fn input<'a>(p: &'a Particles, physics: &'a ContactPhysics) -> ContactInput<'a> {
    ContactInput {
        particles: p,
        physics,
        options: SchemeOptions::default(),
        increment_dt: 1e-5,
    }
}

/// The outputs of a contact pass, owned.
pub(crate) struct Scratch {
    pub force: Vec<Vec2>,
    pub torque: Vec<f64>,
    pub histories: Histories,
    pub ledger: NoLedger,
    pub deferred: Vec<DampedContact>,
}

impl Scratch {
    /// Zero sums for `n` particles (with torques), empty histories.
    pub fn new(n: usize) -> Self {
        Scratch {
            force: vec![Vec2::zeros(); n],
            torque: vec![0.0; n],
            histories: Histories::default(),
            ledger: NoLedger,
            deferred: Vec::new(),
        }
    }

    /// The pass's view of these outputs.
    pub fn output(&mut self) -> ContactOutput<'_, NoLedger> {
        ContactOutput {
            force: &mut self.force,
            torque: &mut self.torque,
            histories: &mut self.histories,
            ledger: &mut self.ledger,
            deferred: &mut self.deferred,
        }
    }
}
