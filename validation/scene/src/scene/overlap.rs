//! The "centre inside another disk" check of docs/files.md ("Scene files"), about O(n) for any
//! arrangement and radii: scenes may hold 10^5 particles, also in one column.
//!
//! Two disks are rejected when their overlap is at least the smaller radius,
//! `r_i + r_j - d >= min(r_i, r_j)`, which is the same as `d <= max(r_i, r_j)`: the centre of
//! one lies inside (or on the rim of) the other. The kernel's guard rail
//! ([`dem_kernel::guard::MAX_OVERLAP_FRACTION`] = 1 of the smaller radius, on the overlap as
//! the kernel computes it) is checked too, so no pair that passes stops the run at its first
//! step. Deeply overlapping settled packings (overlap up to about 0.9 of the smaller radius)
//! pass.
//!
//! The pairs examined are the overlapping ones of the kernel's NBS search
//! ([`for_each_overlapping_pair`]); the reported pair is the least in a fixed order
//! ([`sweep_order`]), so the result never depends on the order of the search.

use std::cmp::Ordering;

use dem_kernel::contact::ContactGeometry;
use dem_kernel::guard::MAX_OVERLAP_FRACTION;
use dem_kernel::Vec2;

use super::error::{Key, SceneError};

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
    for_each_overlapping_pair(pos, radius, |i, j| {
        if nested(pos, radius, i, j) && first.is_none_or(|f| sweep_order(pos, (i, j), f).is_lt()) {
            first = Some((i, j));
        }
    });
    first.map(|(i, j)| (i.min(j), i.max(j)))
}

/// Calls `f(i, j)` (`i < j`) once for every pair of disks that overlap, `d < r_i + r_j`, in
/// increasing `(i, j)`: the kernel's NBS search ([`dem_kernel::Nbs`]), which sizes its cells by
/// the disks of ordinary size and searches the few very large ones apart, so a scene of any
/// radii and arrangement costs about O(n) (one 1e3 m disk among 10^5 of 1e-9 m once made a
/// grid of the large disk's cells and this check O(n^2), 22 s).
pub(super) fn for_each_overlapping_pair(
    pos: &[Vec2],
    radius: &[f64],
    mut f: impl FnMut(usize, usize),
) {
    use dem_kernel::PairDetector;
    let mut pairs = Vec::new();
    dem_kernel::Nbs::new().candidates(pos, radius, &mut pairs);
    for (i, j) in pairs {
        f(i as usize, j as usize);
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
        fn the_search_agrees_with_brute_force_and_with_the_sweep(
            disks in prop::collection::vec((0.0..0.1f64, 0.0..0.1f64, 0.001..0.02f64), 1..40)
        ) {
            let pos: Vec<Vec2> = disks.iter().map(|d| Vec2::new(d.0, d.1)).collect();
            let radius: Vec<f64> = disks.iter().map(|d| d.2).collect();
            let found = nested_pair(&pos, &radius);
            prop_assert_eq!(found.is_some(), brute_force(&pos, &radius));
            prop_assert_eq!(found, sweep(&pos, &radius));
        }

        #[test]
        fn the_search_gives_every_overlapping_pair_once(
            disks in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64, 0.001..0.3f64), 1..40)
        ) {
            let pos: Vec<Vec2> = disks.iter().map(|d| Vec2::new(d.0, d.1)).collect();
            let radius: Vec<f64> = disks.iter().map(|d| d.2).collect();
            let mut seen = Vec::new();
            for_each_overlapping_pair(&pos, &radius, |i, j| seen.push((i.min(j), i.max(j))));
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
    fn centres_spread_over_all_of_f64_are_searched() {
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
