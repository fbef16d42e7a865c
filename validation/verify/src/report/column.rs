//! Section: a column of five disks of different radii settled on a floor, static overlaps
//! against the chain's closed form ([`dem_oracles::column`]; issue 12, item 4(b)).

use crate::cases::column::{material, oracle, overlaps, simulation, thesis_limit, RADII, T_END};
use dem_kernel::{Damping, SchemeOptions};
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_scene::run_loop;

/// The schemes of the section with their steps: the study's (L-stable dashpots) and its
/// trapezoidal variant at dt = 1e-4 s, the thesis scheme at half its predicted limit.
pub fn schemes() -> Vec<(&'static str, SchemeOptions, f64)> {
    vec![
        (
            "second_order (l_stable)",
            SchemeOptions::second_order(),
            1e-4,
        ),
        (
            "second_order, damping = trapezoidal",
            SchemeOptions {
                damping: Damping::Trapezoidal,
                ..SchemeOptions::second_order()
            },
            1e-4,
        ),
        ("thesis", SchemeOptions::thesis(), 0.5 * thesis_limit()),
    ]
}

/// The column after [`T_END`] of settling.
#[derive(Clone, Debug, PartialEq)]
pub struct Settled {
    /// Geometric overlaps from the positions, contact 0 the floor's, m.
    pub overlaps: Vec<f64>,
    /// Centre heights, m.
    pub heights: Vec<f64>,
    /// Largest remaining speed, m/s.
    pub speed: f64,
    /// Steps taken.
    pub steps: u64,
}

/// Settles the column from rest, each disk just touching the one below, or `None` if the
/// kernel stopped the run.
pub fn settle(options: SchemeOptions, dt: f64) -> Option<Settled> {
    let mut sim = simulation(options, dt);
    let steps = dem_kernel::steps_in(T_END, dt);
    run_loop::steps(&mut sim, steps).ok()?;
    let p = sim.particles();
    let overlaps = overlaps(p);
    Some(Settled {
        overlaps,
        heights: p.pos.iter().map(|x| x.y).collect(),
        speed: p.vel.iter().map(|v| v.norm()).fold(0.0, f64::max),
        steps,
    })
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Column of five disks on a floor: static overlaps");
    let column = oracle();
    let m = material();
    let w = column.frequencies();
    let top = column.top_frequency();
    s.push(&format!(
        "Five frictionless disks of radii {} mm (sphere mass, Table 4-1: K_n = {} N/m, \
         beta = {} s, alpha = {} 1/s) stacked on one vertical line on a floor, released from \
         rest each just touching the one below, settled for {} s. Closed form \
         (`dem_oracles::column`): contact c (contact 0 the floor's) carries the weight of the \
         disks above it, `F_c = g sum_(i >= c) m_i`, so `overlap_c = F_c / k`, and \
         `y_0 = r_0 - overlap_0`, `y_c = y_(c-1) + r_(c-1) + r_c - overlap_c`. The chain's \
         frequencies, from `det(K - omega^2 M) = 0` (Sturm bisection on \
         `M^(-1/2) K M^(-1/2)`), are {} rad/s; with the proportional damping \
         `C = beta K + alpha M` every mode is over-damped and the slowest decays at {} 1/s. The \
         thesis scheme's predicted stable step (lagged dashpot, least over the modes of \
         `4/(sqrt(4 omega^2 + gamma^2) + gamma)`, `gamma = beta omega^2`) is {} s; it runs at \
         half of it. `tests/column_settling.rs` asserts each overlap, spring force and height \
         to a bound derived from the remaining velocity and the round-off of the incremental \
         spring.",
        RADII
            .iter()
            .map(|r| format!("{}", r * 1e3))
            .collect::<Vec<_>>()
            .join(", "),
        m.kn,
        m.beta,
        m.alpha,
        T_END,
        w.iter().map(|w| sig(*w, 4)).collect::<Vec<_>>().join(", "),
        sig(column.slowest_decay_rate(m.beta, m.alpha), 4),
        sig(thesis_limit(), 3),
    ));
    let (forces, overlaps, heights) =
        (column.contact_forces(), column.overlaps(), column.heights());
    let mut chain = Table::new(&[
        "disk / contact c",
        "r (mm)",
        "m (kg)",
        "F_c (N)",
        "overlap_c (m)",
        "overlap_c / r_c",
        "y_c (m)",
    ]);
    for c in 0..RADII.len() {
        chain.row(vec![
            c.to_string(),
            format!("{}", RADII[c] * 1e3),
            sig(column.masses[c], 4),
            sig(forces[c], 6),
            sig(overlaps[c], 6),
            sig(overlaps[c] / RADII[c], 3),
            sig(heights[c], 6),
        ]);
    }
    s.push(&format!("The closed form.\n\n{}", chain.render()));
    let runs: Vec<_> = schemes()
        .into_iter()
        .map(|(name, options, dt)| (name, dt, settle(options, dt)))
        .collect();
    let mut summary = Table::new(&[
        "scheme",
        "dt (s)",
        "omega_max dt",
        "steps",
        "largest remaining speed (m/s)",
        "largest relative error of an overlap (abs.)",
        "largest relative error of a height (abs.)",
    ]);
    let worst = |got: &[f64], want: &[f64]| {
        got.iter()
            .zip(want)
            .map(|(g, w)| ((g - w) / w).abs())
            .fold(0.0, f64::max)
    };
    for (name, dt, run) in &runs {
        let mut row = vec![name.to_string(), sig(*dt, 3), sig(top * dt, 3)];
        match run {
            Some(r) => row.extend([
                r.steps.to_string(),
                sig(r.speed, 2),
                sig(worst(&r.overlaps, &overlaps), 2),
                sig(worst(&r.heights, &heights), 2),
            ]),
            None => row.extend(vec!["failed".to_string(); 4]),
        }
        summary.row(row);
    }
    s.push(&format!(
        "The kernel after {} s (top frequency omega_max = {} rad/s).\n\n{}",
        T_END,
        sig(top, 4),
        summary.render()
    ));
    let mut header = vec!["contact c".to_string(), "closed form (m)".to_string()];
    for (name, _, _) in &runs {
        header.push(format!("{name} (m)"));
        header.push("rel. error".to_string());
    }
    let mut t = Table::new(&header);
    for (c, want) in overlaps.iter().enumerate() {
        let mut row = vec![c.to_string(), sig(*want, 10)];
        for (_, _, run) in &runs {
            match run {
                Some(r) => row.extend([
                    sig(r.overlaps[c], 10),
                    sig((r.overlaps[c] - want) / want, 2),
                ]),
                None => row.extend(["failed".to_string(), "-".to_string()]),
            }
        }
        t.row(row);
    }
    s.push(&format!(
        "Static overlaps, kernel against closed form.\n\n{}",
        t.render()
    ));
    s.push(
        "Reading the table. The static state does not depend on the damping or the onset (each \
         contact closes from zero gap), so every scheme reaches the closed form up to the \
         round-off of the incremental spring: the spring is the sum of its increments, the \
         overlap is computed from the positions, and the two drift apart by rounding only, a \
         bound of `N eps (y_max + 2 overlap_max)` after N steps (about 1e-8 of the smallest \
         overlap at dt = 1e-4 s).",
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The section's runs all settle (none fails) and its table has a row per contact; the
    /// overlaps agree to 1e-6 (the tight, derived bounds are `tests/column_settling.rs`'s).
    #[test]
    fn section_lists_every_contact_of_every_scheme() {
        let s = section();
        assert!(!s.markdown.contains("failed"), "{}", s.markdown);
        let want = oracle().overlaps();
        for (name, options, dt) in schemes() {
            let r = settle(options, dt).expect(name);
            for (g, w) in r.overlaps.iter().zip(&want) {
                assert!(((g - w) / w).abs() <= 1e-6, "{name}: {g} vs {w}");
            }
        }
        let rows = s
            .markdown
            .lines()
            .filter(|l| l.starts_with("| 4 |"))
            .count();
        assert_eq!(
            rows, 2,
            "contact 4 in the closed-form and the overlap tables"
        );
    }
}
