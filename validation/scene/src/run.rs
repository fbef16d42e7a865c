//! Running a validated [`Scene`] to the end: one dispatch to the kernel composition the scene
//! needs (detection chosen by its size, [`Detection`]; the tangential law by its material),
//! then the step loop, handing each output frame to a caller-supplied sink. No I/O here.
//! Besides the kernel's guard rails, the loop stops a run whose mechanical energy grows
//! ([`crate::limits::guard`], checked every 64 steps).
//!
//! A scene with `[settle]` stops at the first check at which it is at rest; its last frame is
//! then that time, and the outcome carries the settled state ([`Settling`]).
//!
//! Output times are t = 0, every `output_every`, and `t_end`; `t` is (step number) x dT. The
//! velocities of a frame are time-synchronous: the scene's `v(0)` at t = 0, and later the mean of
//! the half-step velocities around `t`, i.e. the particle's velocity before and after the step
//! that starts at `t`. The frame at `t_end` therefore takes one extra step, which is discarded.

use std::borrow::Cow;
use std::ops::ControlFlow;

use dem_kernel::{
    AllPairs, Coulomb, DissipativeCoulomb, EnergyLedger, ExternalForces, Failure, Frictionless,
    GuardLedger, NoExternal, NoPairs, PairDetector, Particles, SavedContacts, Setup, Simulation,
    TangentialLaw, Vec2,
};

use crate::detection::{detector, Detection};
use crate::limits::guard::EnergyGuard;
use crate::limits::{predict_scene, Prediction};
use crate::packing::PackingState;
use crate::run_loop::advance;
use crate::scene::Scene;
use crate::settle::{residual, HorizontalBodyForce, Residual, Verdict};
use crate::slope::run::{run_observed, SlopeSim, StepObserver};
use crate::slope::scene::spec_of;
use crate::slope::{Checkpointing, RunResult, SlopeForces};

/// Steps between two calls of [`RunOptions::progress`].
pub const PROGRESS_EVERY: u64 = 1024;

/// How a run is carried out. Nothing here changes its results.
#[derive(Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// Threads of the contact pass (0 and 1: the calling thread only). The results are bitwise
    /// the same for any count ([`dem_kernel::Builder::threads`]).
    pub threads: usize,
    /// Called with the steps taken every [`PROGRESS_EVERY`] steps (for a progress bar).
    pub progress: Option<&'a dyn Fn(u64)>,
    /// The pair detection; `None` (the default, what `dem run` uses) chooses it by the
    /// scene's size, [`Detection::for_particles`]. Any detection that tests every
    /// overlapping pair gives bitwise the same results; the choice is one of speed.
    pub detection: Option<Detection>,
}

/// The state of all particles at one output time, indexed by particle id (scene order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// The step number n of the frame.
    pub step: u64,
    /// Its time, `n * dT` rounded to the decimals of dT ([`output_time`]), s.
    pub t: f64,
    /// Centre positions, m.
    pub pos: Vec<Vec2>,
    /// Time-synchronous velocities, m/s.
    pub vel: Vec<Vec2>,
    /// Orientation angles, rad, counter-clockwise.
    pub theta: Vec<f64>,
    /// Time-synchronous angular velocities, rad/s.
    pub omega: Vec<f64>,
    /// Per particle, the sum over its contacts (disks and walls) of the magnitude of the
    /// contact spring force `sqrt(F_n^2 + F_t^2)` of the last step taken, N: the quantity that
    /// draws force chains. Zero at t = 0 for contacts that start then.
    pub contact_force: Vec<f64>,
    /// The intact reinforcement springs `(i, j)` of a `[slope]` scene; empty otherwise.
    pub springs: Vec<(usize, usize)>,
}

/// Particle pairs tied by something other than contacts (drawn by the run's outputs): the
/// intact reinforcement springs of a slope run, none for a plain scene.
pub trait Bonds {
    /// Fills `out` with the tied pairs, in a defined order.
    fn bonds(&self, out: &mut Vec<(usize, usize)>);
}

impl Bonds for NoExternal {
    fn bonds(&self, out: &mut Vec<(usize, usize)>) {
        out.clear();
    }
}

impl Bonds for HorizontalBodyForce {
    fn bonds(&self, out: &mut Vec<(usize, usize)>) {
        out.clear();
    }
}

impl Bonds for SlopeForces {
    fn bonds(&self, out: &mut Vec<(usize, usize)>) {
        out.clear();
        out.extend(
            self.springs
                .list
                .iter()
                .filter(|s| !s.broken)
                .map(|s| (s.i, s.j)),
        );
    }
}

impl Frame {
    /// Copies positions, angles, the half-step velocities before the step at `step` and the
    /// contact spring forces of the step before.
    fn capture<D: PairDetector, T: TangentialLaw, E: ExternalForces + Bonds, L: EnergyLedger>(
        &mut self,
        sim: &Simulation<D, T, E, L>,
        step: u64,
    ) {
        let p = sim.particles();
        sim.external().bonds(&mut self.springs);
        self.step = step;
        self.t = output_time(step, sim.dt());
        self.pos.clone_from(&p.pos);
        self.theta.clone_from(&p.theta);
        self.vel.clone_from(&p.vel);
        self.omega.clone_from(&p.omega);
        self.contact_force.clear();
        self.contact_force.resize(p.len(), 0.0);
        for (i, j, h) in sim.pair_contacts() {
            let f = h.f_n.hypot(h.f_t);
            self.contact_force[i] += f;
            self.contact_force[j] += f;
        }
        for (_, i, h) in sim.wall_contact_list() {
            self.contact_force[i] += h.f_n.hypot(h.f_t);
        }
    }

    /// Averages the captured velocities with the half-step velocities after the step.
    fn synchronise(&mut self, p: &Particles) {
        for (v, after) in self.vel.iter_mut().zip(&p.vel) {
            *v = *v * 0.5 + *after * 0.5;
        }
        for (w, after) in self.omega.iter_mut().zip(&p.omega) {
            *w = *w * 0.5 + *after * 0.5;
        }
    }
}

/// The time of step `step`, `step * dt` rounded to the decimal places of `dt`'s shortest text,
/// s: with dt = 1e-3, step 30 is 0.03, not the product's 0.030000000000000002. The rounding
/// moves the product by less than half a unit of dt's last decimal, far below dt, so distinct
/// steps keep distinct, ordered times; a dt with more than 17 decimals is left as the product.
pub fn output_time(step: u64, dt: f64) -> f64 {
    let t = dem_kernel::StepClock::at(step, dt).t;
    match decimals(dt) {
        Some(d) => format!("{t:.d$}").parse().unwrap_or(t),
        None => t,
    }
}

/// The decimal places of the shortest text of `x` (`2.5e-5`: 6), or `None` beyond 17.
fn decimals(x: f64) -> Option<usize> {
    let text = format!("{x:e}");
    let (mantissa, exponent) = text.split_once('e')?;
    let fraction = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i64;
    let places = fraction - exponent.parse::<i64>().ok()?;
    (places <= 17).then_some(places.max(0) as usize)
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The pair detection the run used.
    pub detection: Detection,
    /// Contacts present at t = 0 (started at `F_n = k_n overlap` compression, `F_t = 0`).
    pub initial_contacts: usize,
    /// Steps the kernel completed, including the extra step of the last frame.
    pub steps_taken: u64,
    /// Frames handed to the sink.
    pub frames: u64,
    /// `Some` when the kernel stopped the run; the frames before it were delivered.
    pub failure: Option<Failure>,
    /// The study's figures of a `[slope]` scene (Delta-S and the rest of a study result).
    pub slope: Option<Box<RunResult>>,
    /// How a `[settle]` scene settled.
    pub settling: Option<Settling>,
}

/// How a `[settle]` scene ended: the residuals at every check and, if it came to rest, when
/// and in what state.
#[derive(Clone, Debug, PartialEq)]
pub struct Settling {
    /// The residuals at every check, in time order.
    pub history: Vec<Residual>,
    /// The step at which the criterion first held and the state then (`None`: not at rest by
    /// `t_end`, or the run failed).
    pub settled: Option<(u64, Box<PackingState>)>,
}

impl Outcome {
    /// Whether the run reached `t_end`.
    pub fn stable(&self) -> bool {
        self.failure.is_none()
    }
}

/// Runs `scene` to `t_end` on the calling thread: [`run_with`] and default options.
pub fn run<E>(scene: &Scene, sink: impl FnMut(&Frame) -> Result<(), E>) -> Result<Outcome, E> {
    run_with(scene, RunOptions::default(), sink)
}

/// Runs `scene` to `t_end`, handing each output frame to `sink` in time order. A sink error
/// stops the run and is returned; a kernel [`Failure`] stops it and is reported in the
/// [`Outcome`].
pub fn run_with<E>(
    scene: &Scene,
    options: RunOptions,
    sink: impl FnMut(&Frame) -> Result<(), E>,
) -> Result<Outcome, E> {
    if scene.slope().is_some() {
        return drive_slope(scene, options, sink);
    }
    // Predicted before the simulation exists: the prediction's contact network (about 100
    // bytes per disk of a dense packing) is then not held beside it.
    let omega = predict_scene(scene).limit.omega;
    let history = scene.saved_history().map(Cow::Borrowed);
    dispatch(
        scene,
        (scene.setup().clone(), history, omega),
        options,
        sink,
    )
    .0
}

/// [`run_with`] for a caller done with the scene's state at t = 0 (`dem run`): its particles
/// and saved contact history are moved into the simulation instead of copied, so a packing
/// file's state (72 bytes per disk of particles, about 120 of contacts in a dense packing) is
/// not held twice during the run. The frames and the outcome are [`run_with`]'s.
///
/// Afterwards the scene holds no saved history, and its particles are those of the last step
/// taken (radii, masses and inertias unchanged): what depends on the state at t = 0 is
/// `prediction`, [`predict_scene`] of the scene, made before by the caller (whose warnings
/// and suggested time step it reports). A `[slope]` scene is run as [`run_with`] runs it and
/// left as it was (the study's run loop reads the scene's saved state itself).
pub fn run_taking_state<E>(
    scene: &mut Scene,
    prediction: &Prediction,
    options: RunOptions,
    sink: impl FnMut(&Frame) -> Result<(), E>,
) -> Result<Outcome, E> {
    if scene.slope().is_some() {
        return drive_slope(scene, options, sink);
    }
    let history = scene.take_saved_history().map(Cow::Owned);
    let setup = scene.take_setup();
    let omega = prediction.limit.omega;
    let (outcome, particles) = dispatch(scene, (setup, history, omega), options, sink);
    scene.put_particles(particles);
    outcome
}

/// The state a run starts from: the kernel's setup, the scene's saved contacts (or none) and
/// the predicted highest angular frequency of its contact network (the energy guard's scale).
type Start<'a> = (Setup, Option<Cow<'a, SavedContacts>>, f64);

/// The composition a plain (not `[slope]`) `scene` needs, run from `start`; returns the
/// outcome, or the sink's error, and the particles at the end.
fn dispatch<E>(
    scene: &Scene,
    start: Start<'_>,
    options: RunOptions,
    sink: impl FnMut(&Frame) -> Result<(), E>,
) -> (Result<Outcome, E>, Particles) {
    let c = scene.composition();
    let particles = start.0.particles.len();
    let skinned = detector(&start.0.particles.radius);
    let detection = match options.detection {
        // A single particle has no pairs to test, whatever was asked for.
        Some(d) if particles > 1 && d != Detection::None => d,
        _ => Detection::for_particles(particles),
    };
    macro_rules! with_external {
        ($detector:expr, $law:ty) => {
            match scene.body_force() {
                None => drive::<_, $law, _, E>(
                    (scene, start),
                    ($detector, detection, NoExternal),
                    options,
                    sink,
                ),
                Some(&f) => {
                    drive::<_, $law, _, E>((scene, start), ($detector, detection, f), options, sink)
                }
            }
        };
    }
    macro_rules! with_law {
        ($detector:expr) => {
            match (c.friction, c.dissipative) {
                (false, _) => with_external!($detector, Frictionless),
                (true, false) => with_external!($detector, Coulomb),
                (true, true) => with_external!($detector, DissipativeCoulomb),
            }
        };
    }
    match detection {
        Detection::None => with_law!(NoPairs),
        Detection::AllPairs => with_law!(AllPairs),
        Detection::NbsSkin => with_law!(skinned),
    }
}

/// Turns the states of a run, observed before the first step and after every step, into
/// output frames handed to a sink: the frame of output step n is captured before step n + 1
/// and synchronised after it (module doc). The first sink error stops the emission and is kept.
struct FrameRecorder<'a, S, E> {
    steps: u64,
    output_steps: u64,
    progress: Option<&'a dyn Fn(u64)>,
    sink: S,
    frame: Frame,
    pending: bool,
    frames: u64,
    steps_taken: u64,
    initial_contacts: usize,
    failure: Option<Failure>,
    error: Option<E>,
}

impl<'a, S: FnMut(&Frame) -> Result<(), E>, E> FrameRecorder<'a, S, E> {
    fn new(scene: &Scene, options: RunOptions<'a>, sink: S) -> Self {
        FrameRecorder {
            steps: scene.steps(),
            output_steps: scene.output_steps(),
            progress: options.progress,
            sink,
            frame: Frame::default(),
            pending: false,
            frames: 0,
            steps_taken: 0,
            initial_contacts: 0,
            failure: None,
            error: None,
        }
    }

    fn emit(&mut self) {
        if self.error.is_none() {
            match (self.sink)(&self.frame) {
                Ok(()) => self.frames += 1,
                Err(e) => self.error = Some(e),
            }
        }
    }

    /// Takes the state after `sim.steps_done()` steps.
    fn observe<D: PairDetector, T: TangentialLaw, X: ExternalForces + Bonds, L: EnergyLedger>(
        &mut self,
        sim: &Simulation<D, T, X, L>,
    ) {
        let k = sim.steps_done();
        self.steps_taken = k;
        self.initial_contacts = sim.initial_contacts();
        if k == 0 {
            // t = 0: the kernel's velocities before the first step are the scene's v(0).
            self.frame.capture(sim, 0);
            self.emit();
        } else if self.pending {
            self.frame.synchronise(sim.particles());
            self.pending = false;
            self.emit();
        }
        if k > 0 && (k.is_multiple_of(self.output_steps) || k == self.steps) {
            self.frame.capture(sim, k);
            self.pending = true;
        }
        if let Some(progress) = self.progress {
            if k > 0 && k.is_multiple_of(PROGRESS_EVERY) {
                progress(k);
            }
        }
    }

    /// The outcome of the run, or the sink's error.
    fn finish(self, detection: Detection) -> Result<Outcome, E> {
        if let Some(e) = self.error {
            return Err(e);
        }
        Ok(Outcome {
            detection,
            initial_contacts: self.initial_contacts,
            steps_taken: self.steps_taken,
            frames: self.frames,
            failure: self.failure,
            slope: None,
            settling: None,
        })
    }
}

impl<S: FnMut(&Frame) -> Result<(), E>, E> StepObserver for FrameRecorder<'_, S, E> {
    fn observe<T: TangentialLaw>(&mut self, sim: &SlopeSim<T>) {
        FrameRecorder::observe(self, sim);
    }

    fn failed(&mut self, failure: &Failure) {
        self.failure = Some(failure.clone());
    }

    fn extra_steps(&self) -> u64 {
        1
    }
}

/// The step loop for one composition; returns the outcome, or the sink's error, and the
/// particles at the end.
fn drive<D: PairDetector, T: TangentialLaw, X: ExternalForces + Bonds, E>(
    (scene, (setup, history, omega)): (&Scene, Start<'_>),
    (detector, detection, external): (D, Detection, X),
    options: RunOptions,
    sink: impl FnMut(&Frame) -> Result<(), E>,
) -> (Result<Outcome, E>, Particles) {
    let builder = Simulation::builder(setup)
        .detector(detector)
        .law(T::default())
        .external(external)
        .ledger(GuardLedger::default())
        .threads(options.threads);
    // A packing file: resume from its contact history and half-step velocities (an owned
    // history is loaded as the simulation is built, and freed as it is loaded).
    let mut sim = match history {
        Some(Cow::Owned(saved)) => builder.history(saved).build(),
        Some(Cow::Borrowed(saved)) => {
            let mut sim = builder.build();
            sim.load_history(0, saved);
            sim
        }
        None => builder.build(),
    };
    // Energy growth in a run that can only lose energy (scenes have no external forces and
    // beta, alpha >= 0): see `stability::guard` for the tolerance and the cost.
    let mut guard = EnergyGuard::new(&sim, omega);
    let mut recorder = FrameRecorder::new(scene, options, sink);
    let mut settling = scene.settle().map(|_| Settling {
        history: Vec::new(),
        settled: None,
    });
    recorder.observe(&sim);
    // One step past the last output time, for its synchronous velocities. The energy guard
    // stops the run with its failure (`Break(Some)`), a settled scene after the extra step of
    // its last frame and a sink error at once (`Break(None)`).
    let ended = advance(&mut sim, scene.steps() + 1, |sim| {
        if let Some(f) = guard.check(sim) {
            return ControlFlow::Break(Some(f));
        }
        let k = sim.steps_done();
        if let (Some(s), Some(settling)) = (scene.settle(), settling.as_mut()) {
            if settling.settled.is_some() {
                // The extra step of the settled frame is taken: stop.
                recorder.observe(sim);
                return ControlFlow::Break(None);
            }
            if k.is_multiple_of(s.check_steps) && k <= scene.steps() {
                let r = residual(sim, scene.setup().gravity);
                settling.history.push(r);
                if s.criterion.judge(&r, sim.dt()) == Verdict::Settled {
                    let state = PackingState::capture(sim, scene.setup().gravity);
                    settling.settled = Some((k, Box::new(state)));
                    // This is the last output time.
                    recorder.steps = k;
                }
            }
        }
        recorder.observe(sim);
        if recorder.error.is_some() {
            ControlFlow::Break(None)
        } else {
            ControlFlow::Continue(())
        }
    });
    if let Err(f) | Ok(Some(Some(f))) = ended {
        recorder.failure = Some(f);
    }
    let outcome = recorder.finish(detection).map(|mut outcome| {
        outcome.settling = settling;
        outcome
    });
    (outcome, sim.into_particles())
}

/// A `[slope]` scene: the study's own run loop ([`crate::slope::run`]) with the recorder
/// watching every step; the outcome carries the run's figures.
fn drive_slope<E>(
    scene: &Scene,
    options: RunOptions,
    sink: impl FnMut(&Frame) -> Result<(), E>,
) -> Result<Outcome, E> {
    let (spec, initial, start) = spec_of(scene).expect("a scene with a [slope] table");
    let mut recorder = FrameRecorder::new(scene, options, sink);
    let threads = options.threads.max(1);
    let result = run_observed(
        &spec,
        (&initial, start),
        Checkpointing::none(),
        threads,
        &mut recorder,
    )
    .expect("a run without checkpoints returns its result");
    let mut outcome = recorder.finish(Detection::NbsSkin)?;
    outcome.slope = Some(Box::new(result));
    Ok(outcome)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    fn frames(text: &str) -> (Vec<Frame>, Outcome) {
        let scene = Scene::from_toml_str(text).unwrap();
        let mut frames = Vec::new();
        let outcome = run(&scene, |f| {
            frames.push(f.clone());
            Ok::<_, Infallible>(())
        })
        .unwrap();
        (frames, outcome)
    }

    fn heap(n: usize) -> String {
        crate::heap::heap_scene(n, 2e-5, 0.1, 0.025)
    }

    #[test]
    fn every_detection_and_thread_count_gives_the_same_frames() {
        let scene = Scene::from_toml_str(&heap(60)).unwrap();
        let frames = |options: RunOptions| {
            let mut frames = Vec::new();
            let outcome = run_with(&scene, options, |f| {
                frames.push(f.clone());
                Ok::<_, Infallible>(())
            })
            .unwrap();
            assert!(outcome.stable(), "{:?}", outcome.failure);
            (frames, outcome.detection)
        };
        let (chosen, detection) = frames(RunOptions::default());
        assert_eq!(detection, Detection::NbsSkin);
        // The heap really collides: many contacts at the end.
        assert!(
            chosen
                .last()
                .unwrap()
                .contact_force
                .iter()
                .filter(|&&f| f > 0.0)
                .count()
                > 50
        );
        for options in [
            RunOptions {
                detection: Some(Detection::AllPairs),
                ..RunOptions::default()
            },
            RunOptions {
                threads: 2,
                ..RunOptions::default()
            },
            RunOptions {
                threads: 2,
                detection: Some(Detection::AllPairs),
                ..RunOptions::default()
            },
        ] {
            let (other, _) = frames(options);
            for (a, b) in other.iter().zip(&chosen) {
                assert!(
                    a == b,
                    "threads {}, {:?}: step {} differs",
                    options.threads,
                    options.detection,
                    a.step
                );
            }
            assert_eq!(other.len(), chosen.len());
        }
    }

    /// The run that takes the scene's state gives the frames and outcome of the one that
    /// copies it, and leaves the scene the particles of its end with their radii and masses.
    #[test]
    fn a_packing_file_run_taking_its_state_gives_the_same_frames() {
        // A heap stopped mid-collapse, written as a packing file: contacts with history.
        let heap = Scene::from_toml_str(&heap(60)).unwrap();
        let mut sim = Simulation::builder(heap.setup().clone())
            .detector(detector(&heap.setup().particles.radius))
            .law(DissipativeCoulomb)
            .build();
        for _ in 0..3000 {
            sim.step().unwrap();
        }
        let state = PackingState::capture(&sim, heap.setup().gravity);
        let text = crate::packing::file::to_toml(&state, "a test heap");
        let mut scene = Scene::from_toml_str(&text).unwrap();
        let saved = scene.saved_history().unwrap().len();
        assert!(saved > 20, "{saved} contacts");
        let start = scene.setup().particles.clone();
        let prediction = predict_scene(&scene);
        let frames = |scene: &mut Scene, take: bool| {
            let mut frames = Vec::new();
            let sink = |f: &Frame| {
                frames.push(f.clone());
                Ok::<_, Infallible>(())
            };
            let outcome = match take {
                false => run_with(scene, RunOptions::default(), sink),
                true => run_taking_state(scene, &prediction, RunOptions::default(), sink),
            };
            let outcome = outcome.unwrap();
            assert!(outcome.stable());
            (frames, outcome)
        };
        let copied = frames(&mut scene, false);
        assert_eq!(scene.saved_history().map(SavedContacts::len), Some(saved));
        assert_eq!(scene.setup().particles, start);
        let moved = frames(&mut scene, true);
        assert!(scene.saved_history().is_none());
        assert!(copied == moved);
        let end = &scene.setup().particles;
        assert_eq!(
            (&end.radius, &end.mass, &end.inertia),
            (&start.radius, &start.mass, &start.inertia)
        );
        assert_ne!(end.pos, start.pos, "the particles of the end, not of t = 0");
        // Without its history the same file runs differently: the history was used.
        let mut forgetful = Scene::from_toml_str(&text).unwrap();
        forgetful.take_saved_history();
        assert!(frames(&mut forgetful, false).0 != moved.0);
    }

    #[test]
    fn progress_is_reported_every_so_many_steps() {
        let scene = Scene::from_toml_str(&heap(2)).unwrap();
        let seen = std::cell::RefCell::new(Vec::new());
        let progress = |steps: u64| seen.borrow_mut().push(steps);
        let options = RunOptions {
            progress: Some(&progress),
            ..RunOptions::default()
        };
        run_with(&scene, options, |_| Ok::<_, Infallible>(())).unwrap();
        let expected: Vec<u64> = (1..=5001 / PROGRESS_EVERY)
            .map(|k| k * PROGRESS_EVERY)
            .collect();
        assert_eq!(*seen.borrow(), expected);
    }

    #[test]
    fn output_times_are_rounded_to_the_decimals_of_dt() {
        assert_eq!(3.0 * 0.1, 0.30000000000000004);
        assert_eq!(output_time(3, 0.1), 0.3);
        assert_eq!(output_time(50_000, 1e-6), 0.05);
        assert_eq!(output_time(3, 2.5e-5), 7.5e-5);
        assert_eq!(output_time(7, 0.5), 3.5);
        assert_eq!(output_time(0, 1e-6), 0.0);
        // Every step keeps its own time, in order, within a hair of n dt.
        let dt = 1e-5;
        let times: Vec<f64> = (0..20_000).map(|n| output_time(n, dt)).collect();
        assert!(times.windows(2).all(|w| w[0] < w[1]));
        for (n, t) in times.iter().enumerate() {
            assert!((t - n as f64 * dt).abs() <= 1e-9 * dt, "{n}: {t}");
        }
        // A dt of more than 17 decimals is left alone.
        assert_eq!(decimals(1e-20), None);
        assert_eq!(output_time(3, 1e-20), 3.0 * 1e-20);
    }

    #[test]
    fn frames_at_zero_every_interval_and_the_end_with_synchronous_velocities() {
        // Free fall with the second-order start: the synchronous velocity is exact.
        let (frames, outcome) = frames(
            "[material]\nalpha = 0.0\n[time]\ndt = 0.001\nt_end = 0.01\noutput_every = 0.004\n\
             start = \"half_step\"\n[[particles]]\nx = 0.0\ny = 0.0\nr = 0.01\nvx = 0.5\n",
        );
        let steps: Vec<u64> = frames.iter().map(|f| f.step).collect();
        assert_eq!(steps, [0, 4, 8, 10]);
        assert_eq!(outcome.steps_taken, 11);
        assert_eq!(outcome.frames, 4);
        assert!(outcome.stable());
        for f in &frames {
            assert_eq!(f.t, output_time(f.step, 0.001));
            assert!((f.vel[0].y + 9.81 * f.t).abs() < 1e-14, "{f:?}");
            assert_eq!(f.vel[0].x, 0.5);
        }
    }

    #[test]
    fn a_failure_stops_the_run_after_the_finite_frames() {
        // A disk squeezed by 0.1 um between two stiff walls, dt far above the limit: the
        // displacement grows by about (w dT)^2 per step until a step exceeds a quarter
        // radius (the kernel's guard rail), a few steps in (k = 1e5 N/m: (w dT)^2 = 22).
        let (frames, outcome) = frames(
            "gravity = [0.0, 0.0]\n[material]\nkn = 1e5\nbeta = 0.0\nalpha = 0.0\n\
             [time]\ndt = 1e-3\nt_end = 1.0\noutput_every = 1e-3\n\
             [[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\
             [[walls]]\npoint = [0.0, 0.0149999]\nnormal = [0.0, -1.0]\n\
             [[particles]]\nx = 0.0\ny = 0.0075\nr = 0.0075\n",
        );
        let failure = outcome.failure.expect("the run must fail");
        assert_eq!(failure.reason, "too_fast");
        assert_eq!(frames.len() as u64, outcome.frames);
        assert!(frames.len() > 1 && frames.len() < 100);
        assert!(frames
            .iter()
            .all(|f| f.pos[0].y.is_finite() && f.vel[0].y.is_finite()));
    }
}
