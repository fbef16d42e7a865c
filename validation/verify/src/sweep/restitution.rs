//! The restitution map (issue "Verified where the study runs"): the head-on collision of
//! thesis 5.1.2 over contact damping beta from 1e-4 to 10 s and time steps dt from 1e-6 to
//! 1e-3 s, every one below the spring's own limit `2/omega = 2 sqrt(mu/k)` = 6.7e-3 s, for
//! each dashpot method, as the error of the restitution against the no-tension closed form.
//!
//! The cases run in parallel (rayon) and are collected in input order.

use dem_kernel::{Damping, SchemeOptions};
use rayon::prelude::*;

use crate::cases::collision::{record, setup};
use crate::cases::CaseOptions;
use crate::compare::collision::{evaluate, oracle};
use dem_oracles::collision::{ContactModel, HeadOnCollision};
use dem_scene::limits::restitution::{families, restitution};

/// The contact damping constants of the map, s.
pub const BETAS: [f64; 12] = [
    1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.15, 0.3, 1.0, 3.0, 10.0,
];

/// The time steps of the map, s. 2e-4 s puts this pair (7.5 mm) at omega dT = 0.059, about the
/// study's contact (two 5 mm disks at dt = 1e-4 s: omega dT = 0.055); 5e-4 s puts a 5 mm disk
/// on a wall at omega dT = 0.19, inside the "resolved" bound 0.2.
pub const DTS: [f64; 10] = [1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 2e-4, 3e-4, 5e-4, 6e-4, 1e-3];

/// The radius of the study's smallest disks, m: the pair of them is the lightest contact
/// `dem check` measures in a study heap.
pub const SMALL_RADIUS: f64 = 0.005;

/// The schemes of the map: the thesis reading and the second-order scheme with each implicit
/// dashpot method (the L-stable one is `second_order`'s).
pub fn schemes() -> Vec<(&'static str, SchemeOptions)> {
    let with = |damping| SchemeOptions {
        damping,
        ..SchemeOptions::second_order()
    };
    vec![
        ("thesis", SchemeOptions::thesis()),
        ("second_order (l_stable)", with(Damping::LStable)),
        (
            "second_order, damping = trapezoidal",
            with(Damping::Trapezoidal),
        ),
    ]
}

/// One cell of the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// Contact damping, s.
    pub beta: f64,
    /// Time step, s.
    pub dt: f64,
    /// The exact (no-tension) restitution.
    pub exact: f64,
    /// The kernel's restitution, or `None` where the run went unstable.
    pub measured: Option<f64>,
}

impl Cell {
    /// `measured - exact`, or `None` where the run went unstable.
    pub fn error(&self) -> Option<f64> {
        self.measured.map(|e| e - self.exact)
    }
}

/// The collision's mode: `omega = sqrt(k/mu)`, `mu = m/2` (sphere mass, Table 4-1).
pub fn omega() -> f64 {
    oracle(
        &CaseOptions::thesis(1e-6, 0.0, 0.0),
        ContactModel::NoTension,
    )
    .omega()
}

/// Runs one case: long enough for the disks to separate (30 ms, at least 50 steps).
pub fn cell(scheme: SchemeOptions, beta: f64, dt: f64) -> Cell {
    let opt = CaseOptions {
        scheme,
        ..CaseOptions::thesis(dt, beta, 0.0)
    };
    let steps = dem_kernel::steps_in(0.03f64.max(50.0 * dt), dt) as usize;
    let exact = oracle(&opt, ContactModel::NoTension)
        .restitution()
        .expect("the no-tension contact always ends");
    let measured = record(setup(&opt), steps)
        .ok()
        .map(|s| evaluate(&opt, &s).restitution);
    Cell {
        beta,
        dt,
        exact,
        measured,
    }
}

/// The restitution `dem check` measures for a head-on pair of [`SMALL_RADIUS`] disks (sphere
/// mass, Table 4-1) at `beta` and `dt`, the worst of its five moments of touch within a step
/// ([`dem_scene::limits::restitution`]), against the oracle's no-tension closed form; `None`
/// measured where the impact did not end.
pub fn small_pair_cell(scheme: SchemeOptions, beta: f64, dt: f64) -> Cell {
    let opt = CaseOptions::thesis(dt, beta, 0.0);
    let material = opt.material();
    let m = material.mass_model.mass(SMALL_RADIUS, material.density);
    let pair = families(&[m, m], &[SMALL_RADIUS; 2], false)[0];
    let exact = HeadOnCollision {
        m1: m,
        m2: m,
        ..oracle(&opt, ContactModel::NoTension)
    }
    .restitution()
    .expect("the no-tension contact always ends");
    Cell {
        beta,
        dt,
        exact,
        measured: restitution(&material, scheme, pair, dt).map(|r| r.at_dt),
    }
}

/// The map of one scheme: rows of [`BETAS`], columns of [`DTS`], each cell from `cell`.
pub fn map_of(
    scheme: SchemeOptions,
    cell: impl Fn(SchemeOptions, f64, f64) -> Cell + Sync,
) -> Vec<Vec<Cell>> {
    let cases: Vec<(f64, f64)> = BETAS
        .iter()
        .flat_map(|&b| DTS.iter().map(move |&dt| (b, dt)))
        .collect();
    let cells: Vec<Cell> = cases
        .par_iter()
        .map(|&(beta, dt)| cell(scheme, beta, dt))
        .collect();
    cells.chunks(DTS.len()).map(|r| r.to_vec()).collect()
}

/// The map of the 5.1.2 collision (7.5 mm) under one scheme.
pub fn map(scheme: SchemeOptions) -> Vec<Vec<Cell>> {
    map_of(scheme, cell)
}

/// The map of the [`SMALL_RADIUS`] pair as `dem check` measures it, under one scheme.
pub fn small_pair_map(scheme: SchemeOptions) -> Vec<Vec<Cell>> {
    map_of(scheme, small_pair_cell)
}
