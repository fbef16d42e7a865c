//! A particle settling on a rigid wall under gravity (thesis section 5.1.1).
//!
//! The particle (mass `m`) starts at rest just touching the wall. With the
//! overlap `delta >= 0`, spring `k` and dashpot `c = beta k`,
//!
//! `m delta'' = -k delta - c delta' + m g`, `delta(0) = 0`, `delta'(0) = 0`.
//!
//! Derived here: `delta / delta_s` is the unit-step solution of
//! [`DampedOscillator`] with `omega = sqrt(k/m)`, `zeta = c/(2 sqrt(k m))`,
//! `delta_s = m g / k`, so `delta = delta_s (1 - h)`, `delta' = delta_s omega^2 g`,
//! where `h`, `g` are the unit-displacement and unit-velocity solutions.
//! The thesis's `y = delta_s - delta = delta_s h` (positive upward, measured
//! from static equilibrium) and its three printed cases (`beta = 0`, under-,
//! over-damped) are all this one expression.

use crate::damped::{DampedOscillator, Motion};
use crate::derived::{critical_beta, damping_ratio, natural_frequency};

/// Parameters of the wall-settling problem, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallSettling {
    /// Particle mass `m` (kg).
    pub mass: f64,
    /// Normal spring stiffness `k` (N/m).
    pub kn: f64,
    /// Contact damping constant `beta` (s); dashpot `c = beta k`.
    pub beta: f64,
    /// Gravitational acceleration `g` (m/s^2), acting toward the wall.
    pub gravity: f64,
}

impl WallSettling {
    /// Natural frequency `omega = sqrt(k/m)` (thesis 5.1.1).
    pub fn omega(&self) -> f64 {
        natural_frequency(self.kn, self.mass)
    }

    /// Damping ratio `zeta = beta k / (2 sqrt(k m))` (thesis 5.1.1).
    pub fn zeta(&self) -> f64 {
        damping_ratio(self.beta * self.kn, self.kn, self.mass)
    }

    /// Critical contact damping `beta_c = 2 sqrt(m/k)` (derived here from
    /// `zeta = 1`; see [`crate::derived::critical_beta`]).
    pub fn critical_beta(&self) -> f64 {
        critical_beta(self.kn, self.mass)
    }

    /// Static deflection `delta_s = m g / k` (thesis 5.1.1).
    pub fn static_deflection(&self) -> f64 {
        self.mass * self.gravity / self.kn
    }

    /// The overlap's oscillator (`omega`, `zeta`).
    pub fn oscillator(&self) -> DampedOscillator {
        DampedOscillator {
            omega: self.omega(),
            zeta: self.zeta(),
        }
    }

    /// `delta/delta_s` and its derivatives: the unit-step solution.
    fn step(&self, t: f64) -> Motion {
        self.oscillator().unit_step(t)
    }

    /// Overlap `delta(t) = delta_s (1 - h(t))` (m), derived in the module doc.
    pub fn overlap(&self, t: f64) -> f64 {
        self.static_deflection() * self.step(t).pos
    }

    /// Overlap rate `delta'(t) = delta_s omega^2 g(t) = g_grav g(t)` (m/s).
    pub fn overlap_rate(&self, t: f64) -> f64 {
        self.static_deflection() * self.step(t).vel
    }

    /// Height above static equilibrium `y(t) = delta_s - delta = delta_s h(t)`
    /// (m, positive upward); thesis 5.1.1 (its `y(t)` formulas, which are
    /// correct).
    pub fn y(&self, t: f64) -> f64 {
        self.static_deflection() * self.oscillator().unit_displacement(t).pos
    }

    /// Velocity `dy/dt = -delta'(t)` (m/s, positive upward).
    pub fn velocity(&self, t: f64) -> f64 {
        -self.overlap_rate(t)
    }

    /// Acceleration `d^2y/dt^2 = -delta''(t) = -delta_s omega^2 g'(t)` (m/s^2).
    pub fn acceleration(&self, t: f64) -> f64 {
        -self.static_deflection() * self.step(t).acc
    }

    /// Contact force on the particle `F = k delta + c delta'` (N, positive
    /// pushing away from the wall).
    ///
    /// Never negative for this problem. Derived here: from the equation of
    /// motion `F = m g - m delta'' = m g (1 - g'(t))`, where `g'` is the
    /// velocity of the unit-velocity solution. Its energy
    /// `(g'^2 + omega^2 g^2)/2` starts at `1/2` and has rate
    /// `-2 zeta omega g'^2 <= 0`, so `|g'(t)| <= 1` and `F >= 0` for every
    /// `beta >= 0`: the pulling-dashpot question never arises on the wall.
    pub fn contact_force(&self, t: f64) -> f64 {
        let s = self.step(t);
        let ds = self.static_deflection();
        self.kn * ds * s.pos + self.beta * self.kn * ds * s.vel
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{central, zeta_strategy};
    use proptest::prelude::*;

    /// Thesis-like particle: the 7.5 mm sphere of section 5.1.1 on k = 200 N/m.
    fn particle(zeta: f64) -> WallSettling {
        let mass = 4.524e-3;
        let kn = 200.0;
        WallSettling {
            mass,
            kn,
            beta: zeta * critical_beta(kn, mass),
            gravity: 9.81,
        }
    }

    proptest! {
        /// `m delta'' + c delta' + k delta = m g` by 8th-order central
        /// differences of `overlap`, with the bound of `testutil::central`:
        /// `delta - delta_s = -delta_s h` so `|delta^(k)| <= Lambda^k delta_s`,
        /// `Lambda = omega (1 + 2 zeta)`; 32 ulps of `delta_s` evaluation noise.
        #[test]
        fn overlap_solves_the_equation_of_motion(zeta in zeta_strategy(), periods in 0.0f64..5.0) {
            let p = particle(zeta);
            let (w, ds) = (p.omega(), p.static_deflection());
            let lambda = w * (1.0 + 2.0 * zeta);
            let h = 0.1 / lambda;
            let t = 4.0 * h + periods * std::f64::consts::TAU / w;
            let noise = 32.0 * f64::EPSILON * ds;
            let d = central(|s| p.overlap(s), t, h, lambda, ds, noise);
            let (m, k, c) = (p.mass, p.kn, p.beta * p.kn);
            let residual = m * d.d2 + c * d.d1 + k * p.overlap(t) - m * p.gravity;
            let tol = m * d.tol2 + c * d.tol1 + 2.0 * k * noise + 4.0 * f64::EPSILON * m * p.gravity;
            prop_assert!(residual.abs() <= tol, "{residual} > {tol}");
            prop_assert!((d.d1 - p.overlap_rate(t)).abs() <= d.tol1 + w * noise);
            prop_assert!((d.d2 + p.acceleration(t)).abs() <= d.tol2 + w * w * noise);
            // y and velocity are the same motion seen from equilibrium.
            prop_assert!((p.y(t) - (ds - p.overlap(t))).abs() <= 4.0 * noise);
            prop_assert_eq!(p.velocity(t), -p.overlap_rate(t));
        }

        /// Sampling check of `F >= 0` (proved in the doc of `contact_force`).
        /// Near `t = 0` the overlap is summed from its Taylor series and
        /// `c delta' >= 0`, so only rounding of size `eps m g` can go negative.
        #[test]
        fn contact_force_never_pulls(zeta in zeta_strategy(), periods in 0.0f64..20.0) {
            let p = particle(zeta);
            let t = periods * std::f64::consts::TAU / p.omega();
            let f = p.contact_force(t);
            prop_assert!(f >= -8.0 * f64::EPSILON * p.mass * p.gravity, "F({t}) = {f}");
        }
    }

    #[test]
    fn initial_conditions_and_equilibrium() {
        for zeta in [0.0, 0.5, 1.0, 2.0] {
            let p = particle(zeta);
            assert_eq!(
                (p.overlap(0.0), p.overlap_rate(0.0), p.contact_force(0.0)),
                (0.0, 0.0, 0.0)
            );
            assert_eq!(p.y(0.0), p.static_deflection());
            // At t = 0 the only force is gravity: y'' = -g.
            assert!((p.acceleration(0.0) + p.gravity).abs() <= 4.0 * f64::EPSILON * p.gravity);
        }
        // Damped cases settle to delta_s; the force then equals the weight.
        let p = particle(0.7);
        let late = 200.0 / p.omega();
        assert!((p.overlap(late) / p.static_deflection() - 1.0).abs() <= 1e-12);
        assert!((p.contact_force(late) / (p.mass * p.gravity) - 1.0).abs() <= 1e-12);
    }

    #[test]
    fn undamped_and_printed_under_damped_forms_are_reproduced() {
        // Thesis 5.1.1: y = delta_s cos(omega t) for beta = 0, and
        // y = delta_s e^{-zeta omega t}[zeta/sqrt(1-zeta^2) sin + cos] below critical.
        let p = particle(0.0);
        let (w, ds) = (p.omega(), p.static_deflection());
        for t in [0.01, 0.1, 0.37] {
            assert!(
                (p.y(t) - ds * (w * t).cos()).abs() <= 16.0 * f64::EPSILON * ds * (1.0 + w * t)
            );
        }
        let p = particle(0.3);
        let wd = w * (1.0f64 - 0.09).sqrt();
        for t in [0.01, 0.1, 0.37] {
            let printed = ds
                * (-0.3 * w * t).exp()
                * (0.3 / (1.0f64 - 0.09).sqrt() * (wd * t).sin() + (wd * t).cos());
            assert!((p.y(t) - printed).abs() <= 16.0 * f64::EPSILON * ds * (1.0 + w * t));
        }
    }
}
