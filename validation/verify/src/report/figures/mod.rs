//! The figures of thesis section 5.1, recomputed: Fig. 5-3 ([`settling`]), Figs. 5-4 and 5-5
//! ([`time_step`]), Figs. 5-6 and 5-7 ([`global_damping`]), Fig. 5-9 ([`velocity_error`]),
//! Fig. 5-10 ([`velocities`]), Figs. 5-11 and 5-12 ([`conservation`]), and the sweep tables
//! ([`sweep_tables`]).
//!
//! Each figure is drawn twice: in disk mass (1 m thick), the convention under which the
//! thesis's damping labels hold and with which its figures are consistent, and in sphere mass,
//! the convention of its stated weight ([`conventions`]). The thesis's stated numbers are quoted
//! from [`dem_oracles::thesis_quotes`] beside ours.

pub mod conservation;
pub mod global_damping;
pub mod metric;
pub mod settling;
pub mod sweep_tables;
pub mod time_step;
pub mod velocities;
pub mod velocity_error;

use crate::cases::collision::CollisionSeries;
use crate::cases::{CaseOptions, OverlapSeries};
use crate::compare::{collision as collision_cmp, wall as wall_cmp};
use crate::sweep::grid::wall_gravity;
use crate::sweep::runner;
use dem_kernel::{Failure, MassModel};
use dem_oracles::collision::ContactModel;
use dem_oracles::thesis_quotes as q;
use dem_oracles::wall::WallSettling;
use dem_pages::markdown::sig;

/// The disk mass of the thesis's figures, 1 m thick.
pub const DISK: MassModel = MassModel::Disk { thickness: 1.0 };

/// The two conventions, the figures' own (disk) first, with the words used in captions.
pub const CONVENTIONS: [(MassModel, &str); 2] = [
    (DISK, "disk mass (the thesis's figures)"),
    (
        MassModel::Sphere,
        "sphere mass (the thesis's stated weight)",
    ),
];

/// File-name part of a mass model.
pub fn slug(mass_model: MassModel) -> &'static str {
    match mass_model {
        MassModel::Sphere => "sphere",
        MassModel::Disk { .. } => "disk",
    }
}

/// Indices that thin a series of `len` entries to at most about `max` points, keeping the last.
pub fn thin(len: usize, max: usize) -> Vec<usize> {
    let stride = len.div_ceil(max.max(1)).max(1);
    let mut v: Vec<usize> = (0..len).step_by(stride).collect();
    if len > 0 && v.last() != Some(&(len - 1)) {
        v.push(len - 1);
    }
    v
}

/// Indices of the samples at every `interval` of simulated time from `t = interval` on (the
/// thesis's "data points for every 0.02 sec"), for a series of `len` steps of `dt`.
pub fn every(interval: f64, dt: f64, len: usize) -> Vec<usize> {
    let stride = dem_kernel::interval_steps(interval, dt) as usize;
    (stride..len).step_by(stride).collect()
}

/// A wall run of `t_end` (whole steps) at the sweeps' gravity, in physical units, and the
/// failure that stopped it early, if any (the series then ends there).
pub fn wall_run(opt: &CaseOptions, t_end: f64) -> (OverlapSeries, Option<Failure>) {
    match runner::wall(opt, dem_kernel::steps_in(t_end, opt.dt) as usize) {
        Ok(s) => (s, None),
        Err(u) => {
            let u = *u;
            (u.partial, Some(u.failure))
        }
    }
}

/// A collision run of `t_end` (whole steps), and the failure that stopped it early, if any.
pub fn collision_run(opt: &CaseOptions, t_end: f64) -> (CollisionSeries, Option<Failure>) {
    match runner::collision(opt, dem_kernel::steps_in(t_end, opt.dt) as usize) {
        Ok(s) => (s, None),
        Err(u) => {
            let u = *u;
            (u.partial, Some(u.failure))
        }
    }
}

/// The wall oracle at the sweeps' gravity ([`crate::sweep::grid::wall_gravity`]).
pub fn wall_oracle(opt: &CaseOptions) -> WallSettling {
    WallSettling {
        gravity: wall_gravity(opt.mass_model),
        ..wall_cmp::oracle(opt)
    }
}

/// A legend suffix for a run that stopped early.
pub fn failed(f: &Option<Failure>) -> String {
    f.as_ref().map_or(String::new(), |f| {
        format!(" (unstable at t = {} s)", sig(f.t, 3))
    })
}

/// The paragraph that says which convention the figures used, with the computed numbers.
pub fn conventions() -> String {
    let wall =
        |m: MassModel| wall_cmp::oracle(&CaseOptions::thesis(1e-4, 0.0, 0.0).with_mass_model(m));
    let coll = |m: MassModel| {
        collision_cmp::oracle(
            &CaseOptions::thesis(1e-4, 0.0, 0.0).with_mass_model(m),
            ContactModel::NoTension,
        )
    };
    let (d, s) = (wall(DISK), wall(MassModel::Sphere));
    let period = |o: &dem_oracles::wall::WallSettling| std::f64::consts::TAU / o.omega();
    let zeta = |o: &dem_oracles::wall::WallSettling, beta: f64| {
        dem_oracles::wall::WallSettling { beta, ..*o }.zeta()
    };
    format!(
        "**Which mass convention the figures are consistent with.** The thesis labels \
         beta = {u} s under-damped and beta = {o} s over-damped, with critical damping {c} s \
         (quoted, 5.1.1). Computed: the wall's critical beta is {bd} s with disk mass (1 m thick) and {bs} s with sphere mass, so the \
         labels hold with disk mass only (zeta = {zdu} and {zdo}; sphere: {zsu} and {zso}). The \
         figures were sampled every {dt} s (quoted): the undamped period is {pd} s with disk mass \
         ({nd} samples a period) but {ps} s with sphere mass, shorter than two samples, which \
         could not draw the oscillations the figures show. The stated weight {w} N and static \
         deflection {ds} m = {r} r (quoted) are the sphere's. Every figure below is therefore drawn \
         in disk mass (the thesis's figures) and in sphere mass. In the wall scene the weight is \
         the sphere's in both ({g} m/s^2 on the disk): with g = 9.81 m/s^2 the disk would settle \
         {deep} r deep, where the kernel's guard stops the run; the scene is linear in g, so the \
         errors relative to m g / k do not change. For the collision the critical beta \
         `2 sqrt(mu/k)` is {cd} s (disk) and {cs} s (sphere).",
        u = q::WALL_BETA_CALLED_UNDER_DAMPED,
        o = q::WALL_BETA_CALLED_OVER_DAMPED,
        c = q::WALL_CRITICAL_BETA,
        bd = sig(d.critical_beta(), 3),
        bs = sig(s.critical_beta(), 3),
        zdu = sig(zeta(&d, q::WALL_BETA_CALLED_UNDER_DAMPED), 3),
        zdo = sig(zeta(&d, q::WALL_BETA_CALLED_OVER_DAMPED), 3),
        zsu = sig(zeta(&s, q::WALL_BETA_CALLED_UNDER_DAMPED), 3),
        zso = sig(zeta(&s, q::WALL_BETA_CALLED_OVER_DAMPED), 3),
        dt = q::FIGURE_SAMPLING_INTERVAL,
        pd = sig(period(&d), 3),
        nd = sig(period(&d) / q::FIGURE_SAMPLING_INTERVAL, 3),
        ps = sig(period(&s), 3),
        w = q::WALL_WEIGHT,
        ds = q::WALL_STATIC_DEFLECTION,
        r = q::WALL_DEFLECTION_RATIO,
        g = sig(wall_gravity(DISK), 3),
        deep = sig(d.static_deflection() / crate::cases::wall::RADIUS, 3),
        cd = sig(coll(DISK).critical_beta(), 3),
        cs = sig(coll(MassModel::Sphere).critical_beta(), 3),
    )
}

/// An overlap-over-time plot (Figs. 5-3, 5-6, 5-7), legend at the lower right.
pub fn overlap_plot(title: String, series: Vec<dem_pages::plot::Series>) -> String {
    use dem_pages::plot::{Legend, LinePlot, Scale, Style};
    LinePlot {
        title,
        x_label: "t (s)".into(),
        y_label: "overlap (mm)".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
    }
    .to_svg_styled(&Style {
        legend: Legend::LowerRight,
        ..Style::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_and_sampling() {
        assert_eq!(thin(10, 4), vec![0, 3, 6, 9]);
        assert_eq!(thin(3, 100), vec![0, 1, 2]);
        assert_eq!(every(0.02, 1e-3, 61), vec![20, 40, 60]);
    }
}
