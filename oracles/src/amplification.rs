//! Per-mode amplification of the kernel's three dashpot methods, against the exact flow.
//!
//! One mode of a linear contact network: `x'' = -omega^2 x - gamma x'` (`gamma = c/m`, the
//! dashpots plus the global damping per unit mass, `zeta = gamma/(2 omega)`). The kernel's
//! cycle (thesis 3.7) holds the spring force at `x_n` over the velocity step from
//! `u_n = v_{n-1/2}` to `u_{n+1}`, then moves `x_{n+1} = x_n + h u_{n+1}`. Over that step the
//! velocity obeys `u' = -omega^2 x_n - gamma u`, whose terminal velocity is
//! `u* = -omega^2 x_n / gamma`. Each method advances it by a factor `R(z)`, `z = gamma h`:
//! `u_{n+1} = u* + R(z) (u_n - u*)`, i.e. (derived here)
//!
//! `u_{n+1} = R u_n - Phi(z) h omega^2 x_n`, `Phi(z) = (1 - R(z))/z`,
//!
//! so the one-step matrix on `(x_n, u_n)` is
//!
//! `A = [[1 - Phi (omega h)^2, h R], [-Phi omega^2 h, R]]`, `det A = R(z)`.
//!
//! - Lagged (thesis): the dashpot reads `u_n`, `u_{n+1} = u_n + h (-omega^2 x_n - gamma u_n)`:
//!   `R = 1 - z`, `Phi = 1` (explicit Euler on the velocity; first order, `|R| <= 1` only
//!   for `z <= 2`).
//! - Trapezoidal: `R = (1 - z/2)/(1 + z/2)`, `Phi = 1/(1 + z/2)`; `R -> -1` as `z -> infinity`.
//! - L-stable (three-stage SDIRK, `g = (3 + sqrt 3)/6`): `R = (1 + (3g - 1) z)/(1 + g z)^3`,
//!   `1 - R = z (1 + 3 g^2 z + g^3 z^2)/(1 + g z)^3` (expanding `(1 + g z)^3` and using
//!   `3 g - 1 + 1 = 3 g`), `Phi = (1 + 3 g^2 z + g^3 z^2)/(1 + g z)^3`; `R -> 0`.
//!
//! The exact flow over h has eigenvalues `e^{s h}`, `s = omega (-zeta +- sqrt(zeta^2 - 1))`,
//! whose product is `e^{-2 zeta omega h}`: per step the geometric mean of the two moduli is
//! `e^{-zeta omega h}`, and a method's is `sqrt(|det A|) = sqrt(|R(2 zeta omega h)|)`. So the
//! dashpot factor `R(z)` against `e^{-z}` is the per-mode amplification the damping sets; the
//! two moduli of `A` against the exact two show how it shares between the fast (dashpot) and
//! the slow (spring) mode. The global damping alpha of the kernel's lagged scheme is centred
//! (trapezoidal) even there; in the implicit methods it joins the dashpot matrix. A mode of
//! the scheme with alpha alone therefore follows the trapezoidal factor with `z = alpha h`.

use crate::discrete::Mat2;

/// A dashpot method of the kernel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DashpotMethod {
    /// The thesis's lagged explicit dashpot.
    Lagged,
    /// The trapezoidal (mean-velocity) implicit dashpot.
    Trapezoidal,
    /// The three-stage L-stable SDIRK dashpot.
    LStable,
}

/// Every method, in the order the reports list them.
pub const METHODS: [DashpotMethod; 3] = [
    DashpotMethod::Lagged,
    DashpotMethod::Trapezoidal,
    DashpotMethod::LStable,
];

/// `g = (3 + sqrt 3)/6` of the L-stable method.
pub const SDIRK_GAMMA: f64 = 0.788_675_134_594_812_9;

impl DashpotMethod {
    /// Name as in scene files (`time.damping`).
    pub fn name(self) -> &'static str {
        match self {
            DashpotMethod::Lagged => "lagged",
            DashpotMethod::Trapezoidal => "trapezoidal",
            DashpotMethod::LStable => "l_stable",
        }
    }

    /// The velocity factor `R(z)` of one step of `u' = -gamma u`, `z = gamma h >= 0`.
    pub fn factor(self, z: f64) -> f64 {
        match self {
            DashpotMethod::Lagged => 1.0 - z,
            DashpotMethod::Trapezoidal => (1.0 - 0.5 * z) / (1.0 + 0.5 * z),
            DashpotMethod::LStable => {
                let g = SDIRK_GAMMA;
                (1.0 + (3.0 * g - 1.0) * z) / (1.0 + g * z).powi(3)
            }
        }
    }

    /// `Phi(z) = (1 - R(z))/z`, formed without the `0/0` at `z = 0` (module doc).
    pub fn phi(self, z: f64) -> f64 {
        match self {
            DashpotMethod::Lagged => 1.0,
            DashpotMethod::Trapezoidal => 1.0 / (1.0 + 0.5 * z),
            DashpotMethod::LStable => {
                let g = SDIRK_GAMMA;
                (1.0 + 3.0 * g * g * z + g.powi(3) * z * z) / (1.0 + g * z).powi(3)
            }
        }
    }

    /// The one-step matrix on `(x_n, u_n)` of the mode `omega`, `zeta` at step `h`.
    pub fn matrix(self, omega: f64, zeta: f64, h: f64) -> Mat2 {
        let z = 2.0 * zeta * omega * h;
        let (r, phi) = (self.factor(z), self.phi(z));
        let w2 = omega * h * omega * h;
        [[1.0 - phi * w2, h * r], [-phi * omega * omega * h, r]]
    }

    /// The largest stable `omega h` of a mode with damping ratio `zeta >= 0` (derived here).
    /// Jury's conditions for `A`: `|det A| = |R| < 1` (true for `z > 0` while the lagged
    /// `z < 2`), `1 + det - trace = Phi (omega h)^2 > 0` (always), and
    /// `1 + det + trace = 2 (1 + R(z)) - Phi(z) (omega h)^2 > 0`, `z = 2 zeta omega h`. Lagged:
    /// `(omega h)^2 + 4 zeta omega h - 4 < 0`, i.e. `omega h < 2/(sqrt(1 + zeta^2) + zeta)`.
    /// Trapezoidal: `2 (1 + R)/Phi = 4`, i.e. `omega h < 2` whatever the damping. L-stable: the
    /// one root of the last condition, found by bisection (at `zeta = 0` it is 2, and it
    /// grows to about `4 zeta` for large `zeta`: the damping never lowers the spring's limit).
    pub fn max_stable_omega_dt(self, zeta: f64) -> f64 {
        match self {
            DashpotMethod::Lagged => 2.0 / ((1.0 + zeta * zeta).sqrt() + zeta),
            DashpotMethod::Trapezoidal => 2.0,
            DashpotMethod::LStable => {
                let margin = |w: f64| {
                    let z = 2.0 * zeta * w;
                    2.0 * (1.0 + self.factor(z)) - self.phi(z) * w * w
                };
                let (mut lo, mut hi) = (0.0, 2.0);
                while margin(hi) > 0.0 {
                    (lo, hi) = (hi, 2.0 * hi);
                }
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    if margin(mid) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                lo
            }
        }
    }

    /// The moduli of the two eigenvalues of [`Self::matrix`], larger first.
    pub fn moduli(self, omega: f64, zeta: f64, h: f64) -> (f64, f64) {
        moduli(&self.matrix(omega, zeta, h))
    }
}

/// The moduli of the eigenvalues of a real 2x2 matrix, larger first.
pub fn moduli(a: &Mat2) -> (f64, f64) {
    let t = a[0][0] + a[1][1];
    let d = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let disc = t * t - 4.0 * d;
    if disc < 0.0 {
        let r = d.sqrt();
        (r, r)
    } else {
        // The larger root without cancellation, the smaller from the product.
        let big = 0.5 * (t + t.signum() * disc.sqrt());
        if big == 0.0 {
            return (0.0, 0.0);
        }
        let small = d / big;
        let (a, b) = (big.abs(), small.abs());
        (a.max(b), a.min(b))
    }
}

/// The moduli of the exact flow's two eigenvalues over h, larger first (module doc).
pub fn exact_moduli(omega: f64, zeta: f64, h: f64) -> (f64, f64) {
    if zeta < 1.0 {
        let r = (-zeta * omega * h).exp();
        (r, r)
    } else {
        let root = (zeta * zeta - 1.0).sqrt();
        // zeta - root = 1/(zeta + root), formed without cancellation.
        let slow = omega * h / (zeta + root);
        let fast = omega * h * (zeta + root);
        ((-slow).exp(), (-fast).exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log_grid(lo: f64, hi: f64, per_decade: usize) -> Vec<f64> {
        let n = ((hi / lo).log10() * per_decade as f64).round() as usize;
        (0..=n)
            .map(|k| lo * 10f64.powf(k as f64 / per_decade as f64))
            .collect()
    }

    /// Each factor is one step of `u' = -gamma u` by its method, derived from the method's
    /// own equations (not from the closed forms above): the lagged `u+ = u - z u`; the
    /// trapezoidal `u+ - u = -z (u + u+)/2`; the SDIRK stages `Y_i = u - z sum_j a_ij Y_j`
    /// with the tableau of `dem_kernel::implicit` written out from `sqrt 3`.
    #[test]
    fn factors_are_one_step_of_each_method() {
        let r3 = 3f64.sqrt();
        let g = (3.0 + r3) / 6.0;
        assert!((g - SDIRK_GAMMA).abs() <= f64::EPSILON);
        let (a21, a31, a32) = (-g, (1.0 - r3) / 2.0, 1.0 / r3);
        for z in log_grid(1e-3, 1e3, 4) {
            let u = 1.0;
            let lagged = u - z * u;
            let trapezoidal = u * (1.0 - 0.5 * z) / (1.0 + 0.5 * z);
            let y1 = u / (1.0 + g * z);
            let y2 = (u - z * a21 * y1) / (1.0 + g * z);
            let y3 = (u - z * (a31 * y1 + a32 * y2)) / (1.0 + g * z);
            for (m, step) in [
                (DashpotMethod::Lagged, lagged),
                (DashpotMethod::Trapezoidal, trapezoidal),
                (DashpotMethod::LStable, y3),
            ] {
                let r = m.factor(z);
                assert!(
                    (r - step).abs() <= 1e-14 * (1.0 + step.abs()),
                    "{m:?} z {z}"
                );
                assert!((m.phi(z) * z - (1.0 - r)).abs() <= 1e-13, "{m:?} z {z}");
            }
        }
    }

    /// Order against `e^-z`: the error over `z^(p+1)` tends to a constant (the error
    /// constant): 1/2 for the lagged method (p = 1), 1/12 for the trapezoidal rule and
    /// 0.359 for the L-stable method (p = 2: the `z^3` coefficient of
    /// `(1 + (3g - 1) z)(1 - 3 g z + 6 g^2 z^2 - 10 g^3 z^3)`, plus 1/6).
    #[test]
    fn orders_and_error_constants() {
        let g = SDIRK_GAMMA;
        let cases = [
            (DashpotMethod::Lagged, 2, 0.5),
            (DashpotMethod::Trapezoidal, 3, 1.0 / 12.0),
            (
                DashpotMethod::LStable,
                3,
                (-10.0 * g.powi(3) + 6.0 * g * g * (3.0 * g - 1.0) + 1.0 / 6.0).abs(),
            ),
        ];
        for (m, power, constant) in cases {
            for z in [1e-3, 3e-4] {
                let c = (m.factor(z) - (-z).exp()).abs() / z.powi(power);
                assert!((c - constant).abs() <= 1e-2 * constant, "{m:?} z {z}: {c}");
            }
        }
    }

    /// L-stability and monotonicity of the L-stable factor: `0 < R <= 1` on `z` from 1e-6 to
    /// 1e8 and `R -> 0`; the trapezoidal factor tends to -1 and the lagged one leaves [-1, 1]
    /// at `z = 2`.
    #[test]
    fn l_stable_factor_is_positive_and_vanishes() {
        for z in log_grid(1e-6, 1e8, 8) {
            let r = DashpotMethod::LStable.factor(z);
            assert!(r > 0.0 && r <= 1.0, "z {z}: {r}");
        }
        assert!(DashpotMethod::LStable.factor(1e8) < 1e-7);
        assert!(DashpotMethod::Trapezoidal.factor(1e8) < -1.0 + 1e-7);
        assert!(DashpotMethod::Lagged.factor(2.0 + 1e-9) < -1.0);
    }

    /// The one-step matrix is the module doc's map: two steps of the recurrence
    /// `u+ = u* + R (u - u*)`, `x+ = x + h u+` from an arbitrary state agree with `A` applied;
    /// `det A = R`; and the lagged matrix equals the thesis cycle's
    /// [`crate::discrete::LinearRecurrence`] without global damping.
    #[test]
    fn matrix_is_the_recurrence() {
        let (omega, h) = (546.0, 1e-4);
        for zeta in [0.0, 0.3, 1.0, 41.0] {
            for m in METHODS {
                let a = m.matrix(omega, zeta, h);
                let gamma = 2.0 * zeta * omega;
                let (x, u) = (1e-4, -3e-3);
                let (u_next, x_next) = if gamma == 0.0 {
                    let u_next = u - h * omega * omega * x;
                    (u_next, x + h * u_next)
                } else {
                    let terminal = -omega * omega * x / gamma;
                    let u_next = terminal + m.factor(gamma * h) * (u - terminal);
                    (u_next, x + h * u_next)
                };
                let mapped = [a[0][0] * x + a[0][1] * u, a[1][0] * x + a[1][1] * u];
                assert!(
                    (mapped[0] - x_next).abs() <= 1e-12 * x.abs(),
                    "{m:?} {zeta}"
                );
                assert!(
                    (mapped[1] - u_next).abs() <= 1e-12 * u.abs(),
                    "{m:?} {zeta}"
                );
                let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
                assert!((det - m.factor(gamma * h)).abs() <= 1e-12);
            }
        }
        let lagged = DashpotMethod::Lagged.matrix(omega, 0.3, h);
        let thesis = crate::discrete::LinearRecurrence {
            omega2: omega * omega,
            c_over_m: 2.0 * 0.3 * omega,
            alpha: 0.0,
            f_over_m: 0.0,
            dt: h,
        }
        .matrix();
        for (a, b) in lagged.iter().flatten().zip(thesis.iter().flatten()) {
            assert!((a - b).abs() <= 1e-15 * (1.0 + b.abs()));
        }
    }

    /// At each method's stability limit the larger modulus of `A` crosses 1: just below it is
    /// at most 1, just above it exceeds 1. The lagged limit is the thesis cycle's
    /// ([`crate::discrete::LinearRecurrence::max_stable_dt`]); the trapezoidal one is 2 for
    /// every zeta; the L-stable one is 2 undamped and never below it.
    #[test]
    fn stability_limits_are_where_a_modulus_reaches_one() {
        let omega = 546.0;
        for zeta in [0.0, 0.1, 1.0, 5.0, 41.0, 1e3] {
            for m in METHODS {
                let w = m.max_stable_omega_dt(zeta);
                let (below, _) = m.moduli(omega, zeta, 0.999 * w / omega);
                let (above, _) = m.moduli(omega, zeta, 1.001 * w / omega);
                assert!(
                    below <= 1.0 + 1e-12 && above > 1.0,
                    "{m:?} zeta {zeta}: {w}"
                );
                if m == DashpotMethod::LStable {
                    assert!(w >= 2.0 - 1e-12, "zeta {zeta}: {w}");
                }
            }
            let thesis = crate::discrete::LinearRecurrence {
                omega2: omega * omega,
                c_over_m: 2.0 * zeta * omega,
                alpha: 0.0,
                f_over_m: 0.0,
                dt: 1e-4,
            }
            .max_stable_dt();
            let lagged = DashpotMethod::Lagged.max_stable_omega_dt(zeta) / omega;
            assert!((lagged - thesis).abs() <= 1e-12 * thesis, "zeta {zeta}");
            assert_eq!(DashpotMethod::Trapezoidal.max_stable_omega_dt(zeta), 2.0);
        }
        assert!((DashpotMethod::LStable.max_stable_omega_dt(0.0) - 2.0).abs() <= 1e-12);
    }

    /// The exact moduli are those of `e^{s h}` for the roots of `s^2 + 2 zeta omega s +
    /// omega^2 = 0`, checked by substituting the roots; their product is `e^{-2 zeta omega h}`.
    #[test]
    fn exact_moduli_solve_the_characteristic_equation() {
        let (omega, h) = (546.0, 1e-4);
        for zeta in [0.1, 0.99, 1.5, 41.0, 1e4] {
            let (a, b) = exact_moduli(omega, zeta, h);
            assert!((a * b - (-2.0 * zeta * omega * h).exp()).abs() <= 1e-12 * a * b);
            if zeta > 1.0 {
                // (At zeta = 1e4 the fast modulus e^-1092 underflows to 0: nothing to check.)
                for modulus in [a, b].into_iter().filter(|m| *m > 0.0) {
                    let s = modulus.ln() / h;
                    let residual = s * s + 2.0 * zeta * omega * s + omega * omega;
                    let scale = (2.0 * zeta * omega * s).abs() + omega * omega;
                    assert!(residual.abs() <= 1e-8 * scale, "zeta {zeta}");
                }
            }
        }
    }
}
