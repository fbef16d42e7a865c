//! Particle settling on a rigid wall (thesis 5.1.1): a 7.5 mm disk starts at rest, just
//! touching a floor, and settles under gravity on a frictionless normal contact.

use std::ops::ControlFlow;

use super::{CaseOptions, OverlapSeries, Unstable};
use dem_kernel::{Material, Particles, Setup, Simulation, Vec2, Wall};
use dem_scene::run_loop::advance;

/// Radius of the thesis's validation particle (section 5.1.1), m.
pub const RADIUS: f64 = 0.0075;
/// Gravitational acceleration used throughout, m/s^2.
pub const GRAVITY: f64 = 9.81;

/// The wall-settling scene for the given options (Table 4-1 density and K_n).
pub fn setup(opt: &CaseOptions) -> Setup {
    let material = opt.material();
    let mut particles = Particles::new();
    particles.push(
        Vec2::new(0.0, RADIUS),
        Vec2::zeros(),
        0.0,
        RADIUS,
        material.density,
        opt.mass_model,
    );
    Setup {
        particles,
        walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).expect("unit normal")],
        material,
        gravity: Vec2::new(0.0, -GRAVITY),
        dt: opt.dt,
        options: opt.scheme,
    }
}

/// Mass of the scene's particle.
pub fn mass(opt: &CaseOptions) -> f64 {
    opt.mass_model.mass(RADIUS, Material::table_4_1().density)
}

/// Runs `steps` steps of `setup` (the wall scene, possibly with another gravity) and records
/// the overlap `r - y` and its rate `-v_y`; a step that fails ends the run with the kernel's
/// failure and the steps recorded before it.
pub fn record(setup: Setup, steps: usize) -> Result<OverlapSeries, Box<Unstable<OverlapSeries>>> {
    let dt = setup.dt;
    let mut sim = Simulation::builder(setup).build();
    let mut s = OverlapSeries {
        dt,
        ..Default::default()
    };
    // Each step records the overlap and rate before it, and the synchronous rate from the
    // half-step rates either side.
    let read = |p: &Particles| (p.pos[0].y, -p.vel[0].y);
    let mut before = read(sim.particles());
    let stepped = advance(&mut sim, steps as u64 + 1, |sim| {
        let (y, u) = before;
        before = read(sim.particles());
        s.overlap.push(RADIUS - y);
        s.rate_half.push(u);
        s.rate.push(if s.rate.is_empty() {
            u
        } else {
            0.5 * (u + before.1)
        });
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
pub fn run(opt: &CaseOptions, steps: usize) -> OverlapSeries {
    match record(setup(opt), steps) {
        Ok(s) => s,
        Err(u) => panic!("the wall scene went unstable: {}", u.failure),
    }
}
