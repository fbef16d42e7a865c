//! Fig. 5-10: both disks' velocities through the collision for several beta, dt = 1e-4 s,
//! with the contact durations of the kernel and of both oracles.

use super::velocity_error::DT;
use super::{collision_run, failed, slug, thin, CONVENTIONS};
use crate::cases::collision::V0;
use crate::cases::CaseOptions;
use crate::compare::collision::{evaluate, oracle};
use crate::sweep::collision::duration;
use crate::sweep::grid::FIXED_BETAS;
use dem_oracles::collision::ContactModel;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::{Legend, LinePlot, Scale, Series, Style};

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Fig. 5-10: velocities through the collision");
    s.push(&format!(
        "v1 (solid) and v2 (dashed, same colour) over v0, dt = {DT} s, beta = 0, 0.001, 0.01, \
         0.05, 0.1 s. Thesis states (quoted): without damping the momentum of disk 1 is \
         completely transferred; with damping disk 1 keeps part of its velocity; over-damped, \
         \"the two particles act as a single joint particle\"; \"the duration of contact is \
         increased as beta is increased\". The table gives the kernel's contact duration (steps \
         with a pushing force) beside the no-tension oracle's (the force reaches zero) and the \
         pulling-dashpot model's (the overlap reaches zero; never for zeta >= 1), and the final \
         velocities."
    ));
    let mut t = Table::new(&[
        "mass",
        "beta (s)",
        "zeta",
        "duration kernel (ms)",
        "no-tension (ms)",
        "pulling dashpot (ms)",
        "final v1 / v0, v2 / v0 (kernel)",
        "no-tension oracle",
    ]);
    for (mass_model, name) in CONVENTIONS {
        let mut curves = Vec::new();
        for beta in FIXED_BETAS {
            let opt = CaseOptions::thesis(DT, beta, 0.0).with_mass_model(mass_model);
            let (run, failure) = collision_run(&opt, duration(mass_model));
            let nt = oracle(&opt, ContactModel::NoTension);
            let pulling = oracle(&opt, ContactModel::PullingDashpot);
            let ms = |d: Option<f64>| d.map_or("never ends".into(), |d| sig(1e3 * d, 3));
            let n = run.v1.len() - 1;
            let (f1, f2) = nt.final_velocities().expect("the no-tension contact ends");
            t.row(vec![
                slug(mass_model).into(),
                sig(beta, 3),
                sig(nt.zeta(), 3),
                if failure.is_some() {
                    "unstable".into()
                } else {
                    ms(Some(evaluate(&opt, &run).duration))
                },
                ms(nt.contact_duration()),
                ms(pulling.contact_duration()),
                format!(
                    "{}, {}",
                    sig(run.v1_half[n] / V0, 3),
                    sig(run.v2_half[n] / V0, 3)
                ),
                format!("{}, {}", sig(f1 / V0, 3), sig(f2 / V0, 3)),
            ]);
            let idx = thin(run.v1.len(), 1200);
            let label = format!("beta = {beta} s{}", failed(&failure));
            for (v, who) in [(&run.v1, "v1"), (&run.v2, "v2")] {
                curves.push(Series {
                    label: format!("{who}, {label}"),
                    points: idx
                        .iter()
                        .map(|&i| (1e3 * run.overlap.time(i), v[i] / V0))
                        .collect(),
                });
            }
        }
        let k = curves.len();
        s.figure(
            &format!("figures/fig5_10_{}.svg", slug(mass_model)),
            &format!("Fig. 5-10 recomputed: v1 and v2 over time, {name}"),
            LinePlot {
                title: format!("Fig. 5-10, {name}"),
                x_label: "t (ms)".into(),
                y_label: "v / v0".into(),
                x_scale: Scale::Linear,
                y_scale: Scale::Linear,
                series: curves,
            }
            .to_svg_styled(&Style {
                legend: Legend::LowerRight,
                dashed: (1..k).step_by(2).collect(),
                colours: (0..k).map(|i| i / 2).collect(),
                ..Style::default()
            }),
        );
    }
    s.push(&t.render());
    s
}
