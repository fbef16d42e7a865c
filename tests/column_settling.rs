//! Issue 12, item 4(b): a column of five disks of different radii stacked on a floor, settling
//! under gravity from rest, each disk just touching the one below. Its static overlaps, spring
//! forces and centre heights against the chain's closed form (`dem_oracles::column`), for the
//! study's scheme (`SchemeOptions::second_order()`, L-stable dashpots, dt = 1e-4 s), the same
//! with trapezoidal dashpots, and the thesis scheme (lagged dashpots) at half its predicted
//! stable step. Table 4-1 material (beta = 0.15 s, alpha = 3 1/s), sphere mass, frictionless.
//!
//! The tolerance is derived, not fitted; it has two parts.
//!
//! 1. Residual motion. The dashpots `beta k` and the global damping `alpha m` make the damping
//!    proportional, `C = beta K + alpha M`, so the chain's modes decouple and each is an
//!    over-damped oscillator. After a few seconds only the slow root of each mode is left, and
//!    a mode decaying at rate `s` has velocity `-s q`: `|q| = |q'|/s <= |q'|/sigma`, `sigma`
//!    the oracle's slowest decay rate. In the mass norm, `||u||_M <= ||v||_M / sigma`; we take
//!    twice that (the discrete slow rate of each scheme differs from `sigma` by `O(sigma dt)`,
//!    below 1e-3 here). A disk then is at most `||u||_M / sqrt(m_i)` from equilibrium, and an
//!    overlap at most the sum of its two disks'. The measured velocities bound this part, and
//!    we require it to be below 1e-6 of the smallest overlap (settled).
//! 2. Round-off of the incremental spring. The kernel's spring is the sum of its increments
//!    `k dV dT`, the geometric overlap is computed from the positions, and the two drift apart
//!    only by rounding: per step, each of the contact's two disks rounds its position update by
//!    at most `eps y_max / 2`, and the spring sum rounds by at most `eps F_max` (an overlap
//!    `eps overlap_max`, twice for the increment). Over N steps:
//!    `N eps (y_max + 2 overlap_max)`. The spring force itself does not carry this part: at
//!    rest it balances the weights whatever the positions, so the spring forces are checked
//!    against `F_c` with part 1 and a few ulps of `F_0` only. A contact that forms after t = 0
//!    under the thesis onset starts from the relative motion of its first step, which includes
//!    the gap of the step before; the column starts touching to a few ulps of `y_max` (a few
//!    more ulps of that floor), and we assert that no contact opens again once formed.

use std::time::Instant;

use dem_kernel::{Damping, SchemeOptions};
use dem_verify::cases::column::{
    material, oracle, overlaps, simulation, thesis_limit, RADII, T_END,
};

const EPS: f64 = f64::EPSILON;

/// The settled column as the kernel left it.
struct Settled {
    /// Geometric overlaps from the positions, contact 0 the floor's.
    overlaps: Vec<f64>,
    /// Compressive spring forces of the contact histories.
    springs: Vec<f64>,
    /// Centre heights.
    heights: Vec<f64>,
    /// Half-step velocities (vertical).
    velocities: Vec<f64>,
    steps: u64,
    seconds: f64,
}

fn settle(options: SchemeOptions, dt: f64) -> Settled {
    let mut sim = simulation(options, dt);
    let steps = dem_kernel::steps_in(T_END, dt);
    let start = Instant::now();
    let mut formed = false;
    for n in 0..steps {
        sim.step().unwrap();
        let contacts = sim.pair_contacts().count() + sim.wall_contact_list().count();
        if contacts == RADII.len() {
            formed = true;
        }
        assert!(
            !formed || contacts == RADII.len(),
            "{options:?}: a contact opened at step {n} ({contacts} left)"
        );
    }
    let seconds = start.elapsed().as_secs_f64();
    assert!(formed, "{options:?}: the column never closed");
    let p = sim.particles();
    for i in 0..RADII.len() {
        assert!(
            p.pos[i].x == 0.0 && p.vel[i].x == 0.0,
            "disk {i} moved sideways"
        );
    }
    let overlaps = overlaps(p);
    let mut springs = vec![0.0; RADII.len()];
    for (_, i, h) in sim.wall_contact_list() {
        assert_eq!(i, 0, "only the bottom disk touches the floor");
        springs[0] = -h.f_n;
    }
    for (i, j, h) in sim.pair_contacts() {
        assert_eq!(j, i + 1, "only neighbours touch");
        springs[j] = -h.f_n;
    }
    Settled {
        overlaps,
        springs,
        heights: p.pos.iter().map(|x| x.y).collect(),
        velocities: p.vel.iter().map(|v| v.y).collect(),
        steps,
        seconds,
    }
}

fn check(name: &str, options: SchemeOptions, dt: f64) {
    let column = oracle();
    let m = material();
    let s = settle(options, dt);
    let (overlaps, forces, heights) =
        (column.overlaps(), column.contact_forces(), column.heights());
    let n = RADII.len();
    // Part 1: residual motion, from the measured velocities.
    let sigma = column.slowest_decay_rate(m.beta, m.alpha);
    let speed_m = s
        .velocities
        .iter()
        .zip(&column.masses)
        .map(|(v, m)| m * v * v)
        .sum::<f64>()
        .sqrt();
    let u_m = 2.0 * speed_m / sigma;
    let disk = |i: usize| u_m / column.masses[i].sqrt();
    let contact = |c: usize| disk(c) + if c > 0 { disk(c - 1) } else { 0.0 };
    let smallest = overlaps.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        (0..n).all(|c| contact(c) <= 1e-6 * smallest),
        "{name}: not settled, |u|_M <= {u_m:e} m sqrt(kg)"
    );
    // Part 2: round-off of the incremental spring over the run.
    let y_max = heights[n - 1] + RADII[n - 1];
    let floor = s.steps as f64 * EPS * (y_max + 2.0 * overlaps[0]) + 8.0 * EPS * y_max;
    eprintln!(
        "{name}: dt {dt:e} s, {} steps in {:.3} s; |v|_M {speed_m:e}, residual bound {:e} m, \
         round-off floor {floor:e} m",
        s.steps,
        s.seconds,
        contact(n - 1),
    );
    for c in 0..n {
        let (got, want) = (s.overlaps[c], overlaps[c]);
        let tol = contact(c) + floor;
        eprintln!(
            "  contact {c}: overlap {got:.12e} vs {want:.12e} (rel {:.1e}, tol {:.1e}); \
             spring rel {:.1e}; height rel {:.1e}",
            (got - want) / want,
            tol / want,
            (s.springs[c] - forces[c]) / forces[c],
            (s.heights[c] - heights[c]) / heights[c],
        );
        assert!(
            (got - want).abs() <= tol,
            "{name}: overlap {c}: kernel {got:e}, oracle {want:e}, tolerance {tol:e}"
        );
        let tol_f = m.kn * contact(c) + 8.0 * EPS * forces[0];
        assert!(
            (s.springs[c] - forces[c]).abs() <= tol_f,
            "{name}: spring {c}: kernel {:e}, oracle {:e}, tolerance {tol_f:e}",
            s.springs[c],
            forces[c]
        );
        // A height is the floor plus the radii less the overlaps below it: its round-off
        // floor is the sum of theirs, its residual motion the disk's own.
        let tol_y = disk(c) + (c + 1) as f64 * floor + 4.0 * (c + 1) as f64 * EPS * y_max;
        assert!(
            (s.heights[c] - heights[c]).abs() <= tol_y,
            "{name}: height {c}: kernel {:e}, oracle {:e}, tolerance {tol_y:e}",
            s.heights[c],
            heights[c]
        );
    }
}

#[test]
fn second_order_l_stable_settles_to_the_chain() {
    check(
        "second_order (L-stable)",
        SchemeOptions::second_order(),
        1e-4,
    );
}

#[test]
fn second_order_trapezoidal_settles_to_the_chain() {
    let options = SchemeOptions {
        damping: Damping::Trapezoidal,
        ..SchemeOptions::second_order()
    };
    check("second_order (trapezoidal)", options, 1e-4);
}

#[test]
fn thesis_scheme_settles_to_the_chain() {
    let limit = thesis_limit();
    // The top mode's lagged limit is near 2/(beta omega^2) = 4e-5 s.
    assert!(limit > 3e-5 && limit < 5e-5, "{limit}");
    check("thesis (lagged)", SchemeOptions::thesis(), 0.5 * limit);
}
