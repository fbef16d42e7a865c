//! Section: the per-mode amplification of the three dashpot methods against the exact flow
//! ([`dem_oracles::amplification`]).

use super::Section;
use crate::markdown::{sig, Table};
use crate::plot::{Legend, LinePlot, Scale, Series, Style};
use dem_oracles::amplification::{exact_moduli, DashpotMethod, METHODS};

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
    // The two moduli of the full one-step matrix at the study's omega dT.
    let zetas: Vec<f64> = grid().iter().map(|x| x / (omega * dt)).collect();
    let mut modes = vec![
        Series {
            label: "exact, larger".into(),
            points: zetas
                .iter()
                .map(|&z| (z * omega * dt, exact_moduli(omega, z, dt).0))
                .collect(),
        },
        Series {
            label: "exact, smaller".into(),
            points: zetas
                .iter()
                .map(|&z| (z * omega * dt, exact_moduli(omega, z, dt).1))
                .collect(),
        },
    ];
    for m in METHODS {
        for (which, pick) in [("larger", 0), ("smaller", 1)] {
            modes.push(Series {
                label: format!("{}, {which}", label(m)),
                points: zetas
                    .iter()
                    .map(|&z| {
                        let (a, b) = m.moduli(omega, z, dt);
                        (z * omega * dt, if pick == 0 { a } else { b })
                    })
                    .filter(|(_, r)| *r <= 10.0)
                    .collect(),
            });
        }
    }
    let plot = LinePlot {
        title: format!(
            "Eigenvalue moduli of one step, omega dT = {}",
            sig(omega * dt, 3)
        ),
        x_label: "zeta omega dT".into(),
        y_label: "|eigenvalue|".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series: modes,
    };
    s.figure(
        "figures/amplification_modes.svg",
        "Both eigenvalue moduli of the one-step matrix of the study's contact mode (5 mm disks, \
         dt = 1e-4 s) against the exact flow's, over the damping: where zeta > 1 the exact flow \
         has a slow (spring) and a fast (dashpot) mode; every method follows the slow one, and \
         only the L-stable method also kills the fast one (the trapezoidal's stays near 1 in \
         modulus, alternating in sign; the lagged one leaves the plot where it turns unstable)",
        plot.to_svg_styled(&Style {
            legend: Legend::LowerLeft,
            dashed: vec![1, 3, 5, 7],
            colours: vec![9, 9, 0, 0, 1, 1, 2, 2],
            ..Style::default()
        }),
    );
    s
}
