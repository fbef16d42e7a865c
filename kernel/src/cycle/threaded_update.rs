//! Stages 4 and 5 of the explicit scheme on the pair pass's pool ([`PairPool`]): each range of
//! particles updates its velocities ([`update_range`]) and then its positions
//! ([`advance_range`]). No particle reads another's state in either stage, so each particle
//! gets the serial stages' arithmetic in their order and the same bits; the first offender
//! of each kind is the lowest index over the ranges, as the serial stage reports it.
//!
//! Inputs: the loads, the update's factors, dT and the step count after this step. Outputs:
//! the particles' half-step velocities and positions, or the guard's failure.

use rayon::prelude::*;

use super::explicit_velocities::{update_range, Inertial, Loads};
use super::pairs::PairPool;
use super::positions::{advance_range, Moving, Offenders};
use crate::contact::tangential::TangentialLaw;
use crate::external::ExternalForces;
use crate::guard::Failure;
use crate::integrate::DampedUpdate;
use crate::particles::Particles;

/// Below this many particles the stages stay on the calling thread (the same results): they
/// cost about 4 ns per particle on one thread, and a trip through the pool some
/// microseconds.
pub(crate) const MIN_THREADED_PARTICLES: usize = 8192;

/// Ranges per worker (load balance on a shared host).
const RANGES_PER_THREAD: usize = 4;

/// The velocity update and the position step of every particle, on `pool`.
pub(crate) fn update_and_advance<T: TangentialLaw, E: ExternalForces>(
    pool: &PairPool,
    p: &mut Particles,
    loads: &Loads,
    (update, dt, steps_after): (DampedUpdate, f64, u64),
) -> Result<(), Failure> {
    let per = p.len().div_ceil(pool.threads() * RANGES_PER_THREAD).max(1);
    let inertial = Inertial {
        mass: &p.mass,
        inertia: &p.inertia,
    };
    let radius = &p.radius;
    let (pos, theta, vel, omega) = (&mut p.pos, &mut p.theta, &mut p.vel, &mut p.omega);
    let found = pool.install(|| {
        pos.par_chunks_mut(per)
            .zip(theta.par_chunks_mut(per))
            .zip(vel.par_chunks_mut(per).zip(omega.par_chunks_mut(per)))
            .enumerate()
            .map(|(k, ((pos, theta), (vel, omega)))| {
                let first = k * per;
                update_range::<T, E>(vel, omega, &inertial, loads, update, first);
                let moving = Moving {
                    vel,
                    omega,
                    radius: &radius[first..],
                };
                advance_range(pos, theta, &moving, dt).shifted(first)
            })
            .reduce(Offenders::default, Offenders::and)
    });
    found.report(p, dt, steps_after)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::tangential::Coulomb;
    use crate::cycle::explicit_velocities::explicit_velocities;
    use crate::cycle::positions::advance_positions;
    use crate::external::NoExternal;
    use crate::math::Vec2;
    use crate::testing::cluster;

    /// On 2 to 5 workers the fused ranges give the serial stages' bits, and the failure of
    /// the lowest offender: non-finite before too fast, whichever range they lie in.
    #[test]
    fn ranges_on_the_pool_equal_the_serial_stages_bitwise() {
        let (mut p, _) = cluster(MIN_THREADED_PARTICLES + 1001);
        let n = p.len();
        let wobble = |k: usize| ((k * 7919) % 1000) as f64 / 1000.0 - 0.5;
        for i in 0..n {
            p.vel[i] = Vec2::new(wobble(i), wobble(i + 1)) * 1e-2;
            p.omega[i] = wobble(i + 2);
        }
        let force: Vec<Vec2> = (0..n)
            .map(|i| Vec2::new(wobble(i + 3), wobble(i + 4)))
            .collect();
        let torque: Vec<f64> = (0..n).map(|i| wobble(i + 5) * 1e-4).collect();
        let loads = Loads {
            force: &force,
            torque: &torque,
            external: &[],
            gravity: Vec2::new(0.0, -9.81),
        };
        let (update, dt) = (DampedUpdate::new(3.0, 1e-5), 1e-5);
        let serial = |mut q: Particles| {
            explicit_velocities::<Coulomb, NoExternal>(&mut q, &loads, update);
            let failure = advance_positions(&mut q, dt, 7);
            (q, failure)
        };
        let mut fast = p.clone();
        fast.vel[n - 10] = Vec2::new(1e3, 0.0);
        fast.vel[n / 2 + 3] = Vec2::new(2e3, 0.0);
        let mut broken = fast.clone();
        broken.omega[n - 20] = f64::NAN;
        for threads in 2..=5 {
            let pool = PairPool::new(threads).unwrap().expect("a pool");
            for start in [&p, &fast, &broken] {
                let (want, want_failure) = serial(start.clone());
                let mut got = start.clone();
                let failure = update_and_advance::<Coulomb, NoExternal>(
                    &pool,
                    &mut got,
                    &loads,
                    (update, dt, 7),
                );
                assert_eq!(failure, want_failure, "{threads} threads");
                let bits = |q: &Particles| -> Vec<u64> {
                    (0..n)
                        .flat_map(|i| [q.pos[i].x, q.pos[i].y, q.vel[i].y, q.omega[i], q.theta[i]])
                        .map(f64::to_bits)
                        .collect()
                };
                assert_eq!(bits(&got), bits(&want), "{threads} threads");
            }
        }
        let (_, too_fast) = serial(fast);
        assert_eq!(
            too_fast.map_err(|f| (f.reason, f.particle)),
            Err(("too_fast", n / 2 + 3))
        );
        let (_, non_finite) = serial(broken);
        assert_eq!(
            non_finite.map_err(|f| (f.reason, f.particle)),
            Err(("non_finite", n - 20))
        );
    }

    /// A whole simulation big enough for the pool's updates (and pair pass) gives the same
    /// particles and ledger on 1 and 3 threads.
    #[test]
    fn threaded_simulation_steps_equal_one_thread() {
        let (p, _) = cluster(MIN_THREADED_PARTICLES + 8);
        let disks: Vec<_> = (0..p.len())
            .map(|k| (p.pos[k] + Vec2::new(0.0, 0.011), p.vel[k], p.omega[k]))
            .collect();
        let setup = crate::testing::on_floor(&disks);
        let run = |threads: usize| {
            let mut sim = crate::Simulation::builder(setup.clone())
                .detector(crate::Skin::new(crate::Nbs::new(), 1e-3))
                .law(Coulomb)
                .ledger(crate::Ledger::default())
                .threads(threads)
                .build();
            for _ in 0..20 {
                sim.step().expect("stable");
            }
            (sim.particles().clone(), sim.ledger())
        };
        let (one, three) = (run(1), run(3));
        assert_eq!(one, three);
        assert_ne!(one.0.pos, setup.particles.pos, "the disks moved");
    }
}
