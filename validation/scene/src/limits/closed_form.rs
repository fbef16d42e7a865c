//! Closed-form stability and accuracy limits of the thesis's central-difference cycle
//! (section 3.7) for one linear degree of freedom, derived here.
//!
//! One mode of natural frequency `omega`, dashpot per unit mass `gamma = c/m` read at the lagged
//! half-step velocity `u_n = v_{n-1/2}`, and global damping `alpha` on the centred velocity:
//!
//! `(1 + alpha dt/2) u_{n+1} = (1 - alpha dt/2) u_n + dt (-omega^2 x_n - gamma u_n)`,
//! `x_{n+1} = x_n + dt u_{n+1}`.
//!
//! Eliminating `u` (`dt u_n = x_n - x_{n-1}`) gives the three-term recurrence
//! `D x_{n+1} - (2 - gamma dt - omega^2 dt^2) x_n + (1 - alpha dt/2 - gamma dt) x_{n-1} = 0`
//! with `D = 1 + alpha dt/2`, i.e. the characteristic polynomial
//! `p(z) = D z^2 - tau z + P`, `tau = 2 - gamma dt - omega^2 dt^2`,
//! `P = 1 - alpha dt/2 - gamma dt`.
//! Both roots lie in the unit disk iff (Schur–Cohn / Jury for a quadratic)
//! `p(1) > 0`, `p(-1) > 0` and `|P| < D`:
//!
//! * `p(1) = omega^2 dt^2 > 0`: always;
//! * `P < D` iff `(alpha + gamma) dt > 0`, and `P > -D` iff `gamma dt < 2`;
//! * `p(-1) = D + tau + P = 4 - 2 gamma dt - omega^2 dt^2 > 0` — note that `alpha` cancels.
//!
//! The last condition is a quadratic in `dt`; its positive root is
//! `dt* = (sqrt(gamma^2 + 4 omega^2) - gamma)/omega^2 = 4/(sqrt(4 omega^2 + gamma^2) + gamma)`,
//! and with `zeta = gamma/(2 omega)` this is **`dt* = (2/omega)(sqrt(1 + zeta^2) - zeta)`**
//! ([`lagged_dashpot_limit`]). Since `omega dt* < 2`, `gamma dt* = 2 zeta omega dt* < 2` follows,
//! so `p(-1) > 0` is the only binding condition. With no dashpot, `dt* = 2/omega`
//! ([`undamped_limit`]); at `zeta >> 1`, `dt* -> 1/(zeta omega) = 2/gamma`: the dashpot alone,
//! `u_{n+1} = (1 - gamma dt) u_n`, over-corrects beyond `gamma dt = 2`.
//!
//! Global damping does not move the limit: a centred (Crank–Nicolson) damping term is
//! unconditionally stable. But its velocity factor with no force, `u_{n+1} = k u_n` with
//! `k = (1 - alpha dt/2)/(1 + alpha dt/2)` ([`global_damping_factor`]), turns negative for
//! `alpha dt > 2`: the velocity then flips sign every step while its magnitude still decays —
//! bounded but wrong (the exact factor `exp(-alpha dt)` is positive). That is an accuracy limit,
//! `dt < 2/alpha` ([`global_damping_accuracy_limit`]), not a stability limit.
//!
//! The dashpot methods' factor per step on a velocity alone ([`dashpot_factor`]) is derived
//! for each method.
//!
//! These are checked against the eigenvalues of the one-step matrix of
//! [`dem_oracles::discrete::LinearRecurrence`] in the tests; the oracle's own
//! `max_stable_dt` is what the scene predictions call.

use dem_kernel::Damping;

/// Undamped central-difference limit `dt < 2/omega` (module doc, `gamma = 0`).
pub fn undamped_limit(omega: f64) -> f64 {
    2.0 / omega
}

/// Lagged-dashpot limit `dt < (2/omega)(sqrt(1 + zeta^2) - zeta)`, evaluated as
/// `(2/omega)/(sqrt(1 + zeta^2) + zeta)` (the same number without cancellation). `zeta` is the
/// damping ratio of the contact dashpot alone, `gamma/(2 omega)`.
pub fn lagged_dashpot_limit(omega: f64, zeta: f64) -> f64 {
    undamped_limit(omega) / (1.0f64.hypot(zeta) + zeta)
}

/// The velocity factor of the global-damping update with no force,
/// `(1 - alpha dt/2)/(1 + alpha dt/2)`.
pub fn global_damping_factor(alpha: f64, dt: f64) -> f64 {
    let half = 0.5 * alpha * dt;
    (1.0 - half) / (1.0 + half)
}

/// The factor `R(z)` by which one step of the dashpot method `damping` multiplies a relative
/// velocity that only its dashpot acts on, `u' = -gamma u`, `z = gamma dT` (derived here from
/// the kernel's updates, `kernel/src/implicit/` for the implicit ones):
///
/// * lagged: the dashpot reads the velocity before the step, `u+ = u - z u`: `R = 1 - z`;
/// * trapezoidal: it reads the mean, `u+ = u - z (u + u+)/2`: `R = (1 - z/2)/(1 + z/2)`;
/// * L-stable: the three SDIRK stages with diagonal `g = (3 + sqrt 3)/6`, `a_21 = -g`,
///   `a_31 = (1 - sqrt 3)/2`, `a_32 = 1/sqrt 3`, are `(1 + g z) Y1 = u`,
///   `(1 + g z) Y2 = u + g z Y1`, `(1 + g z) Y3 = u - z (a_31 Y1 + a_32 Y2)`, `u+ = Y3`; with
///   `a_31 + a_32 = 1 - g` the numerator of `Y3` is
///   `(1 + g z)^2 - z (1 + g z)(1 - g) - a_32 g z^2 = 1 + (3 g - 1) z + g (2 g - 1 - a_32) z^2`,
///   and `2 g - 1 = 1/sqrt 3 = a_32`, so `R = (1 + (3 g - 1) z)/(1 + g z)^3`.
///
/// `R < 0` (the velocity flips sign every step) beyond `z = 1` lagged and `z = 2`
/// trapezoidal; never for the L-stable method.
pub fn dashpot_factor(damping: Damping, z: f64) -> f64 {
    match damping {
        Damping::Lagged => 1.0 - z,
        Damping::Trapezoidal => (1.0 - 0.5 * z) / (1.0 + 0.5 * z),
        Damping::LStable => {
            let g = 0.5 + 3f64.sqrt() / 6.0;
            (1.0 + (3.0 * g - 1.0) * z) / (1.0 + g * z).powi(3)
        }
    }
}

/// The accuracy limit of global damping, `dt < 2/alpha` (infinite for `alpha = 0`): beyond it
/// [`global_damping_factor`] is negative.
pub fn global_damping_accuracy_limit(alpha: f64) -> f64 {
    if alpha > 0.0 {
        2.0 / alpha
    } else {
        f64::INFINITY
    }
}

/// The restitution of a no-tension linear spring-dashpot contact, `e = -delta'(t_f)/v0` at the
/// first time `t_f` at which the total force `k delta + c delta'` returns to zero (the contact
/// then lets go and the bodies coast apart), as a function of the damping ratio
/// `zeta = c / (2 sqrt(k m*))` (Schwager & Pöschel 2007, Granular Matter 9:465):
///
/// * `zeta < 1`: `delta = (v0/omega_d) e^{-zeta omega t} sin(omega_d t)`; the force vanishes at
///   `omega_d t_f = 2 arccos(zeta)`, where `delta' = -v0 e^{-zeta omega t_f}`, so
///   `e = exp(-2 zeta arccos(zeta) / sqrt(1 - zeta^2))`;
/// * `zeta > 1`: the same with `arccosh(zeta) / sqrt(zeta^2 - 1)` (`zeta = cosh(eta)`);
/// * `zeta = 1`: `e = exp(-2)`; near it both ratios tend to 1 with slope `-1/3`, and the one
///   used is evaluated without cancellation (`theta / sin(theta)`, `eta / sinh(eta)`).
///
/// The same as `dem_oracles::collision::no_tension` (the tests hold it to the oracle and to
/// the equation of motion); the run layer keeps its own copy so that what users run does not
/// depend on the closed forms that check it.
pub fn no_tension_restitution(zeta: f64) -> f64 {
    let ratio = if zeta < 1.0 {
        let theta = zeta.acos();
        theta / theta.sin()
    } else if zeta > 1.0 {
        // eta = arccosh(zeta) = ln(zeta + sqrt(zeta^2 - 1)), with t = zeta - 1 for accuracy.
        let t = zeta - 1.0;
        let eta = (t + (t * (2.0 + t)).sqrt()).ln_1p();
        eta / eta.sinh()
    } else {
        1.0
    };
    (-2.0 * zeta * ratio).exp()
}

/// The restitution of a linear spring-dashpot contact whose dashpot may pull while the bodies
/// overlap ([`dem_kernel::NormalLaw::DashpotPulls`]; the contact ends when the overlap does),
/// `e = exp(-zeta pi / sqrt(1 - zeta^2))` for `zeta < 1`: `delta = (v0/omega_d) e^{-zeta omega
/// t} sin(omega_d t)` returns to zero at `omega_d t = pi`, where `delta' = -v0 e^{-zeta omega
/// t}` (thesis 5.1.2's model). At `zeta >= 1` the overlap never returns to zero: `None`, the
/// bodies never part.
pub fn pulling_restitution(zeta: f64) -> Option<f64> {
    (zeta < 1.0).then(|| (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp())
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_oracles::discrete::LinearRecurrence;

    fn rec(omega: f64, zeta: f64, alpha: f64, dt: f64) -> LinearRecurrence {
        LinearRecurrence {
            omega2: omega * omega,
            c_over_m: 2.0 * zeta * omega,
            alpha,
            f_over_m: 0.0,
            dt,
        }
    }

    /// The derived limit separates spectral radius <= 1 from > 1 of the oracle's amplification
    /// matrix, for damping ratios from 0 to 30 and global damping up to 10 omega.
    #[test]
    fn derived_limit_is_the_spectral_boundary_of_the_amplification_matrix() {
        let omega = 298.1;
        for &zeta in &[0.0, 0.05, 0.5, 1.0, 3.0, 22.3, 30.0] {
            for &alpha in &[0.0, 3.0, 10.0 * omega] {
                let dt = lagged_dashpot_limit(omega, zeta);
                let oracle = rec(omega, zeta, alpha, 1.0).max_stable_dt();
                assert!(
                    (dt - oracle).abs() <= 4.0 * f64::EPSILON * dt,
                    "{dt} vs {oracle}"
                );
                let below = rec(omega, zeta, alpha, dt * (1.0 - 1e-6)).spectral_radius();
                let above = rec(omega, zeta, alpha, dt * (1.0 + 1e-6)).spectral_radius();
                assert!(below <= 1.0 + 1e-12, "zeta {zeta} alpha {alpha}: {below}");
                assert!(above > 1.0, "zeta {zeta} alpha {alpha}: {above}");
            }
        }
        assert_eq!(lagged_dashpot_limit(omega, 0.0), undamped_limit(omega));
    }

    /// The derived factor of each dashpot method is the oracle's `R(z)`, from no damping to
    /// a dashpot a thousand times faster than the step.
    #[test]
    fn dashpot_factor_is_the_oracles() {
        use dem_kernel::Named;
        use dem_oracles::amplification::DashpotMethod;
        let methods = [
            (Damping::Lagged, DashpotMethod::Lagged),
            (Damping::Trapezoidal, DashpotMethod::Trapezoidal),
            (Damping::LStable, DashpotMethod::LStable),
        ];
        for (damping, oracle) in methods {
            for z in [0.0, 1e-3, 0.5, 1.0, 2.0, 7.3, 1e3] {
                let (ours, theirs) = (dashpot_factor(damping, z), oracle.factor(z));
                assert!(
                    (ours - theirs).abs() <= 8.0 * f64::EPSILON,
                    "{damping:?} z {z}: {ours} vs {theirs}"
                );
            }
            assert_eq!(damping.name(), oracle.name());
        }
    }

    /// `p(-1) = 4 - 2 gamma dt - omega^2 dt^2` vanishes at the limit (module doc).
    #[test]
    fn the_limit_is_the_root_of_p_at_minus_one() {
        let (omega, zeta) = (386.0, 0.7);
        let (dt, gamma) = (lagged_dashpot_limit(omega, zeta), 2.0 * zeta * omega);
        let p = 4.0 - 2.0 * gamma * dt - omega * omega * dt * dt;
        assert!(p.abs() <= 16.0 * f64::EPSILON * 4.0, "{p}");
    }

    /// With no force the oracle's velocity update multiplies `u` by the derived factor; it is
    /// positive below `alpha dt = 2`, zero there and negative beyond (a sign flip every step).
    #[test]
    fn global_damping_factor_flips_sign_at_alpha_dt_two() {
        let alpha = 50.0;
        let limit = global_damping_accuracy_limit(alpha);
        assert_eq!(limit, 0.04);
        for (dt, sign) in [(0.5 * limit, 1.0), (limit, 0.0), (1.5 * limit, -1.0)] {
            let r = LinearRecurrence {
                omega2: 0.0,
                c_over_m: 0.0,
                alpha,
                f_over_m: 0.0,
                dt,
            };
            let u = r.step(dem_oracles::discrete::State { x: 0.0, u: 1.0 }).u;
            assert!((u - global_damping_factor(alpha, dt)).abs() <= 2.0 * f64::EPSILON);
            assert_eq!(u.signum() * (u != 0.0) as i32 as f64, sign, "dt {dt}: {u}");
            assert!(u.abs() <= 1.0, "bounded: {u}");
        }
        assert_eq!(global_damping_accuracy_limit(0.0), f64::INFINITY);
    }

    /// The restitution is the oracle's from no damping through critical to heavy damping,
    /// and the separating speed of the equation of motion `m* delta'' = -(k delta + c delta')`
    /// integrated (RK4, 2e5 steps per natural period) up to the first zero of the force.
    #[test]
    fn no_tension_restitution_is_the_oracles_and_the_equation_of_motion() {
        use dem_oracles::collision::no_tension::no_tension_restitution as oracle;
        for zeta in [0.0, 0.01, 0.3, 0.7, 0.999, 1.0, 1.001, 2.0, 22.3, 1e3] {
            let (ours, theirs) = (no_tension_restitution(zeta), oracle(zeta));
            assert!(
                (ours - theirs).abs() <= 1e-14 * theirs,
                "zeta {zeta}: {ours} vs {theirs}"
            );
        }
        for zeta in [0.05, 0.5, 1.0, 3.0] {
            // omega = 1, m* = 1, v0 = 1: x'' = -x - 2 zeta x'.
            let f = |x: f64, v: f64| -x - 2.0 * zeta * v;
            let h = 2.0 * std::f64::consts::PI / 2e5;
            let (mut x, mut v) = (0.0f64, 1.0f64);
            loop {
                let (k1x, k1v) = (v, f(x, v));
                let (k2x, k2v) = (v + 0.5 * h * k1v, f(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
                let (k3x, k3v) = (v + 0.5 * h * k2v, f(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
                let (k4x, k4v) = (v + h * k3v, f(x + h * k3x, v + h * k3v));
                let (nx, nv) = (
                    x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
                    v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
                );
                if nx + 2.0 * zeta * nv <= 0.0 {
                    // The force's zero within this step, linearly: the speed there.
                    let (fa, fb) = (x + 2.0 * zeta * v, nx + 2.0 * zeta * nv);
                    let e = -(v + (nv - v) * fa / (fa - fb));
                    let exact = no_tension_restitution(zeta);
                    assert!(
                        (e - exact).abs() <= 1e-6 * exact,
                        "zeta {zeta}: {e} vs {exact}"
                    );
                    break;
                }
                (x, v) = (nx, nv);
            }
        }
    }

    /// The pulling dashpot's restitution is the oracle's (its `PullingDashpot` model, a head-on
    /// pair at the same zeta), and none from critical damping on.
    #[test]
    fn pulling_restitution_is_the_oracles() {
        use dem_oracles::collision::{ContactModel, HeadOnCollision};
        let pair = |beta: f64| HeadOnCollision {
            m1: 4.5e-3,
            m2: 4.5e-3,
            kn: 200.0,
            beta,
            v0: 0.01,
            model: ContactModel::PullingDashpot,
        };
        for beta in [0.0, 1e-3, 3e-3, 6e-3, 6.7e-3, 1e-2, 0.15] {
            let o = pair(beta);
            let (ours, theirs) = (pulling_restitution(o.zeta()), o.restitution());
            match (ours, theirs) {
                (Some(a), Some(b)) => assert!((a - b).abs() <= 1e-14, "beta {beta}: {a} {b}"),
                (None, None) => {}
                _ => panic!("beta {beta}: {ours:?} vs {theirs:?}"),
            }
        }
    }
}
