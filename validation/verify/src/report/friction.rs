//! Section: observed orders where friction acts ([`crate::cases::friction`]; issue 12, item 3).

use crate::cases::friction::FrictionCase;
use dem_kernel::SchemeOptions;
use dem_pages::fit::observed_order;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use rayon::prelude::*;

/// The step ladder: 1e-4 s halved six times.
pub fn ladder() -> Vec<f64> {
    (0..7).map(|k| 1e-4 / 2f64.powi(k)).collect()
}

/// Self-convergence of one case under one scheme: the differences `|q(h) - q(h/2)|` of each
/// quantity `(v_t, v_n, omega)` at the coarser step of each pair, or `None` if a run stopped.
pub fn differences(case: FrictionCase, scheme: SchemeOptions, beta: f64) -> Option<Vec<[f64; 3]>> {
    let runs: Vec<Option<[f64; 3]>> = ladder()
        .par_iter()
        .map(|&dt| case.run(scheme, dt, beta))
        .collect();
    let runs: Vec<[f64; 3]> = runs.into_iter().collect::<Option<_>>()?;
    Some(
        runs.windows(2)
            .map(|w| [0, 1, 2].map(|c| (w[0][c] - w[1][c]).abs()))
            .collect(),
    )
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Friction: observed orders in sliding and stick-slip");
    s.push(
        "Where the tangential law acts there is no closed form with the kernel's incremental \
         spring, so the order is observed by self-convergence: `e(h) = |q(h) - q(h/2)|` for the \
         final tangential velocity `v_t`, normal velocity `v_n` and spin `omega`, fitted over \
         h = 1e-4 s to 3.1e-6 s (the coarser step of each pair). Oblique impacts on a floor \
         without gravity (normal speed 0.1 m/s; `v_t` = 2 m/s slides throughout the contact, \
         0.05 m/s starts sliding and sticks within it, as the spin catches up with the \
         rolling speed) and a disk released on an incline above (70 deg) and below (30 deg) \
         the rolling limit `tan theta <= 3.5 tan phi` (67.8 deg): 7.5 mm, sphere mass, \
         Table 4-1's K_t and phi, zeta = 0.1 on the wall, the default sliding split.",
    );
    let mut t = Table::new(&[
        "case",
        "scheme",
        "order v_t",
        "order v_n",
        "order omega",
        "e(1e-4 s) v_t (m/s)",
        "e(1e-4 s) omega (1/s)",
    ]);
    let schemes = [
        ("thesis", SchemeOptions::thesis()),
        ("second_order", SchemeOptions::second_order()),
    ];
    let dts: Vec<f64> = ladder()[..ladder().len() - 1].to_vec();
    for case in FrictionCase::all() {
        for (name, scheme) in schemes {
            let Some(d) = differences(case, scheme, FrictionCase::beta()) else {
                t.row(vec![
                    case.name(),
                    name.into(),
                    "unstable".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                ]);
                continue;
            };
            let order = |c: usize| {
                let e: Vec<f64> = d.iter().map(|x| x[c]).collect();
                observed_order(&dts, &e).map_or("-".into(), |f| format!("{:.2}", f.order))
            };
            // On the incline the disk never leaves its rest overlap: v_n differences are
            // round-off, with no order to fit.
            let v_n = match case {
                FrictionCase::Incline { .. } => "- (at rest)".into(),
                FrictionCase::Impact { .. } => order(1),
            };
            t.row(vec![
                case.name(),
                name.into(),
                order(0),
                v_n,
                order(2),
                sig(d[0][0], 2),
                sig(d[0][2], 2),
            ]);
        }
    }
    s.push(&t.render());
    s.push(&ingredients());
    s.push(
        "Measured (velocities are synchronous, the mean of the half-step velocities either side \
         of the end time: the half-step velocity alone reads `v(t - dT/2)`, first order wherever \
         the disk accelerates, which an earlier version of this page mistook for a first-order \
         tangential law). Where the contact never switches between sticking and sliding \
         within a step, the second-order scheme is second order: the sticking incline (v_t and \
         omega), the normal velocity of the impacts, and gross sliding at the impact (v_t and \
         omega). The last needs the sliding force at the solved velocity: the Coulomb limit \
         `|F_n + D_n| tan(phi)` moves with the normal dashpot, and a solve that holds it at the \
         status prediction's lagged velocity is first order there; the kernel corrects it once at the solved \
         velocity and re-solves, which costs a second solve on steps where a contact slides. \
         The table without damping shows that the thesis start is what makes the thesis scheme \
         first order on the sticking incline. Where a contact switches regime within a step the \
         order is lost: through the stick-slip transition (v_t = 0.05 m/s, the slip velocity \
         reaches zero inside the contact) the differences do not fall at all, and the sliding \
         incline (the spring builds up to the limit over the first steps, then slips) falls \
         irregularly below 1e-8 m/s. The Coulomb limit is a non-smooth switch evaluated once \
         per step, so the step in which it switches applies one regime to the whole step \
         instead of from the moment of the switch: an impulse error of O(dT) whose size \
         depends on where in the step the switch falls. That cannot be made second order \
         without locating the switch within the step (an event-located sub-step), which the \
         kernel does not do.",
    );
    s
}

/// Which ingredient of the second-order scheme makes the sticking incline second order: the
/// thesis scheme with one ingredient switched at a time, without contact damping (beta = 0,
/// where the lagged dashpot's own first order is absent), observed order of `v_t`.
fn ingredients() -> String {
    use dem_kernel::{Damping, Onset, StartVelocity};
    let thesis = SchemeOptions::thesis();
    let variants = [
        ("thesis", thesis),
        (
            "thesis + half-step start",
            SchemeOptions {
                start: StartVelocity::HalfStep,
                ..thesis
            },
        ),
        (
            "thesis + onset at the overlap force",
            SchemeOptions {
                onset: Onset::Overlap,
                ..thesis
            },
        ),
        (
            "thesis + trapezoidal dashpots",
            SchemeOptions {
                damping: Damping::Trapezoidal,
                ..thesis
            },
        ),
        (
            "thesis + l_stable dashpots",
            SchemeOptions {
                damping: Damping::LStable,
                ..thesis
            },
        ),
        ("second_order", SchemeOptions::second_order()),
    ];
    let dts: Vec<f64> = ladder()[..ladder().len() - 1].to_vec();
    let mut t = Table::new(&[
        "scheme (beta = 0)",
        "order v_t",
        "order omega",
        "e(1e-4 s) v_t",
    ]);
    for (name, scheme) in variants {
        let d = differences(FrictionCase::Incline { degrees: 30.0 }, scheme, 0.0);
        let cells = match d {
            None => vec!["unstable".into(), "-".into(), "-".into()],
            Some(d) => {
                let order = |c: usize| {
                    let e: Vec<f64> = d.iter().map(|x| x[c]).collect();
                    observed_order(&dts, &e).map_or("-".into(), |f| format!("{:.2}", f.order))
                };
                vec![order(0), order(2), sig(d[0][0], 2)]
            }
        };
        let mut row = vec![name.to_string()];
        row.extend(cells);
        t.row(row);
    }
    format!(
        "The sticking incline (30 deg) without contact damping, one ingredient of the \
         second-order scheme at a time:\n\n{}",
        t.render()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The page's claims for the sticking incline, held: the second-order scheme is second
    /// order in v_t and omega (+-0.2), the thesis scheme first order; without damping the
    /// half-step start alone makes the thesis scheme second order.
    #[test]
    fn the_sticking_incline_is_second_order_with_the_half_step_start() {
        use dem_kernel::StartVelocity;
        let dts: Vec<f64> = ladder()[..ladder().len() - 1].to_vec();
        let order = |scheme, beta, c: usize| {
            let d = differences(FrictionCase::Incline { degrees: 30.0 }, scheme, beta).unwrap();
            let e: Vec<f64> = d.iter().map(|x| x[c]).collect();
            observed_order(&dts, &e).unwrap().order
        };
        let beta = FrictionCase::beta();
        for c in [0, 2] {
            assert!((order(SchemeOptions::second_order(), beta, c) - 2.0).abs() <= 0.2);
        }
        assert!((order(SchemeOptions::thesis(), beta, 0) - 1.0).abs() <= 0.2);
        let half_step = SchemeOptions {
            start: StartVelocity::HalfStep,
            ..SchemeOptions::thesis()
        };
        assert!((order(half_step, 0.0, 0) - 2.0).abs() <= 0.2);
    }

    /// What the section claims, held: in gross sliding the second-order scheme converges at
    /// order 2 in the normal velocity, the tangential velocity and the spin (the sliding force
    /// corrected at the solved velocity), the thesis scheme at order 1 in all three, to +-0.2.
    #[test]
    fn gross_sliding_orders() {
        let dts: Vec<f64> = ladder()[..ladder().len() - 1].to_vec();
        let case = FrictionCase::Impact { v_t: 2.0 };
        for (scheme, expected) in [
            (SchemeOptions::second_order(), 2.0),
            (SchemeOptions::thesis(), 1.0),
        ] {
            let d = differences(case, scheme, FrictionCase::beta()).expect("stable");
            for c in 0..3 {
                let e: Vec<f64> = d.iter().map(|x| x[c]).collect();
                let order = observed_order(&dts, &e).unwrap().order;
                assert!(
                    (order - expected).abs() <= 0.2,
                    "{scheme:?} quantity {c}: {order}"
                );
            }
        }
    }
}
