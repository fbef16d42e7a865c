//! `[[walls]]` and `[[particles]]`: finite values, positive radii and masses, a non-zero wall
//! normal, and no particle starting with its centre inside another disk or behind a wall (nor
//! so close to a wall that the kernel's guard rail stops the run at its first step).

use dem_kernel::contact::ContactGeometry;
use dem_kernel::guard::MAX_OVERLAP_FRACTION;
use dem_kernel::{Material, Particles, Vec2, Wall};

use super::error::{Key, SceneError};
use super::file::{ParticleFile, WallFile};
use super::overlap::check_centres;

/// The validated walls, normals normalised. A wall given twice (the same line and free side
/// as an earlier entry, to 1e-12) is an error: every disk on it would feel twice its
/// stiffness.
pub(super) fn walls(files: &[WallFile]) -> Result<Vec<Wall>, SceneError> {
    let mut walls: Vec<Wall> = Vec::with_capacity(files.len());
    for (w, file) in files.iter().enumerate() {
        let key = Key::entry("walls", w, "point");
        let point = key.vector(&file.point)?;
        coordinate(key, point.x.abs().max(point.y.abs()))?;
        let key = Key::entry("walls", w, "normal");
        let normal = key.vector(&file.normal)?;
        let wall = Wall::new(point, normal).ok_or_else(|| {
            key.error(format!(
                "must be a non-zero vector of finite length, got [{}, {}]",
                normal.x, normal.y
            ))
        })?;
        if let Some(k) = walls.iter().position(|earlier| same_wall(earlier, &wall)) {
            return Err(Key::entry("walls", w, "").error(format!(
                "the same wall as walls[{k}] (the same line and free side): a disk on it would \
                 feel twice the wall's stiffness; give each wall once"
            )));
        }
        walls.push(wall);
    }
    Ok(walls)
}

/// The centres `pos` (radii `radius`) placed as [`particles`] requires: on the free side of
/// every wall, clear of its guard rail, no centre inside another disk. For centres moved after
/// validation (a `[slope]` perturbation).
pub(super) fn check_placement(
    pos: &[Vec2],
    radius: &[f64],
    walls: &[Wall],
) -> Result<(), SceneError> {
    for (i, (&p, &r)) in pos.iter().zip(radius).enumerate() {
        for (w, wall) in walls.iter().enumerate() {
            check_wall(Key::entry("particles", i, ""), p, r, wall, w)?;
        }
    }
    check_centres(pos, radius)
}

/// The largest coordinate or radius a scene may give, m: the squares of distances between
/// such points stay finite (`(2e150)^2 = 4e300`), where the contact search, the VTK wall
/// lines and the plots' extents are computed; 1e308 made them NaN and infinite.
pub const MAX_COORDINATE: f64 = 1e150;

/// `v` (a coordinate or a radius as `key` gives it) when finite and within [`MAX_COORDINATE`].
fn coordinate(key: Key, v: f64) -> Result<f64, SceneError> {
    let v = key.finite(v)?;
    if v.abs() > MAX_COORDINATE {
        return Err(key.error(format!(
            "{v:e} m is beyond the {MAX_COORDINATE:e} m a scene may span (squared distances \
             must stay finite)"
        )));
    }
    Ok(v)
}

/// Whether `a` and `b` are one wall: unit normals within 1e-12 and each point on the other's
/// line within 1e-12 of the points' size.
fn same_wall(a: &Wall, b: &Wall) -> bool {
    let scale = 1.0f64.max(a.point.norm()).max(b.point.norm());
    (a.normal - b.normal).norm() <= 1e-12
        && (b.point - a.point).dot(&a.normal).abs() <= 1e-12 * scale
}

/// A centre on or behind `wall` (index `w`), or so close to it that the overlap the kernel
/// computes reaches its guard rail ([`MAX_OVERLAP_FRACTION`] of `r`) and the run would stop at
/// its first step, is an error naming the particle (`key`) and the wall.
fn check_wall(key: Key, pos: Vec2, r: f64, wall: &Wall, w: usize) -> Result<(), SceneError> {
    let distance = wall.distance(pos);
    if distance.is_nan() || distance <= 0.0 {
        return Err(key.error(format!(
            "centre ({}, {}) is on or behind walls[{w}] (signed distance {distance} m); it must \
             start on the free side",
            pos.x, pos.y
        )));
    }
    match ContactGeometry::wall(pos, r, wall) {
        Some(g) if g.overlap >= MAX_OVERLAP_FRACTION * r => Err(key.error(format!(
            "centre ({:?}, {:?}) is only {distance:?} m from walls[{w}]: its overlap r - d = {:?} \
             m reaches {MAX_OVERLAP_FRACTION:?} x r = {:?} m in floating point, where the \
             kernel's guard rail stops the run at the first step; it must start clearly on the \
             free side",
            pos.x,
            pos.y,
            g.overlap,
            MAX_OVERLAP_FRACTION * r
        ))),
        _ => Ok(()),
    }
}

/// The validated particles with masses from `material`, checked against each other and against
/// `walls`.
pub(super) fn particles(
    files: &[ParticleFile],
    material: &Material,
    walls: &[Wall],
) -> Result<Particles, SceneError> {
    if files.is_empty() {
        return Err(Key::top("particles").error("at least one particle is required"));
    }
    let mut particles = Particles::new();
    for (i, file) in files.iter().enumerate() {
        let key = |name| Key::entry("particles", i, name);
        let pos = Vec2::new(coordinate(key("x"), file.x)?, coordinate(key("y"), file.y)?);
        let vel = Vec2::new(key("vx").finite(file.vx)?, key("vy").finite(file.vy)?);
        let omega = key("omega").finite(file.omega)?;
        let r = coordinate(key("r"), key("r").positive(file.r)?)?;
        for (w, wall) in walls.iter().enumerate() {
            check_wall(key(""), pos, r, wall, w)?;
        }
        particles.push(pos, vel, omega, r, material.density, material.mass_model);
        particles.theta[i] = key("theta").finite(file.theta)?;
        let (mass, inertia) = (particles.mass[i], particles.inertia[i]);
        if !(mass > 0.0 && mass.is_finite() && inertia > 0.0 && inertia.is_finite()) {
            return Err(key("r").error(format!(
                "r = {r} m gives mass {mass} kg and moment of inertia {inertia} kg m^2; both \
                 must be positive and finite"
            )));
        }
    }
    check_centres(&particles.pos, &particles.radius)?;
    Ok(particles)
}
