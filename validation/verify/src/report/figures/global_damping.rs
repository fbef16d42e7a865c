//! Figs. 5-6 and 5-7: the effect of global damping alpha on the wall overlap, without contact
//! damping (beta = 0) and with it (beta = 0.01 s), dt = 1e-4 s. On the wall global damping is
//! one more dashpot (errata), so each run is also held against the oscillator with
//! `beta + alpha m / k`.

use super::overlap_plot;
use super::settling::{settling_time, window, RUN_TIME};
use super::{failed, slug, thin, wall_oracle, wall_run, CONVENTIONS};
use crate::cases::{CaseOptions, OverlapSeries};
use crate::compare::wall::errors;
use crate::sweep::grid::{to_standard_gravity, ALPHAS};
use dem_oracles::derived::damped_frequency;
use dem_oracles::thesis_quotes as q;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::Series;

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Figs. 5-6 and 5-7: effect of global damping");
    s.push(&format!(
        "Overlap over time for alpha = 0, 0.5, 1, 3, 10 1/s, dt = {} s, without contact damping \
         (Fig. 5-6) and with beta = {} s (Fig. 5-7; the thesis does not say which beta its \
         figure used). Thesis states: global damping \"did not affect the frequency of the \
         oscillations and could not produce non-oscillatory motion\", and its contribution \
         \"becomes less significant when the contact damping is increased\" (quoted). Computed \
         below: the damping ratio with alpha folded in, `zeta = (beta k/m + alpha)/(2 omega)`, the \
         damped frequency ratio `sqrt(1 - zeta^2)`, the alpha that makes the motion critically \
         damped, and the run's max error against that oscillator (relative to `m g / k`), which \
         shows the comparison the thesis calls impossible.",
        q::WALL_TIME_STEP,
        q::WALL_BETA_CALLED_UNDER_DAMPED,
    ));
    let mut t = Table::new(&[
        "mass",
        "beta (s)",
        "alpha (1/s)",
        "zeta",
        "omega_d / omega",
        "alpha for zeta = 1 (1/s)",
        "max |err| / (m g/k), 3 s",
    ]);
    for (fig, beta) in [("5-6", 0.0), ("5-7", q::WALL_BETA_CALLED_UNDER_DAMPED)] {
        for (mass_model, name) in CONVENTIONS {
            let mut runs = Vec::new();
            for alpha in ALPHAS {
                let opt =
                    CaseOptions::thesis(q::WALL_TIME_STEP, beta, alpha).with_mass_model(mass_model);
                let o = wall_oracle(&opt);
                let (run, failure) = wall_run(&opt, RUN_TIME);
                let (w, z) = (o.omega(), o.zeta());
                let alpha_c = 2.0 * w - beta * o.kn / o.mass;
                t.row(vec![
                    slug(mass_model).into(),
                    sig(beta, 3),
                    sig(alpha, 3),
                    sig(z, 3),
                    damped_frequency(w, z).map_or("none (zeta >= 1)".into(), |wd| sig(wd / w, 3)),
                    if alpha_c > 0.0 {
                        sig(alpha_c, 3)
                    } else {
                        "none: over-damped at alpha = 0".into()
                    },
                    if failure.is_some() {
                        "unstable".into()
                    } else {
                        sig(
                            errors(&opt, &to_standard_gravity(mass_model, &run)).overlap,
                            3,
                        )
                    },
                ]);
                let label = format!(
                    "alpha = {alpha} 1/s, zeta = {}{}",
                    sig(z, 3),
                    failed(&failure)
                );
                runs.push((label, run, o.static_deflection()));
            }
            let dt = q::WALL_TIME_STEP;
            let shown = plotted_window(&runs, dt, window(mass_model));
            let n = dem_kernel::steps_in(shown, dt) as usize + 1;
            let curves: Vec<Series> = runs
                .iter()
                .map(|(label, run, _)| Series {
                    label: label.clone(),
                    points: thin(n.min(run.len()), 1500)
                        .into_iter()
                        .map(|i| (run.time(i), 1e3 * run.overlap[i]))
                        .collect(),
                })
                .collect();
            let what = format!("{name}, beta = {beta} s");
            let file = format!("fig{}_{}", fig.replace('-', "_"), slug(mass_model));
            s.figure(
                &format!("figures/{file}.svg"),
                &format!(
                    "Fig. {fig} recomputed: overlap over time for several alpha, {what} (to {} s{})",
                    sig(shown, 2),
                    if shown < window(mass_model) {
                        ": twice the time the slowest run takes to settle"
                    } else {
                        ""
                    }
                ),
                overlap_plot(format!("Fig. {fig}, {what}"), curves),
            );
            if beta > 0.0 {
                s.figure(
                    &format!("figures/{file}_change.svg"),
                    &format!(
                        "Fig. {fig}: what global damping changes, the overlap minus the alpha = 0 \
                         run's, {what}: how much alpha still does beside the contact dashpot"
                    ),
                    change_plot(format!("Fig. {fig}, change by alpha, {what}"), &runs, n),
                );
            }
        }
    }
    s.push(&t.render());
    s
}

/// The plotted time: twice the time the slowest of `runs` takes to settle within
/// [`super::settling::SETTLED_BAND`] of its static deflection, at most `longest` (all of it when one does not
/// settle).
fn plotted_window(runs: &[(String, OverlapSeries, f64)], dt: f64, longest: f64) -> f64 {
    runs.iter()
        .map(|(_, run, ds)| settling_time(&run.overlap, dt, *ds))
        .collect::<Option<Vec<f64>>>()
        .map_or(longest, |t| {
            (2.0 * t.into_iter().fold(0.0, f64::max)).clamp(dt, longest)
        })
}

/// The overlap of each run but the first (alpha = 0) minus the first's, micrometres, over the
/// first `n` steps.
fn change_plot(title: String, runs: &[(String, OverlapSeries, f64)], n: usize) -> String {
    use dem_pages::plot::{LinePlot, Scale, Style};
    let (_, first, _) = &runs[0];
    let series = runs[1..]
        .iter()
        .map(|(label, run, _)| Series {
            label: label.clone(),
            points: thin(n.min(run.len()).min(first.len()), 1500)
                .into_iter()
                .map(|i| (run.time(i), 1e6 * (run.overlap[i] - first.overlap[i])))
                .collect(),
        })
        .collect();
    LinePlot {
        title,
        x_label: "t (s)".into(),
        y_label: "overlap change (um)".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
    }
    // Each alpha in the colour it has in the overlap figure (alpha = 0 is the first).
    .to_svg_styled(&Style {
        colours: (1..runs.len()).collect(),
        ..Style::default()
    })
}
