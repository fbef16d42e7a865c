//! Tests of the discrete-cycle solution: exactness against step-by-step
//! iteration, the undamped closed forms, and convergence to the continuous
//! oracles.

use super::mat2::{mul, IDENTITY};
use super::*;
use crate::wall::WallSettling;
use proptest::prelude::*;

/// Infinity norm of `(x, u/omega)`: the unit-consistent size of a state.
fn scaled_norm(s: State, omega: f64) -> f64 {
    s.x.abs().max(s.u.abs() / omega)
}

/// `K_p = max_{j <= p} ||S A^j S^{-1}||_inf`, `S = diag(1, 1/omega)`: the
/// largest amplification of a perturbation over `p` steps.
fn amplification(r: &LinearRecurrence, p: u64) -> f64 {
    let w = r.omega2.sqrt();
    let a = r.matrix();
    let (mut m, mut k) = (IDENTITY, 1.0f64);
    for _ in 0..p {
        m = mul(&m, &a);
        let row0 = m[0][0].abs() + m[0][1].abs() * w;
        let row1 = m[1][0].abs() / w + m[1][1].abs();
        k = k.max(row0.max(row1));
    }
    k
}

proptest! {
    /// Step-by-step iteration, repeated squaring and the eigenvalue closed
    /// form agree. Derived first-order rounding bounds (scaled norm, unit
    /// round-off eps): each step of the iteration commits at most
    /// `8 eps max_j ||s_j||` (six flops on O(||s||) terms), and an error
    /// committed at step `j` is amplified by at most `K_p`, so
    /// `|iter - exact| <= 8 (p + 1) eps K_p max_j ||s_j||`. Repeated squaring
    /// commits `<= 2 log2 p` products of powers, each `<= 2 eps K_p^2` in
    /// norm, then amplified by `<= K_p`; the closed form's `r^p` and
    /// `sin(p theta)` carry relative errors `<= 4 (p + 1) eps` on terms of
    /// size `<= K_p`. Both are below `16 (p + 1) eps K_p^2 ||s_0 - s*||`
    /// (plus `4 eps ||s*||` for adding back `s*`).
    #[test]
    fn closed_forms_reproduce_the_iteration(
        h_frac in 1e-3f64..0.9,
        zeta in 0.0f64..3.0,
        alpha in 0.0f64..2.0,
        omega in 0.1f64..1e3,
        p in 1u64..1500,
        v0 in -1.0f64..1.0,
    ) {
        let probe = LinearRecurrence { omega2: omega * omega, c_over_m: 2.0 * zeta * omega, alpha: alpha * omega, f_over_m: 1.0, dt: 1.0 };
        let r = LinearRecurrence { dt: h_frac * probe.max_stable_dt(), ..probe };
        let s1 = r.start(Start::Thesis, v0 * omega * r.fixed_point().x);
        let mut s = s1;
        let mut peak = scaled_norm(s, omega);
        for _ in 0..p {
            s = r.step(s);
            peak = peak.max(scaled_norm(s, omega));
        }
        let k = amplification(&r, p);
        let star = r.fixed_point();
        let dev = scaled_norm(State { x: s1.x - star.x, u: s1.u - star.u }, omega);
        let eps = f64::EPSILON;
        let pf = (p + 1) as f64;
        let by_squaring = r.state_at(1, s1, p + 1);
        let by_eigen = r.state_at_eigen(1, s1, p + 1);
        let diff = |a: State, b: State| scaled_norm(State { x: a.x - b.x, u: a.u - b.u }, omega);
        let tol_iter = 8.0 * pf * eps * k * peak + 16.0 * pf * eps * k * k * dev;
        let tol_pow = 16.0 * pf * eps * k * k * dev + 4.0 * eps * star.x.abs();
        prop_assert!(diff(s, by_squaring) <= tol_iter, "iter vs squaring {} > {tol_iter}", diff(s, by_squaring));
        prop_assert!(diff(by_eigen, by_squaring) <= tol_pow, "eigen vs squaring {} > {tol_pow}", diff(by_eigen, by_squaring));
    }
}

/// Thesis-scale wall particle (7.5 mm sphere, k = 200 N/m).
fn wall(beta: f64) -> WallSettling {
    WallSettling {
        mass: 4.524e-3,
        kn: 200.0,
        beta,
        gravity: 9.81,
    }
}

fn wall_recurrence(p: &WallSettling, alpha: f64, dt: f64) -> LinearRecurrence {
    LinearRecurrence {
        omega2: p.kn / p.mass,
        c_over_m: p.beta * p.kn / p.mass,
        alpha,
        f_over_m: p.gravity,
        dt,
    }
}

#[test]
fn undamped_closed_forms_for_both_starts() {
    // beta = alpha = 0: e_n = x_n - x* obeys e_{n+1} - 2 cos(theta) e_n + e_{n-1} = 0,
    // cos(theta) = 1 - h^2/2. Thesis start: x_0 = 0, x_1 = h^2 x* gives
    // e_n = -x* cos((n + 1/2) theta)/cos(theta/2). Half-step start: x_1 = h^2 x*/2
    // gives e_n = -x* cos(n theta). Rounding: the state_at bound above with
    // K ~ 1/cos(theta/2) and 1 + n theta for the phase, 32 (n + 1) ulps of x*.
    let p = wall(0.0);
    let dt = 0.05 / p.omega();
    let r = wall_recurrence(&p, 0.0, dt);
    let theta = r.phase_per_step().unwrap();
    let xs = r.fixed_point().x;
    let thesis = r.start(Start::Thesis, 0.0);
    let half = r.start(Start::HalfStep, 0.0);
    assert_eq!(thesis, r.step(State { x: 0.0, u: 0.0 }));
    for n in [1u64, 2, 7, 100, 1234] {
        let tol = 32.0 * (n + 1) as f64 * f64::EPSILON * xs;
        let nf = n as f64;
        let expected = xs * (1.0 - ((nf + 0.5) * theta).cos() / (0.5 * theta).cos());
        assert!(
            (r.state_at(1, thesis, n).x - expected).abs() <= tol,
            "thesis n={n}"
        );
        let expected = xs * (1.0 - (nf * theta).cos());
        assert!(
            (r.state_at(1, half, n).x - expected).abs() <= tol,
            "half n={n}"
        );
    }
}

#[test]
fn collision_start_is_force_free_touch() {
    // f = 0, alpha = 0: s_1 = (v0 dt, v0) exactly; global damping scales u_1 by P/D.
    let r = LinearRecurrence {
        omega2: 4e4,
        c_over_m: 30.0,
        alpha: 0.0,
        f_over_m: 0.0,
        dt: 1e-4,
    };
    assert_eq!(
        r.start(Start::Thesis, 0.01),
        State {
            x: 0.01 * 1e-4,
            u: 0.01
        }
    );
    let half = r.start(Start::HalfStep, 0.01);
    assert_eq!(half.u, 0.01 - 0.5 * 1e-4 * 30.0 * 0.01);
    assert_eq!(synchronous_velocity(1.0, 2.0), 1.5);
}

/// Sup-norm errors of overlap and synchronous velocity against the
/// continuous solution over `[0, t_end]`, sampled at the common times
/// `n dt`, for the wall with the given start and global damping. The
/// continuous reference has damping ratio `(c/m + alpha)/(2 omega)`: for the
/// wall the global damping acts on the overlap rate, so it is a dashpot.
fn wall_errors(p: &WallSettling, alpha: f64, start: Start, dt: f64, t_end: f64) -> (f64, f64) {
    let r = wall_recurrence(p, alpha, dt);
    let total = WallSettling {
        beta: p.beta + alpha * p.mass / p.kn,
        ..*p
    };
    let steps = (t_end / dt).round() as u64;
    let mut s = r.start(start, 0.0);
    let (mut ex, mut ev) = (s.x.abs(), 0.0f64);
    for n in 1..steps {
        let next = r.step(s);
        let t = n as f64 * dt;
        ex = ex.max((s.x - total.overlap(t)).abs());
        ev = ev.max((synchronous_velocity(s.u, next.u) - total.overlap_rate(t)).abs());
        s = next;
    }
    (ex, ev)
}

/// Observed order `log2(E(dt)/E(dt/2))` of overlap and velocity errors.
fn orders(p: &WallSettling, alpha: f64, start: Start) -> (f64, f64) {
    let t_end = 2.0 * std::f64::consts::TAU / p.omega();
    let dt = 0.01 / p.omega();
    let (x1, v1) = wall_errors(p, alpha, start, dt, t_end);
    let (x2, v2) = wall_errors(p, alpha, start, 0.5 * dt, t_end);
    ((x1 / x2).log2(), (v1 / v2).log2())
}

#[test]
fn lagged_dashpot_converges_at_first_order() {
    // Derived: the dashpot reads u_n = v(t_n - dt/2) = v - (dt/2) a + O(dt^2),
    // an O(dt) change of the force, hence first order in overlap and
    // velocity. Observed orders within 0.1 of 1 (the O(dt) correction to
    // the error ratio is ~ omega dt = 0.01).
    let p = wall(0.3 * wall(0.0).critical_beta());
    for start in [Start::Thesis, Start::HalfStep] {
        let (ox, ov) = orders(&p, 0.0, start);
        assert!(
            (ox - 1.0).abs() < 0.1 && (ov - 1.0).abs() < 0.1,
            "{start:?}: {ox} {ov}"
        );
    }
}

#[test]
fn undamped_order_depends_on_the_start() {
    // Derived above: the thesis start lags the phase by theta/2 (first
    // order); the half-step start leaves only the O(dt^2) frequency error.
    let p = wall(0.0);
    let (ox, ov) = orders(&p, 0.0, Start::Thesis);
    assert!(
        (ox - 1.0).abs() < 0.1 && (ov - 1.0).abs() < 0.1,
        "thesis: {ox} {ov}"
    );
    let (ox, ov) = orders(&p, 0.0, Start::HalfStep);
    assert!(
        (ox - 2.0).abs() < 0.1 && (ov - 2.0).abs() < 0.1,
        "half step: {ox} {ov}"
    );
}

#[test]
fn global_damping_on_the_wall_is_a_centred_dashpot() {
    // Global damping uses the mean of the two half-step velocities, a
    // centred (second-order) difference, so with the half-step start the
    // discrete wall converges at second order to the continuous oscillator
    // with zeta = alpha/(2 omega); the thesis (5.1.1) says no analytic
    // comparison is possible with global damping.
    let p = wall(0.0);
    let alpha = 0.6 * p.omega();
    let (ox, ov) = orders(&p, alpha, Start::HalfStep);
    assert!(
        (ox - 2.0).abs() < 0.1 && (ov - 2.0).abs() < 0.1,
        "{ox} {ov}"
    );
    let total = WallSettling {
        beta: alpha * p.mass / p.kn,
        ..p
    };
    assert!((total.zeta() - 0.3).abs() <= 4.0 * f64::EPSILON);
}
