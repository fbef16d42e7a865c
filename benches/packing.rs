//! Cost of one time step on dense settled packings (issue 6): the settled 10^4-disk Table 4-1
//! packing of `bench-data/`, cropped to 350 disks and tiled side by side to 10^5 and
//! 10^6, stepped with NBS behind a 1 mm Verlet skin, Coulomb friction, no ledger, on one
//! thread and on two (bitwise-identical results). Throughput is in particles, so criterion's
//! "elem/s" is particle-steps per second. `cargo run --release -- bench` prints the split into
//! detection, forces and integration, memory and LAMMPS beside it.

use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use dem_bench::Base;

const SIZES: [usize; 4] = [350, 10_000, 100_000, 1_000_000];

fn packing(c: &mut Criterion) {
    let dir = dem_bench::shared_dir(Path::new(env!("CARGO_MANIFEST_DIR")));
    let base = Base::load(&dir).expect("the committed settled packing of bench-data/");
    let mut g = c.benchmark_group("dense packing step");
    for &n in &SIZES {
        g.throughput(Throughput::Elements(n as u64));
        g.warm_up_time(Duration::from_millis(500));
        if n >= 1_000_000 {
            g.sample_size(10);
            g.measurement_time(Duration::from_secs(4));
        } else {
            g.sample_size(20);
            g.measurement_time(Duration::from_secs(2));
        }
        for threads in [1, 2] {
            let (disks, width) = base.packing(n);
            let mut sim = dem_bench::simulation(dem_bench::setup(&disks, width), threads);
            drop(disks);
            sim.step().expect("stable");
            g.bench_with_input(
                BenchmarkId::new(format!("{threads} thread(s)"), n),
                &n,
                |b, _| b.iter(|| sim.step().expect("the settled packing stays stable")),
            );
        }
    }
    g.finish();
}

criterion_group!(benches, packing);
criterion_main!(benches);
