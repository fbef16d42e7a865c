//! Specimen generation by the triangulation method of Cui & O'Sullivan (2003), as thesis
//! section 4.1 describes it (Fig. 4-1):
//!
//! 1. seeded random points in the domain (a [`StdRng`] from the seed): points on the domain
//!    boundary every `spacing`, then random "darts" in the interior, each kept only if it is at
//!    least `spacing` from every point so far (a fixed number of darts, `30 A / spacing^2`);
//! 2. their Delaunay triangulation (`spade`, `bulk_load_stable`, so vertex handles keep the
//!    input order); refinement: every triangle whose incircle is larger than the band
//!    (`r > r_max`) gets its centroid inserted, and the points are triangulated again, until
//!    no such triangle is left (Fig. 4-1 a);
//! 3. the incircles of the triangles (Fig. 4-1 b);
//! 4. a disk at each vertex with radius equal to the clear distance to the disks around it
//!    (the adjacent incircles) and to the domain boundary (Fig. 4-1 c);
//! 5. secondary incircles in the corner gaps of each triangle, between its incircle and the
//!    vertex disk: tangent to the triangle's two sides where they fit, centred on the corner's
//!    bisector (Fig. 4-1 d).
//!
//! Every disk's radius is also capped by its clear distance to all disks placed before it and
//! to the boundary, so no two disks overlap and none leaves the domain, by construction.
//! Disks whose radius falls outside `[r_min, r_max]` are not inserted; [`Dropped`] counts them
//! by stage and side of the band.

use dem_kernel::Vec2;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spade::{DelaunayTriangulation, Point2, Triangulation};

use super::clearance::PlacedDisks;
use super::domain::Domain;

/// The generation stage that placed a disk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DiskKind {
    /// Incircle of a triangle (Fig. 4-1 b).
    Incircle = 0,
    /// Vertex disk (Fig. 4-1 c).
    Vertex = 1,
    /// Secondary incircle in a corner gap (Fig. 4-1 d).
    Secondary = 2,
}

/// One generated disk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// Centre, m.
    pub centre: Vec2,
    /// Radius, m.
    pub r: f64,
    /// Stage that placed it.
    pub kind: DiskKind,
}

/// Disks not inserted because their radius fell outside the band, by stage
/// (index = [`DiskKind`] as usize).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dropped {
    /// Radius below `r_min`.
    pub small: [usize; 3],
    /// Radius above `r_max`.
    pub large: [usize; 3],
}

impl Dropped {
    /// All dropped disks.
    pub fn total(&self) -> usize {
        self.small.iter().sum::<usize>() + self.large.iter().sum::<usize>()
    }
}

/// What to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct GenerationSpec {
    /// The region to fill.
    pub domain: Domain,
    /// Minimum distance between random points, m (sets the triangle size).
    pub spacing: f64,
    /// Smallest radius inserted, m (thesis: 5 mm).
    pub r_min: f64,
    /// Largest radius inserted, m (thesis: 10 mm).
    pub r_max: f64,
    /// Seed of the random points.
    pub seed: u64,
}

/// A generated specimen and the intermediate steps (for Fig. 4-1).
#[derive(Clone, Debug, PartialEq)]
pub struct Specimen {
    /// The triangulated points (random and refinement points).
    pub points: Vec<Vec2>,
    /// The final triangles as indices into `points`.
    pub triangles: Vec<[usize; 3]>,
    /// The disks, in placement order (stage by stage).
    pub disks: Vec<Disk>,
    /// Disks dropped for a radius outside the band.
    pub dropped: Dropped,
    /// Refinement rounds needed.
    pub refinement_rounds: usize,
}

/// Why generation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum GenerationError {
    /// The parameters cannot work (named in the message).
    BadSpec(String),
    /// spade refused the points.
    Triangulation(String),
    /// Refinement did not bring every incircle into the band within the round limit.
    Refinement {
        /// Rounds tried.
        rounds: usize,
        /// Triangles still too large.
        remaining: usize,
    },
}

impl std::fmt::Display for GenerationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GenerationError::BadSpec(m) => write!(f, "generation: {m}"),
            GenerationError::Triangulation(m) => write!(f, "generation: triangulation: {m}"),
            GenerationError::Refinement { rounds, remaining } => write!(
                f,
                "generation: after {rounds} refinement rounds {remaining} triangles still have \
                 an incircle above the radius band"
            ),
        }
    }
}

impl std::error::Error for GenerationError {}

/// Refinement rounds allowed; each round at least splits every oversized triangle in three.
const MAX_ROUNDS: usize = 40;

/// Darts thrown per `spacing^2` of domain area.
const DARTS_PER_CELL: f64 = 30.0;

/// Generates a specimen (see the module documentation for the method).
pub fn generate(spec: &GenerationSpec) -> Result<Specimen, GenerationError> {
    let ok = spec.r_min > 0.0 && spec.r_max > spec.r_min && spec.spacing > 0.0;
    if !(ok && spec.r_max.is_finite() && spec.spacing.is_finite()) {
        return Err(GenerationError::BadSpec(format!(
            "need 0 < r_min < r_max and spacing > 0, got r_min = {}, r_max = {}, spacing = {}",
            spec.r_min, spec.r_max, spec.spacing
        )));
    }
    let mut points = random_points(&spec.domain, spec.spacing, spec.seed);
    if points.len() < 3 {
        return Err(GenerationError::BadSpec(format!(
            "the domain (area {} m^2) holds fewer than 3 points at spacing {} m",
            spec.domain.area(),
            spec.spacing
        )));
    }
    let mut rounds = 0;
    let triangles = loop {
        let triangles = triangulate(&points)?;
        let big: Vec<Vec2> = triangles
            .iter()
            .map(|t| corners(&points, t))
            .filter(|c| incircle(c).1 > spec.r_max)
            .map(|c| (c[0] + c[1] + c[2]) / 3.0)
            .collect();
        if big.is_empty() {
            break triangles;
        }
        if rounds == MAX_ROUNDS {
            return Err(GenerationError::Refinement {
                rounds,
                remaining: big.len(),
            });
        }
        points.extend(big);
        rounds += 1;
    };
    let (disks, dropped) = place_disks(spec, &points, &triangles);
    Ok(Specimen {
        points,
        triangles,
        disks,
        dropped,
        refinement_rounds: rounds,
    })
}

/// Boundary points every ~`spacing` along each edge, then interior darts at least `spacing`
/// from all points so far.
fn random_points(domain: &Domain, spacing: f64, seed: u64) -> Vec<Vec2> {
    let mut points = Vec::new();
    for (a, b) in domain.edges() {
        let n = ((b - a).norm() / spacing).round().max(1.0) as usize;
        for k in 0..n {
            points.push(a + (b - a) * (k as f64 / n as f64));
        }
    }
    let (lo, hi) = domain.bounds();
    let mut grid = PlacedDisks::new(lo, hi, 0.5 * spacing);
    for &p in &points {
        grid.insert(p, 0.0);
    }
    let mut rng = StdRng::seed_from_u64(seed);
    let darts = (DARTS_PER_CELL * domain.area() / (spacing * spacing)).ceil() as usize;
    for _ in 0..darts {
        let p = Vec2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
        if domain.clearance(p) > 0.5 * spacing && grid.clearance(p, spacing) >= spacing {
            grid.insert(p, 0.0);
            points.push(p);
        }
    }
    points
}

/// Delaunay triangles of `points` as index triples (input order kept by `bulk_load_stable`).
fn triangulate(points: &[Vec2]) -> Result<Vec<[usize; 3]>, GenerationError> {
    let input: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p.x, p.y)).collect();
    let tri = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(input)
        .map_err(|e| GenerationError::Triangulation(format!("{e:?}")))?;
    if tri.num_vertices() != points.len() {
        return Err(GenerationError::Triangulation(
            "duplicate points were merged".to_string(),
        ));
    }
    Ok(tri
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index()))
        .collect())
}

fn corners(points: &[Vec2], t: &[usize; 3]) -> [Vec2; 3] {
    [points[t[0]], points[t[1]], points[t[2]]]
}

/// Incentre and inradius of a triangle: `I = (a A + b B + c C) / (a + b + c)` with `a` the
/// side opposite `A`, and `r = 2 area / perimeter`.
pub fn incircle(c: &[Vec2; 3]) -> (Vec2, f64) {
    let a = (c[1] - c[2]).norm();
    let b = (c[2] - c[0]).norm();
    let cc = (c[0] - c[1]).norm();
    let p = a + b + cc;
    let e1 = c[1] - c[0];
    let e2 = c[2] - c[0];
    let area2 = (e1.x * e2.y - e1.y * e2.x).abs();
    ((c[0] * a + c[1] * b + c[2] * cc) / p, area2 / p)
}

/// The largest circle in the corner gap at vertex `v` between the vertex disk (radius `rho`,
/// centred at `v`) and the incircle `(centre, r)`, tangent to the two sides where that is the
/// binding limit: centre on the bisector at distance `d` from `v`, radius
/// `s(d) = min(d sin(A/2), d - rho, D - r - d)` with `D = |v - I|` and `sin(A/2) = r / D`,
/// maximised at the breakpoints of this concave piecewise-linear function.
fn corner_circle(v: Vec2, centre: Vec2, r: f64, rho: f64) -> Option<(Vec2, f64)> {
    let axis = centre - v;
    let big_d = axis.norm();
    let sin_half = r / big_d;
    let s = |d: f64| (d * sin_half).min(d - rho).min(big_d - r - d);
    let mut candidates = vec![(big_d - r) / (1.0 + sin_half), 0.5 * (big_d - r + rho)];
    if sin_half < 1.0 {
        candidates.push(rho / (1.0 - sin_half));
    }
    let (d, s_max) = candidates
        .into_iter()
        .filter(|d| d.is_finite())
        .map(|d| (d, s(d)))
        .fold((0.0, 0.0), |best, c| if c.1 > best.1 { c } else { best });
    (s_max > 0.0).then(|| (v + axis * (d / big_d), s_max))
}

/// The disks placed so far, and the rule that admits a new one.
struct Placer<'a> {
    spec: &'a GenerationSpec,
    placed: PlacedDisks,
    disks: Vec<Disk>,
    dropped: Dropped,
}

impl Placer<'_> {
    /// Clear distance from `p` to the placed disks and the boundary (capped above the band).
    fn free(&self, p: Vec2) -> f64 {
        let cap = 1.5 * self.spec.r_max;
        self.placed
            .clearance(p, cap)
            .min(self.spec.domain.clearance(p))
    }

    /// Caps a proposed radius by the clear distance and inserts the disk if it lies in the
    /// band; returns its radius.
    fn offer(&mut self, centre: Vec2, proposed: f64, kind: DiskKind) -> Option<f64> {
        let r = proposed.min(self.free(centre));
        if r < self.spec.r_min {
            self.dropped.small[kind as usize] += 1;
            None
        } else if r > self.spec.r_max {
            self.dropped.large[kind as usize] += 1;
            None
        } else {
            self.placed.insert(centre, r);
            self.disks.push(Disk { centre, r, kind });
            Some(r)
        }
    }
}

/// A local maximum of the clear distance `free` near `seed`: a pattern search over eight
/// directions with the step halved from `step` down to `step / 64` (the centre of the largest
/// disk that fits in the gap around `seed`).
fn largest_empty_circle(seed: Vec2, step: f64, free: impl Fn(Vec2) -> f64) -> (Vec2, f64) {
    let (mut best, mut value) = (seed, free(seed));
    let mut h = step;
    let dirs: [(f64, f64); 8] = [
        (1.0, 0.0),
        (0.0, 1.0),
        (-1.0, 0.0),
        (0.0, -1.0),
        (
            std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
        ),
        (
            -std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
        ),
        (
            -std::f64::consts::FRAC_1_SQRT_2,
            -std::f64::consts::FRAC_1_SQRT_2,
        ),
        (
            std::f64::consts::FRAC_1_SQRT_2,
            -std::f64::consts::FRAC_1_SQRT_2,
        ),
    ];
    while h >= step / 64.0 {
        let mut moved = false;
        for (dx, dy) in dirs {
            let p = best + Vec2::new(dx, dy) * h;
            let v = free(p);
            if v > value {
                (best, value, moved) = (p, v, true);
            }
        }
        if !moved {
            h *= 0.5;
        }
    }
    (best, value)
}

/// Stages 3-5: incircles, vertex disks, secondary incircles.
fn place_disks(
    spec: &GenerationSpec,
    points: &[Vec2],
    triangles: &[[usize; 3]],
) -> (Vec<Disk>, Dropped) {
    let (lo, hi) = spec.domain.bounds();
    let mut p = Placer {
        spec,
        placed: PlacedDisks::new(lo, hi, spec.r_max),
        disks: Vec::new(),
        dropped: Dropped::default(),
    };
    let circles: Vec<(Vec2, f64)> = triangles
        .iter()
        .map(|t| incircle(&corners(points, t)))
        .collect();
    let inserted: Vec<bool> = circles
        .iter()
        .map(|&(c, r)| p.offer(c, r, DiskKind::Incircle).is_some())
        .collect();
    // Vertex disks: the clear distance to the adjacent incircles is the clear distance to the
    // placed disks (the adjacent incircles are the nearest ones) and to the boundary.
    let mut used = vec![false; points.len()];
    for t in triangles {
        for &v in t {
            used[v] = true;
        }
    }
    let mut vertex_radius = vec![0.0; points.len()];
    for (v, &q) in points.iter().enumerate() {
        if used[v] {
            vertex_radius[v] = p.offer(q, f64::INFINITY, DiskKind::Vertex).unwrap_or(0.0);
        }
    }
    // Secondary incircles: the largest disk in each remaining gap, searched from the corner
    // circle of every triangle corner (centred on the corner's bisector between the vertex
    // disk and the incircle) and from every vertex left without a vertex disk.
    let mut seeds = Vec::new();
    for (k, t) in triangles.iter().enumerate() {
        if inserted[k] {
            let (centre, r) = circles[k];
            for &v in t {
                if let Some((c, _)) = corner_circle(points[v], centre, r, vertex_radius[v]) {
                    seeds.push(c);
                }
            }
        }
    }
    seeds.extend(
        (0..points.len())
            .filter(|&v| used[v] && vertex_radius[v] == 0.0)
            .map(|v| points[v]),
    );
    for seed in seeds {
        let (c, r) = largest_empty_circle(seed, 0.5 * spec.r_min, |q| p.free(q));
        p.offer(c, r, DiskKind::Secondary);
    }
    (p.disks, p.dropped)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn incircle_of_a_3_4_5_triangle() {
        let (c, r) = incircle(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(0.0, 3.0),
        ]);
        assert!((r - 1.0).abs() < 1e-15 && (c - Vec2::new(1.0, 1.0)).norm() < 1e-15);
    }

    #[test]
    fn corner_circle_fits_between_vertex_disk_and_incircle() {
        // Right-angle corner at the origin, incircle (1, 1) r = 1, no vertex disk.
        let (c, s) = corner_circle(Vec2::zeros(), Vec2::new(1.0, 1.0), 1.0, 0.0).unwrap();
        let sin_half = std::f64::consts::FRAC_1_SQRT_2;
        assert!((s - c.norm() * sin_half).abs() < 1e-12);
        assert!(((c - Vec2::new(1.0, 1.0)).norm() - 1.0 - s).abs() < 1e-12);
    }
}
