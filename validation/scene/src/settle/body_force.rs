//! The horizontal body-force procedure of thesis section 4.1 that flattens a heap while it
//! settles: a force `+x` of `peak m(i) g` ramped up linearly from t = 0 to 1 s and down again
//! to zero at t = 2 s, on the particles whose centres lie above a line `y = a x + b`.
//!
//! The thesis's two packings: `y = -0.24 x + 12` cm with `0.25 m g` (the 12.9 degree slope)
//! and `y = -0.28 x + 14` cm with `0.57 m g` (8.7 degrees). The thesis does not say whether the
//! loaded set is fixed at t = 0; here it is re-evaluated every step from the current centres
//! (a particle pushed below the line is no longer loaded).

use dem_kernel::{ExternalForces, Particles, StepClock, Vec2};

/// A horizontal body force on the particles above a line, with the thesis's triangular ramp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HorizontalBodyForce {
    /// Line slope `a` (dimensionless).
    pub slope: f64,
    /// Line intercept `b`, m.
    pub intercept: f64,
    /// Peak force as a fraction of the particle's weight.
    pub peak: f64,
    /// Gravitational acceleration magnitude, m/s^2.
    pub g: f64,
    /// Ramp time, s: up over `[0, ramp]`, down over `[ramp, 2 ramp]` (thesis: 1 s).
    pub ramp: f64,
}

impl HorizontalBodyForce {
    /// The force as a fraction of the weight at time `t`.
    pub fn fraction(&self, t: f64) -> f64 {
        let u = t / self.ramp;
        self.peak
            * if u <= 1.0 {
                u.max(0.0)
            } else {
                (2.0 - u).max(0.0)
            }
    }

    /// When the force has gone back to zero, s.
    pub fn end(&self) -> f64 {
        2.0 * self.ramp
    }

    /// Whether a centre is above the line (and hence loaded).
    pub fn loads(&self, p: Vec2) -> bool {
        p.y > self.slope * p.x + self.intercept
    }
}

impl ExternalForces for HorizontalBodyForce {
    const ACTIVE: bool = true;

    fn accumulate(&mut self, clock: StepClock, particles: &Particles, force: &mut [Vec2]) {
        let f = self.fraction(clock.t) * self.g;
        if f == 0.0 {
            return;
        }
        for (i, out) in force.iter_mut().enumerate() {
            if self.loads(particles.pos[i]) {
                out.x += f * particles.mass[i];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangular_ramp() {
        let b = HorizontalBodyForce {
            slope: -0.24,
            intercept: 0.12,
            peak: 0.25,
            g: 9.81,
            ramp: 1.0,
        };
        assert_eq!(b.fraction(0.0), 0.0);
        assert_eq!(b.fraction(0.5), 0.125);
        assert_eq!(b.fraction(1.0), 0.25);
        assert_eq!(b.fraction(1.5), 0.125);
        assert_eq!(b.fraction(2.5), 0.0);
        assert!(b.loads(Vec2::new(0.1, 0.1)) && !b.loads(Vec2::new(0.4, 0.02)));
    }
}
