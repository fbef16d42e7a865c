//! `dem run SCENE.toml --out DIR [--threads N] [--vtk]`: runs one scene and writes
//! `DIR/trajectory.csv` and `DIR/summary.json` (docs/command-line.md), with
//! `--vtk` also a ParaView series in `DIR/vtk/`. A `[settle]` scene that comes to rest also
//! writes its state then as the packing file `DIR/packing.toml` (`dem run` resumes it).
//!
//! Bad input (status 2) is detected before anything is written. A run that goes unstable
//! (status 3) leaves `summary.json` with `stable = false` and its `failure`, and the rows before
//! the failure as `trajectory.partial.csv`, but no `trajectory.csv`. On a terminal a progress
//! bar runs on stderr; a closing line on stdout says where the output went and how fast.

mod plot;
mod summary;
mod trajectory;
mod vtk;

use std::fs;
use std::io;
use std::path::PathBuf;
use std::time::Instant;

use dem_scene::limits::predict_scene;
use dem_scene::packing::file::{to_toml_with, SceneExtras};
use dem_scene::run::{output_time, run_taking_state, Frame, RunOptions};
use indicatif::{ProgressBar, ProgressStyle};

use super::error::CliError;
use super::scene_file;
use super::staged_dir::StagedDir;
use plot::RunPlots;
use summary::Summary;
use trajectory::TrajectoryWriter;
use vtk::VtkSeries;

/// Arguments of `dem run`.
#[derive(clap::Args)]
#[command(
    after_help = "Exit status: 0 success; 1 I/O or internal error; 2 bad input \
                        (nothing written); 3 the run went unstable (summary.json with \
                        stable = false, trajectory.partial.csv, no trajectory.csv)."
)]
pub struct Args {
    /// The scene file (TOML; see README.md, "Scene files").
    scene: PathBuf,
    /// The output directory. An existing one is replaced only when dem wrote it (it holds
    /// the `.dem-output` marker) or it is empty; any other is refused (exit 2) unless --force.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Replace --out even when it is not a directory dem wrote.
    #[arg(long)]
    force: bool,
    /// Threads of the contact force pass; results are bitwise the same for any value.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=super::MAX_THREADS))]
    threads: Option<u32>,
    /// Also write a ParaView series: DIR/vtk/run.pvd and one .vtp file per output time.
    #[arg(long)]
    vtk: bool,
    /// Also draw DIR/last_frame.svg (the last output time) and DIR/kinetic_energy.svg.
    #[arg(long)]
    plot: bool,
}

/// Where the frames of a run go.
struct Sinks {
    csv: TrajectoryWriter,
    vtk: Option<VtkSeries>,
    plots: Option<RunPlots>,
}

impl Sinks {
    fn frame(&mut self, f: &Frame) -> io::Result<()> {
        self.csv.frame(f)?;
        if let Some(v) = &mut self.vtk {
            v.frame(f)?;
        }
        if let Some(p) = &mut self.plots {
            p.frame(f);
        }
        Ok(())
    }
}

/// A progress bar on stderr (hidden when stderr is not a terminal): steps, simulated time, ETA.
fn progress_bar(steps: u64) -> ProgressBar {
    let bar = ProgressBar::new(steps);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:20} {pos}/{len} steps, t = {msg} s, {elapsed}, ETA {eta}",
        )
        .expect("a valid template"),
    );
    bar.set_message("0");
    bar
}

/// Runs the subcommand.
pub fn main(args: Args) -> Result<(), CliError> {
    let Args {
        scene,
        out,
        threads,
        vtk,
        plot,
        force,
    } = args;
    // summary.json's wall_clock_s: what the user waits for, reading the scene included.
    let clock = Instant::now();
    let path = scene;
    let mut scene = scene_file::load(&path)?;
    // At t = 0, once: the warnings of `dem check`, repeated before the run (and kept in
    // summary.json), the energy guard's scale and the time step suggested after a failure.
    let prediction = predict_scene(&scene);
    if let Some(why) = prediction.unresolvable() {
        return Err(CliError::bad_input(format!("{}: {why}", path.display())));
    }
    for w in prediction.warnings(scene.dt()) {
        eprintln!("dem: warning: {}: {w}", path.display());
    }
    let staged = StagedDir::create_with(&out, force, &[&path])?;
    let csv = staged.path().join("trajectory.csv");
    let vtk_dir = staged.path().join("vtk");
    let mut sinks = Sinks {
        csv: TrajectoryWriter::create(&csv).map_err(|e| CliError::io("creating", &csv, e))?,
        vtk: if vtk {
            let setup = scene.setup();
            Some(
                VtkSeries::create(&vtk_dir, &setup.particles.radius, &setup.walls)
                    .map_err(|e| CliError::io("creating", &vtk_dir, e))?,
            )
        } else {
            None
        },
        plots: plot.then(|| RunPlots::new(&scene.setup().particles)),
    };
    let dt = scene.dt();
    let bar = progress_bar(scene.steps() + 1);
    let show = |steps: u64| {
        // The message first: set_position redraws the line once, with both.
        bar.set_message(format!("{:.4}", steps as f64 * dt));
        bar.set_position(steps);
    };
    let options = RunOptions {
        threads: threads.map_or(1, |t| t as usize),
        progress: Some(&show),
        detection: None,
    };
    // From here on the scene's particles are those at the run's end (radii and masses as
    // they were): what needs the state at t = 0 reads the prediction.
    let outcome = run_taking_state(&mut scene, &prediction, options, |frame| sinks.frame(frame))
        .map_err(|e| CliError::io("writing to", staged.path(), e))?;
    bar.finish_and_clear();
    sinks
        .csv
        .finish()
        .map_err(|e| CliError::io("writing", &csv, e))?;
    if let Some(v) = sinks.vtk {
        v.finish()
            .map_err(|e| CliError::io("writing", &vtk_dir, e))?;
    }
    if let Some(p) = &sinks.plots {
        let setup = scene.setup();
        let (frame, energy) = p.render(&setup.particles.radius, &setup.walls);
        for (name, text) in [("last_frame.svg", frame), ("kinetic_energy.svg", energy)] {
            let file = staged.path().join(name);
            fs::write(&file, text).map_err(|e| CliError::io("writing", &file, e))?;
        }
    }
    if !outcome.stable() {
        let partial = staged.path().join("trajectory.partial.csv");
        fs::rename(&csv, &partial).map_err(|e| CliError::io("renaming", &csv, e))?;
    }
    if let Some((k, state)) = outcome.settling.as_ref().and_then(|s| s.settled.as_ref()) {
        let packing = staged.path().join("packing.toml");
        let comment = format!(
            "Settled by `dem run {}` at t = {} s ([settle] criterion).",
            path.display(),
            output_time(*k, dt)
        );
        // The file resumes under the scheme it settled with (the packing default, the
        // thesis's, writes no key).
        let extras = SceneExtras {
            options: Some(scene.options()),
            ..SceneExtras::packing(state.dt)
        };
        fs::write(&packing, to_toml_with(state, &comment, &extras))
            .map_err(|e| CliError::io("writing", &packing, e))?;
    }
    let summary_path = staged.path().join("summary.json");
    let wall_clock_s = clock.elapsed().as_secs_f64();
    let summary = Summary::new(&scene, &prediction, &outcome, wall_clock_s);
    fs::write(&summary_path, summary.to_json())
        .map_err(|e| CliError::io("writing", &summary_path, e))?;
    staged.commit()?;
    let particle_steps = outcome.steps_taken as f64 * scene.setup().particles.len() as f64;
    println!(
        "dem run: {}: {} steps of {} particles in {:.3} s wall ({:.3e} particle-steps/s){}",
        out.display(),
        outcome.steps_taken,
        scene.setup().particles.len(),
        wall_clock_s,
        particle_steps / wall_clock_s.max(1e-9),
        if outcome.stable() { "" } else { ", unstable" }
    );
    match outcome.failure {
        None => Ok(()),
        Some(failure) => {
            let advice = dem_scene::limits::advice(&scene, &prediction, &failure);
            let what_to_do = match (advice.suggested_dt, advice.cause) {
                (Some(dt), _) => format!("suggested dt = {dt} s"),
                (None, Some(cause)) => cause,
                (None, None) => "no suggestion".to_string(),
            };
            Err(CliError::unstable(format!(
                "{failure}; summary in {} ({what_to_do})",
                out.display()
            )))
        }
    }
}
