//! The kernel computes the scheme it claims: over at least 10^4 steps it matches the exact
//! solution of the thesis's discrete cycle (matrix power of the one-step map) to round-off.
//!
//! Tolerance, derived in [`roundoff_bounds`]: overlap `4 N eps (1 + P/S)`, rate `4 N eps`, with
//! P the size of the positions (r or 2r) and S the largest overlap. Without the P/S
//! amplification, N = 10^4 gives 4.4e-12, inside the reference figure of 1e-11.

use dem_kernel::StartVelocity;
use dem_verify::cases::{collision, wall, CaseOptions};
use dem_verify::compare::discrete::{
    collision_agreement, roundoff_bounds, wall_agreement, DiscreteAgreement,
};

fn check(label: &str, a: DiscreteAgreement, min_steps: usize, position: f64) {
    assert!(a.steps >= min_steps, "{label}: compared {} steps", a.steps);
    let (tol_x, tol_u) = roundoff_bounds(a.steps, position, a.max_overlap);
    assert!(
        a.overlap <= tol_x && a.rate <= tol_u,
        "{label}: {a:?}, bounds {tol_x:.2e} {tol_u:.2e}"
    );
    println!(
        "{label}: overlap {:.2e} (bound {tol_x:.2e}), rate {:.2e} (bound {tol_u:.2e}), {} steps",
        a.overlap, a.rate, a.steps
    );
}

#[test]
fn wall_matches_the_discrete_exact_solution() {
    // dt = 1e-6: with beta = 0 the thesis start overshoots and the disk leaves the wall at its
    // first top (step ~3 10^4), where the linear recurrence ends; the window stops there.
    let steps = 25_000;
    for beta in [0.0, 0.01, 0.1] {
        for alpha in [0.0, 3.0] {
            let opt = CaseOptions::thesis(1e-6, beta, alpha);
            let a = wall_agreement(&opt, steps);
            assert_eq!(
                a.drift_from,
                steps + 1,
                "the contact holds through the window"
            );
            check(
                &format!("wall beta {beta} alpha {alpha}"),
                a,
                10_000,
                wall::RADIUS,
            );
        }
    }
}

#[test]
fn wall_with_half_step_start_never_leaves_and_matches_over_many_periods() {
    // The half-step start gives x_n = x*(1 - cos(theta n)) <= 2 x* exactly and never a negative
    // overlap, so the linear regime lasts; 10^5 steps at dt = 1e-5 is 1 s, ~33 periods.
    let mut opt = CaseOptions::thesis(1e-5, 0.0, 0.0);
    opt.scheme.start = StartVelocity::HalfStep;
    let a = wall_agreement(&opt, 20_000);
    assert_eq!(a.drift_from, 20_001);
    check("wall half-step beta 0", a, 20_000, wall::RADIUS);
}

#[test]
fn collision_matches_the_discrete_exact_solution_through_the_no_tension_end() {
    // dt = 1e-6 s, 2 10^4 steps = 20 ms: the contact (~10.6 ms) ends inside the window, by the
    // overlap returning to zero (beta = 0) or by the no-tension clamp (beta > 0); the drift after
    // it is part of the comparison.
    for beta in [0.0, 0.001, 0.01, 0.1] {
        let opt = CaseOptions::thesis(1e-6, beta, 0.0);
        let a = collision_agreement(&opt, 20_000);
        assert!(
            a.drift_from <= 20_000,
            "beta {beta}: contact ended inside the window"
        );
        check(
            &format!("collision beta {beta}"),
            a,
            10_000,
            2.0 * collision::RADIUS,
        );
    }
}
