//! Running a validated [`Scene`] to the end: one dispatch to the kernel composition the scene
//! needs, then the step loop, handing each output frame to a caller-supplied sink. No I/O here.
//! Besides the kernel's guard rails, the loop stops a run whose mechanical energy grows
//! ([`crate::stability::guard`], checked every 64 steps).
//!
//! Output times are t = 0, every `output_every`, and `t_end`; `t` is (step number) x dT. The
//! velocities of a frame are time-synchronous: the scene's `v(0)` at t = 0, and later the mean of
//! the half-step velocities around `t`, i.e. the particle's velocity before and after the step
//! that starts at `t`. The frame at `t_end` therefore takes one extra step, which is discarded.

use std::time::Instant;

use dem_kernel::{
    AllPairs, Coulomb, DissipativeCoulomb, Failure, Frictionless, Ledger, NoExternal, NoPairs,
    PairDetector, Particles, Simulation, TangentialLaw, Vec2,
};

use crate::scene::Scene;
use crate::stability::guard::EnergyGuard;
use crate::stability::predict_scene;

/// The state of all particles at one output time, indexed by particle id (scene order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// The step number n of the frame.
    pub step: u64,
    /// Its time, `n * dT`, s.
    pub t: f64,
    /// Centre positions, m.
    pub pos: Vec<Vec2>,
    /// Time-synchronous velocities, m/s.
    pub vel: Vec<Vec2>,
    /// Orientation angles, rad, counter-clockwise.
    pub theta: Vec<f64>,
    /// Time-synchronous angular velocities, rad/s.
    pub omega: Vec<f64>,
}

impl Frame {
    /// Copies positions, angles and the half-step velocities before the step at `step`.
    fn capture(&mut self, p: &Particles, step: u64, dt: f64) {
        self.step = step;
        self.t = step as f64 * dt;
        self.pos.clone_from(&p.pos);
        self.theta.clone_from(&p.theta);
        self.vel.clone_from(&p.vel);
        self.omega.clone_from(&p.omega);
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

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Contacts present at t = 0 (started at `F_n = k_n overlap` compression, `F_t = 0`).
    pub initial_contacts: usize,
    /// Steps the kernel completed, including the extra step of the last frame.
    pub steps_taken: u64,
    /// Frames handed to the sink.
    pub frames: u64,
    /// Wall-clock time of the run (set-up, steps and the sink), s.
    pub wall_clock_s: f64,
    /// `Some` when the kernel stopped the run; the frames before it were delivered.
    pub failure: Option<Failure>,
}

impl Outcome {
    /// Whether the run reached `t_end`.
    pub fn stable(&self) -> bool {
        self.failure.is_none()
    }
}

/// Whether step `n` of `scene` is an output time.
fn is_output_step(scene: &Scene, n: u64) -> bool {
    n.is_multiple_of(scene.output_steps()) || n == scene.steps()
}

/// Runs `scene` to `t_end`, handing each output frame to `sink` in time order. A sink error
/// stops the run and is returned; a kernel [`Failure`] stops it and is reported in the
/// [`Outcome`].
pub fn run<E>(scene: &Scene, sink: impl FnMut(&Frame) -> Result<(), E>) -> Result<Outcome, E> {
    let c = scene.composition();
    match (c.pairs, c.friction, c.dissipative) {
        (false, false, _) => drive::<NoPairs, Frictionless, E>(scene, sink),
        (false, true, false) => drive::<NoPairs, Coulomb, E>(scene, sink),
        (false, true, true) => drive::<NoPairs, DissipativeCoulomb, E>(scene, sink),
        (true, false, _) => drive::<AllPairs, Frictionless, E>(scene, sink),
        (true, true, false) => drive::<AllPairs, Coulomb, E>(scene, sink),
        (true, true, true) => drive::<AllPairs, DissipativeCoulomb, E>(scene, sink),
    }
}

/// The step loop for one composition.
fn drive<D: PairDetector + Default, T: TangentialLaw, E>(
    scene: &Scene,
    mut sink: impl FnMut(&Frame) -> Result<(), E>,
) -> Result<Outcome, E> {
    let clock = Instant::now();
    let mut sim = Simulation::new(
        scene.setup().clone(),
        D::default(),
        T::default(),
        NoExternal,
        Ledger::default(),
    );
    if let Some(saved) = scene.saved_history() {
        // A packing file: resume from its contact history and half-step velocities.
        sim.load_history(0, saved.pairs.iter().copied(), saved.walls.iter().copied());
    }
    // Energy growth in a run that can only lose energy (scenes have no external forces and
    // beta, alpha >= 0): see `stability::guard` for the tolerance and the cost.
    let mut guard = EnergyGuard::new(&sim, predict_scene(scene).limit.omega);
    let dt = scene.dt();
    let mut frame = Frame::default();
    // t = 0: the kernel's velocities before the first step are the scene's v(0).
    frame.capture(sim.particles(), 0, dt);
    sink(&frame)?;
    let mut frames = 1;
    let mut failure = None;
    for n in 0..=scene.steps() {
        let output = n > 0 && is_output_step(scene, n);
        if output {
            frame.capture(sim.particles(), n, dt);
        }
        if let Err(f) = sim.step() {
            failure = Some(f);
            break;
        }
        if let Some(f) = guard.check(&sim) {
            failure = Some(f);
            break;
        }
        if output {
            frame.synchronise(sim.particles());
            sink(&frame)?;
            frames += 1;
        }
    }
    Ok(Outcome {
        initial_contacts: sim.initial_contacts(),
        steps_taken: sim.steps_done(),
        frames,
        wall_clock_s: clock.elapsed().as_secs_f64(),
        failure,
    })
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
            assert_eq!(f.t, f.step as f64 * 0.001);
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
