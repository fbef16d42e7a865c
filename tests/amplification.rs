//! The kernel's step is the per-mode map of `dem_oracles::amplification` for each dashpot
//! method: a disk resting on a wall under gravity, nudged off its equilibrium, moves by
//! `s_{n+1} - s* = A (s_n - s*)` with `s = (overlap, approach velocity)`, `s* = (m g / k, 0)`,
//! and A the oracle's one-step matrix of the method. Checked at the study's step (dt = 1e-4 s)
//! from weak to very strong damping (zeta = 0.1 to 1000), where the trapezoidal factor is
//! near -1 and the L-stable one near 0.

use dem_kernel::{
    Damping, Frictionless, Material, NoExternal, NoLedger, NoPairs, Particles, SchemeOptions,
    Setup, Simulation, Vec2, Wall,
};
use dem_oracles::amplification::DashpotMethod;

const RADIUS: f64 = 0.0075;
const G: f64 = 9.81;
const DT: f64 = 1e-4;

fn simulation(
    damping: Damping,
    zeta: f64,
    nudge: f64,
) -> (
    Simulation<NoPairs, Frictionless, NoExternal, NoLedger>,
    f64,
    f64,
) {
    let base = Material::table_4_1();
    let m = base.mass_model.mass(RADIUS, base.density);
    let omega = (base.kn / m).sqrt();
    let material = Material {
        beta: 2.0 * zeta / omega,
        alpha: 0.0,
        friction_angle_deg: 0.0,
        ..base
    };
    let rest = m * G / material.kn;
    let mut particles = Particles::new();
    particles.push(
        Vec2::new(0.0, RADIUS - rest),
        Vec2::new(0.0, -nudge),
        0.0,
        RADIUS,
        material.density,
        material.mass_model,
    );
    let setup = Setup {
        particles,
        walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).unwrap()],
        material,
        gravity: Vec2::new(0.0, -G),
        dt: DT,
        options: SchemeOptions {
            damping,
            ..SchemeOptions::second_order()
        },
    };
    (Simulation::builder(setup).build(), omega, rest)
}

/// Deviation from equilibrium: (overlap - m g/k, approach velocity).
fn deviation(sim: &Simulation<NoPairs, Frictionless, NoExternal, NoLedger>, rest: f64) -> [f64; 2] {
    let p = sim.particles();
    [RADIUS - p.pos[0].y - rest, -p.vel[0].y]
}

#[test]
fn each_step_is_the_oracles_matrix() {
    let methods = [
        (Damping::Lagged, DashpotMethod::Lagged),
        (Damping::Trapezoidal, DashpotMethod::Trapezoidal),
        (Damping::LStable, DashpotMethod::LStable),
    ];
    for (damping, method) in methods {
        for zeta in [0.1, 1.0, 41.0, 1000.0] {
            let (mut sim, omega, rest) = simulation(damping, zeta, 1e-6);
            let z = 2.0 * zeta * omega * DT;
            // The lagged dashpot is unstable beyond z = 2 (its factor 1 - z leaves [-1, 1]).
            if damping == Damping::Lagged && z > 2.0 {
                continue;
            }
            let a = method.matrix(omega, zeta, DT);
            // Step 1 is the half-step start; from then on every step is a full one.
            sim.step().unwrap();
            let mut s = deviation(&sim, rest);
            for n in 1..40 {
                sim.step().unwrap();
                let next = deviation(&sim, rest);
                let predicted = [
                    a[0][0] * s[0] + a[0][1] * s[1],
                    a[1][0] * s[0] + a[1][1] * s[1],
                ];
                // Relative 1e-8 of one step's motion (the implicit solve stops at 1e-9 of its
                // increment), plus round-off floors: of the position near RADIUS, and of the
                // velocity from the summed spring increments (eps g dT per step).
                let scale_u = s[1].abs() + omega * s[0].abs();
                let floor_x = 8.0 * f64::EPSILON * RADIUS;
                let floor_u = 8.0 * f64::EPSILON * G * DT * (n + 1) as f64;
                assert!(
                    (next[0] - predicted[0]).abs() <= 1e-8 * DT * scale_u + floor_x
                        && (next[1] - predicted[1]).abs() <= 1e-8 * scale_u + floor_u,
                    "{damping:?} zeta {zeta} step {n}: kernel {next:?}, oracle {predicted:?}"
                );
                s = next;
            }
        }
    }
}
