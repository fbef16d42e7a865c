//! Where `dem run` switches from testing every pair to NBS behind the Verlet skin
//! (`dem_scene::detection::ALL_PAIRS_BELOW`): the cost of a step of `dem run`'s own
//! composition (`run_with`, energy ledger and guard included, no output) on the falling heap of
//! `dem_scene::heap` with n = 4 .. 128 disks, all pairs against the skinned NBS.
//!
//! The figures measured (2026-12-17) are in the doc comment of that constant.

use std::convert::Infallible;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use dem_scene::detection::Detection;
use dem_scene::heap::heap_scene;
use dem_scene::run::{run_with, RunOptions};
use dem_scene::scene::Scene;

const SIZES: [usize; 8] = [2, 3, 4, 8, 16, 32, 64, 128];
const STEPS: u64 = 500;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("dem run detection");
    g.sample_size(20);
    g.warm_up_time(std::time::Duration::from_millis(300));
    g.measurement_time(std::time::Duration::from_secs(1));
    let dt = 2e-5;
    for &n in &SIZES {
        let scene = Scene::from_toml_str(&heap_scene(n, dt, dt * STEPS as f64, 1.0)).unwrap();
        g.throughput(Throughput::Elements(STEPS));
        for detection in [Detection::AllPairs, Detection::NbsSkin] {
            let options = RunOptions {
                detection: Some(detection),
                ..RunOptions::default()
            };
            g.bench_with_input(BenchmarkId::new(detection.name(), n), &n, |b, _| {
                b.iter(|| run_with(&scene, options, |_| Ok::<_, Infallible>(())).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
