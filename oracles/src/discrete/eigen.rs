//! Eigenvalues of the one-step matrix, `A^p` in closed form, and the exact
//! stability limit.
//!
//! Derived here. With `D = 1 + alpha dt/2`, `tau = 2 - gamma dt - omega^2 dt^2`:
//!
//! * trace `T = tau / D`, determinant `Delta = (1 - alpha dt/2 - gamma dt)/D`;
//! * `4 Delta - T^2 = dt^2 Q / D^2` with, expanding and cancelling exactly,
//!   `Q = 4 omega^2 - (alpha + gamma)^2 - omega^2 dt (2 gamma + omega^2 dt)`,
//!   the discrete analogue of `4 omega_d^2`; `Q` is formed directly so that
//!   no `O(1)` terms cancel for small `dt`.
//! * `Q > 0`: complex pair `r e^{± i theta}`, `r = sqrt(Delta)`,
//!   `theta = atan2(dt sqrt(Q), tau)`. `Q <= 0`: real pair `(T ± dt sqrt(-Q)/D)/2`.
//!
//! Cayley–Hamilton: `A^p = U_p A - Delta U_{p-1} I` where
//! `U_p = (l1^p - l2^p)/(l1 - l2)` (`U_0 = 0`, `U_1 = 1`,
//! `U_{p+1} = T U_p - Delta U_{p-1}`). It is evaluated without the
//! `0/0` of a double root: with `sigma = sign(T)`,
//! `U_p = sigma^{p-1} r^{p-1} sin(p theta')/sin(theta')` (complex,
//! `theta' = atan2(dt sqrt Q, |tau|)`), or
//! `U_p = sigma^{p-1} mu1^{p-1} (1 - rho^p)/(1 - rho)` (real, `mu1` the larger
//! modulus, `rho = mu2/mu1`, `w = 1 - rho = dt sqrt(-Q)/(D mu1)` formed directly,
//! `1 - rho^p = -expm1(p ln(1 - w))` for `w < 1/2`, `rho = 1 - w` exactly
//! otherwise, so `U_1 = 1` to rounding). Both tend to
//! `p mu1^{p-1}` at the double root.
//!
//! Stability (Jury: `|Delta| < 1`, `|T| < 1 + Delta`): `1 + Delta - T = omega^2 dt^2/D > 0`,
//! `Delta < 1` iff `(alpha + gamma) dt > 0`, `Delta > -1` iff `gamma dt < 2`, and
//! `1 + Delta + T = (4 - 2 gamma dt - omega^2 dt^2)/D > 0` iff
//! `dt < 4/(sqrt(4 omega^2 + gamma^2) + gamma) = (2/omega)(sqrt(1 + zeta^2) - zeta)`,
//! `zeta = gamma/(2 omega)`, which also implies `gamma dt < 2`. The limit does
//! not depend on `alpha`: global damping neither lowers nor raises it, and with
//! `c = 0` it is `2/omega`, the undamped limit.

use super::mat2::{Mat2, IDENTITY};
use super::recurrence::LinearRecurrence;

/// Eigenvalues of the one-step matrix `A`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eigenvalues {
    /// `r e^{± i theta}`, `theta` in `(0, pi)`: the discrete motion oscillates.
    Complex {
        /// `r = sqrt(det A)`, the per-step amplitude factor.
        modulus: f64,
        /// `theta`, the discrete phase advance per step (rad).
        angle: f64,
    },
    /// Two real eigenvalues, `|larger| >= |smaller|`.
    Real {
        /// The eigenvalue of larger modulus.
        larger: f64,
        /// The eigenvalue of smaller modulus.
        smaller: f64,
    },
}

impl LinearRecurrence {
    /// `tau = 2 - gamma dt - omega^2 dt^2 = D trace(A)`.
    fn tau(&self) -> f64 {
        2.0 - self.c_over_m * self.dt - self.omega2 * self.dt * self.dt
    }

    /// `Q = 4 omega^2 - (alpha + gamma)^2 - omega^2 dt (2 gamma + omega^2 dt)`,
    /// with `4 det A - trace(A)^2 = dt^2 Q / D^2` (module doc).
    fn q(&self) -> f64 {
        let ag = self.alpha + self.c_over_m;
        let w2dt = self.omega2 * self.dt;
        4.0 * self.omega2 - ag * ag - w2dt * (2.0 * self.c_over_m + w2dt)
    }

    /// `trace(A) = (2 - gamma dt - omega^2 dt^2)/(1 + alpha dt/2)`.
    pub fn trace(&self) -> f64 {
        self.tau() / self.d()
    }

    /// `det(A) = (1 - alpha dt/2 - gamma dt)/(1 + alpha dt/2)`.
    pub fn determinant(&self) -> f64 {
        self.p_minus_gamma_dt() / self.d()
    }

    /// Eigenvalues of `A` (module doc).
    pub fn eigenvalues(&self) -> Eigenvalues {
        let q = self.q();
        if q > 0.0 {
            Eigenvalues::Complex {
                modulus: self.determinant().sqrt(),
                angle: (self.dt * q.sqrt()).atan2(self.tau()),
            }
        } else {
            let (mu1, mu2) = self.real_moduli(q);
            let sign = if self.tau() < 0.0 { -1.0 } else { 1.0 };
            Eigenvalues::Real {
                larger: sign * mu1,
                smaller: sign * mu2,
            }
        }
    }

    /// For `Q <= 0`: `mu1 = (|T| + dt sqrt(-Q)/D)/2` and `mu2 = det/mu1`.
    fn real_moduli(&self, q: f64) -> (f64, f64) {
        let mu1 = 0.5 * (self.tau().abs() + self.dt * (-q).sqrt()) / self.d();
        (mu1, self.determinant() / mu1)
    }

    /// Spectral radius `max |lambda|`; the iterates decay iff it is `< 1`.
    pub fn spectral_radius(&self) -> f64 {
        match self.eigenvalues() {
            Eigenvalues::Complex { modulus, .. } => modulus,
            Eigenvalues::Real { larger, .. } => larger.abs(),
        }
    }

    /// Discrete phase advance per step `theta` (`None` for real eigenvalues).
    /// For small `dt` and `alpha = gamma = 0`: `theta = 2 arcsin(omega dt/2)`.
    pub fn phase_per_step(&self) -> Option<f64> {
        match self.eigenvalues() {
            Eigenvalues::Complex { angle, .. } => Some(angle),
            Eigenvalues::Real { .. } => None,
        }
    }

    /// Largest stable time step `4/(sqrt(4 omega^2 + gamma^2) + gamma)
    /// = (2/omega)(sqrt(1 + zeta^2) - zeta)`, for any `alpha >= 0`
    /// (module doc; stable means spectral radius `< 1`, or `= 1` with
    /// `alpha = gamma = 0`). Depends only on `omega2` and `c_over_m`.
    pub fn max_stable_dt(&self) -> f64 {
        let g = self.c_over_m;
        4.0 / ((4.0 * self.omega2 + g * g).sqrt() + g)
    }

    /// `U_p = (l1^p - l2^p)/(l1 - l2)` without `0/0` (module doc).
    fn lucas_u(&self, p: u64) -> f64 {
        if p == 0 {
            return 0.0;
        }
        let q = self.q();
        let odd = (p - 1) % 2 == 1;
        let sign = if self.tau() < 0.0 && odd { -1.0 } else { 1.0 };
        let (pf, pm1) = (p as f64, (p - 1) as f64);
        if q > 0.0 {
            let theta = (self.dt * q.sqrt()).atan2(self.tau().abs());
            sign * self.determinant().powf(0.5 * pm1) * (pf * theta).sin() / theta.sin()
        } else {
            let (mu1, _) = self.real_moduli(q);
            let w = self.dt * (-q).sqrt() / (self.d() * mu1); // 1 - rho
            let rho = 1.0 - w; // exact for w in [1/2, 2] (Sterbenz)
            let geometric = if w == 0.0 {
                pf
            } else if w < 0.5 {
                -(pf * (-w).ln_1p()).exp_m1() / w
            } else {
                let parity = if rho < 0.0 && p % 2 == 1 { -1.0 } else { 1.0 };
                (1.0 - parity * rho.abs().powf(pf)) / w
            };
            sign * mu1.powf(pm1) * geometric
        }
    }

    /// Cayley–Hamilton coefficients `(c1, c0)` with `A^p = c1 A + c0 I`:
    /// `c1 = U_p`, `c0 = -det(A) U_{p-1}` (`(0, 1)` for `p = 0`). Module doc.
    pub fn power_coefficients(&self, p: u64) -> (f64, f64) {
        if p == 0 {
            (0.0, 1.0)
        } else {
            (self.lucas_u(p), -self.determinant() * self.lucas_u(p - 1))
        }
    }

    /// `A^p = c1 A + c0 I` from the eigenvalues (module doc).
    pub fn matrix_power_eigen(&self, p: u64) -> Mat2 {
        let (c1, c0) = self.power_coefficients(p);
        let a = self.matrix();
        let e = |i: usize, j: usize| c1 * a[i][j] + c0 * IDENTITY[i][j];
        [[e(0, 0), e(0, 1)], [e(1, 0), e(1, 1)]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Non-dimensional recurrence (omega = 1) with step `h` and damping ratios.
    fn rec(h: f64, zeta: f64, alpha: f64) -> LinearRecurrence {
        LinearRecurrence {
            omega2: 1.0,
            c_over_m: 2.0 * zeta,
            alpha,
            f_over_m: 1.0,
            dt: h,
        }
    }

    proptest! {
        /// Trace, determinant and `Q` against the matrix entries; the
        /// eigenvalues against the characteristic polynomial. Rounding: each
        /// compared quantity is a sum of O(1) terms, 16 ulps of their size.
        #[test]
        fn invariants_match_the_matrix(h in 1e-4f64..2.0, zeta in 0.0f64..3.0, alpha in 0.0f64..3.0) {
            let r = rec(h, zeta, alpha);
            let a = r.matrix();
            let (t, det) = (r.trace(), r.determinant());
            let size = 1.0 + a[0][0].abs() + a[1][1].abs() + (a[0][1] * a[1][0]).abs();
            prop_assert!((t - (a[0][0] + a[1][1])).abs() <= 16.0 * f64::EPSILON * size);
            prop_assert!((det - (a[0][0] * a[1][1] - a[0][1] * a[1][0])).abs() <= 16.0 * f64::EPSILON * size);
            let d = r.d();
            let direct = 4.0 * det - t * t;
            // Both sides cancel: allow 16 ulps of the terms of each.
            let ag = alpha + 2.0 * zeta;
            let q_terms = h * h * (4.0 + ag * ag + h * (4.0 * zeta + h)) / (d * d);
            let tol = 16.0 * f64::EPSILON * (4.0 * det.abs() + t * t + q_terms);
            prop_assert!((direct - h * h * r.q() / (d * d)).abs() <= tol);
            match r.eigenvalues() {
                Eigenvalues::Complex { modulus, angle } => {
                    prop_assert!((2.0 * modulus * angle.cos() - t).abs() <= 16.0 * f64::EPSILON * size);
                    prop_assert!((modulus * modulus - det).abs() <= 16.0 * f64::EPSILON * size);
                }
                Eigenvalues::Real { larger, smaller } => {
                    prop_assert!((larger + smaller - t).abs() <= 16.0 * f64::EPSILON * size);
                    prop_assert!((larger * smaller - det).abs() <= 16.0 * f64::EPSILON * size);
                    prop_assert!(larger.abs() >= smaller.abs());
                }
            }
        }

        /// The closed-form limit against the eigenvalues: just below it the
        /// spectral radius is `<= 1` (rounding allowance 1e-12), just above `> 1`.
        #[test]
        fn max_stable_dt_is_the_spectral_boundary(zeta in 0.0f64..5.0, alpha in 0.0f64..3.0) {
            let dt_max = rec(1.0, zeta, alpha).max_stable_dt();
            let closed = 2.0 * ((1.0 + zeta * zeta).sqrt() - zeta);
            prop_assert!((dt_max - closed).abs() <= 64.0 * f64::EPSILON * (1.0 + zeta));
            let below = rec(dt_max * (1.0 - 1e-6), zeta, alpha).spectral_radius();
            let above = rec(dt_max * (1.0 + 1e-6), zeta, alpha).spectral_radius();
            prop_assert!(below <= 1.0 + 1e-12, "below: {below}");
            prop_assert!(above > 1.0, "above: {above}");
        }

        /// Cayley–Hamilton closed form against the recurrence
        /// `U_{p+1} = T U_p - det U_{p-1}` in f64 for small `p`; the
        /// recurrence has rounding growing like `p^2 eps max|U|` at a double
        /// root, so 8 p^2 ulps of `max_j |U_j|`.
        #[test]
        fn lucas_sequence_matches_its_recurrence(h_frac in 1e-3f64..0.999, zeta in 0.0f64..3.0, alpha in 0.0f64..1.0) {
            let r = rec(h_frac * rec(1.0, zeta, alpha).max_stable_dt(), zeta, alpha);
            let (t, det) = (r.trace(), r.determinant());
            let (mut prev, mut cur) = (0.0f64, 1.0f64);
            let mut peak = 1.0f64;
            for p in 1..60u64 {
                let tol = 8.0 * (p * p) as f64 * f64::EPSILON * peak;
                prop_assert!((r.lucas_u(p) - cur).abs() <= tol, "p={p}: {} vs {cur}", r.lucas_u(p));
                (prev, cur) = (cur, t * cur - det * prev);
                peak = peak.max(cur.abs());
            }
        }
    }

    #[test]
    fn global_damping_only_with_c_zero_keeps_the_undamped_limit() {
        for alpha in [0.0, 0.5, 5.0] {
            let r = rec(1.0, 0.0, alpha);
            assert_eq!(r.max_stable_dt(), 2.0);
            assert!(rec(1.999, 0.0, alpha).spectral_radius() <= 1.0 + 1e-12);
            assert!(rec(2.001, 0.0, alpha).spectral_radius() > 1.0);
        }
    }

    #[test]
    fn undamped_phase_is_two_arcsin_half_step() {
        // alpha = gamma = 0: cos(theta) = 1 - h^2/2, i.e. theta = 2 arcsin(h/2).
        for h in [1e-4, 0.1, 1.0, 1.9] {
            let theta = rec(h, 0.0, 0.0).phase_per_step().unwrap();
            assert!((theta - 2.0 * (h / 2.0).asin()).abs() <= 4.0 * f64::EPSILON * theta);
        }
    }
}
