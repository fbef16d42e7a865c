//! A warning for a particle that starts deeper in a wall than its load explains (a disk placed
//! 73 % into a floor is accepted, but its contact starts at `F_n = K_n x overlap` and launches
//! it off the wall).
//!
//! Rule: at t = 0 every contact pushes with `K_n x overlap` along its normal. For particle `i`
//! and a wall `w` it overlaps by `delta`, the load toward the wall is the component along
//! `-n_w` (`n_w` the wall normal into the free side) of everything else acting on `i`: its
//! weight `m g`, the pushes `K_n delta_ij` of the disks it overlaps, and those of the other
//! walls it overlaps. In static equilibrium the wall carries exactly that load, so its overlap
//! would be `delta_load = max(0, load) / K_n`. The scene gets a warning (in `summary.json`
//! `warnings`) when
//!
//! `delta > FACTOR x delta_load + MARGIN x r`, [`FACTOR`] = 2, [`MARGIN`] = 0.01,
//!
//! i.e. when less than half of the overlap is explained. The factor leaves room for a settled
//! state whose contact forces are not exactly `K_n x overlap` (saved spring histories,
//! residual velocities); the margin keeps a disk merely touching a wall (overlap of rounding
//! size) quiet. With zero gravity only the neighbours' and other walls' pushes explain an
//! overlap, so any wall overlap beyond 1 % of the radius that no other contact presses into is
//! reported.
//!
//! Plain scenes only: a saved state (packing file) resumes its contacts from the saved spring
//! history, not from `K_n x overlap`, so its overlaps say nothing about the forces at t = 0.

use dem_kernel::{Particles, Vec2, Wall};

use super::overlap::for_each_overlapping_pair;

/// The overlap may be this many times what the load explains (module doc).
pub const FACTOR: f64 = 2.0;

/// ... plus this fraction of the particle's radius (module doc).
pub const MARGIN: f64 = 0.01;

/// At most this many particles are named; the rest are counted.
const LISTED: usize = 5;

/// The warnings for the wall overlaps of `p` that its load does not explain (module doc).
pub(super) fn unexplained_wall_overlaps(
    p: &Particles,
    walls: &[Wall],
    kn: f64,
    gravity: Vec2,
) -> Vec<String> {
    let deep = deep_wall_overlaps(p, walls);
    if deep.is_empty() {
        return Vec::new();
    }
    let pushes = pushes(p, walls, kn);
    let mut found: Vec<String> = Vec::new();
    let mut more = 0;
    for &(w, i, overlap) in &deep {
        let n = walls[w].normal;
        let others = pushes[i] - kn * overlap * n;
        let load = -(p.mass[i] * gravity + others).dot(&n);
        let explained = load.max(0.0) / kn;
        if overlap > FACTOR * explained + MARGIN * p.radius[i] {
            if found.len() < LISTED {
                found.push(describe(p, i, w, overlap, explained, kn));
            } else {
                more += 1;
            }
        }
    }
    if more > 0 {
        found.push(format!(
            "{more} more particles overlap a wall by more than their load explains"
        ));
    }
    found
}

/// `(wall, particle, overlap)` for every overlap deeper than [`MARGIN`] of the radius (only
/// those can be reported), in wall order then particle order.
fn deep_wall_overlaps(p: &Particles, walls: &[Wall]) -> Vec<(usize, usize, f64)> {
    let mut deep = Vec::new();
    for (w, wall) in walls.iter().enumerate() {
        for i in 0..p.len() {
            let overlap = wall_overlap(p, i, wall);
            if overlap > MARGIN * p.radius[i] {
                deep.push((w, i, overlap));
            }
        }
    }
    deep
}

/// `r - d` of particle `i` and `wall` (> 0 in contact).
fn wall_overlap(p: &Particles, i: usize, wall: &Wall) -> f64 {
    p.radius[i] - wall.distance(p.pos[i])
}

/// The sum of the t = 0 contact pushes `K_n x overlap` on each particle, from the disks and
/// walls it overlaps, in increasing pair order.
fn pushes(p: &Particles, walls: &[Wall], kn: f64) -> Vec<Vec2> {
    let mut push = vec![Vec2::zeros(); p.len()];
    for_each_overlapping_pair(&p.pos, &p.radius, |i, j| {
        let d = p.pos[i] - p.pos[j];
        let norm = d.norm();
        let overlap = p.radius[i] + p.radius[j] - norm;
        if overlap > 0.0 && norm > 0.0 {
            let f = (kn * overlap / norm) * d;
            push[i] += f;
            push[j] -= f;
        }
    });
    for wall in walls {
        for (i, push) in push.iter_mut().enumerate() {
            let overlap = wall_overlap(p, i, wall);
            if overlap > 0.0 {
                *push += kn * overlap * wall.normal;
            }
        }
    }
    push
}

/// The warning for particle `i` in wall `w`.
fn describe(p: &Particles, i: usize, w: usize, overlap: f64, explained: f64, kn: f64) -> String {
    let r = p.radius[i];
    let speed = (overlap - explained) * (kn / p.mass[i]).sqrt();
    format!(
        "particles[{i}]: overlaps walls[{w}] by {overlap} m ({:.3} r), more than {FACTOR} x the \
         {explained} m its load explains (weight and the pushes of the disks and other walls it \
         overlaps, over K_n) plus {MARGIN} r; the contact starts at F_n = K_n x overlap and will \
         throw it off the wall (undamped, at up to about {speed:.3} m/s)",
        overlap / r
    )
}
