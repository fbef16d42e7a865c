//! Section: the full wall and collision sweeps of issue 3 as tables ([`crate::sweep::summary`])
//! and the wall's error against dt.

use crate::sweep::grid::{mass_name, FIT_DT_MAX, MASS_MODELS};
use crate::sweep::summary::{collision_table, wall_table, DIGITS, ROUNDOFF_FLOOR};
use crate::sweep::wall::WallPoint;
use crate::sweep::{collision, discrete, wall};
use dem_kernel::{MassModel, SchemeOptions};
use dem_pages::markdown::sig;
use dem_pages::page::Section;
use dem_pages::plot::{Legend, LinePlot, Scale, Series, Style};

fn error_plot(points: &[WallPoint], mass_model: MassModel) -> String {
    let mut series: Vec<Series> = Vec::new();
    for p in points
        .iter()
        .filter(|p| p.case.mass_model == mass_model && p.case.alpha == 0.0)
    {
        let label = format!("beta = {} s", sig(p.case.beta, 3));
        if series.last().map(|s| &s.label) != Some(&label) {
            series.push(Series {
                label,
                points: Vec::new(),
            });
        }
        if let Ok(m) = &p.outcome {
            let last = series.last_mut().expect("pushed above");
            last.points.push((p.case.dt, m.errors.overlap));
        }
    }
    LinePlot {
        title: format!(
            "Wall sweep, {}: max overlap error vs dt, alpha = 0",
            mass_name(mass_model)
        ),
        x_label: "dt (s)".into(),
        y_label: "max |overlap error| / (m g/k)".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
    }
    .to_svg_styled(&Style {
        legend: Legend::LowerRight,
        markers: true,
        ..Style::default()
    })
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Sweeps: dt, beta, alpha and mass model");
    let wall_points = wall::sweep(&wall::grid(SchemeOptions::thesis()));
    let collision_points = collision::sweep(&collision::grid(SchemeOptions::thesis()));
    s.push(&format!(
        "Thesis scheme (all `SchemeOptions` defaults), both mass models, dt from 1e-3 to 1e-6 s \
         ({} values), beta in {{0, 0.001, 0.01, critical, 0.05, 0.1}} s with each scene's own \
         critical value, alpha in {{0, 0.5, 1, 3, 10}} 1/s for the wall; {} wall runs and {} \
         collision runs, computed in parallel. Wall runs last {} undamped periods ({} s sphere, \
         {} s disk), collisions {} undamped contact durations ({} s, {} s). Orders are \
         least-squares slopes of log(error) on log(dt) over the stable runs with dt <= {} s. \
         \"Stable for dt <=\" is the largest dt of the ladder from which every smaller one ran to \
         the end; an unstable run is one whose step returned the kernel's failure (named). Within \
         these run lengths no run failed: where the lagged dashpot is unstable (`c dt / m > 2`, \
         the sphere at beta >= 0.05 s and dt = 1e-3 s) the no-tension clamp stops the dashpot \
         from pulling, the growing oscillation throws the disk off the wall and it bounces, \
         bounded but wrong: see the errors at dt = 1e-3 s (and Figs. 5-4/5-5, where the longer \
         run does fail). The \
         discrete-exact column counts the runs (of those where that oracle applies) that match \
         the exact solution of the discrete scheme to within the round-off bound over their first \
         {} steps (the wall: its contact phase). Numbers have {DIGITS} significant digits; \
         relative changes below {} are round-off and printed as such. These tables are the \
         snapshot tests' (`tests/snapshots.rs`).",
        crate::sweep::grid::dts().len(),
        wall_points.len(),
        collision_points.len(),
        wall::PERIODS,
        sig(wall::duration(MassModel::Sphere), 3),
        sig(wall::duration(MASS_MODELS[1]), 3),
        collision::CONTACT_DURATIONS,
        sig(collision::duration(MassModel::Sphere), 3),
        sig(collision::duration(MASS_MODELS[1]), 3),
        FIT_DT_MAX,
        discrete::WINDOW,
        sig(ROUNDOFF_FLOOR, 1),
    ));
    s.push("### Wall settling (5.1.1)");
    s.push(&wall_table(&wall_points));
    for m in MASS_MODELS {
        s.figure(
            &format!("figures/sweep_wall_{}.svg", super::slug(m)),
            &format!(
                "Wall sweep, {}: max overlap error against dt (alpha = 0)",
                mass_name(m)
            ),
            error_plot(&wall_points, m),
        );
    }
    s.push("### Two-disk collision (5.1.2)");
    s.push(&collision_table(&collision_points));
    s
}
