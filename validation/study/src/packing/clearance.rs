//! Placed disks on a uniform grid, for the clear distance from a point to the nearest disk
//! rim: what keeps the generated specimen free of overlaps by construction.

use dem_kernel::Vec2;

/// Disks placed so far, bucketed in square cells of side `2 r_max` over a fixed box.
#[derive(Clone, Debug)]
pub struct PlacedDisks {
    origin: Vec2,
    cell: f64,
    cols: usize,
    rows: usize,
    buckets: Vec<Vec<u32>>,
    centres: Vec<Vec2>,
    radii: Vec<f64>,
}

impl PlacedDisks {
    /// An empty set over the box `lo..hi` for disks of radius at most `r_max`.
    pub fn new(lo: Vec2, hi: Vec2, r_max: f64) -> Self {
        let cell = 2.0 * r_max;
        let cols = (((hi.x - lo.x) / cell).ceil() as usize).max(1);
        let rows = (((hi.y - lo.y) / cell).ceil() as usize).max(1);
        PlacedDisks {
            origin: lo,
            cell,
            cols,
            rows,
            buckets: vec![Vec::new(); cols * rows],
            centres: Vec::new(),
            radii: Vec::new(),
        }
    }

    fn cell_of(&self, p: Vec2) -> (usize, usize) {
        let c = ((p.x - self.origin.x) / self.cell).floor().max(0.0) as usize;
        let r = ((p.y - self.origin.y) / self.cell).floor().max(0.0) as usize;
        (c.min(self.cols - 1), r.min(self.rows - 1))
    }

    /// Adds a disk.
    pub fn insert(&mut self, centre: Vec2, r: f64) {
        let (c, row) = self.cell_of(centre);
        self.buckets[row * self.cols + c].push(self.centres.len() as u32);
        self.centres.push(centre);
        self.radii.push(r);
    }

    /// The clear distance from `p` to the nearest rim, `min_j |p - c_j| - r_j`, capped at
    /// `cap`: disks farther than `cap` from `p` (rim to point) are not looked at. Negative
    /// when `p` lies inside a disk.
    pub fn clearance(&self, p: Vec2, cap: f64) -> f64 {
        let reach = ((cap + 0.5 * self.cell) / self.cell).ceil() as isize + 1;
        let (c0, r0) = self.cell_of(p);
        let mut best = cap;
        for dr in -reach..=reach {
            let row = r0 as isize + dr;
            if row < 0 || row >= self.rows as isize {
                continue;
            }
            for dc in -reach..=reach {
                let col = c0 as isize + dc;
                if col < 0 || col >= self.cols as isize {
                    continue;
                }
                for &j in &self.buckets[row as usize * self.cols + col as usize] {
                    let j = j as usize;
                    best = best.min((p - self.centres[j]).norm() - self.radii[j]);
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearance_is_the_distance_to_the_nearest_rim_up_to_the_cap() {
        let mut s = PlacedDisks::new(Vec2::zeros(), Vec2::new(1.0, 1.0), 0.01);
        s.insert(Vec2::new(0.5, 0.5), 0.01);
        s.insert(Vec2::new(0.9, 0.9), 0.005);
        assert!((s.clearance(Vec2::new(0.53, 0.5), 0.1) - 0.02).abs() < 1e-15);
        assert_eq!(s.clearance(Vec2::new(0.1, 0.1), 0.05), 0.05);
        assert!(s.clearance(Vec2::new(0.5, 0.505), 0.1) < 0.0);
    }
}
