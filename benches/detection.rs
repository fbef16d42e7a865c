//! Cost of the Munjiza-NBS contact detection (thesis 4.2; Munjiza & Andrews 1998, IJNME
//! 43:131-149) per call and per particle, for dense random packings of n = 10^3 .. 10^6 disks
//! with radii U(5, 10) mm on a jittered hexagonal lattice (spacing 15 mm, the mean diameter,
//! so neighbours overlap as in a packing). NBS should cost O(n): ns/particle flat in n.

use std::time::Instant;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use dem_kernel::{Nbs, PairDetector, Vec2};

/// SplitMix64.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// n disks, radii U(5, 10) mm, on a square patch of a hexagonal lattice (spacing 15 mm),
/// each centre jittered by up to 2 mm; ids in lattice (row-major) order.
fn packing(n: usize) -> (Vec<Vec2>, Vec<f64>) {
    let mut rng = Rng(n as u64);
    let a = 0.015;
    let h = a * 3f64.sqrt() / 2.0;
    let per_row = ((n as f64 * h / a).sqrt().ceil() as usize).max(1);
    let mut pos = Vec::with_capacity(n);
    let mut radius = Vec::with_capacity(n);
    for k in 0..n {
        let (row, col) = (k / per_row, k % per_row);
        let shift = if row % 2 == 1 { 0.5 * a } else { 0.0 };
        pos.push(Vec2::new(
            col as f64 * a + shift + rng.range(-0.002, 0.002),
            row as f64 * h + rng.range(-0.002, 0.002),
        ));
        radius.push(rng.range(0.005, 0.010));
    }
    (pos, radius)
}

const SIZES: [usize; 4] = [1_000, 10_000, 100_000, 1_000_000];

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("nbs detection");
    for &n in &SIZES {
        let (pos, radius) = packing(n);
        let mut nbs = Nbs::new();
        let mut out = Vec::new();
        nbs.candidates(&pos, &radius, &mut out);
        if n >= 1_000_000 {
            g.sample_size(10);
            g.warm_up_time(std::time::Duration::from_millis(500));
            g.measurement_time(std::time::Duration::from_secs(3));
        } else {
            g.sample_size(20);
            g.warm_up_time(std::time::Duration::from_millis(500));
            g.measurement_time(std::time::Duration::from_secs(2));
        }
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("per call", n), &n, |b, _| {
            b.iter(|| {
                nbs.candidates(black_box(&pos), black_box(&radius), &mut out);
                black_box(out.len())
            })
        });
    }
    g.finish();

    // Summary: median of repeated calls, as ns per particle.
    eprintln!("\nNBS detection, median per call (dense U(5,10) mm packing):");
    for &n in &SIZES {
        let (pos, radius) = packing(n);
        let mut nbs = Nbs::new();
        let mut out = Vec::new();
        nbs.candidates(&pos, &radius, &mut out);
        let reps = (20_000_000 / n).clamp(11, 2001);
        let mut t: Vec<f64> = (0..reps)
            .map(|_| {
                let s = Instant::now();
                nbs.candidates(black_box(&pos), black_box(&radius), &mut out);
                s.elapsed().as_secs_f64()
            })
            .collect();
        t.sort_by(f64::total_cmp);
        let med = t[t.len() / 2];
        let g = nbs.grid();
        eprintln!(
            "  n = {n:>8}: {:>10.3} ms/call  {:>6.1} ns/particle  ({} contacts, {:.2}/particle; grid {} x {})",
            med * 1e3,
            med * 1e9 / n as f64,
            out.len(),
            out.len() as f64 / n as f64,
            g.rows,
            g.cols
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
