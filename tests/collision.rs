//! The two-disk collision (thesis 5.1.2) conserves momentum and loses the kinetic energy the
//! no-tension oracle predicts.

use dem_oracles::discrete::Eigenvalues;
use dem_verify::cases::CaseOptions;
use dem_verify::compare::collision::measure;

/// Momentum: contact forces are equal and opposite, so the total momentum changes only by
/// round-off: each step adds `F dT / m` to one velocity and subtracts it from the other, with
/// relative rounding eps of velocities of size v0, over N steps: `|dp|/p <= 2 N eps`... which for
/// N = 3 10^4 is 6.7e-12; the bound 1e-12 is tighter and must hold too, since rounding
/// errors of opposite kicks largely cancel. Measured: below 1e-14.
#[test]
fn momentum_is_conserved_to_round_off() {
    for beta in [0.0, 0.001, 0.01, 0.05, 0.1] {
        let r = measure(&CaseOptions::thesis(1e-6, beta, 0.0), 0.03);
        assert!(r.momentum_change <= 1e-12, "beta {beta}: {r:?}");
    }
}

/// Damped: the kinetic-energy change `-(1 - e^2)/2` (equal masses: the centre-of-mass share
/// `1/2` is kept) must match the no-tension oracle's within 1e-3 relative at dt = 1e-6 s.
#[test]
fn damped_energy_loss_matches_the_no_tension_restitution() {
    for beta in [0.001, 0.00672, 0.01, 0.05, 0.1] {
        let r = measure(&CaseOptions::thesis(1e-6, beta, 0.0), 0.03);
        let expected = -(1.0 - r.restitution_oracle.powi(2)) / 2.0;
        assert!(
            ((r.kinetic_change - expected) / expected).abs() <= 1e-3,
            "beta {beta}: kinetic change {} vs oracle {expected}",
            r.kinetic_change
        );
        assert!(((r.restitution - r.restitution_oracle) / r.restitution_oracle).abs() <= 1e-3);
    }
}

/// Undamped: derived bound. With an exact onset (the disks start touching), the discrete overlap
/// is `x_n = A sin(theta n)` with `cos(theta) = 1 - (omega dT)^2 / 2` (omega^2 = k/mu). The contact
/// ends at the first m with `theta m >= pi`, and the drift velocity is then
/// `(x_m - x_{m-1})/dT = v0 cos(theta (m - 1/2)) / cos(theta/2)` in magnitude, with
/// `theta (m - 1/2)` within theta/2 of pi. So `1 <= e <= 1/cos(theta/2)` and the relative
/// kinetic-energy change `(e^2 - 1)/2` lies in `[0, (1/cos^2(theta/2) - 1)/2]`.
#[test]
fn undamped_energy_change_within_the_derived_bound() {
    for dt in [1e-4, 1e-5, 1e-6] {
        let opt = CaseOptions::thesis(dt, 0.0, 0.0);
        let r = measure(&opt, 0.03);
        let mu = 0.5 * dem_verify::cases::collision::mass(&opt);
        let theta = match (dem_oracles::discrete::LinearRecurrence {
            omega2: 200.0 / mu,
            c_over_m: 0.0,
            alpha: 0.0,
            f_over_m: 0.0,
            dt,
        })
        .eigenvalues()
        {
            Eigenvalues::Complex { angle, .. } => angle,
            other => panic!("undamped and stable: complex pair expected, got {other:?}"),
        };
        let upper = (1.0 / (theta / 2.0).cos().powi(2) - 1.0) / 2.0;
        let slack = 64.0 * f64::EPSILON;
        assert!(
            r.kinetic_change >= -slack && r.kinetic_change <= upper + slack,
            "dt {dt}: {} not in [0, {upper}]",
            r.kinetic_change
        );
    }
}
