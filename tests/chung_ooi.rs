//! Issue 34: the Chung & Ooi impact tests in their 2D linear-spring form
//! (`validation/verify/src/cases/chung_ooi.rs`), held to the closed forms and the RK4
//! reference of `dem_oracles::oblique` within bounds from each scheme's order, with
//! `omega_n = sqrt(K_n / m)` = 210 rad/s the wall contact's frequency (297 rad/s for the
//! pair's reduced mass) and the impact speed 0.1 m/s:
//!
//! - second order: errors `<= (omega dt)^2` (restitution) or `v (omega dt)^2` (velocities),
//!   which an O(omega dt) error (the thesis scheme's, 2.7e-4 in e at 1e-5 s) fails;
//! - first order, where the contact sticks and slides in turn (one regime applied to the
//!   whole step of each switch): errors `<= v omega dt`, falling with dt.

use dem_kernel::SchemeOptions;
use dem_verify::cases::chung_ooi::{mass, runs, Impact, OBLIQUE_E, RADIUS, SPEED};
use dem_verify::report::chung_ooi::{normal, test_4, test_6, Row};

/// The wall contact's `omega_n = sqrt(K_n / m)`, rad/s.
fn omega_n() -> f64 {
    (200.0 / mass()).sqrt()
}

/// The index in `runs()` of the second-order scheme at 1e-5 s.
fn second_order_fine() -> usize {
    let k = 3;
    assert_eq!((runs()[k].0, runs()[k].2), ("second_order", 1e-5));
    k
}

/// Tests 1-3: the second-order scheme at 1e-5 s restitutes within `(omega dt)^2` of the
/// closed form (pair: `omega = sqrt(2) omega_n`) over the sweep, for two disks and the wall;
/// the thesis scheme at the same step is outside it (first order).
#[test]
fn normal_restitution_is_second_order_accurate() {
    let k = second_order_fine();
    let bound = (2f64.sqrt() * omega_n() * 1e-5).powi(2);
    let mut thesis_worst: f64 = 0.0;
    for (e, pair, wall) in normal() {
        for (what, v) in [("pair", &pair), ("wall", &wall)] {
            let err = (v[k].expect("stable") - e).abs();
            assert!(err <= bound, "{what} e = {e}: {err} > {bound}");
            thesis_worst = thesis_worst.max((v[0].expect("stable") - e).abs());
        }
    }
    assert!(thesis_worst > bound, "thesis {thesis_worst} within {bound}");
}

/// The largest velocity error (`v_t` and `omega r`) of the rows with or without a closed form,
/// run `k`; the rows hold `e_t = v_t'/v_t` (test 4) and the spin.
fn worst_velocity(rows: &[Row], impact: impl Fn(f64) -> Impact, k: usize, closed: bool) -> f64 {
    rows.iter()
        .filter(|r| r.closed_form == closed)
        .map(|r| {
            let i = impact(r.x);
            let got = r.kernel[k].expect("stable");
            let spin = (got[2] - r.expected[2]).abs() * RADIUS;
            let v_t = if i.v_t != 0.0 {
                (got[0] - r.expected[0]).abs() * i.v_t.abs()
            } else {
                0.0
            };
            spin.max(v_t)
        })
        .fold(0.0, f64::max)
}

/// Tests 4 and 6 where the contact slides throughout: the second-order scheme at 1e-5 s is
/// within `v (omega_n dt)^2` of the rigid-body sliding closed form; the thesis scheme at the
/// same step is not. Where it sticks and slides in turn: within `v omega_n dt` of the RK4
/// reference at 1e-5 s.
#[test]
fn oblique_impacts_against_the_closed_forms() {
    let k = second_order_fine();
    let second = SPEED * (omega_n() * 1e-5).powi(2);
    let first = SPEED * omega_n() * 1e-5;
    let incidence = |a: f64| Impact::incidence(a, OBLIQUE_E);
    let spin = |x: f64| Impact::spin(x * SPEED / RADIUS, OBLIQUE_E);
    let t4 = test_4();
    let t6 = test_6();
    assert!(t4.iter().any(|r| r.closed_form) && t4.iter().any(|r| !r.closed_form));
    assert!(t6.iter().any(|r| r.closed_form) && t6.iter().any(|r| !r.closed_form));
    for (name, sliding, mixed, thesis) in [
        (
            "test 4",
            worst_velocity(&t4, incidence, k, true),
            worst_velocity(&t4, incidence, k, false),
            worst_velocity(&t4, incidence, 0, true),
        ),
        (
            "test 6",
            worst_velocity(&t6, spin, k, true),
            worst_velocity(&t6, spin, k, false),
            worst_velocity(&t6, spin, 0, true),
        ),
    ] {
        assert!(sliding <= second, "{name}: sliding {sliding} > {second}");
        assert!(thesis > second, "{name}: thesis {thesis} within {second}");
        assert!(mixed <= first, "{name}: stick-slip {mixed} > {first}");
    }
}

/// Where the contact sticks and slides in turn, the kernel converges to the RK4 reference:
/// over two decades of dt, 1e-5 to 1e-7 s, the second-order scheme's error in `v_t` and
/// `omega r` falls at least 10x (first order: 100x; measured 21x at 15 deg, 57x at 45 deg:
/// the error constant depends on where in the step each switch falls, so one decade alone
/// can show 2.3x), to within `v omega_n dt` at 1e-7 s.
#[test]
fn stick_slip_converges_to_the_reference() {
    for deg in [15.0, 45.0, 75.0] {
        let i = Impact::incidence(deg, OBLIQUE_E);
        let (expected, closed_form) = i.expected();
        assert!(!closed_form, "{deg} deg sticks and slides");
        let error = |dt: f64| {
            let r = i.run(SchemeOptions::second_order(), dt).expect("stable");
            (r.v_t - expected.v_t)
                .abs()
                .max((r.omega - expected.omega).abs() * RADIUS)
        };
        let (coarse, fine) = (error(1e-5), error(1e-7));
        assert!(fine * 10.0 <= coarse, "{deg} deg: {coarse} -> {fine}");
        assert!(fine <= SPEED * omega_n() * 1e-7, "{deg} deg: {fine}");
    }
}
