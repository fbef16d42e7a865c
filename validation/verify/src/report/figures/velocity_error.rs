//! Fig. 5-9: the error of disk 1's velocity over time for several beta, dt = 1e-4 s, in the
//! thesis's percent error against its own analytic model (the pulling dashpot) and in the
//! well-posed error relative to v0 against the no-tension oracle (the kernel's model).

use super::metric::{finite_max, scaled_percent, thesis_percent};
use super::{collision_run, failed, slug, thin, CONVENTIONS};
use crate::cases::collision::V0;
use crate::cases::CaseOptions;
use crate::compare::collision::oracle;
use crate::sweep::collision::duration;
use crate::sweep::grid::collision_betas;
use dem_oracles::collision::ContactModel;
use dem_oracles::thesis_quotes as q;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::{LinePlot, Scale, Series};

/// Time step of the collision figures, s (the thesis's 1e-4 s "for all simulations").
pub const DT: f64 = 1e-4;

/// The thesis's numbers for a beta, as quoted, or "-".
fn quoted(beta: f64, zeta: f64) -> String {
    let mut v = Vec::new();
    if beta == 0.0 {
        v.push(format!("final about {} %", q::FIG_5_9_FINAL_ERROR_UNDAMPED));
    }
    if beta == 0.001 {
        v.push(format!(
            "peak {} %, then about {} %",
            q::FIG_5_9_PEAK_ERROR_BETA_0_001,
            q::FIG_5_9_LATE_ERROR_UNDER_DAMPED
        ));
    }
    if beta == 0.01 {
        v.push(format!(
            "peak {} %, then about {} %",
            q::FIG_5_9_PEAK_ERROR_BETA_0_01,
            q::FIG_5_9_LATE_ERROR_UNDER_DAMPED
        ));
    }
    if beta == q::COLLISION_BETA_CALLED_OVER_DAMPED {
        v.push(format!("final {} %", q::FIG_5_9_FINAL_ERROR_BETA_0_1));
    }
    if zeta > 1.0 && beta == q::COLLISION_BETA_CALLED_OVER_DAMPED {
        v.push(format!(
            "below {} % throughout",
            q::FIG_5_9_OVER_DAMPED_MAX_ERROR
        ));
    }
    if v.is_empty() {
        "-".into()
    } else {
        v.join("; ")
    }
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Fig. 5-9: error of disk 1's velocity over time");
    s.push(&format!(
        "dt = {DT} s, the disks touch at t = 0 with v0 = 1 cm/s; runs of 3 undamped contact \
         durations. First plot: the thesis's percent error `(v1_exact - v1_sim) / v1_exact x 100` \
         against its own analytic model (the dashpot may pull; the contact ends at zero overlap, \
         never for zeta >= 1), absolute value on a log scale. Second plot: the well-posed \
         `|v1_sim - v1_exact| / v0 x 100` against the no-tension oracle, the model the kernel \
         implements. After an undamped collision v1 is exactly 0, so the thesis's measure divides \
         by zero (or by round-off): its \"final\" error at beta = 0 measures nothing, and the \
         table shows it as such. Thesis states (quoted): peak {} % for beta = 0.001 and {} % for \
         beta = 0.01, then about {} %; final error from about {} % (beta = 0) to {} % (beta = 0.1); \
         over-damped below {} % throughout.",
        q::FIG_5_9_PEAK_ERROR_BETA_0_001,
        q::FIG_5_9_PEAK_ERROR_BETA_0_01,
        q::FIG_5_9_LATE_ERROR_UNDER_DAMPED,
        q::FIG_5_9_FINAL_ERROR_UNDAMPED,
        q::FIG_5_9_FINAL_ERROR_BETA_0_1,
        q::FIG_5_9_OVER_DAMPED_MAX_ERROR,
    ));
    let mut t = Table::new(&[
        "mass",
        "beta (s)",
        "zeta",
        "thesis %: max / final (vs pulling dashpot)",
        "thesis %: max / final (vs no-tension)",
        "|err| / v0 %: max / final (vs no-tension)",
        "thesis states (quoted)",
    ]);
    let mut note = String::new();
    for (mass_model, name) in CONVENTIONS {
        let (mut thesis_curves, mut scaled_curves) = (Vec::new(), Vec::new());
        for beta in collision_betas(mass_model) {
            let opt = CaseOptions::thesis(DT, beta, 0.0).with_mass_model(mass_model);
            let (run, failure) = collision_run(&opt, duration(mass_model));
            let pulling = oracle(&opt, ContactModel::PullingDashpot);
            let nt = oracle(&opt, ContactModel::NoTension);
            let time = |i: usize| run.overlap.time(i);
            let th_p: Vec<f64> = (0..run.v1.len())
                .map(|i| thesis_percent(pulling.v1(time(i)), run.v1[i]))
                .collect();
            let th_n: Vec<f64> = (0..run.v1.len())
                .map(|i| thesis_percent(nt.v1(time(i)), run.v1[i]))
                .collect();
            let sc: Vec<f64> = (0..run.v1.len())
                .map(|i| scaled_percent(nt.v1(time(i)), run.v1[i], V0))
                .collect();
            let pair = |v: &[f64]| {
                let (m, bad) = finite_max(v.iter().copied());
                let last = v.last().copied().unwrap_or(f64::NAN);
                format!(
                    "{}{} / {}",
                    sig(m, 3),
                    if bad { " (and x/0 points)" } else { "" },
                    sig(last.abs(), 3)
                )
            };
            let zeta = nt.zeta();
            if mass_model == super::DISK && beta == q::COLLISION_BETA_CALLED_OVER_DAMPED {
                let n = run.v1.len() - 1;
                note = format!(
                    "**Which model the thesis's over-damped numbers match.** At beta = {beta} s \
                     (disk mass, zeta = {}) the kernel's disks part, disk 1 ending at v1 = {} v0 \
                     as the no-tension oracle has it ({} v0), while the pulling-dashpot model \
                     keeps them together at {} v0. By the thesis's own measure the kernel is \
                     then {} % off that model, not below {} % (quoted). The thesis's \
                     over-damped and final-error figures, like its Fig. 5-10 statements (a joint \
                     particle; a contact duration that grows with beta, where the no-tension \
                     duration falls: Fig. 5-10 table), match the pulling-dashpot model, which \
                     the no-tension contact the thesis describes (3.5) cannot produce; whether \
                     its code lacked the clamp or its numbers came from the analytic model, the \
                     thesis does not show (errata page).",
                    sig(zeta, 3),
                    sig(run.v1[n] / V0, 4),
                    sig(nt.v1(time(n)) / V0, 4),
                    sig(pulling.v1(time(n)) / V0, 4),
                    sig(th_p[n].abs(), 3),
                    q::FIG_5_9_OVER_DAMPED_MAX_ERROR,
                );
            }
            t.row(vec![
                slug(mass_model).into(),
                sig(beta, 3),
                sig(zeta, 3),
                pair(&th_p),
                pair(&th_n),
                pair(&sc),
                quoted(beta, zeta),
            ]);
            let label = format!(
                "beta = {} s, zeta = {}{}",
                sig(beta, 3),
                sig(zeta, 2),
                failed(&failure)
            );
            let idx = thin(run.v1.len(), 1500);
            thesis_curves.push(Series {
                label: label.clone(),
                points: idx.iter().map(|&i| (time(i), th_p[i].abs())).collect(),
            });
            scaled_curves.push(Series {
                label,
                points: idx.iter().map(|&i| (time(i), sc[i])).collect(),
            });
        }
        let plot = |title: String, y: &str, series| {
            LinePlot {
                title,
                x_label: "t (s)".into(),
                y_label: y.into(),
                x_scale: Scale::Linear,
                y_scale: Scale::Log,
                series,
            }
            .to_svg()
        };
        let m = slug(mass_model);
        s.figure(
            &format!("figures/fig5_9_{m}_thesis_percent.svg"),
            &format!("Fig. 5-9 as the thesis: |percent error| of v1 vs the pulling-dashpot model, {name}"),
            plot(format!("Fig. 5-9, thesis measure, {name}"), "|(exact - sim)/exact| x 100 (%)", thesis_curves),
        );
        s.figure(
            &format!("figures/fig5_9_{m}_relative_to_v0.svg"),
            &format!("Fig. 5-9 well-posed: |v1 error| / v0 vs the no-tension oracle, {name}"),
            plot(
                format!("Fig. 5-9, error / v0, {name}"),
                "|sim - exact| / v0 x 100 (%)",
                scaled_curves,
            ),
        );
    }
    s.push(&t.render());
    s.push(&note);
    s
}
