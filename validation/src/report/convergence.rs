//! Section: observed orders of accuracy against the continuous oracles.

use super::Section;
use crate::cases::CaseOptions;
use crate::compare::{collision, wall as wall_cmp};
use crate::fit::{observed_order, OrderFit};
use crate::markdown::{sig, Table};
use crate::plot::{LinePlot, Scale, Series};
use dem_kernel::StartVelocity;

/// The dt values of the convergence study: 1e-4 / 2^k, k = 0..7.
pub fn convergence_dts() -> Vec<f64> {
    (0..8).map(|k| 1e-4 / 2f64.powi(k)).collect()
}

fn start_name(s: StartVelocity) -> &'static str {
    match s {
        StartVelocity::Thesis => "thesis",
        StartVelocity::HalfStep => "half_step",
    }
}

fn fit_cells(fit: Option<OrderFit>) -> (String, String) {
    match fit {
        Some(f) => (
            format!("{:.2}", f.order),
            format!(
                "{} .. {} ({} pts)",
                sig(f.dt_min, 2),
                sig(f.dt_max, 2),
                f.points
            ),
        ),
        None => ("-".into(), "-".into()),
    }
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Convergence: observed order of accuracy");
    s.push(
        "Error norms are max-norms over the run, made dimensionless: the wall's overlap by the \
         static deflection `m g / k`, its rate by the undamped peak rate `g / omega`; the \
         collision's disk-1 velocity by `v0`. Wall runs last 0.1 s (about 3 periods), collisions \
         30 ms (through the end of contact and the drift after it). The order is the \
         least-squares slope of log(error) against log(dt) over the range given. With global \
         damping the wall oracle is the oscillator with `beta + alpha m / k` (global damping is \
         one more dashpot on this scene; see the errata).",
    );
    let dts = convergence_dts();
    let mut t = Table::new(&[
        "scene",
        "beta (s)",
        "alpha (1/s)",
        "zeta",
        "start",
        "quantity",
        "order",
        "fit range dt (s)",
        "error at 1e-4 s",
        "derived",
    ]);
    let mut curves = Vec::new();
    for start in [StartVelocity::Thesis, StartVelocity::HalfStep] {
        for (beta, alpha) in [(0.0, 0.0), (0.01, 0.0), (0.1, 0.0), (0.0, 3.0), (0.01, 3.0)] {
            let (mut eo, mut ev) = (Vec::new(), Vec::new());
            for &dt in &dts {
                let mut opt = CaseOptions::thesis(dt, beta, alpha);
                opt.scheme.start = start;
                let e = wall_cmp::run_errors(&opt, 0.1);
                eo.push(e.overlap);
                ev.push(e.rate);
            }
            let zeta = wall_cmp::oracle(&CaseOptions::thesis(1e-4, beta, alpha)).zeta();
            let derived = if start == StartVelocity::Thesis || beta > 0.0 {
                "1"
            } else {
                "2"
            };
            for (q, e) in [("overlap", &eo), ("rate", &ev)] {
                let (order, range) = fit_cells(observed_order(&dts, e));
                t.row(vec![
                    "wall".into(),
                    beta.to_string(),
                    alpha.to_string(),
                    format!("{zeta:.3}"),
                    start_name(start).into(),
                    q.into(),
                    order,
                    range,
                    sig(e[0], 3),
                    derived.into(),
                ]);
            }
            curves.push(Series {
                label: format!("{}, beta {beta}, alpha {alpha}", start_name(start)),
                points: dts.iter().copied().zip(eo).collect(),
            });
        }
    }
    for beta in [0.0, 0.001, 0.01, 0.1] {
        let e: Vec<f64> = dts
            .iter()
            .map(|&dt| collision::measure(&CaseOptions::thesis(dt, beta, 0.0), 0.03).velocity_error)
            .collect();
        let zeta = collision::oracle(
            &CaseOptions::thesis(1e-4, beta, 0.0),
            dem_oracles::collision::ContactModel::NoTension,
        )
        .zeta();
        let (order, range) = fit_cells(observed_order(&dts, &e));
        let derived = if beta > 0.0 { "1" } else { "2" };
        t.row(vec![
            "collision".into(),
            beta.to_string(),
            "0".into(),
            format!("{zeta:.3}"),
            "either".into(),
            "v1".into(),
            order,
            range,
            sig(e[0], 3),
            derived.into(),
        ]);
    }
    s.push(&t.render());
    s.push(
        "Why the orders below 2, measured: the leapfrog is second order by itself (the half-step \
         start without contact damping shows 2.00, with and without global damping, which the \
         thesis evaluates at the mean of the two half-step velocities). (1) The thesis start takes \
         `v(0)` as `V^{-dT/2}`: the exact discrete solution is \
         `y_n = y_0 cos(theta (n + 1/2)) / cos(theta/2)`, a phase lead of half a step, first \
         order; switching only the start to the half step turns 1.00 into 2.00 at beta = 0. \
         (2) The dashpot reads the lagged half-step velocity `V^{T - dT/2}`: with the half-step \
         start and beta > 0 the order stays 1.00, so the lag alone costs the order. In the \
         collision the disks start touching and no force acts at n = 0, so the start convention \
         does not matter and only the lag does.",
    );
    s.figure(
        "figures/convergence_wall.svg",
        "Wall settling: max overlap error / (m g / k) against dt, sphere mass",
        LinePlot {
            title: "Wall settling: overlap error vs dt".into(),
            x_label: "dt (s)".into(),
            y_label: "max |overlap error| / (m g / k)".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            series: curves,
        }
        .to_svg(),
    );
    s
}
