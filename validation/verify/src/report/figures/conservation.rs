//! Figs. 5-11 and 5-12: the percent change of momentum and of kinetic energy in the collision
//! against beta, dt = 1e-4 s, beside the kinetic-energy change of both oracles.

use rayon::prelude::*;

use super::velocity_error::DT;
use super::{slug, CONVENTIONS};
use crate::cases::CaseOptions;
use crate::compare::collision::{oracle, CollisionResult};
use crate::sweep::collision::measure;
use dem_kernel::MassModel;
use dem_oracles::collision::ContactModel;
use dem_oracles::thesis_quotes as q;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::{Legend, LinePlot, Scale, Series, Style};

/// The beta values of the curves: 0 to 0.1 s in steps of 0.0025 s, with 0.001 s added.
pub fn betas() -> Vec<f64> {
    let mut v: Vec<f64> = (0..=40).map(|i| 0.0025 * i as f64).collect();
    v.push(0.001);
    v.sort_by(f64::total_cmp);
    v
}

/// The oracle's kinetic-energy change in percent, `-(1 - e^2) mu / m1 x 100` for equal disks;
/// a contact that never ends (pulling dashpot, zeta >= 1) tends to a joint motion, e = 0.
pub fn oracle_kinetic_change(opt: &CaseOptions, model: ContactModel) -> f64 {
    let o = oracle(opt, model);
    let e = o.restitution().unwrap_or(0.0);
    -(1.0 - e * e) * o.reduced_mass() / o.m1 * 100.0
}

fn runs(mass_model: MassModel) -> Vec<(f64, Option<CollisionResult>)> {
    betas()
        .par_iter()
        .map(|&beta| {
            let opt = CaseOptions::thesis(DT, beta, 0.0).with_mass_model(mass_model);
            (beta, measure(&opt).outcome.ok().map(|m| m.result))
        })
        .collect()
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Figs. 5-11 and 5-12: momentum and kinetic energy against beta");
    let (mut momentum, mut energy) = (Vec::new(), Vec::new());
    let mut t = Table::new(&[
        "mass",
        "max |momentum change| (%)",
        "KE change at beta = 0.05 s: kernel / no-tension / pulling (%)",
        "KE change at beta = 0.1 s: kernel / no-tension / pulling (%)",
        "unstable betas",
    ]);
    for (mass_model, name) in CONVENTIONS {
        let r = runs(mass_model);
        let ok: Vec<(f64, CollisionResult)> =
            r.iter().filter_map(|(b, m)| m.map(|m| (*b, m))).collect();
        let unstable: Vec<String> = r
            .iter()
            .filter(|(_, m)| m.is_none())
            .map(|(b, _)| sig(*b, 2))
            .collect();
        let m = slug(mass_model);
        momentum.push(Series {
            label: format!("kernel, {m}"),
            points: ok
                .iter()
                .map(|(b, m)| (*b, 100.0 * m.momentum_change))
                .collect(),
        });
        let opt = |beta| CaseOptions::thesis(DT, beta, 0.0).with_mass_model(mass_model);
        energy.push(Series {
            label: format!("kernel, {m}"),
            points: ok
                .iter()
                .map(|(b, m)| (*b, 100.0 * m.kinetic_change))
                .collect(),
        });
        for (model, what) in [
            (ContactModel::NoTension, "no-tension oracle"),
            (ContactModel::PullingDashpot, "pulling-dashpot model"),
        ] {
            energy.push(Series {
                label: format!("{what}, {m}"),
                points: betas()
                    .into_iter()
                    .map(|b| (b, oracle_kinetic_change(&opt(b), model)))
                    .collect(),
            });
        }
        let at = |beta: f64| {
            let kernel = ok
                .iter()
                .find(|(b, _)| (b - beta).abs() < 1e-12)
                .map_or("unstable".into(), |(_, m)| {
                    format!("{:.3}", 100.0 * m.kinetic_change)
                });
            format!(
                "{kernel} / {:.3} / {:.3}",
                oracle_kinetic_change(&opt(beta), ContactModel::NoTension),
                oracle_kinetic_change(&opt(beta), ContactModel::PullingDashpot)
            )
        };
        let max_p = ok
            .iter()
            .map(|(_, m)| m.momentum_change)
            .fold(0.0, f64::max);
        t.row(vec![
            name.into(),
            sig(100.0 * max_p, 2),
            at(q::FIG_5_12_PLATEAU_BETA),
            at(q::COLLISION_BETA_CALLED_OVER_DAMPED),
            if unstable.is_empty() {
                "none".into()
            } else {
                unstable.join(", ")
            },
        ]);
    }
    s.push(&format!(
        "dt = {DT} s, beta from 0 to 0.1 s in steps of 0.0025 s (and 0.001 s). Momentum and \
         kinetic energy are taken from the half-step velocities after separation. Thesis states \
         (quoted): the momentum change was \"less than {} %\" in all runs; the kinetic-energy \
         change \"increased from 0 % to about {} %\" as beta went from 0 to {} s and \"did not \
         change\" from {} to {} s. The pulling-dashpot model (the thesis's analytic one) loses \
         exactly 50 % once zeta >= 1, where the disks move on together; the no-tension contact \
         of the kernel always lets them part (e > 0), so its loss approaches 50 % without \
         reaching it.",
        sig(q::FIG_5_11_MOMENTUM_CHANGE_BOUND, 1),
        q::FIG_5_12_KINETIC_ENERGY_CHANGE,
        q::FIG_5_12_PLATEAU_BETA,
        q::FIG_5_12_PLATEAU_BETA,
        q::COLLISION_BETA_CALLED_OVER_DAMPED,
    ));
    s.push(&t.render());
    let style = Style {
        legend: Legend::UpperRight,
        markers: true,
        ..Style::default()
    };
    s.figure(
        "figures/fig5_11.svg",
        "Fig. 5-11 recomputed: percent change of momentum against beta (round-off level)",
        LinePlot {
            title: "Fig. 5-11: momentum change".into(),
            x_label: "beta (s)".into(),
            y_label: "|p_end - p_0| / p_0 x 100 (%)".into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: momentum,
        }
        .to_svg_styled(&style),
    );
    s.figure(
        "figures/fig5_12.svg",
        "Fig. 5-12 recomputed: percent change of kinetic energy against beta",
        LinePlot {
            title: "Fig. 5-12: kinetic-energy change".into(),
            x_label: "beta (s)".into(),
            y_label: "(K_end - K_0) / K_0 x 100 (%)".into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: energy,
        }
        .to_svg_styled(&Style {
            markers: false,
            ..style
        }),
    );
    s
}
