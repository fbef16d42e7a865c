//! The user's path: the bench packing written as a packing file (a scene with its contact
//! history, what `dem slopes --packings-only` and `--scene` write) and run by `dem run`, timed
//! as a user gets it: `summary.json`'s `wall_clock_s` over particle-steps (reading and
//! validating the file, the scene's stability prediction, set-up, the steps with the energy
//! ledger and guard, the output), and the whole process (its start and exit too).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use dem_scene::packing::file::{to_toml_with, SceneExtras};
use dem_scene::packing::PackingState;

use super::{setup, simulation, Base};

/// `dem run` of the bench packing: the medians of a few runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UserPath {
    /// Steps of the run (`t_end / dt`).
    pub steps: u64,
    /// Threads given to `dem run --threads`.
    pub threads: usize,
    /// Runs the medians are taken over.
    pub rounds: usize,
    /// `summary.json`'s `wall_clock_s` per particle-step, ns (median over the rounds).
    pub run_ns: f64,
    /// The process's wall time per particle-step, ns (reading the file included; median).
    pub process_ns: f64,
    /// `summary.json`'s `peak_rss_bytes` per particle (median; `None` where not reported).
    pub peak_bytes: Option<f64>,
}

/// The packing of `n` disks as a packing file of a run of `steps` steps with one output at
/// the end: the bench's state at t = 0 with the contacts started from its overlaps.
pub fn scene_text(base: &Base, n: usize, steps: u64) -> String {
    let (disks, width) = base.packing(n);
    let s = setup(&disks, width);
    let (gravity, dt) = (s.gravity, s.dt);
    let sim = simulation(s, 1);
    let state = PackingState::capture(&sim, gravity);
    let t_end = dem_kernel::StepClock::at(steps, dt).t;
    let extras = SceneExtras {
        t_end,
        output_every: t_end,
        scheme: None,
        options: None,
        sliding: None,
        tail: "",
    };
    to_toml_with(
        &state,
        &format!("dem bench: the bench packing of {n} disks, {steps} steps"),
        &extras,
    )
}

/// Writes the scene of `n` disks into `scratch` once and runs `exe run` on it `rounds` times
/// for each of `threads`, alternated (one round runs every thread count in turn, so a ratio
/// between them is taken under the same load); returns, per thread count, the medians over
/// the rounds. The files are removed afterwards.
pub fn measure(
    exe: &Path,
    base: &Base,
    n: usize,
    steps: u64,
    threads: &[usize],
    rounds: usize,
    scratch: &Path,
) -> Result<Vec<UserPath>, String> {
    let scene = scratch.join(format!("bench_{n}.toml"));
    std::fs::write(&scene, scene_text(base, n, steps)).map_err(|e| e.to_string())?;
    let mut runs: Vec<Vec<Run>> = threads.iter().map(|_| Vec::new()).collect();
    for _ in 0..rounds.max(1) {
        for (&t, runs) in threads.iter().zip(&mut runs) {
            runs.push(run_once(exe, &scene, n, t, scratch)?);
        }
    }
    let _ = std::fs::remove_file(&scene);
    Ok(threads
        .iter()
        .zip(runs)
        .map(|(&threads, runs)| {
            let mut run: Vec<f64> = runs.iter().map(|r| r.run_ns).collect();
            let mut process: Vec<f64> = runs.iter().map(|r| r.process_ns).collect();
            let mut peak: Vec<f64> = runs.iter().filter_map(|r| r.peak_bytes).collect();
            UserPath {
                steps,
                threads,
                rounds: runs.len(),
                run_ns: super::median(&mut run),
                process_ns: super::median(&mut process),
                peak_bytes: (peak.len() == runs.len()).then(|| super::median(&mut peak)),
            }
        })
        .collect())
}

/// What one run gave, per particle-step (ns) or per particle (bytes).
struct Run {
    run_ns: f64,
    process_ns: f64,
    peak_bytes: Option<f64>,
}

/// One `exe run` of `scene` (`n` disks) on `threads`: `summary.json`'s `wall_clock_s` and the
/// process's wall time, and its `peak_rss_bytes`.
fn run_once(
    exe: &Path,
    scene: &Path,
    n: usize,
    threads: usize,
    scratch: &Path,
) -> Result<Run, String> {
    let out = scratch.join(format!("bench_{n}_out"));
    let clock = Instant::now();
    let run = Command::new(exe)
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(&out)
        .args(["--threads", &threads.to_string(), "--force"])
        .output()
        .map_err(|e| format!("starting {}: {e}", exe.display()))?;
    let process_s = clock.elapsed().as_secs_f64();
    if !run.status.success() {
        return Err(format!(
            "dem run exited with {}: {}",
            run.status,
            String::from_utf8_lossy(&run.stderr).trim()
        ));
    }
    let summary = std::fs::read_to_string(out.join("summary.json")).map_err(|e| e.to_string())?;
    let _ = std::fs::remove_dir_all(&out);
    let json: serde_json::Value = serde_json::from_str(&summary).map_err(|e| e.to_string())?;
    let field = |k: &str| {
        json.get(k)
            .and_then(serde_json::Value::as_f64)
            .ok_or_else(|| format!("summary.json has no number `{k}`"))
    };
    let taken = field("steps_taken")?;
    let per = |s: f64| s * 1e9 / (taken * n as f64);
    Ok(Run {
        run_ns: per(field("wall_clock_s")?),
        process_ns: per(process_s),
        peak_bytes: field("peak_rss_bytes").ok().map(|b| b / n as f64),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_scene::scene::Scene;

    /// The written packing is a valid scene of the bench's disks, box and step, whose run
    /// length and single output are the steps asked for.
    #[test]
    fn the_scene_is_the_bench_packing() {
        let base = Base::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench-data"))
            .expect("the committed bench data");
        let scene = Scene::from_toml_str(&scene_text(&base, 200, 30)).expect("a valid scene");
        let (disks, width) = base.packing(200);
        let expected = setup(&disks, width);
        assert_eq!(scene.setup().particles.pos, expected.particles.pos);
        assert_eq!(scene.setup().particles.radius, expected.particles.radius);
        assert_eq!(scene.setup().walls, expected.walls);
        assert_eq!(scene.dt(), expected.dt);
        assert_eq!(scene.steps(), 30);
        assert!(scene.saved_history().is_some_and(|h| !h.is_empty()));
    }
}
