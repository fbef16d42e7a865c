//! Head-on collision of two disks (thesis section 5.1.2), two contact models.
//!
//! Disk 1 (mass `m1`) moves at `v0 > 0` toward disk 2 (mass `m2`) at rest;
//! they touch at `t = 0`. With the overlap `delta = 2r - (x2 - x1) >= 0`
//! and the contact force `F = k delta + c delta'` (`c = beta k`) pushing the
//! disks apart, Newton gives `m1 x1'' = -F`, `m2 x2'' = +F`, hence
//!
//! `mu delta'' = -k delta - c delta'`, `delta(0) = 0`, `delta'(0) = v0`,
//! `mu = m1 m2 / (m1 + m2)`,
//!
//! so `delta = v0 g(t)` with `g` the unit-velocity solution of
//! [`DampedOscillator`] (`omega = sqrt(k/mu)`, `zeta = c/(2 sqrt(k mu))`).
//! Because `delta' = x1' - x2'` and the momentum `m1 x1' + m2 x2' = m1 v0`
//! is conserved,
//!
//! `v1 = v_cm + (m2/M) delta'`, `v2 = v_cm - (m1/M) delta'`, `v_cm = m1 v0 / M`, `M = m1 + m2`,
//!
//! and the kinetic energy is `M v_cm^2/2 + mu delta'^2/2`. After the contact
//! ends at `t_e` the disks drift: `delta' = delta'(t_e)`, `delta` linear in
//! `t` (negative values are then a gap). For both models the end state
//! satisfies `delta'(t_e) = -v0 e^{-zeta omega t_e}` (see
//! [`ContactModel`]), so `e = exp(-zeta omega t_e)` and the energy change is
//! `-(1 - e^2) mu v0^2 / 2`. The thesis prints these equations with errors
//! (`reports/errata.md`: the equations of motion, the initial rate and the
//! under-damped velocity of 5.1.2).

pub mod no_tension;

use crate::damped::DampedOscillator;
use crate::derived::{
    critical_beta, damped_frequency, damping_ratio, natural_frequency, reduced_mass,
};
use no_tension::{no_tension_duration, no_tension_restitution};

/// When the contact ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactModel {
    /// The thesis's analytic model: the force `k delta + c delta'` may become
    /// negative (the dashpot pulls) and the contact lasts until `delta = 0`
    /// again, at `t_e = pi / omega_d` (derived here: `g = e^{-at} sin(omega_d t)/omega_d`
    /// vanishes first at `omega_d t = pi`, where `g' = -e^{-a t_e}`). For
    /// `zeta >= 1` the overlap never returns to zero: no end, no restitution.
    PullingDashpot,
    /// Schwager & Pöschel (2007): the interaction ends when the force first
    /// reaches zero, at `t_f = 2 A(zeta)/omega` with `delta(t_f) > 0` for
    /// `zeta > 0` (see [`no_tension`]); at `zeta = 0`, `t_f = pi/omega`.
    NoTension,
}

/// The end of the contact: time, overlap and overlap rate there.
struct End {
    time: f64,
    overlap: f64,
    rate: f64,
}

/// Parameters of the head-on two-disk collision, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadOnCollision {
    /// Mass of the moving disk (kg).
    pub m1: f64,
    /// Mass of the disk at rest (kg).
    pub m2: f64,
    /// Normal spring stiffness `k` (N/m).
    pub kn: f64,
    /// Contact damping constant `beta` (s); dashpot `c = beta k`.
    pub beta: f64,
    /// Initial velocity of disk 1 toward disk 2 (m/s, `> 0`).
    pub v0: f64,
    /// Which contact law ends the collision.
    pub model: ContactModel,
}

impl HeadOnCollision {
    /// Reduced mass `mu = m1 m2 / (m1 + m2)` (derived in the module doc).
    pub fn reduced_mass(&self) -> f64 {
        reduced_mass(self.m1, self.m2)
    }

    /// `omega = sqrt(k / mu)`; thesis 5.1.2 prints `sqrt(2k/m)` for equal disks.
    pub fn omega(&self) -> f64 {
        natural_frequency(self.kn, self.reduced_mass())
    }

    /// `zeta = beta k / (2 sqrt(k mu))`; thesis 5.1.2 prints `beta k / sqrt(2 k m)`.
    pub fn zeta(&self) -> f64 {
        damping_ratio(self.beta * self.kn, self.kn, self.reduced_mass())
    }

    /// Critical contact damping `beta_c = 2 sqrt(mu / k)` (derived from `zeta = 1`).
    pub fn critical_beta(&self) -> f64 {
        critical_beta(self.kn, self.reduced_mass())
    }

    /// Centre-of-mass velocity `v_cm = m1 v0 / (m1 + m2)` (constant).
    pub fn centre_of_mass_velocity(&self) -> f64 {
        self.m1 * self.v0 / (self.m1 + self.m2)
    }

    /// The overlap's oscillator (`omega`, `zeta`).
    pub fn oscillator(&self) -> DampedOscillator {
        DampedOscillator {
            omega: self.omega(),
            zeta: self.zeta(),
        }
    }

    /// End of the contact, `None` if it never ends (pulling dashpot, `zeta >= 1`).
    fn end(&self) -> Option<End> {
        let (omega, zeta) = (self.omega(), self.zeta());
        match self.model {
            ContactModel::PullingDashpot => damped_frequency(omega, zeta).map(|wd| {
                let time = std::f64::consts::PI / wd;
                End {
                    time,
                    overlap: 0.0,
                    rate: -self.v0 * (-zeta * omega * time).exp(),
                }
            }),
            ContactModel::NoTension => {
                let e = no_tension_restitution(zeta);
                Some(End {
                    time: no_tension_duration(omega, zeta),
                    overlap: 2.0 * zeta * e * self.v0 / omega,
                    rate: -e * self.v0,
                })
            }
        }
    }

    /// Contact duration: `pi/omega_d` (pulling dashpot, `zeta < 1`, else
    /// `None`) or `2 A(zeta)/omega` (no tension). Derived in [`ContactModel`].
    pub fn contact_duration(&self) -> Option<f64> {
        self.end().map(|e| e.time)
    }

    /// `(delta, delta')` at `t`: `v0 (g, g')` during contact, drift after.
    fn overlap_and_rate(&self, t: f64) -> (f64, f64) {
        match self.end() {
            Some(end) if t >= end.time => (end.overlap + end.rate * (t - end.time), end.rate),
            _ => {
                let m = self.oscillator().unit_velocity(t);
                (self.v0 * m.pos, self.v0 * m.vel)
            }
        }
    }

    /// Overlap `delta(t) = v0 g(t)` during contact (m); afterwards
    /// `delta(t_e) + delta'(t_e)(t - t_e)`, negative once the disks have a gap.
    pub fn overlap(&self, t: f64) -> f64 {
        self.overlap_and_rate(t).0
    }

    /// Overlap rate `delta'(t) = v0 g'(t) = v1 - v2` during contact (m/s);
    /// constant `delta'(t_e) = -e v0` afterwards.
    pub fn overlap_rate(&self, t: f64) -> f64 {
        self.overlap_and_rate(t).1
    }

    /// Contact force `k delta + c delta'` on disk 2 (N); zero after the end.
    /// Negative values (pulling) occur only in [`ContactModel::PullingDashpot`].
    pub fn contact_force(&self, t: f64) -> f64 {
        match self.end() {
            Some(end) if t >= end.time => 0.0,
            _ => {
                let (d, r) = self.overlap_and_rate(t);
                self.kn * d + self.beta * self.kn * r
            }
        }
    }

    /// Velocity of disk 1, `v1 = v_cm + (m2/M) delta'` (derived in the
    /// module doc; thesis 5.1.2's `x1-dot` without its spurious 1/2, see `reports/errata.md`).
    pub fn v1(&self, t: f64) -> f64 {
        self.centre_of_mass_velocity() + self.m2 / (self.m1 + self.m2) * self.overlap_rate(t)
    }

    /// Velocity of disk 2, `v2 = v_cm - (m1/M) delta'` (derived in the module doc).
    pub fn v2(&self, t: f64) -> f64 {
        self.centre_of_mass_velocity() - self.m1 / (self.m1 + self.m2) * self.overlap_rate(t)
    }

    /// Velocities after the contact, `v_cm ∓ (m_other/M) e v0`; `None` if it never ends.
    pub fn final_velocities(&self) -> Option<(f64, f64)> {
        self.end().map(|e| (self.v1(e.time), self.v2(e.time)))
    }

    /// Coefficient of restitution `e = -delta'(t_e)/v0 = exp(-zeta omega t_e)`:
    /// `exp(-pi zeta/sqrt(1 - zeta^2))` (pulling dashpot, `zeta < 1`) or
    /// `exp(-2 zeta A(zeta))` (no tension). Derived in [`ContactModel`].
    pub fn restitution(&self) -> Option<f64> {
        self.end().map(|e| -e.rate / self.v0)
    }

    /// Total momentum `m1 v1 + m2 v2` (kg m/s); equals `m1 v0` for all `t`.
    pub fn momentum(&self, t: f64) -> f64 {
        self.m1 * self.v1(t) + self.m2 * self.v2(t)
    }

    /// Kinetic energy `(m1 v1^2 + m2 v2^2)/2` (J); `m1 v0^2/2` at `t = 0`,
    /// `-(1 - e^2) mu v0^2/2` lower after the contact (module doc).
    pub fn kinetic_energy(&self, t: f64) -> f64 {
        let (v1, v2) = (self.v1(t), self.v2(t));
        0.5 * (self.m1 * v1 * v1 + self.m2 * v2 * v2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{bisect, central, zeta_strategy};
    use proptest::prelude::*;

    fn collision(m1: f64, m2: f64, zeta: f64, model: ContactModel) -> HeadOnCollision {
        let kn = 200.0;
        let mu = reduced_mass(m1, m2);
        HeadOnCollision {
            m1,
            m2,
            kn,
            beta: zeta * critical_beta(kn, mu),
            v0: 0.01,
            model,
        }
    }

    fn masses() -> impl Strategy<Value = (f64, f64)> {
        (1e-3f64..1.0, 1e-3f64..1.0)
    }

    fn model() -> impl Strategy<Value = ContactModel> {
        prop_oneof![
            Just(ContactModel::PullingDashpot),
            Just(ContactModel::NoTension)
        ]
    }

    proptest! {
        /// During contact: `mu delta'' + c delta' + k delta = 0` and
        /// `m1 v1' = -F`, `m2 v2' = +F` by 8th-order central differences.
        /// Bound as in `testutil::central` with `|delta^(k)| <= Lambda^k v0/omega`
        /// (energy bound on `g`, `g'`), `Lambda = omega (1 + 2 zeta)`.
        #[test]
        fn overlap_and_velocities_solve_newton(
            (m1, m2) in masses(), zeta in zeta_strategy(), model in model(), frac in 0.0f64..1.0,
        ) {
            let p = collision(m1, m2, zeta, model);
            let (w, mu, v0) = (p.omega(), p.reduced_mass(), p.v0);
            let lambda = w * (1.0 + 2.0 * zeta);
            let h = 0.1 / lambda;
            let span = p.contact_duration().unwrap_or(10.0 / w);
            prop_assume!(span > 10.0 * h);
            let t = 4.0 * h + frac * (span - 8.0 * h);
            let m = v0 / w;
            let noise = 32.0 * f64::EPSILON * m;
            let d = central(|s| p.overlap(s), t, h, lambda, m, noise);
            let (k, c) = (p.kn, p.beta * p.kn);
            let residual = mu * d.d2 + c * d.d1 + k * p.overlap(t);
            let tol = mu * d.tol2 + c * d.tol1 + 2.0 * k * noise;
            prop_assert!(residual.abs() <= tol, "{residual} > {tol}");
            prop_assert!((d.d1 - p.overlap_rate(t)).abs() <= d.tol1 + w * noise);
            // Newton for each disk; velocities are v_cm ± (fraction) delta'.
            let f = p.contact_force(t);
            let vnoise = 32.0 * f64::EPSILON * v0;
            // v1^(k) = (m2/M) v0 g^(k+1), so |v1^(k)| <= Lambda^k (Lambda/omega) v0.
            let mv = v0 * lambda / w;
            let dv1 = central(|s| p.v1(s), t, h, lambda, mv, vnoise);
            let dv2 = central(|s| p.v2(s), t, h, lambda, mv, vnoise);
            let ftol = k * noise + c * w * noise;
            prop_assert!((m1 * dv1.d1 + f).abs() <= m1 * dv1.tol1 + ftol);
            prop_assert!((m2 * dv2.d1 - f).abs() <= m2 * dv2.tol1 + ftol);
        }

        /// Momentum is conserved to rounding: `m1 v1 + m2 v2` evaluates
        /// `M v_cm` plus `(m1 m2/M - m2 m1/M) delta'`, each term with a few
        /// ulps of `m1 v0`.
        #[test]
        fn momentum_is_conserved((m1, m2) in masses(), zeta in zeta_strategy(), model in model(), wt in 0.0f64..30.0) {
            let p = collision(m1, m2, zeta, model);
            let t = wt / p.omega();
            let p0 = m1 * p.v0;
            prop_assert!((p.momentum(t) - p0).abs() <= 8.0 * f64::EPSILON * (p0 + m2 * p.v0));
        }

        /// `KE_after - KE_before = -(1 - e^2) mu v0^2/2`. Rounding: KE is a sum
        /// of two squares of size `<= (m1 + m2) v0^2`; 16 ulps of that.
        #[test]
        fn energy_loss_matches_restitution((m1, m2) in masses(), zeta in zeta_strategy(), model in model()) {
            let p = collision(m1, m2, zeta, model);
            if let Some(e) = p.restitution() {
                let after = p.kinetic_energy(p.contact_duration().unwrap() * 1.5);
                let before = p.kinetic_energy(0.0);
                let ke0 = 0.5 * m1 * p.v0 * p.v0;
                prop_assert!((before - ke0).abs() <= 16.0 * f64::EPSILON * (m1 + m2) * p.v0 * p.v0);
                let loss = -(1.0 - e * e) * 0.5 * p.reduced_mass() * p.v0 * p.v0;
                prop_assert!((after - before - loss).abs() <= 16.0 * f64::EPSILON * (m1 + m2) * p.v0 * p.v0);
                let (v1, v2) = p.final_velocities().unwrap();
                prop_assert!((v1 - v2 + e * p.v0).abs() <= 8.0 * f64::EPSILON * p.v0);
            }
        }

        /// The closed-form `t_f = 2 A(zeta)/omega` against bisection on the
        /// force of the unconstrained solution. Bracket found by scanning
        /// with step `1/(16 Lambda)`, independent of the closed form.
        /// Tolerance: the root's conditioning `|dF| / |F'(t_f)|`, with force
        /// evaluation error 64 ulps of `k|delta| + c|delta'|`, plus 4 ulps of `t_f`.
        #[test]
        fn no_tension_end_matches_root_finder((m1, m2) in masses(), zeta in zeta_strategy()) {
            prop_assume!(zeta > 0.0);
            let p = collision(m1, m2, zeta, ContactModel::NoTension);
            let osc = p.oscillator();
            let (k, c, v0) = (p.kn, p.beta * p.kn, p.v0);
            let force = |t: f64| {
                let m = osc.unit_velocity(t);
                k * v0 * m.pos + c * v0 * m.vel
            };
            let step = 1.0 / (16.0 * p.omega() * (1.0 + 2.0 * zeta));
            // The bracket keeps the last sample with F > 0 itself: recomputing it as
            // `hi - step` can round onto the root (critical damping puts it exactly on a sample).
            let (mut lo, mut hi) = (0.0, step);
            while force(hi) > 0.0 {
                lo = hi;
                hi += step;
            }
            let root = bisect(force, lo, hi);
            let tf = p.contact_duration().unwrap();
            let m = osc.unit_velocity(tf);
            let slope = (k * v0 * m.vel + c * v0 * m.acc).abs();
            let df = 64.0 * f64::EPSILON * (k * v0 * m.pos.abs() + c * v0 * m.vel.abs());
            prop_assert!((root - tf).abs() <= df / slope + 4.0 * f64::EPSILON * tf, "{root} vs {tf}");
            // End state from the closed forms equals the solution at t_f.
            let e = p.restitution().unwrap();
            prop_assert!((m.vel + e).abs() <= 64.0 * f64::EPSILON);
            prop_assert!((v0 * m.pos - 2.0 * zeta * e * v0 / p.omega()).abs() <= 64.0 * f64::EPSILON * v0 / p.omega());
        }
    }

    #[test]
    fn pulling_dashpot_ends_at_half_damped_period_or_never() {
        let p = collision(0.2, 0.3, 0.4, ContactModel::PullingDashpot);
        let wd = damped_frequency(p.omega(), p.zeta()).unwrap();
        let te = p.contact_duration().unwrap();
        assert!((te - std::f64::consts::PI / wd).abs() <= 2.0 * f64::EPSILON * te);
        // g(t_e) = 0 to rounding, pulling force just before the end.
        assert!(
            p.oscillator().unit_velocity(te).pos.abs() <= 8.0 * f64::EPSILON * p.omega().recip()
        );
        assert!(p.contact_force(0.999 * te) < 0.0);
        let e = (-std::f64::consts::PI * 0.4 / (1.0f64 - 0.16).sqrt()).exp();
        assert!((p.restitution().unwrap() - e).abs() <= 8.0 * f64::EPSILON);
        // (zeta = 1 exactly is not reachable through beta = zeta beta_c in
        // floating point; 1 + 1e-12 is the critical case's neighbour.)
        for zeta in [1.0 + 1e-12, 3.0] {
            let p = collision(0.2, 0.3, zeta, ContactModel::PullingDashpot);
            assert_eq!(
                (p.contact_duration(), p.final_velocities(), p.restitution()),
                (None, None, None)
            );
            assert!(p.overlap(100.0 / p.omega()) > 0.0);
        }
    }

    #[test]
    fn undamped_models_coincide_and_exchange_velocities() {
        let a = collision(0.25, 0.25, 0.0, ContactModel::PullingDashpot);
        let b = HeadOnCollision {
            model: ContactModel::NoTension,
            ..a
        };
        let (ta, tb) = (a.contact_duration().unwrap(), b.contact_duration().unwrap());
        assert!((ta - tb).abs() <= 2.0 * f64::EPSILON * ta);
        assert!((ta - std::f64::consts::PI / a.omega()).abs() <= 2.0 * f64::EPSILON * ta);
        let (v1, v2) = a.final_velocities().unwrap();
        assert!(
            v1.abs() <= 4.0 * f64::EPSILON * a.v0 && (v2 - a.v0).abs() <= 4.0 * f64::EPSILON * a.v0
        );
    }

    #[test]
    fn no_tension_is_continuous_across_critical_damping() {
        // t_f and e are analytic in zeta with bounded slope near 1 (dA/dzeta = -1/3),
        // so a 1e-9 change moves them by ~1e-9 relative.
        let base = collision(0.2, 0.3, 1.0, ContactModel::NoTension);
        let (t1, e1) = (
            base.contact_duration().unwrap(),
            base.restitution().unwrap(),
        );
        assert!((t1 * base.omega() - 2.0).abs() <= 4.0 * f64::EPSILON);
        for d in [1e-9, -1e-9, 1e-12, -1e-12] {
            let p = collision(0.2, 0.3, 1.0 + d, ContactModel::NoTension);
            assert!((p.contact_duration().unwrap() / t1 - 1.0).abs() <= 2.0 * d.abs() + 1e-15);
            assert!((p.restitution().unwrap() / e1 - 1.0).abs() <= 4.0 * d.abs() + 1e-15);
            assert!(p.overlap(0.5 * t1) > 0.0 && p.contact_force(0.999 * t1) > 0.0);
        }
    }
}
