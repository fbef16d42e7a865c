//! The linear damped oscillator `x'' + 2 zeta omega x' + omega^2 x = 0`,
//! written with functions that are entire in `q = omega_d^2 = omega^2 (1 - zeta^2)`.
//!
//! Derived here (standard, cf. thesis section 5.1.1). With `a = zeta omega`
//! the characteristic roots are `-a ± sqrt(-q)`, so every solution is
//! `e^{-a t} (A C(q,t) + B S(q,t))` with
//!
//! * `S(q,t) = sin(sqrt(q) t)/sqrt(q)`, `t`, `sinh(sqrt(-q) t)/sqrt(-q)` for `q > 0, = 0, < 0`,
//! * `C(q,t) = cos(sqrt(q) t)`, `1`, `cosh(sqrt(-q) t)`,
//!
//! both entire in `q` (`S = t sum (-q t^2)^k/(2k+1)!`, `C = sum (-q t^2)^k/(2k)!`),
//! with `S' = C`, `C' = -q S`. The three fundamental solutions used here are
//!
//! * unit velocity (`x(0)=0, x'(0)=1`): `g = e^{-at} S`, `g' = e^{-at}(C - a S)`,
//! * unit displacement (`x(0)=1, x'(0)=0`): `h = e^{-at}(C + a S)`, `h' = -omega^2 g`,
//! * unit step (`x'' + 2 zeta omega x' + omega^2 x = omega^2`, `x(0)=x'(0)=0`): `u = 1 - h`, `u' = omega^2 g`.
//!
//! No formula divides by `sqrt(|q|)` where it can vanish, so the same code is
//! exact at `zeta = 1` and continuous across it. In the over-damped regime
//! with `|q| t^2 >= 1` the functions are evaluated as sums of the two decaying
//! exponentials `e^{r1 t}`, `e^{r2 t}` with `r1 = -omega/(zeta + s)` (the
//! cancellation-free form of `omega(-zeta + s)`), `r2 = -omega(zeta + s)`,
//! `s = sqrt(zeta^2 - 1)`, so nothing overflows for large `zeta omega t`.

use crate::derived::damped_frequency_squared;

/// Below this value of `|q| t^2` the Taylor series of `S` and `C` is used.
const SERIES_LIMIT: f64 = 1.0;
/// Terms of the series; the first omitted term is at most `1/22! < 1e-21`
/// relative to the leading one when `|q| t^2 < 1`.
const SERIES_TERMS: u32 = 11;
/// Terms of the unit-step Taylor series in `t`; the first omitted term is at
/// most `(Lambda t)^24 / 24! < 2e-24` (`Lambda t <= 1`, see `step_series`).
const STEP_SERIES_TERMS: u32 = 24;

/// `sum_{k < SERIES_TERMS} y^k / (2k + offset)!` for `offset` 0 or 1, by Horner.
fn even_odd_series(y: f64, offset: u32) -> f64 {
    (1..SERIES_TERMS).rev().fold(1.0, |acc, k| {
        let n = 2 * k + offset;
        1.0 + y * acc / f64::from((n - 1) * n)
    })
}

/// `S(q, t)`: `sin(sqrt(q) t)/sqrt(q)` (`q > 0`), `t` (`q = 0`),
/// `sinh(sqrt(-q) t)/sqrt(-q)` (`q < 0`); entire in `q`.
///
/// Derived here (module doc). For `|q| t^2 < 1` the series
/// `t sum_k (-q t^2)^k / (2k+1)!` is summed (relative truncation below 1e-21);
/// otherwise the trigonometric/hyperbolic form is used (it overflows only
/// when `sqrt(-q) t > 710`, a regime [`DampedOscillator`] never sends here).
pub fn s_entire(q: f64, t: f64) -> f64 {
    let z = q * t * t;
    if z.abs() < SERIES_LIMIT {
        t * even_odd_series(-z, 1)
    } else if q > 0.0 {
        let w = q.sqrt();
        (w * t).sin() / w
    } else {
        let w = (-q).sqrt();
        (w * t).sinh() / w
    }
}

/// `C(q, t)`: `cos(sqrt(q) t)` (`q > 0`), `1` (`q = 0`), `cosh(sqrt(-q) t)`
/// (`q < 0`); entire in `q`. Derived here (module doc); series
/// `sum_k (-q t^2)^k / (2k)!` for `|q| t^2 < 1`, as in [`s_entire`].
pub fn c_entire(q: f64, t: f64) -> f64 {
    let z = q * t * t;
    if z.abs() < SERIES_LIMIT {
        even_odd_series(-z, 0)
    } else if q > 0.0 {
        (q.sqrt() * t).cos()
    } else {
        ((-q).sqrt() * t).cosh()
    }
}

/// A solution value with its first and second time derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// `x(t)`.
    pub pos: f64,
    /// `x'(t)`.
    pub vel: f64,
    /// `x''(t)`.
    pub acc: f64,
}

/// The oscillator `x'' + 2 zeta omega x' + omega^2 x = 0`, `omega > 0`,
/// `zeta >= 0`; solutions are meant for `t >= 0`.
///
/// Source: the equation of motion of thesis section 5.1.1 divided by `m`
/// (`omega = sqrt(k/m)`, `zeta = beta k / (2 sqrt(k m))`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedOscillator {
    /// Natural circular frequency `omega` (rad/s).
    pub omega: f64,
    /// Damping ratio `zeta` (dimensionless).
    pub zeta: f64,
}

/// The pair `(g, g', h)` from which all three fundamental solutions follow.
struct Basis {
    g: f64,
    g_dot: f64,
    h: f64,
}

impl DampedOscillator {
    /// `(g, g', h)` at `t` (module doc).
    fn basis(&self, t: f64) -> Basis {
        let (omega, zeta) = (self.omega, self.zeta);
        let q = damped_frequency_squared(omega, zeta);
        let a = zeta * omega;
        if q < 0.0 && -q * t * t >= SERIES_LIMIT {
            // Over-damped: g = (e1 - e2)/(r1 - r2) = e1 (1 - e^{-2 s omega t})/(2 s omega),
            // g' = e2 + r1 g, h = e1 - r1 g (both identities checked by
            // substituting g; no subtraction of nearly equal terms).
            let s = ((zeta - 1.0) * (zeta + 1.0)).sqrt();
            let r1 = -omega / (zeta + s);
            let r2 = -omega * (zeta + s);
            let two_s_omega = 2.0 * s * omega;
            let e1 = (r1 * t).exp();
            let g = e1 * -(-two_s_omega * t).exp_m1() / two_s_omega;
            Basis {
                g,
                g_dot: (r2 * t).exp() + r1 * g,
                h: e1 - r1 * g,
            }
        } else {
            let decay = (-a * t).exp();
            let es = decay * s_entire(q, t);
            let ec = decay * c_entire(q, t);
            Basis {
                g: es,
                g_dot: ec - a * es,
                h: ec + a * es,
            }
        }
    }

    /// Unit-velocity solution `x(0) = 0, x'(0) = 1`:
    /// `g = e^{-zeta omega t} S(q,t)`, `g' = e^{-zeta omega t}(C - zeta omega S)`,
    /// `g'' = -2 zeta omega g' - omega^2 g`. Derived here (module doc).
    pub fn unit_velocity(&self, t: f64) -> Motion {
        let b = self.basis(t);
        let w2 = self.omega * self.omega;
        Motion {
            pos: b.g,
            vel: b.g_dot,
            acc: -2.0 * self.zeta * self.omega * b.g_dot - w2 * b.g,
        }
    }

    /// Unit-displacement solution `x(0) = 1, x'(0) = 0`:
    /// `h = e^{-zeta omega t}(C + zeta omega S)`, `h' = -omega^2 g`,
    /// `h'' = -omega^2 g'`. Derived here (module doc); the thesis's `y(t)` of
    /// section 5.1.1 is `(m g / k) h(t)`.
    pub fn unit_displacement(&self, t: f64) -> Motion {
        let b = self.basis(t);
        let w2 = self.omega * self.omega;
        Motion {
            pos: b.h,
            vel: -w2 * b.g,
            acc: -w2 * b.g_dot,
        }
    }

    /// Unit-step solution of the forced problem
    /// `x'' + 2 zeta omega x' + omega^2 x = omega^2`, `x(0) = x'(0) = 0`:
    /// `x = 1 - h`, `x' = omega^2 g`, `x'' = omega^2 g'`.
    ///
    /// Derived here: `x - 1` solves the homogeneous equation with
    /// `x(0) - 1 = -1`, `x'(0) = 0`, so it is `-h`. A constant force is
    /// therefore only a shift: `x = x_s (1 - h)` with `x_s = force/(m omega^2)`.
    /// For `Lambda t <= 1` (`Lambda = omega (1 + 2 zeta)`) the value is summed
    /// from its Taylor series so that it keeps full relative accuracy as
    /// `x ~ (omega t)^2 / 2 -> 0`; beyond that `1 - h` is formed directly.
    pub fn unit_step(&self, t: f64) -> Motion {
        let b = self.basis(t);
        let w2 = self.omega * self.omega;
        let lambda_t = self.omega * (1.0 + 2.0 * self.zeta) * t.abs();
        Motion {
            pos: if lambda_t <= 1.0 {
                self.step_series(t)
            } else {
                1.0 - b.h
            },
            vel: w2 * b.g,
            acc: w2 * b.g_dot,
        }
    }

    /// Taylor series of the unit step: `x = sum_{n>=2} d_n` with
    /// `d_2 = (omega t)^2/2` and, from the ODE, for `n >= 1`
    /// `(n+2)(n+1) d_{n+2} = -2 zeta omega t (n+1) d_{n+1} - (omega t)^2 d_n`.
    /// Since `x - 1 = -h` solves the homogeneous equation, whose companion
    /// matrix in the variables `(x, x'/omega)` has infinity norm
    /// `Lambda = omega (1 + 2 zeta)`, `|d_n| <= (Lambda t)^n / n!`.
    fn step_series(&self, t: f64) -> f64 {
        let wt = self.omega * t;
        let two_at = 2.0 * self.zeta * wt;
        let (mut prev, mut cur) = (0.0, 0.5 * wt * wt); // d_1, d_2
        let mut sum = cur;
        for n in 1..STEP_SERIES_TERMS {
            let next =
                -(two_at * f64::from(n + 1) * cur + wt * wt * prev) / f64::from((n + 2) * (n + 1));
            (prev, cur) = (cur, next);
            sum += cur;
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{central, zeta_strategy};
    use proptest::prelude::*;

    /// Check one solution family: analytic derivatives against 8th-order
    /// central differences of `pos`, the ODE residual of those differences,
    /// and the initial conditions. `forcing` is the right-hand side.
    fn check_family(osc: DampedOscillator, t: f64, f: impl Fn(f64) -> Motion, forcing: f64) {
        let (w, z) = (osc.omega, osc.zeta);
        // |x^(k)| <= Lambda^k max(|x - x_p|, |x'|/omega) with Lambda = omega(1 + 2 zeta)
        // (companion matrix norm, see `step_series`); x_p = forcing/omega^2 the particular part.
        let lambda = w * (1.0 + 2.0 * z);
        let h = 0.1 / lambda;
        let xp = forcing / (w * w);
        let env = (-4..=4)
            .map(|j| {
                let m = f(t + f64::from(j) * h);
                (m.pos - xp).abs().max(m.vel.abs() / w)
            })
            .fold(0.0, f64::max);
        // Evaluation noise: the oracle's terms are bounded by `env` plus the
        // constant `xp`; allow 32 ulps of that.
        let noise = 32.0 * f64::EPSILON * (env + xp.abs());
        let d = central(|s| f(s).pos, t, h, lambda, env, noise);
        let m = f(t);
        assert!(
            (d.d1 - m.vel).abs() <= d.tol1 + noise * w,
            "vel {} vs {}",
            d.d1,
            m.vel
        );
        assert!(
            (d.d2 - m.acc).abs() <= d.tol2 + noise * w * w,
            "acc {} vs {}",
            d.d2,
            m.acc
        );
        let residual = d.d2 + 2.0 * z * w * d.d1 + w * w * m.pos - forcing;
        let tol = d.tol2 + 2.0 * z * w * d.tol1 + 2.0 * w * w * noise;
        assert!(residual.abs() <= tol, "residual {residual} > {tol}");
    }

    proptest! {
        #[test]
        fn fundamental_solutions_solve_the_ode(
            omega in 1e-1f64..1e4,
            zeta in zeta_strategy(),
            periods in 0.0f64..5.0,
        ) {
            let osc = DampedOscillator { omega, zeta };
            let h = 0.1 / (omega * (1.0 + 2.0 * zeta));
            let t = 4.0 * h + periods * std::f64::consts::TAU / omega;
            check_family(osc, t, |s| osc.unit_velocity(s), 0.0);
            check_family(osc, t, |s| osc.unit_displacement(s), 0.0);
            check_family(osc, t, |s| osc.unit_step(s), omega * omega);
        }

        #[test]
        fn initial_conditions_hold(omega in 1e-1f64..1e4, zeta in zeta_strategy()) {
            let osc = DampedOscillator { omega, zeta };
            let (v, d, s) = (osc.unit_velocity(0.0), osc.unit_displacement(0.0), osc.unit_step(0.0));
            prop_assert_eq!((v.pos, v.vel), (0.0, 1.0));
            prop_assert_eq!((d.pos, d.vel), (1.0, 0.0));
            prop_assert_eq!((s.pos, s.vel), (0.0, 0.0));
        }

        /// Continuity across zeta = 1. Derived bound: `x_zeta = dx/dzeta`
        /// solves the ODE forced by `-2 omega x'`, so by variation of constants
        /// with `|g| <= t` and `|x'| <= sqrt(E0)` (energy `x'^2 + omega^2 x^2`
        /// is non-increasing) `|x_zeta| <= omega t^2 sqrt(E0)`; `E0 = 1` for the
        /// unit velocity solution. The rounding allowance is 64 ulps of the
        /// terms' size `(1 + omega t) e^{-omega t}/omega`.
        #[test]
        fn continuous_across_critical_damping(omega in 1e-1f64..1e4, wt in 0.0f64..10.0) {
            let t = wt / omega;
            let at_one = DampedOscillator { omega, zeta: 1.0 }.unit_velocity(t).pos;
            prop_assert!((at_one - t * (-wt).exp()).abs() <= 4.0 * f64::EPSILON * t);
            let terms = (1.0 + wt) * (-wt).exp() / omega;
            for d in [1e-9, -1e-9, 1e-12, -1e-12] {
                let near = DampedOscillator { omega, zeta: 1.0 + d }.unit_velocity(t).pos;
                let bound = omega * t * t * d.abs() + 64.0 * f64::EPSILON * terms;
                prop_assert!((near - at_one).abs() <= bound, "d={d}: {near} vs {at_one}");
            }
        }
    }

    #[test]
    fn series_and_closed_forms_agree_at_the_switch() {
        // At |q| t^2 = 1 both branches are accurate; they must agree to a few ulps.
        for q in [1.0, -1.0] {
            let t = 1.0;
            let series_s = t * even_odd_series(-q * t * t, 1);
            let series_c = even_odd_series(-q * t * t, 0);
            assert!((s_entire(q, t) - series_s).abs() <= 4.0 * f64::EPSILON);
            assert!((c_entire(q, t) - series_c).abs() <= 4.0 * f64::EPSILON * 2.0);
        }
        assert_eq!(s_entire(0.0, 2.5), 2.5);
        assert_eq!(c_entire(0.0, 2.5), 1.0);
    }

    #[test]
    fn heavy_over_damping_does_not_overflow_and_decays_on_the_slow_root() {
        // zeta = 100: cosh(s omega t) alone would overflow for omega t > 7.1;
        // here omega t goes to 1e6.
        let osc = DampedOscillator {
            omega: 1.0,
            zeta: 100.0,
        };
        let s = (100.0f64 * 100.0 - 1.0).sqrt();
        let r1 = -1.0 / (100.0 + s);
        // The slow root satisfies r^2 + 2 zeta r + 1 = 0 to rounding.
        assert!((r1 * r1 + 200.0 * r1 + 1.0).abs() <= 4.0 * f64::EPSILON);
        for t in [10.0, 1e3, 1e5, 1e6] {
            let (v, d) = (osc.unit_velocity(t), osc.unit_displacement(t));
            assert!(v.pos.is_finite() && v.pos >= 0.0);
            assert!(d.pos.is_finite() && d.pos >= 0.0);
            // Once e^{-2 s t} < eps the fast mode is gone: g(t + 1)/g(t) = e^{r1}.
            let next = osc.unit_velocity(t + 1.0).pos;
            if v.pos > 1e-300 {
                let ratio = next / v.pos;
                assert!(
                    (ratio / r1.exp() - 1.0).abs() <= 64.0 * f64::EPSILON * (1.0 + t * r1.abs())
                );
            }
        }
    }

    #[test]
    fn unit_step_is_relatively_accurate_near_zero() {
        // x ~ (omega t)^2/2 (1 - 2 zeta omega t/3); a naive 1 - h would lose all digits.
        for zeta in [0.0, 0.3, 1.0, 4.0] {
            let osc = DampedOscillator { omega: 2.0, zeta };
            let t = 1e-9;
            let wt = 2.0 * t;
            let expected = 0.5 * wt * wt * (1.0 - 2.0 * zeta * wt / 3.0);
            assert!((osc.unit_step(t).pos / expected - 1.0).abs() <= 4.0 * f64::EPSILON);
        }
    }
}
