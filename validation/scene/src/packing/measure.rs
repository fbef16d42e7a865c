//! Measurements of a packing: surface particles (thesis 5.2.2's linear rule), the surface
//! slope (linear regression of the surface-particle centres, thesis 4.1), coordination number,
//! overlaps, void ratio (two ways) and the particle size distribution.

use dem_kernel::{Nbs, PairDetector, Vec2, Wall};

/// Width of the side strips of the surface rule: thesis 5.2.2 takes the highest particle with
/// `x < 4 cm` and the highest with `x > 48 cm` in a box about 52 cm wide.
pub const SURFACE_STRIP: f64 = 0.04;

/// The surface particles by the linear rule of thesis section 5.2.2: the particle with the
/// largest `y` among those with `x < 4 cm`, the one with the largest `y` among those with
/// `x > width - 4 cm`, and every particle whose centre lies on or above the straight line
/// through those two centres. `None` if a strip is empty.
pub fn surface_particles(pos: &[Vec2], width: f64) -> Option<Vec<usize>> {
    let highest = |keep: &dyn Fn(f64) -> bool| {
        (0..pos.len())
            .filter(|&i| keep(pos[i].x))
            .max_by(|&a, &b| pos[a].y.total_cmp(&pos[b].y).then(b.cmp(&a)))
    };
    let left = highest(&|x| x < SURFACE_STRIP)?;
    let right = highest(&|x| x > width - SURFACE_STRIP)?;
    let (a, b) = (pos[left], pos[right]);
    let above = |p: Vec2| (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) >= 0.0;
    Some(
        (0..pos.len())
            .filter(|&i| i == left || i == right || above(pos[i]))
            .collect(),
    )
}

/// Least-squares line `y = intercept + slope x` through points (at least two distinct x).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// dy/dx.
    pub slope: f64,
    /// y at x = 0.
    pub intercept: f64,
}

impl Line {
    /// The surface angle in degrees, positive for a surface that falls towards +x (the
    /// packings' heaps are high at the left wall): `-atan(slope)`.
    pub fn angle_deg(&self) -> f64 {
        -self.slope.atan().to_degrees()
    }
}

/// Simple linear regression of y on x (thesis 4.1: "a simple linear regression of the surface
/// particle coordinates"). `None` for fewer than two points or all x equal.
pub fn regression(points: &[Vec2]) -> Option<Line> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let mx = points.iter().map(|p| p.x).sum::<f64>() / n;
    let my = points.iter().map(|p| p.y).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.x - mx) * (p.x - mx)).sum();
    let sxy: f64 = points.iter().map(|p| (p.x - mx) * (p.y - my)).sum();
    (sxx > 0.0).then(|| Line {
        slope: sxy / sxx,
        intercept: my - sxy / sxx * mx,
    })
}

/// Contacts found from the geometry alone (`d < r_i + r_j`; for a wall, distance `< r`), with
/// their overlaps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GeometricContacts {
    /// `(i, j, overlap)` for disk pairs, `i < j`.
    pub pairs: Vec<(usize, usize, f64)>,
    /// `(wall, particle, overlap)`.
    pub walls: Vec<(usize, usize, f64)>,
}

impl GeometricContacts {
    /// Finds the contacts (pairs by the kernel's NBS search, which returns exactly the
    /// overlapping pairs).
    pub fn find(pos: &[Vec2], radius: &[f64], walls: &[Wall]) -> Self {
        let mut candidates = Vec::new();
        Nbs::new().candidates(pos, radius, &mut candidates);
        let pairs = candidates
            .into_iter()
            .map(|(i, j)| (i as usize, j as usize))
            .filter_map(|(i, j)| {
                let overlap = radius[i] + radius[j] - (pos[j] - pos[i]).norm();
                (overlap > 0.0).then_some((i, j, overlap))
            })
            .collect();
        let mut wall_contacts = Vec::new();
        for (w, wall) in walls.iter().enumerate() {
            for i in 0..pos.len() {
                let overlap = radius[i] - wall.distance(pos[i]);
                if overlap > 0.0 {
                    wall_contacts.push((w, i, overlap));
                }
            }
        }
        GeometricContacts {
            pairs,
            walls: wall_contacts,
        }
    }

    /// Coordination number from disk-disk contacts, `Z = 2 C / N`.
    pub fn coordination(&self, n: usize) -> f64 {
        2.0 * self.pairs.len() as f64 / n as f64
    }

    /// Coordination number counting wall contacts too, `(2 C + C_w) / N`.
    pub fn coordination_with_walls(&self, n: usize) -> f64 {
        (2 * self.pairs.len() + self.walls.len()) as f64 / n as f64
    }

    /// Overlaps as fractions of the smaller radius (a wall counts as infinitely large), pairs
    /// then walls.
    pub fn overlap_fractions(&self, radius: &[f64]) -> Vec<f64> {
        let pairs = self
            .pairs
            .iter()
            .map(|&(i, j, d)| d / radius[i].min(radius[j]));
        let walls = self.walls.iter().map(|&(_, i, d)| d / radius[i]);
        pairs.chain(walls).collect()
    }
}

/// Largest and mean of a list (0 for an empty one).
pub fn max_and_mean(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (0.0, 0.0);
    }
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (max, values.iter().sum::<f64>() / values.len() as f64)
}

/// The area a void ratio is measured over.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Region {
    /// Between the walls `x0 <= x <= x1`, above the floor `y = 0` and below the upper envelope
    /// of the disks (the outline of the heap, its surface dips included).
    UnderEnvelope {
        /// Left wall, m.
        x0: f64,
        /// Right wall, m.
        x1: f64,
    },
    /// The rectangle `[x0, x1] x [y0, y1]` (a measurement window).
    Rect {
        /// Left, m.
        x0: f64,
        /// Right, m.
        x1: f64,
        /// Bottom, m.
        y0: f64,
        /// Top, m.
        y1: f64,
    },
}

/// Void ratios of a region, e = void / solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoidRatio {
    /// Area of the region, m^2.
    pub region: f64,
    /// Solid area as the sum of the disk areas in the region, overlaps counted once per disk
    /// (twice in all), m^2.
    pub solid_sum: f64,
    /// Solid area with overlaps subtracted: the area of the union of the disks, m^2.
    pub solid_union: f64,
}

impl VoidRatio {
    /// `region / solid_sum - 1` (overlaps counted as solid, twice). The thesis does not say
    /// how it counted; this reading gives 0.08 for its three 350-disk packings, where it
    /// quotes about 0.12 ([`Self::overlap_subtracted`] gives 0.115-0.119).
    pub fn disk_areas_summed(&self) -> f64 {
        self.region / self.solid_sum - 1.0
    }

    /// `region / solid_union - 1` (overlap areas subtracted).
    pub fn overlap_subtracted(&self) -> f64 {
        self.region / self.solid_union - 1.0
    }
}

/// Measures region and solid areas by the midpoint rule over vertical lines `dx` apart: on
/// each line the disks cut chords `[y_i - h, y_i + h]`, `h = sqrt(r_i^2 - (x - x_i)^2)`, clipped
/// to the region; their summed length gives `solid_sum`, the length of their union (merged
/// intervals) `solid_union`. The chords are exact, so the only error is the quadrature's:
/// `O(dx^1.5)` relative from the square-root ends of each chord (about 1e-5 for dx = r/1000).
pub fn void_ratio(pos: &[Vec2], radius: &[f64], region: Region, dx: f64) -> VoidRatio {
    let (x0, x1) = match region {
        Region::UnderEnvelope { x0, x1 } | Region::Rect { x0, x1, .. } => (x0, x1),
    };
    let mut order: Vec<usize> = (0..pos.len()).collect();
    order.sort_by(|&a, &b| (pos[a].x - radius[a]).total_cmp(&(pos[b].x - radius[b])));
    let columns = ((x1 - x0) / dx).ceil().max(1.0) as usize;
    let h = (x1 - x0) / columns as f64;
    let mut active: Vec<usize> = Vec::new();
    let mut next = 0;
    let mut chords: Vec<(f64, f64)> = Vec::new();
    let (mut region_area, mut sum, mut union) = (0.0, 0.0, 0.0);
    for c in 0..columns {
        let x = x0 + (c as f64 + 0.5) * h;
        while next < order.len() && pos[order[next]].x - radius[order[next]] < x {
            active.push(order[next]);
            next += 1;
        }
        active.retain(|&i| pos[i].x + radius[i] > x);
        chords.clear();
        for &i in &active {
            let dxi = x - pos[i].x;
            let half = (radius[i] * radius[i] - dxi * dxi).max(0.0).sqrt();
            chords.push((pos[i].y - half, pos[i].y + half));
        }
        let (lo, hi) = match region {
            Region::UnderEnvelope { .. } => (0.0, chords.iter().map(|c| c.1).fold(0.0, f64::max)),
            Region::Rect { y0, y1, .. } => (y0, y1),
        };
        region_area += (hi - lo).max(0.0) * h;
        chords.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut reach = lo;
        for &(a, b) in &chords {
            let (a, b) = (a.max(lo), b.min(hi));
            if b <= a {
                continue;
            }
            sum += (b - a) * h;
            let start = a.max(reach);
            if b > start {
                union += (b - start) * h;
                reach = b;
            }
        }
    }
    VoidRatio {
        region: region_area,
        solid_sum: sum,
        solid_union: union,
    }
}

/// The particle size distribution: diameters in increasing order with the percentage of the
/// total mass in particles of that diameter or smaller ("percent finer by mass", as a sieve
/// curve).
pub fn size_distribution(radius: &[f64], mass: &[f64]) -> Vec<(f64, f64)> {
    let mut order: Vec<usize> = (0..radius.len()).collect();
    order.sort_by(|&a, &b| radius[a].total_cmp(&radius[b]).then(a.cmp(&b)));
    let total: f64 = mass.iter().sum();
    let mut acc = 0.0;
    order
        .into_iter()
        .map(|i| {
            acc += mass[i];
            (2.0 * radius[i], 100.0 * acc / total)
        })
        .collect()
}

/// The diameter below which `percent` of the mass lies (linear interpolation on the
/// distribution of [`size_distribution`]), e.g. D50.
pub fn percentile_diameter(distribution: &[(f64, f64)], percent: f64) -> f64 {
    let mut prev = (distribution.first().map_or(0.0, |p| p.0), 0.0);
    for &(d, p) in distribution {
        if p >= percent {
            let w = if p > prev.1 {
                (percent - prev.1) / (p - prev.1)
            } else {
                1.0
            };
            return prev.0 + w * (d - prev.0);
        }
        prev = (d, p);
    }
    prev.0
}
