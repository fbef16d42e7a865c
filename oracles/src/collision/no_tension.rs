//! Closed forms of the no-tension spring–dashpot collision
//! (Schwager & Pöschel 2007, Granular Matter 9:465).
//!
//! Derived here. With the overlap `delta = v0 g(t)` (unit-velocity solution,
//! `a = zeta omega`), the force is
//! `F / (mu v0) = omega^2 g + 2 a g' = e^{-at} [2 a C + (omega^2 - 2 a^2) S]`.
//!
//! * `zeta < 1`: put `phi = omega_d t`. `F = 0` becomes
//!   `2 zeta sqrt(1-zeta^2) cos(phi) + (1 - 2 zeta^2) sin(phi) = 0`, i.e.
//!   `sin(phi + psi) = 0` with `cos(psi) = 1 - 2 zeta^2`, `sin(psi) = 2 zeta sqrt(1-zeta^2)`
//!   (amplitude exactly 1), so `psi = 2 arcsin(zeta)` and the first positive
//!   root is `phi = pi - 2 arcsin(zeta) = 2 arccos(zeta)`.
//!   (The `tan(omega_d t) = -2 zeta sqrt(1-zeta^2)/(1-2 zeta^2)` form needs a
//!   branch switch at `zeta = 1/sqrt 2`; this one does not.)
//! * `zeta > 1`: with `zeta = cosh(eta)`, `tanh(s t) = sinh(2 eta)/cosh(2 eta)`, so `s t = 2 eta`.
//!
//! Both are `t_f = 2 A(zeta) / omega` with the analytic function
//! `A(zeta) = arccos(zeta)/sqrt(1 - zeta^2)` (`= arccosh(zeta)/sqrt(zeta^2 - 1)`
//! above 1, `A(1) = 1`). At `t_f`, `C - a S = -1` in both cases
//! (`cos 2 arccos zeta = 2 zeta^2 - 1`), so `delta'(t_f) = -v0 e^{-a t_f}`:
//! the restitution is `e = exp(-2 zeta A(zeta))` and, from `F = 0`,
//! `delta(t_f) = (2 zeta / omega) e v0`.

/// `A(zeta) = arccos(zeta)/sqrt(1 - zeta^2)` continued analytically to
/// `zeta >= 1` (`A(1) = 1`, `A = arccosh(zeta)/sqrt(zeta^2 - 1)` above).
///
/// Derived here (module doc). Evaluated as `theta / sin(theta)` with
/// `theta = arccos(zeta)`, or `eta / sinh(eta)` with
/// `eta = ln(1 + t + sqrt(t (2 + t)))`, `t = zeta - 1` (exact for
/// `zeta <= 2`), so the ratio has full relative accuracy right up to
/// `zeta = 1`, where both sides tend to 1 with slope `-1/3`.
pub fn arccos_ratio(zeta: f64) -> f64 {
    if zeta < 1.0 {
        let theta = zeta.acos();
        theta / theta.sin()
    } else if zeta > 1.0 {
        let t = zeta - 1.0;
        let eta = (t + (t * (2.0 + t)).sqrt()).ln_1p();
        eta / eta.sinh()
    } else {
        1.0
    }
}

/// Duration of the no-tension contact `t_f = 2 A(zeta)/omega`, the first
/// time at which `k delta + c delta'` returns to zero; `pi/omega` at
/// `zeta = 0`, `2/omega` at `zeta = 1`. Derived here (module doc).
pub fn no_tension_duration(omega: f64, zeta: f64) -> f64 {
    2.0 * arccos_ratio(zeta) / omega
}

/// Restitution of the no-tension contact `e = exp(-2 zeta A(zeta))`
/// (positive for every `zeta`; `~ 1/(4 zeta^2)` for large `zeta`).
/// Derived here (module doc); agrees with Schwager & Pöschel (2007).
pub fn no_tension_restitution(zeta: f64) -> f64 {
    (-2.0 * zeta * arccos_ratio(zeta)).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arccos_ratio_is_smooth_through_one() {
        // Taylor at 1: A = 1 + u/3 + 2u^2/15 + O(u^3), u = 1 - zeta (derived
        // from theta/sin(theta) = 1 + theta^2/6 + 7 theta^4/360, theta^2 = 2u + u^2/3).
        for u in [1e-3, 1e-6, 1e-9, 1e-12, -1e-12, -1e-9, -1e-6, -1e-3] {
            let zeta: f64 = 1.0 - u;
            let u = 1.0 - zeta; // the representable offset
            let series = 1.0 + u / 3.0 + 2.0 * u * u / 15.0;
            let bound = 4.0 * f64::EPSILON + u.abs().powi(3);
            assert!((arccos_ratio(zeta) - series).abs() <= bound, "u={u}");
        }
    }

    #[test]
    fn limits() {
        assert!((no_tension_duration(2.0, 0.0) - std::f64::consts::PI / 2.0).abs() <= 1e-15);
        assert_eq!(no_tension_duration(2.0, 1.0), 1.0);
        assert_eq!(no_tension_restitution(0.0), 1.0);
        // Large zeta: A ~ ln(2 zeta)/zeta, e ~ 1/(4 zeta^2) (1 + O(ln zeta / zeta^2)).
        let z = 1e4;
        assert!((no_tension_restitution(z) * 4.0 * z * z - 1.0).abs() <= 1e-6);
    }
}
