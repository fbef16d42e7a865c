//! Fig. 5-3: the overlap over time for several contact damping values (thesis 5.1.1),
//! dt = 1e-4 s as the thesis, alpha = 0.

use super::overlap_plot;
use super::{conventions, failed, slug, thin, wall_oracle, wall_run, CONVENTIONS};
use crate::cases::{CaseOptions, OverlapSeries};
use crate::sweep::grid::wall_betas;
use dem_kernel::{MassModel, NormalLaw};
use dem_oracles::thesis_quotes as q;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::Series;

/// Length of the runs, s.
pub const RUN_TIME: f64 = 3.0;
/// Band around the static deflection that counts as settled, as a fraction of it.
pub const SETTLED_BAND: f64 = 0.02;

/// Plotted time window, s: 3 s (ten periods) for the disk, 0.5 s for the sphere, whose period is
/// ten times shorter.
pub fn window(mass_model: MassModel) -> f64 {
    match mass_model {
        MassModel::Sphere => 0.5,
        MassModel::Disk { .. } => RUN_TIME,
    }
}

/// First time after which `|overlap / static - 1| <= SETTLED_BAND` for the rest of the series;
/// `None` if the last sample is still outside the band.
pub fn settling_time(overlap: &[f64], dt: f64, static_deflection: f64) -> Option<f64> {
    let outside = |d: &f64| (d / static_deflection - 1.0).abs() > SETTLED_BAND;
    match overlap.iter().rposition(outside) {
        None => Some(0.0),
        Some(i) if i + 1 == overlap.len() => None,
        Some(i) => Some((i + 1) as f64 * dt),
    }
}

fn curve(label: String, s: &OverlapSeries, t_max: f64) -> Series {
    let n = (dem_kernel::steps_in(t_max, s.dt) as usize + 1).min(s.len());
    Series {
        label,
        points: thin(n, 1500)
            .into_iter()
            .map(|i| (s.time(i), 1e3 * s.overlap[i]))
            .collect(),
    }
}

fn settled(t: Option<f64>) -> String {
    t.map_or(format!("not by {RUN_TIME} s"), |t| {
        format!("{} s", sig(t, 3))
    })
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Fig. 5-3: overlap over time for several beta");
    s.push(&conventions());
    s.push(&format!(
        "Runs: dt = {} s (the thesis's), alpha = 0, {RUN_TIME} s. \"Settled\" is the first time \
         after which the overlap stays within {} % of `m g / k`, for the kernel and for the \
         continuous oracle sampled at the same steps. Thesis states for beta = {} s \
         (\"over-damped\"): settled \"within about {} seconds\" (quoted).",
        q::WALL_TIME_STEP,
        100.0 * SETTLED_BAND,
        q::WALL_BETA_CALLED_OVER_DAMPED,
        q::FIG_5_3_OVER_DAMPED_SETTLING_TIME,
    ));
    let mut t = Table::new(&[
        "mass",
        "beta (s)",
        "zeta",
        "max overlap / (m g/k), kernel",
        "settled, kernel",
        "settled, oracle",
        "dashpot_pulls: max |overlap change| / (m g/k)",
    ]);
    let mut largest_change = 0.0_f64;
    for (mass_model, name) in CONVENTIONS {
        let mut curves = Vec::new();
        for beta in wall_betas(mass_model) {
            let opt = CaseOptions::thesis(q::WALL_TIME_STEP, beta, 0.0).with_mass_model(mass_model);
            let o = wall_oracle(&opt);
            let (run, failure) = wall_run(&opt, RUN_TIME);
            let ds = o.static_deflection();
            let exact: Vec<f64> = (0..run.len()).map(|i| o.overlap(run.time(i))).collect();
            let max = run.overlap.iter().fold(0.0f64, |m, d| m.max(*d));
            // The same run with the dashpot free to pull while the disk overlaps the wall.
            let pulling = CaseOptions {
                normal_law: NormalLaw::DashpotPulls,
                ..opt
            };
            let (pulled, _) = wall_run(&pulling, RUN_TIME);
            let change = run
                .overlap
                .iter()
                .zip(&pulled.overlap)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                / ds;
            largest_change = largest_change.max(change);
            t.row(vec![
                slug(mass_model).into(),
                sig(beta, 3),
                sig(o.zeta(), 3),
                sig(max / ds, 3),
                settled(settling_time(&run.overlap, opt.dt, ds)),
                settled(settling_time(&exact, opt.dt, ds)),
                sig(change, 2),
            ]);
            let label = format!(
                "beta = {} s, zeta = {}{}",
                sig(beta, 3),
                sig(o.zeta(), 2),
                failed(&failure)
            );
            curves.push(curve(label, &run, window(mass_model)));
        }
        s.figure(
            &format!("figures/fig5_3_{}.svg", slug(mass_model)),
            &format!("Fig. 5-3 recomputed, {name}: overlap over time, dt = 1e-4 s"),
            overlap_plot(format!("Fig. 5-3, {name}"), curves),
        );
    }
    s.push(&t.render());
    s.push(&pulling_note(largest_change));
    s
}

/// What the pulling dashpot does to these runs, from the largest overlap change it makes.
fn pulling_note(largest_change: f64) -> String {
    let effect = if largest_change == 0.0 {
        "every run is the same to the bit: settling from rest, the total normal force never \
         pulls, so the no-tension clamp never acts and the figure is the same under either law"
            .to_string()
    } else {
        format!(
            "the overlaps change by at most {} m g / k, where the total normal force of the \
             no-tension runs would pull and is clamped",
            sig(largest_change, 2)
        )
    };
    format!(
        "\nThe last column reruns each case with the dashpot free to pull while the disk \
         overlaps the wall (`material.normal_law = \"dashpot_pulls\"`, the model `errata.md` \
         infers behind 5.1's numbers): {effect}.\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settling_time_is_the_last_exit_from_the_band() {
        let d = [0.0, 1.5, 0.99, 1.01, 1.0];
        assert_eq!(settling_time(&d, 0.1, 1.0), Some(0.2));
        assert_eq!(settling_time(&[1.0, 0.5], 0.1, 1.0), None);
    }
}
