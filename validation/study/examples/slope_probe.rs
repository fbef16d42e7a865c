//! Development probe of the slope runs: timing and stability at several steps on a synthetic
//! heap. `cargo run --release -p dem-study --example slope_probe -- COUNT T_END SLOPE
//! scheme:dt:kr:pattern:seed ...` (scheme t|s, pattern none|net|25s|25d|50s, seed 0 = none).
use dem_scene::scene::Scheme;
use dem_scene::slope::*;
use dem_study::slope::synthetic;
use std::time::Instant;

fn main() {
    let t0 = Instant::now();
    let args: Vec<String> = std::env::args().collect();
    let count: usize = args[1].parse().unwrap();
    let t_end: f64 = args[2].parse().unwrap();
    let slope: f64 = args[3].parse().unwrap();
    let packing = synthetic::heap(count, slope, 3, 1.5).unwrap();
    eprintln!(
        "settled {} disks in {:.1} s, slope {:.2}",
        packing.particles.len(),
        t0.elapsed().as_secs_f64(),
        run::packing_slope(&packing)
    );
    for a in &args[4..] {
        let f: Vec<&str> = a.split(':').collect();
        let scheme = if f[0] == "t" {
            Scheme::Thesis
        } else {
            Scheme::SecondOrder
        };
        let dt: f64 = f[1].parse().unwrap();
        let kr: f64 = f[2].parse().unwrap();
        let pattern = *Pattern::ALL.iter().find(|p| p.name() == f[3]).unwrap();
        let seed: u64 = f[4].parse().unwrap();
        let spec = RunSpec {
            id: "probe".into(),
            set: "probe".into(),
            packing: "synthetic".into(),
            rule: SurfaceRule::Envelope,
            pattern,
            kr_over_kn: kr,
            breakable: kr < 1.0,
            resists_compression: false,
            h: 4.0,
            t_end,
            dt,
            scheme,
            perturbation: (seed > 0).then_some(Perturbation {
                seed,
                amplitude: 1e-9,
            }),
            sliding: Default::default(),
            readings: Default::default(),
            specimen: None,
        };
        let c = Instant::now();
        let r = run(&spec, &packing, Checkpointing::none()).unwrap();
        let e = r.energy;
        println!(
            "{a}: {:.2} s wall, dS_end {:.4} cm avg {:.4} cm, maxT {:.3} N, broken {}/{}, fail {:?}\n   drag {:.3e} grav {:.3e} reinf {:.3e} cspring {:.3e} dash {:.3e} glob {:.3e} fric {:.3e} dK {:.3e} dEc {:.3e} Er {:.3e} brk {:.3e} resid {:.2e}",
            c.elapsed().as_secs_f64(),
            100.0 * r.ds_end,
            100.0 * r.ds_time_avg,
            r.max_tension, r.broken, r.springs,
            r.failure,
            e.drag_work, e.gravity_work, e.reinforcement_work, e.contact_spring_work, e.dashpot, e.global, e.friction,
            e.kinetic_change, e.contact_stored_change, e.reinforcement_stored, e.broken_springs, e.residual()
        );
    }
}
