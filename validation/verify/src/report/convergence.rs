//! Section: observed orders of accuracy against the continuous oracles.

use crate::cases::CaseOptions;
use crate::compare::{collision, wall as wall_cmp};
use dem_kernel::{Damping, SchemeOptions, StartVelocity};
use dem_pages::fit::{observed_order, OrderFit};
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::{LinePlot, Scale, Series};

/// The dt values of the convergence study: 1e-4 / 2^k, k = 0..7.
pub fn convergence_dts() -> Vec<f64> {
    (0..8).map(|k| 1e-4 / 2f64.powi(k)).collect()
}

/// The schemes compared: the thesis reading, the thesis reading with only the half-step start,
/// and the second-order scheme.
pub fn schemes() -> Vec<(&'static str, SchemeOptions)> {
    let half_step = SchemeOptions {
        start: StartVelocity::HalfStep,
        ..SchemeOptions::thesis()
    };
    vec![
        ("thesis", SchemeOptions::thesis()),
        ("thesis + half-step start", half_step),
        ("second order", SchemeOptions::second_order()),
    ]
}

/// The order derived for a scheme on a wall or collision case with contact damping `beta`.
fn derived_order(scheme: &SchemeOptions, beta: f64, collision: bool) -> &'static str {
    let lagged = scheme.damping == Damping::Lagged && beta > 0.0;
    let thesis_start = scheme.start == StartVelocity::Thesis && !collision;
    if lagged || thesis_start {
        "1"
    } else {
        "2"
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
        "scheme",
        "quantity",
        "order",
        "fit range dt (s)",
        "error at 1e-4 s",
        "derived",
    ]);
    let mut curves = Vec::new();
    // Overlap orders by (scheme, beta, alpha), quoted in the explanation below.
    let mut wall_orders: Vec<(&str, f64, f64, f64)> = Vec::new();
    for (name, scheme) in schemes() {
        // The last pair is Table 4-1's, the study's operating point (zeta = 15.8 on the wall).
        let cases = [
            (0.0, 0.0),
            (0.01, 0.0),
            (0.1, 0.0),
            (0.0, 3.0),
            (0.01, 3.0),
            (0.15, 3.0),
        ];
        for (beta, alpha) in cases {
            let (mut eo, mut ev) = (Vec::new(), Vec::new());
            for &dt in &dts {
                let opt = CaseOptions {
                    scheme,
                    ..CaseOptions::thesis(dt, beta, alpha)
                };
                let e = wall_cmp::run_errors(&opt, 0.1);
                eo.push(e.overlap);
                ev.push(e.rate);
            }
            let zeta = wall_cmp::oracle(&CaseOptions::thesis(1e-4, beta, alpha)).zeta();
            let derived = derived_order(&scheme, beta, false);
            if let Some(f) = observed_order(&dts, &eo) {
                wall_orders.push((name, beta, alpha, f.order));
            }
            for (q, e) in [("overlap", &eo), ("rate", &ev)] {
                let (order, range) = fit_cells(observed_order(&dts, e));
                t.row(vec![
                    "wall".into(),
                    beta.to_string(),
                    alpha.to_string(),
                    format!("{zeta:.3}"),
                    name.into(),
                    q.into(),
                    order,
                    range,
                    sig(e[0], 3),
                    derived.into(),
                ]);
            }
            if alpha == 0.0 && beta < 0.1 {
                curves.push(Series {
                    label: format!("{name}, beta {beta}"),
                    points: dts.iter().copied().zip(eo).collect(),
                });
            }
        }
    }
    let collision_schemes = [
        ("thesis", SchemeOptions::thesis()),
        ("second order", SchemeOptions::second_order()),
    ];
    for (name, scheme) in collision_schemes {
        for beta in [0.0, 0.001, 0.01, 0.1, 0.15] {
            let e: Vec<f64> = dts
                .iter()
                .map(|&dt| {
                    let opt = CaseOptions {
                        scheme,
                        ..CaseOptions::thesis(dt, beta, 0.0)
                    };
                    collision::measure(&opt, 0.03).velocity_error
                })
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
                name.into(),
                "v1".into(),
                order,
                range,
                sig(e[0], 3),
                derived.into(),
            ]);
        }
    }
    s.push(&t.render());
    let ord = |name: &str, beta: f64, alpha: f64| {
        wall_orders
            .iter()
            .find(|o| o.0 == name && o.1 == beta && o.2 == alpha)
            .map_or("-".to_string(), |o| format!("{:.2}", o.3))
    };
    let (half, second) = ("thesis + half-step start", "second order");
    s.push(&format!(
        "Why the orders below 2, measured: the leapfrog is second order by itself (the half-step \
         start without contact damping shows {} and {} with alpha = 3 1/s, which the thesis \
         evaluates at the mean of the two half-step velocities). (1) The thesis start takes \
         `v(0)` as `V^{{-dT/2}}`: the exact discrete solution is \
         `y_n = y_0 cos(theta (n + 1/2)) / cos(theta/2)`, a phase lead of half a step, first \
         order; switching only the start to the half step turns {} into {} at beta = 0. \
         (2) The dashpot reads the lagged half-step velocity `V^{{T - dT/2}}`: with the half-step \
         start and beta = 0.01 s the order is {}, so the lag alone costs the order. In the \
         collision the disks start touching and no force acts at n = 0, so the start convention \
         does not matter and only the lag does. (3) The second-order scheme solves the dashpots \
         and the global damping implicitly (the L-stable three-stage SDIRK method), starts new springs at the overlap \
         force and lets the dashpot act from the estimated moment of touch (the leapfrog impulse of \
         the first contact step is weighted by `1/2 + overlap/(|dV_n| dT)`): order {} on the wall \
         with beta = 0.01 s, {} with alpha = 3 1/s added, and {} at Table 4-1's beta = 0.15 s, \
         alpha = 3 1/s (zeta = 15.8 on the wall: the study's operating point); the restitution \
         orders are in the table. \
         Its collision v1 max-norm stays first order for beta > 0 for a measured reason: touching \
         at t = 0 is not contact (`d < r_i + r_j`), so the first half step `V^{{dT/2}} = v0` misses \
         the dashpot that acts from t = 0+ in the oracle, an O(c v0 dT / mu) error in that one \
         velocity, corrected at the next step.",
        ord(half, 0.0, 0.0),
        ord(half, 0.0, 3.0),
        ord("thesis", 0.0, 0.0),
        ord(half, 0.0, 0.0),
        ord(half, 0.01, 0.0),
        ord(second, 0.01, 0.0),
        ord(second, 0.01, 3.0),
        ord(second, 0.15, 3.0),
    ));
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
