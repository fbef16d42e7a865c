//! The sweep tables: observed orders, errors at chosen steps, momentum and energy changes,
//! restitution errors, stability status. Numbers carry 3 significant digits
//! ([`dem_pages::markdown::sig`]) so the text is the same on every platform, and the same text goes
//! into the report and the snapshot tests.

use super::collision::CollisionPoint;
use super::grid::{mass_name, FIT_DT_MAX};
use super::wall::WallPoint;
use super::Outcome;
use crate::cases::CaseOptions;
use crate::compare::{collision as collision_cmp, wall as wall_cmp};
use dem_oracles::collision::ContactModel;
use dem_pages::fit::observed_order;
use dem_pages::markdown::{sig, Table};

/// Significant digits of the sweep tables.
pub const DIGITS: usize = 3;

/// Relative changes below this are round-off and are printed as `< 1e-12`, not as digits.
pub const ROUNDOFF_FLOOR: f64 = 1e-12;

fn num(x: f64) -> String {
    sig(x, DIGITS)
}

fn roundoff(x: f64) -> String {
    if x.abs() < ROUNDOFF_FLOOR {
        format!("< {}", sig(ROUNDOFF_FLOOR, 1))
    } else {
        num(x)
    }
}

/// Consecutive runs of points with the same case apart from dt (the sweeps list dt innermost).
fn groups<P>(points: &[P], case: impl Fn(&P) -> CaseOptions) -> Vec<&[P]> {
    let key = |p: &P| {
        let c = case(p);
        CaseOptions { dt: 0.0, ..c }
    };
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=points.len() {
        if i == points.len() || key(&points[i]) != key(&points[start]) {
            out.push(&points[start..i]);
            start = i;
        }
    }
    out
}

/// Stability of a dt ladder (largest dt first): the largest dt from which every smaller one is
/// stable, and the largest unstable dt with its failure.
fn stability<M>(dts: &[f64], outcomes: &[&Outcome<M>]) -> (String, String) {
    let first_bad = outcomes.iter().rposition(|o| o.is_err());
    let stable_from = match first_bad {
        None => dts.first().copied(),
        Some(i) => dts.get(i + 1).copied(),
    };
    let failure = outcomes
        .iter()
        .zip(dts)
        .find_map(|(o, dt)| o.as_ref().err().map(|f| (dt, f)))
        .map_or("none".into(), |(dt, f)| {
            format!("dt = {}: {} {}", num(*dt), f.reason, f.quantity)
        });
    (stable_from.map_or("none".into(), num), failure)
}

/// The stable points with dt at most [`FIT_DT_MAX`], and the order of `err` fitted on them.
fn order<M>(dts: &[f64], outcomes: &[&Outcome<M>], err: impl Fn(&M) -> f64) -> String {
    let (d, e): (Vec<f64>, Vec<f64>) = dts
        .iter()
        .zip(outcomes)
        .filter(|(dt, _)| **dt <= FIT_DT_MAX * (1.0 + 1e-12))
        .filter_map(|(dt, o)| o.as_ref().ok().map(|m| (*dt, err(m))))
        .unzip();
    observed_order(&d, &e).map_or("-".into(), |f| format!("{:.2}", f.order))
}

fn at<'a, M>(dts: &[f64], outcomes: &[&'a Outcome<M>], dt: f64) -> Option<&'a Outcome<M>> {
    dts.iter()
        .position(|d| (d / dt - 1.0).abs() < 1e-9)
        .map(|i| outcomes[i])
}

fn cell<M>(o: Option<&Outcome<M>>, f: impl Fn(&M) -> String) -> String {
    match o {
        Some(Ok(m)) => f(m),
        Some(Err(_)) => "unstable".into(),
        None => "-".into(),
    }
}

/// `ok k/n`: how many of the n runs where the discrete-exact oracle applies agree with it to
/// within the round-off bound.
fn discrete_cell<'a, M: 'a>(
    outcomes: &[&'a Outcome<M>],
    check: impl Fn(&'a M) -> Option<super::discrete::DiscreteCheck>,
) -> String {
    let checks: Vec<_> = outcomes
        .iter()
        .filter_map(|o| o.as_ref().ok())
        .filter_map(check)
        .collect();
    if checks.is_empty() {
        return "n/a".into();
    }
    let ok = checks.iter().filter(|c| c.within_bounds()).count();
    format!("{ok}/{} within round-off", checks.len())
}

/// The wall sweep as a table, one row per (mass model, beta, alpha).
pub fn wall_table(points: &[WallPoint]) -> String {
    let mut t = Table::new(&[
        "mass",
        "beta (s)",
        "alpha (1/s)",
        "zeta (beta + alpha m/k)",
        "order overlap",
        "order rate",
        "max overlap err / (mg/k), dt=1e-3",
        "max overlap err / (mg/k), dt=1e-4",
        "final overlap err, dt=1e-4",
        "max overlap err, dt=1e-6",
        "stable for dt <=",
        "largest unstable",
        "discrete-exact",
    ]);
    for g in groups(points, |p| p.case) {
        let c = g[0].case;
        let dts: Vec<f64> = g.iter().map(|p| p.case.dt).collect();
        let out: Vec<_> = g.iter().map(|p| &p.outcome).collect();
        let (stable, failure) = stability(&dts, &out);
        t.row(vec![
            mass_name(c.mass_model),
            num(c.beta),
            num(c.alpha),
            num(wall_cmp::oracle(&c).zeta()),
            order(&dts, &out, |m| m.errors.overlap),
            order(&dts, &out, |m| m.errors.rate),
            cell(at(&dts, &out, 1e-3), |m| num(m.errors.overlap)),
            cell(at(&dts, &out, 1e-4), |m| num(m.errors.overlap)),
            cell(at(&dts, &out, 1e-4), |m| num(m.final_overlap_error)),
            cell(at(&dts, &out, 1e-6), |m| num(m.errors.overlap)),
            stable,
            failure,
            discrete_cell(&out, |m| m.discrete),
        ]);
    }
    t.render()
}

/// The collision sweep as a table, one row per (mass model, beta).
pub fn collision_table(points: &[CollisionPoint]) -> String {
    let mut t = Table::new(&[
        "mass",
        "beta (s)",
        "zeta",
        "order v1",
        "max v1 err / v0, dt=1e-3",
        "max v1 err / v0, dt=1e-4",
        "final v1 err / v0, dt=1e-4",
        "final v1 err / v0, dt=1e-6",
        "e rel. err vs no-tension, dt=1e-4",
        "e rel. err vs no-tension, dt=1e-6",
        "e - e(pulling dashpot), dt=1e-6",
        "max momentum change",
        "KE change, dt=1e-6",
        "duration kernel / no-tension (ms), dt=1e-6",
        "stable for dt <=",
        "largest unstable",
        "discrete-exact",
    ]);
    for g in groups(points, |p| p.case) {
        let c = g[0].case;
        let dts: Vec<f64> = g.iter().map(|p| p.case.dt).collect();
        let out: Vec<_> = g.iter().map(|p| &p.outcome).collect();
        let (stable, failure) = stability(&dts, &out);
        let momentum = out
            .iter()
            .filter_map(|o| o.as_ref().ok())
            .map(|m| m.result.momentum_change)
            .fold(0.0, f64::max);
        let fine = at(&dts, &out, 1e-6);
        t.row(vec![
            mass_name(c.mass_model),
            num(c.beta),
            num(collision_cmp::oracle(&c, ContactModel::NoTension).zeta()),
            order(&dts, &out, |m| m.result.velocity_error),
            cell(at(&dts, &out, 1e-3), |m| num(m.result.velocity_error)),
            cell(at(&dts, &out, 1e-4), |m| num(m.result.velocity_error)),
            cell(at(&dts, &out, 1e-4), |m| num(m.final_velocity_error)),
            cell(fine, |m| num(m.final_velocity_error)),
            cell(at(&dts, &out, 1e-4), |m| num(m.restitution_error())),
            cell(fine, |m| num(m.restitution_error())),
            cell(fine, |m| {
                m.restitution_minus_pulling()
                    .map_or("never parts".into(), num)
            }),
            roundoff(momentum),
            cell(fine, |m| {
                format!("{} %", num(100.0 * m.result.kinetic_change))
            }),
            cell(fine, |m| {
                format!(
                    "{} / {}",
                    num(1e3 * m.result.duration),
                    num(1e3 * m.result.duration_oracle)
                )
            }),
            stable,
            failure,
            discrete_cell(&out, |m| m.discrete),
        ]);
    }
    t.render()
}
