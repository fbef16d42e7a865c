//! The timing study of `dem bench` and `benches/packing.rs`: dense settled packings of Table 4-1
//! disks (the settled 10^4-disk packing of `bench-data/`, cropped for smaller n and tiled
//! side by side for larger n), the cost of one step split into contact detection, contact forces
//! and integration, peak memory per particle, the speed-up from threads, and the same packing run
//! by LAMMPS when `lmp` is installed.

pub mod lammps;
pub mod memory;
pub mod page;
pub mod small;
pub mod user_path;

use std::path::{Path, PathBuf};
use std::time::Instant;

use dem_kernel::{
    Coulomb, Material, Nbs, NoExternal, NoLedger, Particles, PhaseTimes, SchemeOptions, Setup,
    Simulation, Vec2,
};

use dem_scene::detection::{detector, Detector};
use dem_scene::packing::box_walls;
use dem_scene::run_loop::{self, Timed};
use lammps::{DataDisk, DataFile};

/// The composition timed: NBS behind a Verlet skin, the Coulomb law, no external forces, no
/// ledger (the composition of the packing study).
pub type BenchSim = Simulation<Detector, Coulomb, NoExternal, NoLedger>;

/// Time step of the timing runs, s (the Table 4-1 packings' step).
pub const DT: f64 = 1e-5;
/// Gap between tiled copies, m: one largest diameter, so disks pressed into the side walls of
/// neighbouring copies (overlaps up to a radius) do not overlap each other.
pub const TILE_GAP: f64 = 0.02;

/// Where the settled packing and the LAMMPS input live, relative to the workspace root:
/// `bench-data/`, committed (its README gives the recipe).
pub fn shared_dir(root: &Path) -> PathBuf {
    root.join("bench-data")
}

/// The settled packing and its width.
#[derive(Clone, Debug)]
pub struct Base {
    /// The settled disks.
    pub data: DataFile,
    /// Right wall x, m.
    pub width: f64,
}

impl Base {
    /// Reads `settled_10000.data` and `W_10000.txt` from `dir`.
    pub fn load(dir: &Path) -> Result<Self, String> {
        let data = DataFile::read(&dir.join("settled_10000.data")).map_err(|e| e.to_string())?;
        let w = dir.join("W_10000.txt");
        let width = std::fs::read_to_string(&w)
            .map_err(|e| format!("reading {}: {e}", w.display()))?
            .trim()
            .parse::<f64>()
            .map_err(|e| format!("{}: {e}", w.display()))?;
        Ok(Base { data, width })
    }

    /// A packing of exactly `n` disks: for `n` up to the base size the `n` disks nearest the
    /// left wall (smallest `x + r`, file order kept) with the right wall at the largest `x + r`
    /// among them, so no disk starts behind it; above it, `ceil(n / base)` copies side by side
    /// ([`lammps::tiled`]), truncated to `n` and the right wall moved to the last disk kept.
    pub fn packing(&self, n: usize) -> (Vec<DataDisk>, f64) {
        let base = self.data.len();
        let edge = |d: &DataDisk| d.x + 0.5 * d.diameter;
        let disks: Vec<DataDisk> = if n <= base {
            let mut order: Vec<usize> = (0..base).collect();
            order.sort_by(|&a, &b| edge(&self.data.disks[a]).total_cmp(&edge(&self.data.disks[b])));
            let mut keep = order[..n].to_vec();
            keep.sort_unstable();
            keep.iter().map(|&k| self.data.disks[k]).collect()
        } else {
            let copies = n.div_ceil(base);
            let (it, _) = lammps::tiled(&self.data, self.width, copies, TILE_GAP);
            it.take(n).collect()
        };
        let width = if n.is_multiple_of(base) {
            let copies = (n / base).max(1);
            copies as f64 * self.width + (copies - 1) as f64 * TILE_GAP
        } else {
            disks.iter().map(edge).fold(0.0, f64::max)
        };
        (disks, width)
    }
}

/// Table 4-1 material (sphere mass; density from the data file, 2560 kg/m^3).
pub fn material() -> Material {
    Material::table_4_1()
}

/// The setup of a packing in its box (floor and two side walls), gravity, [`DT`].
pub fn setup(disks: &[DataDisk], width: f64) -> Setup {
    let m = material();
    let mut particles = Particles::new();
    for d in disks {
        particles.push(
            Vec2::new(d.x, d.y),
            Vec2::new(d.vx, d.vy),
            d.wz,
            0.5 * d.diameter,
            d.density,
            m.mass_model,
        );
    }
    Setup {
        particles,
        walls: box_walls(width),
        material: m,
        gravity: Vec2::new(0.0, -9.81),
        dt: DT,
        options: SchemeOptions::default(),
    }
}

/// The timed simulation of a packing.
pub fn simulation(setup: Setup, threads: usize) -> BenchSim {
    let skin = detector(&setup.particles.radius);
    Simulation::builder(setup)
        .detector(skin)
        .law(Coulomb)
        .threads(threads)
        .build()
}

/// Median of a sample (sorts it).
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let k = v.len();
    if k == 0 {
        f64::NAN
    } else if k % 2 == 1 {
        v[k / 2]
    } else {
        0.5 * (v[k / 2 - 1] + v[k / 2])
    }
}

/// Runs `samples` batches of `batch` steps and returns the median seconds per step.
pub fn time_steps(sim: &mut BenchSim, batch: usize, samples: usize) -> f64 {
    let mut t: Vec<f64> = (0..samples)
        .map(|_| {
            let s = Instant::now();
            run_loop::steps(sim, batch as u64).expect("the settled packing stays stable");
            s.elapsed().as_secs_f64() / batch as f64
        })
        .collect();
    median(&mut t)
}

/// What one packing size measured.
#[derive(Clone, Debug, PartialEq)]
pub struct SizeResult {
    /// Disks.
    pub n: usize,
    /// Active disk-disk contacts per disk after the timed steps.
    pub contacts_per_particle: f64,
    /// Median total ns per particle-step, one thread.
    pub total: f64,
    /// Median ns per particle-step in contact detection, one thread.
    pub detection: f64,
    /// Median ns per particle-step in contact forces, one thread.
    pub forces: f64,
    /// Median ns per particle-step in integration, one thread.
    pub integration: f64,
    /// Thread count and median total ns per particle-step of the multi-thread run (`None`
    /// when not run).
    pub multi: Option<(usize, f64)>,
    /// Peak resident set size while building and running the one-thread simulation, bytes per
    /// particle (`None` without `/proc`).
    pub bytes_per_particle: Option<f64>,
    /// What the one-thread simulation's state held on the heap after its timed steps, by part.
    pub heap: dem_kernel::HeapBytes,
    /// Skin list builds / steps during the timed steps.
    pub rebuilds: (u64, u64),
    /// Median ns per particle of one plain NBS call on the same positions: what detection cost
    /// every step before the Verlet skin.
    pub nbs_call: f64,
}

/// Steps per timing sample for `n` disks: about 2e6 particle-steps (a few ms to 0.1 s).
pub fn batch_for(n: usize) -> usize {
    (2_000_000 / n.max(1)).max(1)
}

/// Times one thread count: median ns per particle-step overall and in each phase, over
/// `samples` batches of [`batch_for`] steps after `warm` untimed steps.
fn time_phases(sim: &mut BenchSim, warm: usize, samples: usize) -> [f64; 4] {
    let n = sim.particles().len() as f64;
    let batch = batch_for(sim.particles().len());
    run_loop::steps(sim, warm as u64).expect("the settled packing stays stable");
    let mut cols: [Vec<f64>; 4] = Default::default();
    for _ in 0..samples {
        let mut t = PhaseTimes::default();
        let mut timed = Timed {
            sim: &mut *sim,
            times: &mut t,
        };
        run_loop::steps(&mut timed, batch as u64).expect("the settled packing stays stable");
        let per = |d: std::time::Duration| d.as_secs_f64() * 1e9 / (batch as f64 * n);
        for (c, v) in cols.iter_mut().zip([
            per(t.total()),
            per(t.detection),
            per(t.forces),
            per(t.integration),
        ]) {
            c.push(v);
        }
    }
    cols.map(|mut c| median(&mut c))
}

/// Measures one packing size (one thread, and `threads` when above 1). Peak memory is measured
/// around the one-thread simulation only, from before its particles are built.
pub fn measure_size(base: &Base, n: usize, samples: usize, threads: usize) -> SizeResult {
    memory::reset_peak();
    // The disk list is dropped before the simulation is built: it is input, not state.
    let state = {
        let (disks, width) = base.packing(n);
        setup(&disks, width)
    };
    let mut sim = simulation(state, 1);
    let [total, detection, forces, integration] = time_phases(&mut sim, 3, samples);
    let bytes_per_particle = memory::peak_rss().map(|b| b as f64 / n as f64);
    let heap = sim.heap_bytes();
    let rebuilds = sim.detector().builds_and_calls();
    let contacts_per_particle = sim.pair_contacts().count() as f64 / n as f64;
    let nbs_call = {
        use dem_kernel::PairDetector;
        let (p, mut nbs, mut out) = (sim.particles(), Nbs::new(), Vec::new());
        let mut t: Vec<f64> = (0..samples.max(3))
            .map(|_| {
                let s = Instant::now();
                nbs.candidates(&p.pos, &p.radius, &mut out);
                s.elapsed().as_secs_f64() * 1e9 / n as f64
            })
            .collect();
        median(&mut t)
    };
    drop(sim);
    let multi = (threads > 1).then(|| {
        let (disks, width) = base.packing(n);
        let mut sim = simulation(setup(&disks, width), threads);
        (threads, time_phases(&mut sim, 3, samples)[0])
    });
    SizeResult {
        n,
        contacts_per_particle,
        total,
        detection,
        forces,
        integration,
        multi,
        bytes_per_particle,
        heap,
        rebuilds,
        nbs_call,
    }
}

/// One step of a small scene, ns (median over `samples` batches of 10^5 steps after 1000
/// settling steps).
pub fn time_small<D, T, E, L>(mut sim: Simulation<D, T, E, L>, samples: usize) -> f64
where
    D: dem_kernel::PairDetector,
    T: dem_kernel::TangentialLaw,
    E: dem_kernel::ExternalForces,
    L: dem_kernel::EnergyLedger,
{
    run_loop::steps(&mut sim, 1000).expect("the small scene stays stable");
    let batch = 100_000;
    let mut t: Vec<f64> = (0..samples)
        .map(|_| {
            let s = Instant::now();
            std::hint::black_box(run_loop::steps(&mut sim, batch)).expect("stable");
            s.elapsed().as_secs_f64() * 1e9 / batch as f64
        })
        .collect();
    median(&mut t)
}

/// The small scenes of `benches/timestep.rs` ([`small`]): name and median ns per step.
pub fn small_scenes(samples: usize) -> Vec<(&'static str, f64)> {
    use dem_kernel::external::ConstantForces;
    use dem_kernel::{AllPairs, Ledger};
    let minimal = Simulation::builder(small::disk_on_wall()).build();
    let full = Simulation::builder(small::disk_on_wall())
        .detector(AllPairs)
        .law(Coulomb)
        .external(ConstantForces(vec![Vec2::zeros()]))
        .ledger(Ledger::default())
        .build();
    let pair = Simulation::builder(small::stacked_pair())
        .detector(AllPairs)
        .build();
    vec![
        (
            "disk on a wall, minimal composition",
            time_small(minimal, samples),
        ),
        ("disk on a wall, everything on", time_small(full, samples)),
        (
            "two disks in contact, stacked on a wall",
            time_small(pair, samples),
        ),
    ]
}
