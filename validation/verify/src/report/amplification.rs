//! Section: the per-mode amplification of the three dashpot methods against the exact flow
//! ([`dem_oracles::amplification`]).

use dem_oracles::amplification::{exact_moduli, DashpotMethod, METHODS};
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::{Legend, LinePlot, Scale, Series, Style};

/// The study's contact mode: a pair of 5 mm disks (sphere mass, Table 4-1: K_n = 200 N/m,
/// rho = 2560 kg/m^3) at dt = 1e-4 s: `omega = sqrt(k / mu)`, `mu = m/2`.
pub fn study_mode() -> (f64, f64) {
    let m = dem_kernel::MassModel::Sphere.mass(0.005, 2560.0);
    let omega = (200.0 / (0.5 * m)).sqrt();
    (omega, 1e-4)
}

/// `zeta omega dT` from 1e-3 to 1e3, 10 points a decade.
fn grid() -> Vec<f64> {
    (0..=60)
        .map(|k| 10f64.powf(-3.0 + k as f64 / 10.0))
        .collect()
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Per-mode amplification of the dashpot methods");
    let (omega, dt) = study_mode();
    let zeta_study = 0.15 * omega / 2.0;
    s.push(&format!(
        "One mode of a linear contact network, `x'' = -omega^2 x - 2 zeta omega x'`, advanced by \
         the kernel's cycle: the spring force held at `x_n` over the velocity step, the \
         velocity then advanced by the method's factor `R(z)`, `z = c dT / m = 2 zeta omega dT`, \
         about the step's terminal velocity (derived in `dem_oracles::amplification`; \
         `tests/amplification.rs` checks that each kernel step is that matrix, at dt = 1e-4 s \
         and zeta from 0.1 to 1000). Per step the exact flow multiplies the geometric mean of \
         its two eigenvalue moduli by `e^(-zeta omega dT)`, the method by `sqrt(|R(z)|)` \
         (`det A = R`): so the first figure, `R(z)` against `e^(-z)`, is the amplification the \
         damping sets. Lagged (thesis): `R = 1 - z`, first order, leaves [-1, 1] at `z = 2`. \
         Trapezoidal: `(1 - z/2)/(1 + z/2)`, tends to -1. L-stable (three-stage SDIRK, \
         gamma = (3 + sqrt 3)/6): `(1 + (3 gamma - 1) z)/(1 + gamma z)^3`, in (0, 1], tends to \
         0. \
         The study's contact (5 mm disks, sphere mass, beta = 0.15 s, dt = 1e-4 s): \
         omega dT = {}, zeta = {}, z = {}.",
        sig(omega * dt, 3),
        sig(zeta_study, 3),
        sig(2.0 * zeta_study * omega * dt, 3),
    ));
    let mut t = Table::new(&[
        "z = c dT / m",
        "exact e^-z",
        "lagged",
        "trapezoidal",
        "l_stable",
    ]);
    for z in [1e-2, 0.1, 1.0, 2.0, 4.5, 10.0, 100.0, 1e3] {
        let mut row = vec![sig(z, 2), sig((-z).exp(), 3)];
        row.extend(METHODS.iter().map(|m| sig(m.factor(z), 3)));
        t.row(row);
    }
    s.push(&t.render());
    let label = |m: DashpotMethod| m.name().to_string();
    let mut series = vec![Series {
        label: "exact e^(-2 zeta omega dT)".into(),
        points: grid().iter().map(|&x| (x, (-2.0 * x).exp())).collect(),
    }];
    series.extend(METHODS.iter().map(|&m| {
        Series {
            label: label(m),
            points: grid()
                .iter()
                .map(|&x| (x, m.factor(2.0 * x)))
                .filter(|(_, r)| r.abs() <= 1.5)
                .collect(),
        }
    }));
    let plot = LinePlot {
        title: "Velocity factor per step of a damped mode".into(),
        x_label: "zeta omega dT".into(),
        y_label: "R(2 zeta omega dT)".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Linear,
        series,
    };
    s.figure(
        "figures/amplification_factor.svg",
        "The dashpot's velocity factor per step R(z), z = 2 zeta omega dT, against the exact \
         e^-z: the lagged factor is drawn while |R| <= 1.5 (beyond z = 2 it is unstable); the \
         trapezoidal factor tends to -1, the L-stable one stays positive and tends to 0",
        plot.to_svg_styled(&Style {
            legend: Legend::LowerLeft,
            ..Style::default()
        }),
    );
    // The fast (dashpot) mode of the full one-step matrix at the study's omega dT: the smaller
    // modulus (the larger, the slow spring mode, is within 1e-3 of the exact one for every
    // method where it is stable, so it is given in the text, not drawn over).
    let zetas: Vec<f64> = grid().iter().map(|x| x / (omega * dt)).collect();
    let shown = |r: f64| (1e-8..=10.0).contains(&r);
    let mut modes = vec![Series {
        label: "exact".into(),
        points: zetas
            .iter()
            .map(|&z| (z * omega * dt, exact_moduli(omega, z, dt).1))
            .filter(|(_, r)| shown(*r))
            .collect(),
    }];
    for m in METHODS {
        modes.push(Series {
            label: label(m),
            points: zetas
                .iter()
                .map(|&z| (z * omega * dt, m.moduli(omega, z, dt).1))
                .filter(|(_, r)| shown(*r))
                .collect(),
        });
    }
    let slow_gap = METHODS
        .iter()
        .flat_map(|&m| {
            zetas.iter().filter_map(move |&z| {
                let (a, _) = m.moduli(omega, z, dt);
                let exact = exact_moduli(omega, z, dt).0;
                (a <= 1.0).then(|| (a - exact).abs())
            })
        })
        .fold(0.0, f64::max);
    let plot = LinePlot {
        title: format!(
            "Fast mode: smaller eigenvalue modulus per step, omega dT = {}",
            sig(omega * dt, 3)
        ),
        x_label: "zeta omega dT".into(),
        y_label: "|smaller eigenvalue|".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series: modes,
    };
    s.figure(
        "figures/amplification_modes.svg",
        &format!(
            "The fast (dashpot) mode of the study's contact (5 mm disks, dt = 1e-4 s): the \
             smaller eigenvalue modulus of the one-step matrix against the exact flow's, over \
             the damping (drawn between 1e-8 and 10). The trapezoidal one stays near 1 \
             (alternating in sign: the overshoot), the lagged one leaves the plot where it turns \
             unstable, the L-stable one falls like the exact one, later. The larger modulus \
             (the slow spring mode) is within {} of the exact one for every method wherever \
             the method is stable",
            sig(slow_gap, 2)
        ),
        plot.to_svg_styled(&Style {
            legend: Legend::LowerLeft,
            colours: vec![9, 1, 2, 3],
            ..Style::default()
        }),
    );
    s
}
