//! The one step loop of every run the project makes outside the kernel: `dem run`'s scenes
//! and their settling, the slope study's runs, the verification cases, the stability
//! measurements and the bench's timings. A run is [`advance`]d a number of steps with an
//! observer called after each: what a run records, measures, checkpoints or guards is the
//! observer's, and the loop is the same for all. A kernel [`Failure`] ends the loop at the
//! step that failed; an observer's `Break` ends it after the step it watched.
//!
//! What is stepped is a [`Stepper`]: a [`Simulation`], a simulation whose phases are timed
//! ([`Timed`], the bench), or two stepped in lockstep (a run and its perturbed copy).

use std::ops::ControlFlow;

use dem_kernel::{
    EnergyLedger, ExternalForces, Failure, PairDetector, PhaseTimes, Simulation, TangentialLaw,
};

/// Something the loop steps.
pub trait Stepper {
    /// One time step; `Err` when the kernel refuses it (the state is then that of the failed
    /// step, as the kernel leaves it).
    fn step(&mut self) -> Result<(), Failure>;
}

impl<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger> Stepper
    for Simulation<D, T, E, L>
{
    fn step(&mut self) -> Result<(), Failure> {
        Simulation::step(self)
    }
}

/// A simulation stepped with its phases timed into `times` ([`Simulation::step_timed`]).
pub struct Timed<'a, D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger> {
    /// The simulation.
    pub sim: &'a mut Simulation<D, T, E, L>,
    /// The times of the phases, summed over the steps taken.
    pub times: &'a mut PhaseTimes,
}

impl<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger> Stepper
    for Timed<'_, D, T, E, L>
{
    fn step(&mut self) -> Result<(), Failure> {
        self.sim.step_timed(self.times)
    }
}

/// Two runs stepped in lockstep, the first, then the second; the first failure ends the step.
impl<A: Stepper, B: Stepper> Stepper for (A, B) {
    fn step(&mut self) -> Result<(), Failure> {
        self.0.step()?;
        self.1.step()
    }
}

/// Takes up to `steps` steps of `run`, calling `observe` after each: `Ok(None)` when all were
/// taken, `Ok(Some(b))` when `observe` broke with `b` after a step, `Err` with the kernel's
/// failure of the step that failed (`observe` is not called for it).
pub fn advance<S: Stepper, B>(
    run: &mut S,
    steps: u64,
    mut observe: impl FnMut(&S) -> ControlFlow<B>,
) -> Result<Option<B>, Failure> {
    for _ in 0..steps {
        run.step()?;
        if let ControlFlow::Break(b) = observe(run) {
            return Ok(Some(b));
        }
    }
    Ok(None)
}

/// Takes `steps` steps of `run` with nothing watching (settling, a run to its end state, a
/// timing): [`advance`] without an observer.
pub fn steps<S: Stepper>(run: &mut S, steps: u64) -> Result<(), Failure> {
    advance(run, steps, |_| ControlFlow::<()>::Continue(())).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_kernel::{MassModel, Material, Particles, SchemeOptions, Setup, Vec2, Wall};

    /// A 7.5 mm disk 5 cm above a floor, at rest or thrown down at 3 m/s, which Table 4-1's
    /// K_n without damping cannot stop within a radius (`v sqrt(m/K_n)` = 14 mm): the kernel's
    /// overlap guard then refuses a step.
    fn falling(
        fast: bool,
    ) -> Simulation<
        dem_kernel::NoPairs,
        dem_kernel::Frictionless,
        dem_kernel::NoExternal,
        dem_kernel::NoLedger,
    > {
        let mut particles = Particles::new();
        let v = if fast { -3.0 } else { 0.0 };
        particles.push(
            Vec2::new(0.0, 0.05),
            Vec2::new(0.0, v),
            0.0,
            0.0075,
            2560.0,
            MassModel::Sphere,
        );
        Simulation::builder(Setup {
            particles,
            walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).expect("a unit normal")],
            material: Material {
                beta: 0.0,
                alpha: 0.0,
                ..Material::table_4_1()
            },
            gravity: Vec2::new(0.0, -9.81),
            dt: 1e-4,
            options: SchemeOptions::thesis(),
        })
        .build()
    }

    /// The loop takes exactly the steps asked for, calls the observer after each, and stops
    /// after the step at which it breaks.
    #[test]
    fn the_observer_sees_every_step_and_can_stop_the_run() {
        let mut sim = falling(false);
        let mut seen = Vec::new();
        let stopped = advance(&mut sim, 10, |s| {
            seen.push(s.steps_done());
            ControlFlow::<()>::Continue(())
        });
        assert_eq!(stopped, Ok(None));
        assert_eq!(seen, (1..=10).collect::<Vec<_>>());
        let stopped = advance(&mut sim, 10, |s| {
            if s.steps_done() == 13 {
                ControlFlow::Break(s.steps_done())
            } else {
                ControlFlow::Continue(())
            }
        });
        assert_eq!(stopped, Ok(Some(13)));
        assert_eq!(sim.steps_done(), 13);
    }

    /// A step the kernel refuses ends the loop with its failure, the observer not called for
    /// it; two runs in lockstep take the same steps.
    #[test]
    fn a_failed_step_ends_the_loop_and_lockstep_runs_stay_together() {
        let mut sim = falling(true);
        let mut observed = 0;
        let failure = advance(&mut sim, 1000, |_| {
            observed += 1;
            ControlFlow::<()>::Continue(())
        })
        .expect_err("the thrown disk sinks deeper than its radius");
        assert_eq!(failure.reason, "overlap");
        assert!(observed > 100, "it falls 4 cm first: {observed}");
        assert_eq!(observed, sim.steps_done(), "every step taken was observed");
        let mut pair = (falling(false), falling(false));
        steps(&mut pair, 25).expect("at rest above the floor");
        assert_eq!((pair.0.steps_done(), pair.1.steps_done()), (25, 25));
        assert_eq!(pair.0.particles().pos, pair.1.particles().pos);
    }
}
