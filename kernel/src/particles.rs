//! Particle state in structure-of-arrays form.

use crate::material::MassModel;
use crate::math::Vec2;

/// Disk particles. Velocities are the leapfrog half-step values: between steps, `vel[i]` is
/// `V^{T - dT/2}` for the step about to run at time `T` (thesis 3.7).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles {
    /// Centre positions P(i), m.
    pub pos: Vec<Vec2>,
    /// Half-step velocities V(i), m/s.
    pub vel: Vec<Vec2>,
    /// Angular orientation theta(i), rad, counter-clockwise.
    pub theta: Vec<f64>,
    /// Half-step angular velocities omega(i), rad/s, counter-clockwise.
    pub omega: Vec<f64>,
    /// Radii r(i), m.
    pub radius: Vec<f64>,
    /// Masses m(i), kg.
    pub mass: Vec<f64>,
    /// Moments of inertia I(i), kg m^2.
    pub inertia: Vec<f64>,
}

impl Particles {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a disk at rest orientation 0; mass and inertia from the mass model.
    pub fn push(
        &mut self,
        pos: Vec2,
        vel: Vec2,
        omega: f64,
        radius: f64,
        density: f64,
        model: MassModel,
    ) {
        let mass = model.mass(radius, density);
        self.pos.push(pos);
        self.vel.push(vel);
        self.theta.push(0.0);
        self.omega.push(omega);
        self.radius.push(radius);
        self.mass.push(mass);
        self.inertia.push(model.inertia(radius, mass));
    }

    /// Bytes its arrays hold on the heap ([`crate::HeapBytes::particles`]).
    pub fn heap_bytes(&self) -> crate::memory::Bytes {
        use crate::memory::of;
        of(&self.pos)
            + of(&self.vel)
            + [
                &self.theta,
                &self.omega,
                &self.radius,
                &self.mass,
                &self.inertia,
            ]
            .into_iter()
            .map(of)
            .sum::<crate::memory::Bytes>()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}
