//! The "centre inside another disk" check of DESIGN.md ("Bad input"), in O(n log n + n k)
//! rather than O(n^2): scenes may hold 10^5 particles.
//!
//! Two disks are rejected when their overlap is at least the smaller radius,
//! `r_i + r_j - d >= min(r_i, r_j)`, which is the same as `d <= max(r_i, r_j)`: the centre of
//! one lies inside (or on the rim of) the other. Deeply overlapping settled packings (overlap up
//! to about 0.9 of the smaller radius) pass.
//!
//! Sweep: sort the centres by x; a rejected pair has `|x_j - x_i| <= d <= r_max`, so each disk
//! is compared only with the disks after it in x order up to `r_max` further on (k of them).

use dem_kernel::Vec2;

use super::error::{Key, SceneError};

/// The first pair `(i, j)`, `i < j`, in sweep order whose centre distance is at most the larger
/// radius, as an error naming both particles.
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

/// The sweep itself: the first offending pair, indices ordered.
fn nested_pair(pos: &[Vec2], radius: &[f64]) -> Option<(usize, usize)> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The O(n^2) definition the sweep must agree with.
    fn brute_force(pos: &[Vec2], radius: &[f64]) -> bool {
        (0..pos.len()).any(|i| {
            (i + 1..pos.len()).any(|j| {
                radius[i] + radius[j] - (pos[j] - pos[i]).norm() >= radius[i].min(radius[j])
            })
        })
    }

    proptest! {
        #[test]
        fn sweep_agrees_with_brute_force(
            disks in prop::collection::vec((0.0..0.1f64, 0.0..0.1f64, 0.001..0.02f64), 1..40)
        ) {
            let pos: Vec<Vec2> = disks.iter().map(|d| Vec2::new(d.0, d.1)).collect();
            let radius: Vec<f64> = disks.iter().map(|d| d.2).collect();
            prop_assert_eq!(nested_pair(&pos, &radius).is_some(), brute_force(&pos, &radius));
        }
    }

    #[test]
    fn a_large_deeply_overlapping_packing_is_accepted_quickly() {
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
        let start = std::time::Instant::now();
        assert!(check_centres(&pos, &radius).is_ok());
        assert!(start.elapsed().as_secs_f64() < 5.0);
    }

    #[test]
    fn coincident_centres_name_both_particles() {
        let pos = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 0.0),
        ];
        let message = check_centres(&pos, &[0.01; 3]).unwrap_err().to_string();
        assert!(
            message.starts_with("particles[0]: overlaps particles[2]"),
            "{message}"
        );
    }
}
