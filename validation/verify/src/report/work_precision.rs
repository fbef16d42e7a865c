//! Section: work-precision. For every scheme variant the kernel offers
//! ([`crate::sweep::schemes::variants`]) and every dt of the sweep ladder, the error against the
//! measured run time and against the step count, one pair of plots per scene, and the cheapest
//! dt that meets a target error. The errors are deterministic ([`error_table`], snapshot
//! tested); the times are measured (median of [`REPEATS`] runs of the bare kernel loop), vary
//! from run to run, and are stored ([`dem_pages::timing`]) so that the page does not.

use crate::cases::CaseOptions;
use crate::sweep::grid::dts;
use crate::sweep::runner::{median_time, Scene};
use crate::sweep::schemes::{variants, SchemeVariant};
use crate::sweep::{collision, wall};
use dem_kernel::MassModel;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::{Legend, LinePlot, Scale, Series, Style};
use dem_pages::timing;

/// Timed repeats per point; the median is reported.
pub const REPEATS: usize = 5;
/// Contact damping of both scenes, s: zeta = 0.105 on the wall and 0.149 in the collision
/// (sphere mass), the under-damped regime, and the collision case of the LAMMPS figures.
pub const BETA: f64 = 0.001;
/// Table 4-1's contact damping, the study's operating point: zeta = 15.8 on the wall and 22.3
/// in the collision, where the lagged dashpot bounds the step and the trapezoidal one
/// overshoots.
pub const STUDY_BETA: f64 = 0.15;
/// Target errors of the cheapest-dt table.
pub const TARGETS: [f64; 5] = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6];

/// The case of a scene at a dt under a scheme: sphere mass, contact damping `beta`, alpha = 0.
pub fn case(dt: f64, scheme: &SchemeVariant, beta: f64) -> CaseOptions {
    CaseOptions {
        scheme: scheme.options,
        ..CaseOptions::thesis(dt, beta, 0.0).with_mass_model(MassModel::Sphere)
    }
}

/// Steps of a run of `scene` at `dt` (the sweeps' run lengths).
pub fn steps(scene: Scene, dt: f64) -> usize {
    let t = match scene {
        Scene::Wall => wall::duration(MassModel::Sphere),
        Scene::Collision => collision::duration(MassModel::Sphere),
    };
    dem_kernel::steps_in(t, dt) as usize
}

/// The error of a scene's run (`None`: unstable): the max overlap error over `m g / k` on the
/// wall, the max velocity error of disk 1 over v0 in the collision.
pub fn error(scene: Scene, opt: &CaseOptions) -> Option<f64> {
    match scene {
        Scene::Wall => wall::measure(opt).outcome.ok().map(|m| m.errors.overlap),
        Scene::Collision => collision::measure(opt)
            .outcome
            .ok()
            .map(|m| m.result.velocity_error),
    }
}

/// Errors of every scheme variant at every dt, in the order of [`variants`] and [`dts`], with
/// contact damping `beta`.
pub fn errors(scene: Scene, beta: f64) -> Vec<(SchemeVariant, Vec<Option<f64>>)> {
    use rayon::prelude::*;
    variants()
        .into_iter()
        .map(|s| {
            let e = dts()
                .par_iter()
                .map(|&dt| error(scene, &case(dt, &s, beta)))
                .collect();
            (s, e)
        })
        .collect()
}

fn scene_name(scene: Scene) -> &'static str {
    match scene {
        Scene::Wall => "wall",
        Scene::Collision => "collision",
    }
}

/// The deterministic part: error per dt (rows) and scheme (columns), 3 significant digits.
pub fn error_table(scene: Scene, beta: f64) -> String {
    let e = errors(scene, beta);
    let mut header = vec!["dt (s)".to_string(), "steps".to_string()];
    header.extend(e.iter().map(|(s, _)| s.name.clone()));
    let mut t = Table::new(&header);
    for (i, dt) in dts().into_iter().enumerate() {
        let mut row = vec![sig(dt, 3), steps(scene, dt).to_string()];
        row.extend(
            e.iter()
                .map(|(_, v)| v[i].map_or("unstable".into(), |x| sig(x, 3))),
        );
        t.row(row);
    }
    t.render()
}

/// One measured point: dt, steps, error (`None`: unstable) and median time in seconds.
struct Point {
    dt: f64,
    steps: usize,
    error: Option<f64>,
    seconds: Option<f64>,
}

fn measure(scene: Scene, s: &SchemeVariant, beta: f64, errs: &[Option<f64>]) -> Vec<Point> {
    dts()
        .into_iter()
        .zip(errs)
        .map(|(dt, &error)| {
            let n = steps(scene, dt);
            let key = format!(
                "work_precision/{}/{}/beta {beta:e}/dt {dt:e}",
                scene_name(scene),
                s.name
            );
            let seconds = error.and_then(|_| {
                timing::seconds(&key, || {
                    median_time(scene, &case(dt, s, beta), n, REPEATS)
                        .ok()
                        .map(|d| d.as_secs_f64())
                })
            });
            Point {
                dt,
                steps: n,
                error,
                seconds,
            }
        })
        .collect()
}

fn plot(scene: Scene, beta: f64, x_label: &str, series: Vec<Series>) -> String {
    let n = series.len();
    LinePlot {
        title: format!(
            "Work-precision, {}, beta = {beta} s: error vs {x_label}",
            scene_name(scene)
        ),
        x_label: x_label.into(),
        y_label: match scene {
            Scene::Wall => "max |overlap error| / (m g/k)".into(),
            Scene::Collision => "max |v1 error| / v0".into(),
        },
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
    }
    .to_svg_styled(&Style {
        legend: Legend::Auto,
        markers: true,
        // Twelve variants, ten colours: the last ones repeat a colour, so they are dashed.
        dashed: (10..n).collect(),
        ..Style::default()
    })
}

fn scene_part(s: &mut Section, scene: Scene, beta: f64) {
    let name = scene_name(scene);
    // The file names of beta = BETA keep their names from before the study's beta was added.
    let file = if beta == BETA {
        name.to_string()
    } else {
        format!("{name}_beta{beta}")
    };
    let mut header = vec!["scheme".to_string()];
    header.extend(TARGETS.iter().map(|t| format!("error <= {}", sig(*t, 1))));
    let mut cheapest = Table::new(&header);
    let (mut by_time, mut by_steps) = (Vec::new(), Vec::new());
    for (scheme, errs) in errors(scene, beta) {
        let pts = measure(scene, &scheme, beta, &errs);
        by_time.push(Series {
            label: scheme.name.clone(),
            points: pts
                .iter()
                .filter_map(|p| Some((p.seconds?, p.error?)))
                .collect(),
        });
        by_steps.push(Series {
            label: scheme.name.clone(),
            points: pts
                .iter()
                .filter_map(|p| Some((p.steps as f64, p.error?)))
                .collect(),
        });
        let mut row = vec![scheme.name.clone()];
        for target in TARGETS {
            let best = pts.iter().find(|p| p.error.is_some_and(|e| e <= target));
            row.push(best.map_or("none in the ladder".into(), |p| {
                let ms = p.seconds.map_or("-".into(), |t| sig(1e3 * t, 2));
                format!("dt {} s, {} steps, {ms} ms", sig(p.dt, 3), p.steps)
            }));
        }
        cheapest.row(row);
    }
    s.push(&format!("### {name}, beta = {beta} s"));
    s.figure(
        &format!("figures/work_precision_{file}_time.svg"),
        &format!(
            "Work-precision, {name}, beta = {beta} s: error against measured run time (median \
             of {REPEATS})"
        ),
        plot(scene, beta, "run time (s)", by_time),
    );
    s.figure(
        &format!("figures/work_precision_{file}_steps.svg"),
        &format!("Work-precision, {name}, beta = {beta} s: error against step count"),
        plot(scene, beta, "steps", by_steps),
    );
    s.push(&cheapest.render());
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Work-precision: error against run time and step count");
    s.push(&format!(
        "Every scheme variant that acts on these scenes, named start/onset/damping: start \
         convention x onset rule x dashpot reading (the history update does not act here, the \
         contact normal never turns, which `sweep::schemes` tests bit for bit), sphere \
         mass, beta = {BETA} s (under-damped) and Table 4-1's {STUDY_BETA} s (the study's \
         operating point, zeta = 15.8 on the wall and 22.3 in the collision), alpha = 0, every \
         dt of the sweep ladder. Error: the wall's max \
         overlap error over `m g / k`, the collision's max disk-1 velocity error over v0, over the \
         sweeps' run lengths. Time: median of {REPEATS} runs of the bare kernel loop (set-up and \
         steps, no recording), indicative only. {}. Read a target error \
         on the y axis and take the leftmost curve that reaches it; the tables give the largest dt \
         of the ladder that meets each target (with its steps and median time).",
        timing::PROVENANCE
    ));
    for beta in [BETA, STUDY_BETA] {
        scene_part(&mut s, Scene::Wall, beta);
        scene_part(&mut s, Scene::Collision, beta);
    }
    s
}
