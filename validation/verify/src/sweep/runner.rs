//! Fallible runs of the section 5.1 scenes: the same recording as [`crate::cases::wall::run`]
//! and [`crate::cases::collision::run`] (checked equal in the tests), but a step that fails
//! ends the run with the kernel's [`Failure`] instead of a panic, and runs can be timed.

use std::time::{Duration, Instant};

use super::grid::wall_gravity;
use crate::cases::collision::{self, CollisionSeries};
pub use crate::cases::Unstable;
use crate::cases::{wall, CaseOptions, OverlapSeries};
use dem_kernel::{
    AllPairs, EnergyLedger, ExternalForces, Failure, PairDetector, Setup, Simulation,
    TangentialLaw, Vec2,
};
use dem_scene::run_loop;

/// The wall scene at [`wall_gravity`], the sphere's weight under either mass model.
pub fn wall_setup(opt: &CaseOptions) -> Setup {
    let mut setup = wall::setup(opt);
    setup.gravity = Vec2::new(0.0, -wall_gravity(opt.mass_model));
    setup
}

/// The wall scene of [`wall_setup`] for `steps` steps, recorded by [`crate::cases::wall::record`].
pub fn wall(
    opt: &CaseOptions,
    steps: usize,
) -> Result<OverlapSeries, Box<Unstable<OverlapSeries>>> {
    wall::record(wall_setup(opt), steps)
}

/// The collision for `steps` steps, recorded by [`crate::cases::collision::record`].
pub fn collision(
    opt: &CaseOptions,
    steps: usize,
) -> Result<CollisionSeries, Box<Unstable<CollisionSeries>>> {
    collision::record(collision::setup(opt), steps)
}

/// Wall-clock time of `steps` bare kernel steps (no recording), from construction on.
fn time_steps<D, T, E, L>(
    make: impl Fn() -> Simulation<D, T, E, L>,
    steps: usize,
) -> Result<Duration, Failure>
where
    D: PairDetector,
    T: TangentialLaw,
    E: ExternalForces,
    L: EnergyLedger,
{
    let start = Instant::now();
    let mut sim = make();
    run_loop::steps(&mut sim, steps as u64)?;
    std::hint::black_box(sim.particles().pos[0]);
    Ok(start.elapsed())
}

/// Which scene a timing is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scene {
    /// Thesis 5.1.1, a disk settling on a wall.
    Wall,
    /// Thesis 5.1.2, the head-on collision of two disks.
    Collision,
}

/// Median wall-clock time of `repeats` runs of `steps` kernel steps of `scene`.
pub fn median_time(
    scene: Scene,
    opt: &CaseOptions,
    steps: usize,
    repeats: usize,
) -> Result<Duration, Failure> {
    let mut t = (0..repeats.max(1))
        .map(|_| match scene {
            Scene::Wall => time_steps(|| Simulation::builder(wall_setup(opt)).build(), steps),
            Scene::Collision => time_steps(
                || {
                    Simulation::builder(collision::setup(opt))
                        .detector(AllPairs)
                        .build()
                },
                steps,
            ),
        })
        .collect::<Result<Vec<_>, _>>()?;
    t.sort();
    Ok(t[t.len() / 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_exactly_what_the_cases_record() {
        let opt = CaseOptions::thesis(1e-4, 0.01, 3.0);
        assert_eq!(wall(&opt, 500).unwrap(), wall::run(&opt, 500));
        let opt = CaseOptions::thesis(1e-5, 0.001, 0.0);
        assert_eq!(collision(&opt, 3000).unwrap(), collision::run(&opt, 3000));
    }

    #[test]
    fn an_unstable_run_returns_its_failure() {
        // Sphere mass, beta = 0.1 s: c dt / m = 4.4 > 2, the lagged dashpot blows up.
        let opt = CaseOptions::thesis(1e-3, 0.1, 0.0);
        let err = wall(&opt, 2000).unwrap_err();
        assert!(err.failure.t > 0.0 && err.partial.len() < 2000);
        assert!(median_time(Scene::Wall, &opt, 2000, 1).is_err());
        assert!(median_time(
            Scene::Collision,
            &CaseOptions::thesis(1e-5, 0.0, 0.0),
            10,
            3
        )
        .is_ok());
    }
}
