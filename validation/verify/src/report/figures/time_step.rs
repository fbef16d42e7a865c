//! Figs. 5-4 and 5-5: the error over time for three time steps, alpha = 0, beta = 0.01 s
//! ("under-damped") and 0.1 s ("over-damped"), in the thesis's percent error and in the
//! well-posed error relative to the static deflection ([`super::metric`]).

use super::metric::{finite_max, scaled_percent, thesis_percent};
use super::settling::window;
use super::{every, failed, slug, thin, wall_oracle, wall_run, CONVENTIONS};
use crate::cases::CaseOptions;
use dem_oracles::thesis_quotes as q;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::{LinePlot, Scale, Series};

/// The three time steps, s.
pub const DTS: [f64; 3] = [1e-3, 1e-4, 1e-5];

fn fmt_max((m, bad): (f64, bool)) -> String {
    if bad {
        format!("{} (and 0/0 or x/0 points)", sig(m, 3))
    } else {
        sig(m, 3)
    }
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Figs. 5-4 and 5-5: error over time for three time steps");
    s.push(&format!(
        "alpha = 0; beta = {} s (Fig. 5-4, \"under-damped\") and {} s (Fig. 5-5, \"over-damped\"); \
         dt = 1e-3, 1e-4, 1e-5 s. First plot of each pair: the thesis's percent error \
         `(Delta_exact - Delta_sim) / Delta_exact x 100`, sampled every {} s from t = {} s as the \
         thesis did (its t = 0 value is 0/0: the overlap starts at zero), drawn as its absolute \
         value on a log scale because it spans decades and changes sign. Second plot: the \
         well-posed error `|Delta_sim - Delta_exact| / (m g / k) x 100` at every step (thinned for \
         drawing), log scale. The thesis measure spikes wherever the exact under-damped overlap \
         swings back near zero, so it reads large where the run is accurate; the second measure \
         has a fixed denominator and shows the error itself. Thesis states: the error is larger \
         at the start and decreases, approaches zero sooner for the larger beta, and is smaller \
         for smaller time steps (quoted, no numbers given).",
        q::WALL_BETA_CALLED_UNDER_DAMPED,
        q::WALL_BETA_CALLED_OVER_DAMPED,
        q::FIGURE_SAMPLING_INTERVAL,
        q::FIGURE_SAMPLING_INTERVAL,
    ));
    let mut t = Table::new(&[
        "mass",
        "beta (s)",
        "zeta",
        "dt (s)",
        "thesis % at t = 0.02 s",
        "max thesis % (0.02 s samples)",
        "thesis % at the last sample",
        "max |err| / (m g/k) %",
        "final |err| / (m g/k) %",
    ]);
    for beta in [
        q::WALL_BETA_CALLED_UNDER_DAMPED,
        q::WALL_BETA_CALLED_OVER_DAMPED,
    ] {
        let fig = if beta < 0.05 { "5-4" } else { "5-5" };
        for (mass_model, name) in CONVENTIONS {
            let (mut thesis_curves, mut scaled_curves) = (Vec::new(), Vec::new());
            let horizon = window(mass_model);
            for dt in DTS {
                let opt = CaseOptions::thesis(dt, beta, 0.0).with_mass_model(mass_model);
                let o = wall_oracle(&opt);
                let (run, failure) = wall_run(&opt, horizon);
                let ds = o.static_deflection();
                let exact = |i: usize| o.overlap(run.time(i));
                let samples = every(q::FIGURE_SAMPLING_INTERVAL, dt, run.len());
                let thesis: Vec<(f64, f64)> = samples
                    .iter()
                    .map(|&i| (run.time(i), thesis_percent(exact(i), run.overlap[i])))
                    .collect();
                let scaled: Vec<f64> = (0..run.len())
                    .map(|i| scaled_percent(exact(i), run.overlap[i], ds))
                    .collect();
                let label = format!("dt = {} s{}", sig(dt, 1), failed(&failure));
                t.row(vec![
                    slug(mass_model).into(),
                    sig(beta, 3),
                    sig(o.zeta(), 3),
                    sig(dt, 1),
                    thesis.first().map_or("-".into(), |p| sig(p.1, 3)),
                    fmt_max(finite_max(thesis.iter().map(|p| p.1))),
                    thesis.last().map_or("-".into(), |p| sig(p.1, 3)),
                    if failure.is_some() {
                        "unstable".into()
                    } else {
                        sig(finite_max(scaled.iter().copied()).0, 3)
                    },
                    scaled.last().map_or("-".into(), |e| sig(*e, 3)),
                ]);
                thesis_curves.push(Series {
                    label: label.clone(),
                    points: thesis.iter().map(|&(t, e)| (t, e.abs())).collect(),
                });
                scaled_curves.push(Series {
                    label,
                    points: thin(scaled.len(), 1500)
                        .into_iter()
                        .map(|i| (run.time(i), scaled[i]))
                        .collect(),
                });
            }
            let zeta =
                wall_oracle(&CaseOptions::thesis(1e-4, beta, 0.0).with_mass_model(mass_model))
                    .zeta();
            let what = format!("{name}, beta = {beta} s (zeta = {})", sig(zeta, 3));
            let file = |kind: &str| {
                format!(
                    "figures/fig{}_{}_{kind}.svg",
                    fig.replace('-', "_"),
                    slug(mass_model)
                )
            };
            s.figure(
                &file("thesis_percent"),
                &format!("Fig. {fig} as the thesis: |percent error|, {what}"),
                plot(
                    format!("Fig. {fig}, thesis measure, {what}"),
                    "|(exact - sim)/exact| x 100",
                    thesis_curves,
                ),
            );
            s.figure(
                &file("relative_to_static"),
                &format!("Fig. {fig} well-posed: error / (m g / k), {what}"),
                plot(
                    format!("Fig. {fig}, error / (m g/k), {what}"),
                    "|sim - exact| / (m g/k) x 100",
                    scaled_curves,
                ),
            );
        }
    }
    s.push(&t.render());
    s
}

fn plot(title: String, y_label: &str, series: Vec<Series>) -> String {
    LinePlot {
        title,
        x_label: "t (s)".into(),
        y_label: format!("{y_label} (%)"),
        x_scale: Scale::Linear,
        y_scale: Scale::Log,
        series,
    }
    .to_svg()
}
