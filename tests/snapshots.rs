//! Snapshot regression of the sweep tables (issue 3): the wall and collision sweeps and the
//! work-precision errors, rendered with 3 significant digits (`validation::markdown::sig`) so
//! the text is the same on every platform while any real change in the numerics shows as a
//! diff. Timings are not snapshot. Besides the snapshots, each test asserts what the numbers
//! must show: observed orders in range, errors falling with dt, conservation, stability.
//!
//! Update with `INSTA_UPDATE=always cargo test --release --test snapshots` and read the diff.

use dem_kernel::{MassModel, SchemeOptions};
use dem_pages::fit::observed_order;
use dem_verify::cases::CaseOptions;
use dem_verify::report::work_precision::{error_table, errors, BETA, STUDY_BETA};
use dem_verify::sweep::grid::{dts, FIT_DT_MAX};
use dem_verify::sweep::runner::Scene;
use dem_verify::sweep::summary::{collision_table, wall_table};
use dem_verify::sweep::{collision, wall};

/// Points of one case (all dt), as (dt, error) for the stable runs with dt <= FIT_DT_MAX.
fn fit_points<P>(
    points: &[P],
    case: impl Fn(&P) -> CaseOptions,
    same: impl Fn(&CaseOptions) -> bool,
    err: impl Fn(&P) -> Option<f64>,
) -> (Vec<f64>, Vec<f64>) {
    points
        .iter()
        .filter(|p| same(&case(p)) && case(p).dt <= FIT_DT_MAX * (1.0 + 1e-12))
        .filter_map(|p| err(p).map(|e| (case(p).dt, e)))
        .unzip()
}

fn decreasing(e: &[f64]) -> bool {
    e.windows(2).all(|w| w[1] < w[0])
}

#[test]
fn wall_sweep() {
    let points = wall::sweep(&wall::grid(SchemeOptions::thesis()));
    // Thesis scheme: first order in the overlap for every (mass, beta, alpha); errors fall
    // monotonically with dt in the fit range; the discrete-exact solution is matched to round-off.
    let mut groups = 0;
    for p in points.iter().filter(|p| p.case.dt == 1e-4) {
        let c = p.case;
        let same = |o: &CaseOptions| CaseOptions { dt: c.dt, ..*o } == c;
        let (d, e) = fit_points(
            &points,
            |q| q.case,
            same,
            |q| q.outcome.as_ref().ok().map(|m| m.errors.overlap),
        );
        assert_eq!(d.len(), 9, "{c:?}: every dt <= 1e-4 is stable");
        assert!(decreasing(&e), "{c:?}: {e:?}");
        let order = observed_order(&d, &e).unwrap().order;
        assert!((0.9..1.1).contains(&order), "{c:?}: order {order}");
        groups += 1;
    }
    assert_eq!(groups, 2 * 6 * 5);
    for p in &points {
        if let Ok(m) = &p.outcome {
            if let Some(check) = m.discrete {
                assert!(check.within_bounds(), "{:?}: {check:?}", p.case);
            }
        }
    }
    // No run fails within 4 periods; where the lagged dashpot is unstable (the sphere at
    // beta = 0.1 s, c dt / m = 4.4 at 1e-3 s) the no-tension clamp keeps the run bounded but
    // wrong: its error is a hundred times that of the disk, whose c dt / m is 0.044.
    let at = |m: MassModel, beta: f64, dt: f64| {
        points
            .iter()
            .find(|p| {
                p.case.mass_model == m
                    && p.case.beta == beta
                    && p.case.alpha == 0.0
                    && p.case.dt == dt
            })
            .unwrap()
    };
    let err = |m, beta, dt| at(m, beta, dt).outcome.as_ref().unwrap().errors.overlap;
    let disk = MassModel::Disk { thickness: 1.0 };
    assert!(err(MassModel::Sphere, 0.1, 1e-3) > 1.0);
    assert!(err(MassModel::Sphere, 0.1, 1e-3) > 100.0 * err(disk, 0.1, 1e-3));
    assert!(points.iter().all(|p| p.outcome.is_ok()));
    insta::assert_snapshot!("wall_sweep", wall_table(&points));
}

#[test]
fn collision_sweep() {
    let points = collision::sweep(&collision::grid(SchemeOptions::thesis()));
    for p in &points {
        if let Ok(m) = &p.outcome {
            assert!(m.result.momentum_change < 1e-12, "{:?}", p.case);
            // Never below the stick limit -50 %; a damped run loses energy, the undamped one
            // gains a little at coarse dt. (Where the lagged dashpot is unstable, the sphere at
            // beta >= 0.05 s and dt = 1e-3 s, the clamped run gains several times K_0.)
            let ke = m.result.kinetic_change;
            let top = if p.case.beta > 0.0 { 0.0 } else { 0.02 };
            if p.case.dt <= FIT_DT_MAX * (1.0 + 1e-12) {
                assert!(ke > -0.5 && ke < top, "{:?}: {ke}", p.case);
            }
            if let Some(check) = m.discrete {
                assert!(check.within_bounds(), "{:?}: {check:?}", p.case);
            }
        }
    }
    for p in points.iter().filter(|p| p.case.dt == 1e-4) {
        let c = p.case;
        let same = |o: &CaseOptions| CaseOptions { dt: c.dt, ..*o } == c;
        let (d, e) = fit_points(
            &points,
            |q| q.case,
            same,
            |q| q.outcome.as_ref().ok().map(|m| m.result.velocity_error),
        );
        let order = observed_order(&d, &e).unwrap().order;
        // Undamped: second order (no lagged dashpot, and the start does not act: the disks
        // only touch at t = 0); damped: first order (the lagged dashpot).
        // The sphere's over-damped cases (c dt / mu up to 0.88 at 1e-4 s) are not yet
        // asymptotic there, hence the wider lower bound.
        let range = if c.beta == 0.0 { 1.9..2.1 } else { 0.75..1.15 };
        assert!(range.contains(&order), "{c:?}: order {order}");
        let (_, r) = fit_points(
            &points,
            |q| q.case,
            same,
            |q| q.outcome.as_ref().ok().map(|m| m.restitution_error()),
        );
        assert!(decreasing(&r) || c.beta == 0.0, "{c:?}: {r:?}");
    }
    insta::assert_snapshot!("collision_sweep", collision_table(&points));
}

#[test]
fn work_precision_errors() {
    for (scene, name) in [(Scene::Wall, "wall"), (Scene::Collision, "collision")] {
        let e = errors(scene, BETA);
        let thesis = &e[0].1;
        // The thesis reading is stable on the whole ladder for beta = 0.001 s and first order.
        let ladder = dts();
        let (d, v): (Vec<f64>, Vec<f64>) = ladder
            .iter()
            .zip(thesis)
            .filter(|(dt, _)| **dt <= FIT_DT_MAX * (1.0 + 1e-12))
            .map(|(dt, x)| (*dt, x.expect("stable")))
            .unzip();
        let order = observed_order(&d, &v).unwrap().order;
        assert!((0.9..1.1).contains(&order), "{name}: thesis order {order}");
        insta::assert_snapshot!(format!("work_precision_{name}"), error_table(scene, BETA));
        // Table 4-1's beta: no order is asserted (the lagged dashpot is unstable on the coarse
        // half of the ladder); the table is held as it is.
        insta::assert_snapshot!(
            format!("work_precision_{name}_beta{STUDY_BETA}"),
            error_table(scene, STUDY_BETA)
        );
    }
}
