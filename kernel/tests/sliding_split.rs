//! The two splits of a sliding contact's force, on a disk that slides along a wall.
//!
//! A disk (Table 4-1 material, radius 10 mm) rests on a horizontal wall and starts sliding at
//! 0.1 m/s. Its tangential dashpot `beta K_t v = 0.3 N` is far above the Coulomb limit
//! `mu m g ~ 0.007 N`, so the dashpot carries the contact over the limit on the first step.
//! With global damping off, the mechanical energy `E = K + S - W_gravity` (S the energy stored
//! in the contact springs) can only fall, up to the incremental springs' boundary term
//! `B = (dT/2) |F . dV|` and round-off (validation/scene/src/limits/guard.rs derives the bound).
//! [`Coulomb`] gives the limit to the spring, loading it from its small trial value to the
//! limit: `S` jumps by about `cap^2 / (2 K_t)` with no work done, and `E` rises.
//! [`DissipativeCoulomb`] only lets the spring unload; `E` must never rise beyond the bound,
//! in the thesis scheme and in the implicit second-order scheme.

use dem_kernel::{
    Coulomb, DissipativeCoulomb, Ledger, MassModel, Material, NoExternal, NoPairs, Particles,
    SchemeOptions, Setup, Simulation, TangentialLaw, Vec2, Wall,
};

const RADIUS: f64 = 0.01;

fn setup(options: SchemeOptions, dt: f64) -> Setup {
    let mut material = Material::table_4_1();
    material.alpha = 0.0;
    let mut particles = Particles::new();
    let model = MassModel::Sphere;
    // At its equilibrium overlap m g / K_n, moving along the wall.
    let m = model.mass(RADIUS, material.density);
    let overlap = m * 9.81 / material.kn;
    particles.push(
        Vec2::new(0.0, RADIUS - overlap),
        Vec2::new(0.1, 0.0),
        0.0,
        RADIUS,
        material.density,
        model,
    );
    Setup {
        particles,
        walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).expect("unit normal")],
        material,
        gravity: Vec2::new(0.0, -9.81),
        dt,
        options,
    }
}

/// The largest rise of `E` over the run beyond the bound, J (negative: never beyond it).
fn largest_rise<T: TangentialLaw + Default>(options: SchemeOptions, dt: f64, steps: usize) -> f64 {
    let mut sim = Simulation::builder(setup(options, dt))
        .law(T::default())
        .ledger(Ledger::default())
        .build();
    let energy = |sim: &Simulation<NoPairs, T, NoExternal, Ledger>| {
        let p = sim.particles();
        let kinetic =
            0.5 * (p.mass[0] * p.vel[0].norm_squared() + p.inertia[0] * p.omega[0].powi(2));
        kinetic + sim.stored_spring_energy() - sim.ledger().work_body
    };
    let e0 = energy(&sim);
    let mut worst = f64::NEG_INFINITY;
    for _ in 0..steps {
        sim.step().expect("stable");
        let p = sim.particles();
        let boundary: f64 = sim
            .wall_contact_list()
            .map(|(_, i, h)| {
                let t = dem_kernel::math::tangent_of(h.n);
                let dvt = -p.vel[i].dot(&t) + p.omega[i] * p.radius[i];
                0.5 * dt * (h.f_n * p.vel[i].dot(&h.n)).abs() + 0.5 * dt * (h.f_t * dvt).abs()
            })
            .sum();
        let roundoff = 64.0 * f64::EPSILON * e0.abs().max(1e-12);
        worst = worst.max(energy(&sim) - e0 - boundary - roundoff);
    }
    worst
}

#[test]
fn dissipative_split_never_raises_the_energy_and_the_spring_split_does() {
    let steps = 2000;
    for (name, options, dt) in [
        ("thesis", SchemeOptions::thesis(), 1e-5),
        ("second order", SchemeOptions::second_order(), 1e-5),
        ("second order", SchemeOptions::second_order(), 1e-4),
    ] {
        let dissipative = largest_rise::<DissipativeCoulomb>(options, dt, steps);
        assert!(
            dissipative <= 0.0,
            "{name}, dt {dt}: E rose {dissipative} J beyond the bound"
        );
        let spring = largest_rise::<Coulomb>(options, dt, steps);
        // The spring is loaded to the limit: S gains about cap^2 / (2 K_t).
        let m = Material::table_4_1();
        let cap = MassModel::Sphere.mass(RADIUS, m.density)
            * 9.81
            * m.friction_angle_deg.to_radians().tan();
        assert!(
            spring > 0.25 * cap * cap / (2.0 * m.kt),
            "{name}, dt {dt}: the spring split should show its gain ({spring} J)"
        );
    }
}
