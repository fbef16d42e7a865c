//! Two-disk head-on collision (thesis 5.1.2): disk 1 at v0 = 1 cm/s hits disk 2 at rest; both
//! 7.5 mm, frictionless, no gravity, no global damping.

use std::ops::ControlFlow;

use super::{CaseOptions, OverlapSeries, Unstable};
use dem_kernel::{AllPairs, Material, Particles, Setup, Simulation, Vec2};
use dem_scene::run_loop::advance;

/// Radius of both disks, m.
pub const RADIUS: f64 = 0.0075;
/// Initial speed of disk 1, m/s (thesis: 1 cm/s).
pub const V0: f64 = 0.01;

/// The collision scene: the disks just touch at t = 0.
pub fn setup(opt: &CaseOptions) -> Setup {
    let material = opt.material();
    let mut particles = Particles::new();
    let rho = material.density;
    particles.push(
        Vec2::zeros(),
        Vec2::new(V0, 0.0),
        0.0,
        RADIUS,
        rho,
        opt.mass_model,
    );
    particles.push(
        Vec2::new(2.0 * RADIUS, 0.0),
        Vec2::zeros(),
        0.0,
        RADIUS,
        rho,
        opt.mass_model,
    );
    Setup {
        particles,
        walls: Vec::new(),
        material,
        gravity: Vec2::zeros(),
        dt: opt.dt,
        options: opt.scheme,
    }
}

/// Mass of each disk.
pub fn mass(opt: &CaseOptions) -> f64 {
    opt.mass_model.mass(RADIUS, Material::table_4_1().density)
}

/// The recorded collision: the overlap series plus both disks' velocities.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CollisionSeries {
    /// Overlap `2r - (x2 - x1)` and its rate `v1 - v2`.
    pub overlap: OverlapSeries,
    /// Synchronous velocity of disk 1 at each t_n, m/s.
    pub v1: Vec<f64>,
    /// Synchronous velocity of disk 2 at each t_n, m/s.
    pub v2: Vec<f64>,
    /// Half-step velocity of disk 1 before step n.
    pub v1_half: Vec<f64>,
    /// Half-step velocity of disk 2 before step n.
    pub v2_half: Vec<f64>,
}

/// Runs `steps` steps of `setup` (the collision scene); a step that fails ends the run with the
/// kernel's failure and the steps recorded before it.
pub fn record(
    setup: Setup,
    steps: usize,
) -> Result<CollisionSeries, Box<Unstable<CollisionSeries>>> {
    let dt = setup.dt;
    let mut sim = Simulation::builder(setup).detector(AllPairs).build();
    let mut s = CollisionSeries {
        overlap: OverlapSeries {
            dt,
            ..Default::default()
        },
        ..Default::default()
    };
    // Each step records the overlap and velocities before it, and the synchronous velocities
    // from the half-step velocities either side.
    let read = |p: &Particles| (p.pos[0].x, p.pos[1].x, p.vel[0].x, p.vel[1].x);
    let mut before = read(sim.particles());
    let stepped = advance(&mut sim, steps as u64 + 1, |sim| {
        let (x1, x2, u1, u2) = before;
        before = read(sim.particles());
        let (w1, w2) = if s.v1.is_empty() {
            (u1, u2)
        } else {
            (0.5 * (u1 + before.2), 0.5 * (u2 + before.3))
        };
        s.overlap.overlap.push(2.0 * RADIUS - (x2 - x1));
        s.overlap.rate_half.push(u1 - u2);
        s.overlap.rate.push(w1 - w2);
        s.v1.push(w1);
        s.v2.push(w2);
        s.v1_half.push(u1);
        s.v2_half.push(u2);
        ControlFlow::<()>::Continue(())
    });
    if let Err(failure) = stepped {
        return Err(Box::new(Unstable {
            failure,
            partial: s,
        }));
    }
    Ok(s)
}

/// Runs `steps` steps of the scene of `opt`, which must stay stable (see [`record`]).
pub fn run(opt: &CaseOptions, steps: usize) -> CollisionSeries {
    match record(setup(opt), steps) {
        Ok(s) => s,
        Err(u) => panic!("the collision scene went unstable: {}", u.failure),
    }
}
