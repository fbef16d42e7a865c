//! Bitwise determinism of the time step over dense packings, whatever the detector and the
//! thread count: the state after N steps (positions, velocities, orientations, spins and the
//! contact histories) hashes to the same value with all pairs, with NBS, with NBS behind a
//! Verlet skin, on one thread and on two, and to the value recorded with the kernel before the
//! performance work of issue 6 (the unoptimised serial path with NBS), so every optimisation
//! left the results bitwise unchanged.
//!
//! Scenes: a 300-disk polydisperse lattice dropped into a box (contacts form, slide and end;
//! the skin rebuilds), and, `bench-data/settled_10000.data` (committed), the 400
//! disks of the settled Table 4-1 packing nearest its left wall.

use std::path::Path;

use dem_bench::Base;
use dem_kernel::{
    AllPairs, Coulomb, Material, Nbs, NoExternal, NoLedger, PairDetector, Particles, SchemeOptions,
    Setup, Simulation, Skin, Vec2, Wall,
};

/// FNV-1a over the bits of the whole state.
fn state_hash<D: PairDetector>(sim: &Simulation<D, Coulomb, NoExternal, NoLedger>) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    let p = sim.particles();
    for i in 0..p.len() {
        for v in [
            p.pos[i].x, p.pos[i].y, p.vel[i].x, p.vel[i].y, p.theta[i], p.omega[i],
        ] {
            eat(v.to_bits());
        }
    }
    for (i, j, c) in sim.pair_contacts().chain(sim.wall_contact_list()) {
        eat(i as u64);
        eat(j as u64);
        for v in [c.f_n, c.f_t, c.n.x, c.n.y] {
            eat(v.to_bits());
        }
    }
    for f in sim.contact_forces() {
        eat(f.x.to_bits());
        eat(f.y.to_bits());
    }
    h
}

fn run<D: PairDetector>(setup: &Setup, detector: D, threads: usize, steps: usize) -> u64 {
    let mut sim = Simulation::builder(setup.clone())
        .detector(detector)
        .law(Coulomb)
        .threads(threads)
        .build();
    for _ in 0..steps {
        sim.step().expect("stable");
    }
    state_hash(&sim)
}

/// Every composition gives `expected`.
fn check(name: &str, setup: &Setup, steps: usize, expected: u64) {
    let reference = run(setup, Nbs::new(), 1, steps);
    let all = [
        ("all pairs, 1 thread", run(setup, AllPairs, 1, steps)),
        ("all pairs, 2 threads", run(setup, AllPairs, 2, steps)),
        ("NBS, 2 threads", run(setup, Nbs::new(), 2, steps)),
        (
            "NBS + skin 1 mm, 1 thread",
            run(setup, Skin::new(Nbs::new(), 1e-3), 1, steps),
        ),
        (
            "NBS + skin 1 mm, 2 threads",
            run(setup, Skin::new(Nbs::new(), 1e-3), 2, steps),
        ),
        (
            "NBS + skin 5 mm, 3 threads",
            run(setup, Skin::new(Nbs::new(), 5e-3), 3, steps),
        ),
    ];
    for (what, h) in all {
        assert_eq!(
            h, reference,
            "{name}: {what} differs from NBS on one thread"
        );
    }
    assert_eq!(
        reference, expected,
        "{name}: the state hash {reference:#x} differs from the one recorded before issue 6"
    );
}

/// 300 disks, radii 5-10 mm, on a loose jittered lattice above the floor of a 30 cm box.
fn dropped_lattice() -> Setup {
    let m = Material::table_4_1();
    let mut p = Particles::new();
    let mut s = 7u64;
    let mut unit = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for k in 0..300 {
        let (row, col) = (k / 14, k % 14);
        let c = Vec2::new(0.0105 + col as f64 * 0.021, 0.0105 + row as f64 * 0.021);
        let r = 0.005 + 0.005 * unit();
        p.push(
            c + Vec2::new(unit() - 0.5, 0.0) * 1e-3,
            Vec2::new(unit() - 0.5, 0.0) * 0.1,
            0.0,
            r,
            m.density,
            m.mass_model,
        );
    }
    let wall =
        |x: f64, y: f64, nx: f64, ny: f64| Wall::new(Vec2::new(x, y), Vec2::new(nx, ny)).unwrap();
    Setup {
        particles: p,
        walls: vec![
            wall(0.0, 0.0, 0.0, 1.0),
            wall(0.0, 0.0, 1.0, 0.0),
            wall(0.3, 0.0, -1.0, 0.0),
        ],
        material: m,
        gravity: Vec2::new(0.0, -9.81),
        dt: 1e-5,
        options: SchemeOptions::default(),
    }
}

#[test]
fn dropped_lattice_is_bitwise_the_same_for_every_detector_and_thread_count() {
    check(
        "dropped lattice",
        &dropped_lattice(),
        5000,
        0x0de2_146c_4bb7_bc60,
    );
}

#[test]
fn settled_packing_is_bitwise_the_same_for_every_detector_and_thread_count() {
    let dir = dem_bench::shared_dir(Path::new(env!("CARGO_MANIFEST_DIR")));
    let base = Base::load(&dir).expect("the committed settled packing of bench-data/");
    let (disks, width) = base.packing(400);
    check(
        "settled packing",
        &dem_bench::setup(&disks, width),
        500,
        0x2830_d3fd_4ff7_4489,
    );
}
