//! External forces a scene adds per particle (thesis 3.7, the sum of F_E(i)): drag,
//! reinforcement springs and the like live in the scene, not in the kernel.

use crate::clock::StepClock;
use crate::math::Vec2;
use crate::particles::Particles;

/// Forces added to particles each step, after the contact forces.
pub trait ExternalForces: Send {
    /// Whether any force is added. When `false` the kernel keeps no external-force buffer.
    const ACTIVE: bool;

    /// Adds this step's external forces into `force` (one entry per particle, zeroed by the
    /// kernel). `clock` is the step's index and the time of its positions, `particles` the
    /// state at that time (velocities are the half-step values before the step).
    fn accumulate(&mut self, clock: StepClock, particles: &Particles, force: &mut [Vec2]);
}

/// No external forces.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoExternal;

impl ExternalForces for NoExternal {
    const ACTIVE: bool = false;

    fn accumulate(&mut self, _: StepClock, _: &Particles, _: &mut [Vec2]) {}
}

/// A constant force per particle (a body force other than gravity, a test load).
#[derive(Clone, Debug, Default)]
pub struct ConstantForces(pub Vec<Vec2>);

impl ExternalForces for ConstantForces {
    const ACTIVE: bool = true;

    fn accumulate(&mut self, _: StepClock, _: &Particles, force: &mut [Vec2]) {
        for (f, c) in force.iter_mut().zip(&self.0) {
            *f += *c;
        }
    }
}
