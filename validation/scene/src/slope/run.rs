//! One run of the slope study: a packing, a surface rule, a reinforcing pattern and a drag,
//! stepped to `t_end`, measuring the average surface displacement of thesis 5.2.1,
//!
//! `DeltaS^T = DeltaS^{T - dT} + (1/n) sum_{i in S^T} sqrt(dx(i)^2 + dy(i)^2)`,
//!
//! where `S^T` is the surface set of the step (the set the drag acted on), `n = |S^T|`, and
//! `dx, dy` the displacement of particle i during the step (`dT V^{T + dT/2}`, exactly what
//! the integrator adds to its position). DeltaS is a cumulative path length, not a distance
//! from the start.
//!
//! Composition: NBS detection, the tangential law the spec's `sliding` names (default
//! [`DissipativeCoulomb`]), [`SlopeForces`], the kernel's [`Ledger`] (resumed from
//! a checkpoint's running sums with [`Ledger::resume`]).
//! A run starts in one of two ways ([`Start`]): from a packing, whose contact history is
//! loaded (`load_history`), so the first step continues the settled packing and the velocity
//! step is `h = dT` throughout (the study's runs, and a `[slope]` packing file); or fresh, from
//! a plain scene's t = 0, whose contacts start from their overlaps and whose first velocity
//! step follows the scheme's start rule, exactly as `dem run` starts any plain scene.

use crate::detection::{detector, Detector};
use std::ops::ControlFlow;
use std::path::Path;
use std::time::Instant;

use crate::scene::SlidingSplit;
use dem_kernel::{Coulomb, DissipativeCoulomb, Failure, Ledger, Setup, Simulation, TangentialLaw};

use super::checkpoint::{Checkpoint, Tally};
use super::drag::{Drag, RAMP};
use super::forces::SlopeForces;
use super::pattern::Pattern;
use super::spec::{EnergyBook, RunResult, RunSpec};
use super::springs::{SpringLaw, Springs, BREAK_SPEED};
use super::surface::{box_width, SurfaceRule};
use crate::packing::measure::{regression, surface_particles};
use crate::packing::PackingState;
use crate::run_loop::advance;

/// The simulation type of a slope run.
pub type SlopeSim<T = DissipativeCoulomb> = Simulation<Detector, T, SlopeForces, Ledger>;

/// Interval of the recorded Delta-S samples, s.
pub const SAMPLE_EVERY: f64 = 0.01;

/// How a run saves checkpoints.
#[derive(Clone, Copy, Debug)]
pub struct Checkpointing<'a> {
    /// Checkpoint file (read at start if present and valid for the run, rewritten every
    /// `every`; one that is not is reported on stderr and the run starts from t = 0).
    pub path: Option<&'a Path>,
    /// Interval between checkpoints, s of simulated time.
    pub every: f64,
    /// Stop (as if killed) after this many steps: for tests of the resume.
    pub stop_after: Option<u64>,
}

impl Checkpointing<'_> {
    /// No checkpoints.
    pub fn none() -> Self {
        Checkpointing {
            path: None,
            every: f64::INFINITY,
            stop_after: None,
        }
    }
}

/// How a run's initial state is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// A saved state (a packing): half-step velocities `V^{-dT/2}`, the contact history
    /// loaded.
    Resume,
    /// A plain scene's t = 0: velocities `v(0)`, contacts started from their overlaps
    /// (`F_n = -K_n overlap`, `F_t = 0`), the first velocity step by the scheme's start rule.
    /// Not checkpointed.
    Fresh,
}

/// Why a run returned without a result.
#[derive(Debug)]
pub enum RunError {
    /// Stopped by [`Checkpointing::stop_after`].
    Stopped(u64),
    /// Bad input or I/O.
    Other(String),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Stopped(k) => write!(f, "stopped after {k} steps"),
            RunError::Other(s) => f.write_str(s),
        }
    }
}

/// Slope of a packing by thesis 4.1 (regression of the linear-rule surface centres), degrees.
pub fn packing_slope(state: &PackingState) -> f64 {
    let width = box_width(&state.walls).unwrap_or(0.52);
    surface_particles(&state.particles.pos, width)
        .and_then(|s| {
            let pts: Vec<_> = s.iter().map(|&i| state.particles.pos[i]).collect();
            regression(&pts)
        })
        .map_or(f64::NAN, |l| l.angle_deg())
}

/// The initial state of a run: the packing, perturbed if the spec says so.
fn initial(spec: &RunSpec, packing: &PackingState) -> PackingState {
    let mut s = packing.clone();
    if let Some(p) = spec.perturbation {
        p.displace(&mut s.particles.pos);
    }
    s
}

/// The surface set at t = 0 and the springs of a run.
pub fn reinforcement(spec: &RunSpec, state: &PackingState) -> (Vec<usize>, Springs) {
    let p = &state.particles;
    let width = box_width(&state.walls).unwrap_or(0.52);
    let surface = spec.rule.select(&p.pos, &p.radius, width);
    let springs = if spec.pattern == Pattern::None {
        Springs::none()
    } else {
        let law = SpringLaw {
            k: spec.kr_over_kn * state.material.kn,
            breakable: spec.breakable,
            break_speed: spec.readings.break_speed.unwrap_or(BREAK_SPEED),
            resists_compression: spec.resists_compression,
        };
        Springs::new(
            law,
            &spec
                .pattern
                .pairs_reaching(&surface, &p.pos, &p.radius, &spec.readings.reach()),
            &p.pos,
        )
    };
    (surface, springs)
}

/// Builds the simulation at t = 0 (or from a checkpoint).
fn build<T: TangentialLaw>(
    spec: &RunSpec,
    (state, start): (&PackingState, Start),
    ck: Option<&Checkpoint>,
    threads: usize,
) -> (SlopeSim<T>, Tally, u64) {
    let width = box_width(&state.walls).unwrap_or(0.52);
    let (surface, mut springs) = reinforcement(spec, state);
    let mut particles = state.particles.clone();
    let mut contacts = state.contacts.clone();
    let mut surface = surface;
    let mut tally = Tally::default();
    let mut ledger = Ledger::default();
    let mut steps = 0;
    let mut solver = None;
    if let Some(c) = ck {
        let r = c.restore();
        solver = Some(r.solver);
        particles.pos = r.pos;
        particles.vel = r.vel;
        particles.theta = r.theta;
        particles.omega = r.omega;
        contacts = r.contacts;
        surface = r.surface;
        springs.list = r.springs;
        springs.broken_energy = r.broken_energy;
        tally = r.tally;
        ledger = Ledger::resume(r.ledger);
        steps = r.steps;
    }
    let forces = SlopeForces::new(
        spec.rule,
        width,
        spec.dt,
        Drag {
            h: spec.h,
            ramp: spec.readings.drag_ramp.unwrap_or(RAMP),
        },
        springs,
        surface,
    );
    let setup = Setup {
        particles,
        walls: state.walls.clone(),
        material: spec.readings.material(state.material),
        gravity: state.gravity,
        dt: spec.dt,
        options: spec.scheme.options(),
    };
    let skin = detector(&setup.particles.radius);
    let mut sim = Simulation::builder(setup)
        .detector(skin)
        .law(T::default())
        .external(forces)
        .ledger(ledger)
        .threads(threads)
        .build();
    if ck.is_some() || start == Start::Resume {
        sim.load_history(steps, &contacts);
    }
    if let Some(solver) = solver {
        sim.load_solver_history(solver);
    }
    if ck.is_none() {
        tally.contact_energy_initial = sim.stored_spring_energy();
        tally
            .series
            .push([0.0, 0.0, sim.external().surface.len() as f64]);
    }
    (sim, tally, steps)
}

/// Writes `c` to `path` (through a temporary file) as its checksum line,
/// `checksum <16 hex digits>` ([`super::spec::digest`] of the JSON after it), then its JSON.
fn save(path: &Path, c: &Checkpoint) -> Result<(), RunError> {
    let json = serde_json::to_string(c).map_err(|e| RunError::Other(e.to_string()))?;
    let text = format!(
        "checksum {:016x}\n{json}",
        super::spec::digest(&[json.as_bytes()])
    );
    let tmp = path.with_extension("tmp");
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).map_err(|e| RunError::Other(format!("{}: {e}", d.display())))?;
    }
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| RunError::Other(format!("{}: {e}", path.display())))
}

/// The checkpoint at `path` if there is one and it continues this very run (`key`) on
/// `state`: a file whose checksum does not match its JSON (edited or damaged), that does not
/// parse, belongs to another run or fails [`Checkpoint::check`] is reported on stderr and
/// ignored, so the run starts over.
fn load(path: &Path, spec: &RunSpec, key: u64, state: &PackingState) -> Option<Checkpoint> {
    let text = std::fs::read_to_string(path).ok()?;
    let checked = checksummed(&text)
        .and_then(|json| serde_json::from_str::<Checkpoint>(json).map_err(|e| e.to_string()))
        .and_then(|c| {
            if c.key != key {
                return Err("saved by another spec or packing".into());
            }
            let springs = reinforcement(spec, state).1.list.len();
            let (particles, walls) = (state.particles.len(), state.walls.len());
            c.check(particles, walls, springs, spec.steps())?;
            Ok(c)
        });
    checked
        .map_err(|e| {
            eprintln!(
                "slope run {}: checkpoint {} not used ({e}); running from t = 0",
                spec.id,
                path.display()
            )
        })
        .ok()
}

/// The JSON of a checkpoint file whose checksum line ([`save`]) matches it.
fn checksummed(text: &str) -> Result<&str, String> {
    let (line, json) = text.split_once('\n').unwrap_or((text, ""));
    let written = line
        .strip_prefix("checksum ")
        .and_then(|h| u64::from_str_radix(h, 16).ok())
        .ok_or("no checksum line (written by an older build?)")?;
    if written != super::spec::digest(&[json.as_bytes()]) {
        return Err("its checksum does not match its contents: edited or damaged".into());
    }
    Ok(json)
}

/// What watches a run step by step (`dem run`'s frames of a `[slope]` scene). Nothing it does
/// changes the run's figures.
pub trait StepObserver {
    /// Called with the simulation before the first step and after every step.
    fn observe<T: TangentialLaw>(&mut self, sim: &SlopeSim<T>);
    /// Called when a step fails (the run stops there).
    fn failed(&mut self, failure: &Failure);
    /// Steps to take past `t_end` after the figures are measured (for a time-synchronous
    /// last frame); observed, not measured.
    fn extra_steps(&self) -> u64;
}

/// The observer of the study's own runs: none.
struct Unobserved;

impl StepObserver for Unobserved {
    fn observe<T: TangentialLaw>(&mut self, _: &SlopeSim<T>) {}
    fn failed(&mut self, _: &Failure) {}
    fn extra_steps(&self) -> u64 {
        0
    }
}

/// Runs (or resumes from its checkpoint) one run of the study on its packing, with the
/// tangential law its `sliding` names.
pub fn run(
    spec: &RunSpec,
    packing: &PackingState,
    ck: Checkpointing,
) -> Result<RunResult, RunError> {
    run_observed(spec, (packing, Start::Resume), ck, 1, &mut Unobserved)
}

/// [`run`] from either [`Start`], with the contact pass on `threads` threads (results bitwise
/// the same for any count, [`dem_kernel::Builder::threads`]) and an observer of every step.
/// A [`Start::Fresh`] run takes no checkpoints (its key names a packing, not a scene).
pub fn run_observed<O: StepObserver>(
    spec: &RunSpec,
    initial: (&PackingState, Start),
    ck: Checkpointing,
    threads: usize,
    observer: &mut O,
) -> Result<RunResult, RunError> {
    if initial.1 == Start::Fresh && ck.path.is_some() {
        return Err(RunError::Other(format!(
            "slope run {}: a fresh run is not checkpointed",
            spec.id
        )));
    }
    match spec.sliding {
        SlidingSplit::Spring => run_with::<Coulomb, O>(spec, initial, ck, threads, observer),
        SlidingSplit::Dissipative => {
            run_with::<DissipativeCoulomb, O>(spec, initial, ck, threads, observer)
        }
    }
}

fn run_with<T: TangentialLaw, O: StepObserver>(
    spec: &RunSpec,
    (packing, how): (&PackingState, Start),
    ck: Checkpointing,
    threads: usize,
    observer: &mut O,
) -> Result<RunResult, RunError> {
    let clock = Instant::now();
    let state = initial(spec, packing);
    let key = spec.key(packing);
    let saved = ck.path.and_then(|p| load(p, spec, key, &state));
    let (mut sim, mut tally, start) = build::<T>(spec, (&state, how), saved.as_ref(), threads);
    let n_steps = spec.steps();
    let dt = spec.dt;
    let sample = dem_kernel::interval_steps(SAMPLE_EVERY, dt);
    let ck_every = if ck.every.is_finite() {
        dem_kernel::interval_steps(ck.every, dt)
    } else {
        u64::MAX
    };
    let mut failure = None;
    observer.observe(&sim);
    // Each step measured (drag work, Delta-S and its samples), checkpointed, then observed;
    // `Break` with the error that ends the run without a result.
    let mut k = start;
    let ended = advance(&mut sim, n_steps.saturating_sub(start), |sim| {
        k += 1;
        let forces = sim.external();
        let p = sim.particles();
        tally.drag_work += forces.drag_work(p, dt);
        let n = forces.surface.len();
        let ds_prev = tally.ds;
        if spec.readings.all_particles {
            let path: f64 = p.vel.iter().map(|v| v.norm() * dt).sum();
            tally.ds += path / p.len() as f64;
        } else if n > 0 {
            let path: f64 = forces.surface.iter().map(|&i| p.vel[i].norm() * dt).sum();
            tally.ds += path / n as f64;
        }
        tally.ds_integral += 0.5 * (ds_prev + tally.ds) * dt;
        if k.is_multiple_of(sample) {
            tally
                .series
                .push([dem_kernel::StepClock::at(k, dt).t, tally.ds, n as f64]);
        }
        if k.is_multiple_of(ck_every) && k < n_steps {
            if let Some(path) = ck.path {
                let c = Checkpoint::capture(
                    key,
                    k,
                    p,
                    (sim.pair_contacts(), sim.wall_contact_list()),
                    sim.solver_history(),
                    &forces.surface,
                    &forces.springs,
                    &tally,
                    sim.ledger(),
                );
                if let Err(e) = save(path, &c) {
                    return ControlFlow::Break(e);
                }
            }
        }
        if ck.stop_after == Some(k) {
            return ControlFlow::Break(RunError::Stopped(k));
        }
        observer.observe(sim);
        ControlFlow::Continue(())
    });
    match ended {
        Err(f) => {
            observer.failed(&f);
            failure = Some(format!(
                "{} at t = {} s (particle {}, {})",
                f.reason,
                f.time_text(),
                f.particle,
                f.quantity
            ));
        }
        Ok(Some(stop)) => return Err(stop),
        Ok(None) => {}
    }
    let result = RunResult {
        key,
        ..finish(spec, &state, &sim, &tally, failure, clock)
    };
    if result.failure.is_none() {
        let extra = advance(&mut sim, observer.extra_steps(), |sim| {
            observer.observe(sim);
            ControlFlow::<()>::Continue(())
        });
        if let Err(f) = extra {
            observer.failed(&f);
        }
    }
    Ok(result)
}

fn finish<T: TangentialLaw>(
    spec: &RunSpec,
    state: &PackingState,
    sim: &SlopeSim<T>,
    tally: &Tally,
    failure: Option<String>,
    clock: Instant,
) -> RunResult {
    let forces = sim.external();
    let l = sim.ledger();
    let reinforcement_stored = forces.springs.stored_energy(&sim.particles().pos);
    let energy = EnergyBook {
        drag_work: tally.drag_work,
        gravity_work: l.work_body,
        reinforcement_work: l.work_external - tally.drag_work,
        contact_spring_work: l.work_spring,
        dashpot: l.dissipated_dashpot,
        friction: l.dissipated_friction,
        global: l.dissipated_global,
        broken_springs: forces.springs.broken_energy,
        kinetic_change: l.kinetic - l.kinetic_initial,
        contact_stored_change: sim.stored_spring_energy() - tally.contact_energy_initial,
        reinforcement_stored,
        carried: l.carried,
    };
    let t = sim.time();
    let (_, springs) = reinforcement(spec, state);
    let surface_initial = match spec.rule {
        SurfaceRule::LinearFixed => forces.surface.len(),
        _ => tally.series.first().map_or(0, |s| s[2] as usize),
    };
    RunResult {
        spec: spec.clone(),
        key: 0, // set by the caller, which computed it
        slope_deg: packing_slope(state),
        particles: state.particles.len(),
        surface_initial,
        springs: springs.list.len(),
        broken: forces.springs.broken_count(),
        ds_end: tally.ds,
        ds_time_avg: if t > 0.0 { tally.ds_integral / t } else { 0.0 },
        max_tension: forces.springs.max_tension(),
        series: tally.series.clone(),
        energy,
        steps: sim.steps_done(),
        failure,
        wall_s: clock.elapsed().as_secs_f64(),
    }
}
