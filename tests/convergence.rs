//! Observed order of accuracy of the thesis scheme against the continuous oracles.
//!
//! Derived orders (the scheme is leapfrog, second order by itself; each item below is a
//! first-order perturbation of it):
//! - thesis start (`v(0)` taken as `V^{-dT/2}`, a full first step): the discrete undamped
//!   solution is `y_n = y_0 cos(theta (n + 1/2)) / cos(theta/2)`, a phase lead of half a step:
//!   order 1 in overlap and rate, whatever beta and alpha.
//! - half-step start: order 2 without contact damping. Global damping keeps order 2, since the
//!   thesis evaluates it at the mean of the two half-step velocities (implicit midpoint).
//! - contact damping read at the lagged half-step velocity `V^{T - dT/2}`: an O(dT) error in the
//!   dashpot force, order 1 whenever beta > 0.
//! - collision: both disks start touching and at rest relative to the scheme's start, so the
//!   start convention does not enter (no force at n = 0); beta = 0 is order 2, beta > 0 order 1.
//!
//! Tolerance: the measured slope within +-0.15 of the derived order, fitted by least squares
//! over dt = 1e-4 / 2^k, k = 0..7 (1e-4 ... 7.8e-7 s), with sphere mass.

use dem_kernel::StartVelocity;
use dem_pages::fit::observed_order;
use dem_verify::cases::CaseOptions;
use dem_verify::compare::{collision, wall};

fn dts() -> Vec<f64> {
    (0..8).map(|k| 1e-4 / 2f64.powi(k)).collect()
}

fn assert_order(label: &str, errors: &[f64], expected: f64) {
    let fit = observed_order(&dts(), errors).expect("errors are positive");
    assert!(
        (fit.order - expected).abs() <= 0.15,
        "{label}: observed order {:.3}, derived {expected} (dt {:.1e}..{:.1e}, errors {errors:?})",
        fit.order,
        fit.dt_min,
        fit.dt_max
    );
}

fn wall_orders(start: StartVelocity, beta: f64, alpha: f64, expected: f64) {
    let (mut overlap, mut rate) = (Vec::new(), Vec::new());
    for dt in dts() {
        let mut opt = CaseOptions::thesis(dt, beta, alpha);
        opt.scheme.start = start;
        let e = wall::run_errors(&opt, 0.1);
        overlap.push(e.overlap);
        rate.push(e.rate);
    }
    let label = format!("wall {start:?} beta {beta} alpha {alpha}");
    assert_order(&format!("{label} overlap"), &overlap, expected);
    assert_order(&format!("{label} rate"), &rate, expected);
}

#[test]
fn wall_thesis_start_is_first_order() {
    for beta in [0.0, 0.01, 0.1] {
        for alpha in [0.0, 3.0] {
            wall_orders(StartVelocity::Thesis, beta, alpha, 1.0);
        }
    }
}

#[test]
fn wall_half_step_start_is_second_order_without_contact_damping() {
    for alpha in [0.0, 3.0, 10.0] {
        wall_orders(StartVelocity::HalfStep, 0.0, alpha, 2.0);
    }
}

#[test]
fn lagged_dashpot_costs_an_order() {
    for beta in [0.001, 0.01, 0.1] {
        wall_orders(StartVelocity::HalfStep, beta, 0.0, 1.0);
    }
}

#[test]
fn collision_velocity_order() {
    for (beta, expected) in [(0.0, 2.0), (0.001, 1.0), (0.01, 1.0)] {
        let errors: Vec<f64> = dts()
            .into_iter()
            .map(|dt| collision::measure(&CaseOptions::thesis(dt, beta, 0.0), 0.03).velocity_error)
            .collect();
        assert_order(&format!("collision beta {beta} v1"), &errors, expected);
    }
}
