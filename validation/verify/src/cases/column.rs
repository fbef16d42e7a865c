//! The column of five disks of different radii on a floor (issue 12, item 4(b)): the scene
//! the report section and the settling test share, and its closed form
//! ([`dem_oracles::column`]).

use dem_kernel::{
    AllPairs, Frictionless, Material, NoExternal, NoLedger, Particles, SchemeOptions, Setup,
    Simulation, Vec2, Wall,
};
use dem_oracles::column::Column;

/// Radii of the column, bottom to top, m.
pub const RADII: [f64; 5] = [0.005, 0.0075, 0.006, 0.010, 0.0055];

/// Gravitational acceleration, m/s^2.
pub const G: f64 = 9.81;

/// Settling time, s (the slowest mode decays as `e^{-6.67 t}`).
pub const T_END: f64 = 5.0;

/// Table 4-1 without friction (beta = 0.15 s, alpha = 3 1/s, sphere mass).
pub fn material() -> Material {
    Material {
        friction_angle_deg: 0.0,
        ..Material::table_4_1()
    }
}

/// The closed form of the column.
pub fn oracle() -> Column {
    let m = material();
    let masses = RADII
        .iter()
        .map(|&r| m.mass_model.mass(r, m.density))
        .collect();
    Column::new(RADII.to_vec(), masses, m.kn, G)
}

/// The thesis scheme's predicted stable step: the least over the chain's modes of the lagged
/// dashpot's limit ([`dem_scene::limits::predict::mode_limit`], `gamma = beta omega^2`; the
/// centred global damping does not move it).
pub fn thesis_limit() -> f64 {
    let beta = material().beta;
    oracle()
        .frequencies()
        .into_iter()
        .map(|w| dem_scene::limits::predict::mode_limit(w, beta))
        .fold(f64::INFINITY, f64::min)
}

/// The column released from rest, each disk just touching the one below, on the floor y = 0.
pub fn setup(options: SchemeOptions, dt: f64) -> Setup {
    let material = material();
    let mut particles = Particles::new();
    for (r, y) in RADII.iter().zip(oracle().touching_heights()) {
        particles.push(
            Vec2::new(0.0, y),
            Vec2::zeros(),
            0.0,
            *r,
            material.density,
            material.mass_model,
        );
    }
    Setup {
        particles,
        walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).expect("a unit normal")],
        material,
        gravity: Vec2::new(0.0, -G),
        dt,
        options,
    }
}

/// The column's simulation: all pairs (five disks), frictionless, no ledger.
pub fn simulation(
    options: SchemeOptions,
    dt: f64,
) -> Simulation<AllPairs, Frictionless, NoExternal, NoLedger> {
    Simulation::builder(setup(options, dt))
        .detector(AllPairs)
        .build()
}

/// The geometric overlaps of the column's contacts from the positions, contact 0 the floor's.
pub fn overlaps(p: &Particles) -> Vec<f64> {
    let mut out = vec![RADII[0] - p.pos[0].y];
    for c in 1..RADII.len() {
        out.push(RADII[c - 1] + RADII[c] - (p.pos[c].y - p.pos[c - 1].y));
    }
    out
}
