//! Cost of one time step for the small scenes of `dem bench` ([`dem_bench::small`]),
//! and what the compile-time composition saves: the same disk on a wall stepped with the
//! minimal composition (no pairs, frictionless, no external forces, no ledger) and with
//! everything switched on.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dem_bench::small;
use dem_kernel::external::ConstantForces;
use dem_kernel::{
    AllPairs, Coulomb, EnergyLedger, ExternalForces, Ledger, PairDetector, Simulation,
    TangentialLaw,
};

fn settle<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger>(
    sim: &mut Simulation<D, T, E, L>,
) {
    for _ in 0..1000 {
        sim.step().unwrap();
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("one step");

    let mut minimal = Simulation::builder(small::disk_on_wall()).build();
    settle(&mut minimal);
    g.bench_function("disk on wall, minimal composition", |b| {
        b.iter(|| black_box(minimal.step()).unwrap())
    });

    let mut full = Simulation::builder(small::disk_on_wall())
        .detector(AllPairs)
        .law(Coulomb)
        .external(ConstantForces(vec![Default::default()]))
        .ledger(Ledger::default())
        .build();
    settle(&mut full);
    g.bench_function("disk on wall, everything on", |b| {
        b.iter(|| black_box(full.step()).unwrap())
    });

    // Two disks in lasting contact: the disk with a second one resting on it.
    let mut pair = Simulation::builder(small::stacked_pair())
        .detector(AllPairs)
        .build();
    settle(&mut pair);
    g.bench_function("two disks in contact (stacked on a wall)", |b| {
        b.iter(|| black_box(pair.step()).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
