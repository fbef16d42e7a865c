//! Composing and stepping a simulation from Rust: 200 Table 4-1 disks dropped into a box,
//! Munjiza-NBS detection behind a 1 mm Verlet skin, Coulomb friction with the sliding split
//! that cannot create energy (`DissipativeCoulomb`, the default of scenes), the energy ledger, two
//! threads. Prints the kinetic energy as the heap settles and the ledger's books at the end.
//!
//! `cargo run --release -p dem-kernel --example compose`

use dem_kernel::{
    DissipativeCoulomb, Ledger, Material, Nbs, Particles, SchemeOptions, Setup, Simulation, Skin,
    Vec2, Wall,
};

fn main() {
    let material = Material::table_4_1();
    let mut particles = Particles::default();
    // A loose grid, radii 5 to 10 mm, 25 mm apart, odd rows shifted by 5 mm so the columns
    // topple into a heap.
    for k in 0..200 {
        let (col, row) = ((k % 20) as f64, (k / 20) as f64);
        let r = 0.005 + 0.005 * ((k * 7 % 11) as f64 / 10.0);
        let shift = 0.005 * (row as usize % 2) as f64;
        let centre = Vec2::new(0.0125 + shift + 0.025 * col, 0.0125 + 0.025 * row);
        particles.push(
            centre,
            Vec2::zeros(),
            0.0,
            r,
            material.density,
            material.mass_model,
        );
    }
    let wall = |point: (f64, f64), normal: (f64, f64)| {
        Wall::new(Vec2::new(point.0, point.1), Vec2::new(normal.0, normal.1)).expect("a normal")
    };
    let setup = Setup {
        particles,
        walls: vec![
            wall((0.0, 0.0), (0.0, 1.0)),
            wall((0.0, 0.0), (1.0, 0.0)),
            wall((0.5, 0.0), (-1.0, 0.0)),
        ],
        material,
        gravity: Vec2::new(0.0, -9.81),
        dt: 1e-4,
        options: SchemeOptions::second_order(),
    };
    let mut sim = Simulation::builder(setup)
        .detector(Skin::new(Nbs::new(), 1e-3))
        .law(DissipativeCoulomb)
        .ledger(Ledger::default())
        .threads(2)
        .build();
    for tenth in 1..=10 {
        for _ in 0..1000 {
            if let Err(failure) = sim.step() {
                eprintln!("stopped: {}", failure.reason);
                std::process::exit(1);
            }
        }
        println!(
            "t = {:.1} s: kinetic energy {:.3e} J, {} contacts",
            0.1 * tenth as f64,
            sim.ledger().kinetic,
            sim.pair_contacts().count() + sim.wall_contact_list().count()
        );
    }
    let books = sim.ledger();
    println!(
        "gravity did {:.4e} J; dashpots took {:.4e}, friction {:.4e}, global damping {:.4e}; \
         kinetic-energy residual {:.1e} J",
        books.work_body,
        books.dissipated_dashpot,
        books.dissipated_friction,
        books.dissipated_global,
        books.kinetic_residual()
    );
}
