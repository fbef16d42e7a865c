//! The "centre inside another disk" check of docs/files.md ("Scene files") on a uniform cell grid,
//! O(n log n) for any arrangement: scenes may hold 10^5 particles, also in one column.
//!
//! Two disks are rejected when their overlap is at least the smaller radius,
//! `r_i + r_j - d >= min(r_i, r_j)`, which is the same as `d <= max(r_i, r_j)`: the centre of
//! one lies inside (or on the rim of) the other. The kernel's guard rail
//! ([`dem_kernel::guard::MAX_OVERLAP_FRACTION`] = 1 of the smaller radius, on the overlap as
//! the kernel computes it) is checked too, so no pair that passes stops the run at its first
//! step. Deeply overlapping settled packings (overlap up to about 0.9 of the smaller radius)
//! pass.
//!
//! Grid ([`Grid`]): square cells of side `2 r_max` (larger only when the centres spread over
//! more than 2^20 cells per axis), so every pair closer than `r_i + r_j` lies in the same or
//! in adjacent cells. Cells are visited in sorted order and the reported pair is the least in
//! a fixed order ([`sweep_order`]), so the result never depends on how cells are stored.

use std::cmp::Ordering;

use dem_kernel::contact::ContactGeometry;
use dem_kernel::guard::MAX_OVERLAP_FRACTION;
use dem_kernel::Vec2;

use super::error::{Key, SceneError};

/// The most cells per axis: beyond it the cell side grows, so cell indices stay exact.
const MAX_CELLS_PER_AXIS: f64 = 1_048_576.0;

/// The first offending pair (see [`sweep_order`]), as an error naming both particles.
pub(super) fn check_centres(pos: &[Vec2], radius: &[f64]) -> Result<(), SceneError> {
    match nested_pair(pos, radius) {
        None => Ok(()),
        Some((i, j)) => {
            let d = (pos[j] - pos[i]).norm();
            let overlap = radius[i] + radius[j] - d;
            let smaller = radius[i].min(radius[j]);
            Err(Key::entry("particles", i, "").error(format!(
                "overlaps particles[{j}] by {overlap} m (centre distance {d} m), at least the \
                 smaller radius {smaller} m: one centre lies inside the other disk"
            )))
        }
    }
}

/// Whether the centre of one disk lies inside the other, or the kernel's guard would stop
/// their contact at the first step.
fn nested(pos: &[Vec2], radius: &[f64], i: usize, j: usize) -> bool {
    let (ri, rj) = (radius[i], radius[j]);
    let (dx, dy) = (pos[j].x - pos[i].x, pos[j].y - pos[i].y);
    // Farther apart than sqrt 2 (r_i + r_j) (rounding aside): the centre distance exceeds
    // both radii and the disks do not touch, so neither test below holds; most pairs of
    // adjacent cells are that far, and `hypot` is slow.
    let reach = ri + rj;
    if dx * dx + dy * dy > 2.0 * reach * reach {
        return false;
    }
    let d = dx.hypot(dy);
    d <= ri.max(rj)
        || ContactGeometry::disks(pos[i], ri, pos[j], rj)
            .is_some_and(|g| g.overlap >= MAX_OVERLAP_FRACTION * ri.min(rj))
}

/// The order in which pairs are reported: particles by centre `x` (then by index), a pair by
/// its earlier member, then by its later one. (The order of the x sweep this check used
/// before the grid, so the same scene gives the same error.)
fn sweep_order(pos: &[Vec2], a: (usize, usize), b: (usize, usize)) -> Ordering {
    let by_x = |i: usize, j: usize| pos[i].x.total_cmp(&pos[j].x).then(i.cmp(&j));
    let sorted = |(i, j): (usize, usize)| {
        if by_x(i, j).is_le() {
            (i, j)
        } else {
            (j, i)
        }
    };
    let (a, b) = (sorted(a), sorted(b));
    by_x(a.0, b.0).then_with(|| by_x(a.1, b.1))
}

/// The least offending pair in [`sweep_order`], indices ordered.
fn nested_pair(pos: &[Vec2], radius: &[f64]) -> Option<(usize, usize)> {
    let mut first: Option<(usize, usize)> = None;
    Grid::new(pos, radius).for_each_pair(|i, j| {
        if nested(pos, radius, i, j) && first.is_none_or(|f| sweep_order(pos, (i, j), f).is_lt()) {
            first = Some((i, j));
        }
    });
    first.map(|(i, j)| (i.min(j), i.max(j)))
}

/// A uniform grid over the particle centres: every pair of disks that may overlap lies in the
/// same cell or in two adjacent ones.
pub(super) struct Grid {
    /// `(cell x, cell y, particle)`, sorted.
    cells: Vec<(i64, i64, usize)>,
}

impl Grid {
    /// The grid of cell side `2 r_max` (module doc) over `pos`.
    pub fn new(pos: &[Vec2], radius: &[f64]) -> Self {
        let r_max = radius.iter().copied().fold(0.0, f64::max);
        let lo = pos
            .iter()
            .fold(Vec2::repeat(f64::INFINITY), |a, p| a.inf(p));
        let hi = pos
            .iter()
            .fold(Vec2::repeat(f64::NEG_INFINITY), |a, p| a.sup(p));
        let extent = (hi.x - lo.x).max(hi.y - lo.y);
        let side = (2.0 * r_max).max(extent / MAX_CELLS_PER_AXIS);
        // An extent beyond f64 (centres near +-1e308) gives one cell: correct, if slow.
        let index = |v: f64, lo: f64| {
            if side.is_finite() && side > 0.0 {
                ((v - lo) / side).floor() as i64
            } else {
                0
            }
        };
        let mut cells: Vec<(i64, i64, usize)> = pos
            .iter()
            .enumerate()
            .map(|(i, p)| (index(p.x, lo.x), index(p.y, lo.y), i))
            .collect();
        cells.sort_unstable();
        Grid { cells }
    }

    /// The entries of cell `target`, found from `cursor` onwards, which is moved past every
    /// smaller cell: the cells are visited in sorted order, so the cell at a fixed offset from
    /// the visited one only grows, and a cursor per offset sweeps the list once (a binary
    /// search per lookup was a fifth of reading a 10^6-disk file).
    fn cell_from(&self, cursor: &mut usize, target: (i64, i64)) -> &[(i64, i64, usize)] {
        let key = |k: usize| (self.cells[k].0, self.cells[k].1);
        while *cursor < self.cells.len() && key(*cursor) < target {
            *cursor += 1;
        }
        let mut end = *cursor;
        while end < self.cells.len() && key(end) == target {
            end += 1;
        }
        &self.cells[*cursor..end]
    }

    /// Calls `f(i, j)` once for every pair of particles in the same or adjacent cells (each
    /// unordered pair once), cells in sorted order.
    pub fn for_each_pair(&self, mut f: impl FnMut(usize, usize)) {
        // The forward half of the 8 neighbours: each adjacent pair of cells once.
        const AHEAD: [(i64, i64); 4] = [(0, 1), (1, -1), (1, 0), (1, 1)];
        let mut cursors = [0; AHEAD.len()];
        let mut start = 0;
        while start < self.cells.len() {
            let (cx, cy, _) = self.cells[start];
            let here = self.cell_from(&mut start, (cx, cy));
            for (k, a) in here.iter().enumerate() {
                for b in &here[k + 1..] {
                    f(a.2, b.2);
                }
            }
            for ((dx, dy), cursor) in AHEAD.into_iter().zip(&mut cursors) {
                let (Some(nx), Some(ny)) = (cx.checked_add(dx), cy.checked_add(dy)) else {
                    continue;
                };
                for a in here {
                    for b in self.cell_from(cursor, (nx, ny)) {
                        f(a.2, b.2);
                    }
                }
            }
            start += here.len();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The O(n^2) definition the grid must agree with.
    fn brute_force(pos: &[Vec2], radius: &[f64]) -> bool {
        (0..pos.len()).any(|i| {
            (i + 1..pos.len()).any(|j| {
                radius[i] + radius[j] - (pos[j] - pos[i]).norm() >= radius[i].min(radius[j])
            })
        })
    }

    /// The x sweep this check used before the grid: the reported pair must be the same.
    fn sweep(pos: &[Vec2], radius: &[f64]) -> Option<(usize, usize)> {
        let r_max = radius.iter().copied().fold(0.0, f64::max);
        let mut order: Vec<usize> = (0..pos.len()).collect();
        order.sort_by(|&a, &b| pos[a].x.total_cmp(&pos[b].x));
        for (k, &i) in order.iter().enumerate() {
            for &j in &order[k + 1..] {
                let dx = pos[j].x - pos[i].x;
                if dx > r_max {
                    break;
                }
                let d = dx.hypot(pos[j].y - pos[i].y);
                if d <= radius[i].max(radius[j]) {
                    return Some((i.min(j), i.max(j)));
                }
            }
        }
        None
    }

    proptest! {
        #[test]
        fn grid_agrees_with_brute_force_and_with_the_sweep(
            disks in prop::collection::vec((0.0..0.1f64, 0.0..0.1f64, 0.001..0.02f64), 1..40)
        ) {
            let pos: Vec<Vec2> = disks.iter().map(|d| Vec2::new(d.0, d.1)).collect();
            let radius: Vec<f64> = disks.iter().map(|d| d.2).collect();
            let found = nested_pair(&pos, &radius);
            prop_assert_eq!(found.is_some(), brute_force(&pos, &radius));
            prop_assert_eq!(found, sweep(&pos, &radius));
        }

        #[test]
        fn grid_pairs_include_every_overlapping_pair(
            disks in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64, 0.001..0.3f64), 1..40)
        ) {
            let pos: Vec<Vec2> = disks.iter().map(|d| Vec2::new(d.0, d.1)).collect();
            let radius: Vec<f64> = disks.iter().map(|d| d.2).collect();
            let mut seen = Vec::new();
            Grid::new(&pos, &radius).for_each_pair(|i, j| seen.push((i.min(j), i.max(j))));
            let total = seen.len();
            seen.sort_unstable();
            seen.dedup();
            prop_assert_eq!(seen.len(), total, "a pair visited twice");
            for i in 0..pos.len() {
                for j in i + 1..pos.len() {
                    if (pos[j] - pos[i]).norm() < radius[i] + radius[j] {
                        prop_assert!(seen.binary_search(&(i, j)).is_ok(), "{} {}", i, j);
                    }
                }
            }
        }
    }

    /// `check_centres` rejects `pos` with a message starting `start`.
    fn assert_rejected(pos: &[Vec2], radius: &[f64], start: &str) {
        let message = check_centres(pos, radius).unwrap_err().to_string();
        assert!(message.starts_with(start), "{message}");
    }

    #[test]
    fn a_large_deeply_overlapping_packing_is_accepted() {
        // 10^5 equal disks on a square lattice with spacing 1.1 r: overlap 0.9 r everywhere.
        let r = 0.0075;
        let side = 316;
        let mut pos = Vec::new();
        for a in 0..side {
            for b in 0..side {
                pos.push(Vec2::new(a as f64 * 1.1 * r, b as f64 * 1.1 * r));
            }
        }
        let radius = vec![r; pos.len()];
        assert!(check_centres(&pos, &radius).is_ok());
    }

    #[test]
    fn a_column_of_touching_disks_is_accepted_and_one_nested_disk_found() {
        // 10^5 disks sharing one x (the case that made the x sweep all-pairs).
        let r = 0.0075;
        let mut pos: Vec<Vec2> = (0..100_000)
            .map(|k| Vec2::new(0.0, k as f64 * 1.9 * r))
            .collect();
        let radius = vec![r; pos.len()];
        assert!(check_centres(&pos, &radius).is_ok());
        pos[70_000].y = pos[69_999].y + 0.5 * r;
        assert_rejected(&pos, &radius, "particles[69999]: overlaps particles[70000]");
    }

    #[test]
    fn centres_spread_over_all_of_f64_fall_back_to_one_cell() {
        let pos = [
            Vec2::new(-1e308, 0.0),
            Vec2::new(1e308, 0.0),
            Vec2::new(1e308, 1e-3),
        ];
        assert_rejected(&pos, &[0.01; 3], "particles[1]: overlaps particles[2]");
    }

    #[test]
    fn coincident_centres_name_both_particles() {
        let pos = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 0.0),
        ];
        assert_rejected(&pos, &[0.01; 3], "particles[0]: overlaps particles[2]");
    }
}
