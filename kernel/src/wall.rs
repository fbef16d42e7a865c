//! Rigid half-plane walls.

use crate::math::Vec2;

/// A rigid half-plane: the free side is where `(x - point) . normal > 0`.
///
/// In the contact law a wall is a particle of infinite radius at rest (thesis 3.5); the
/// contact normal points from the particle into the wall, `n = -normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    /// A point on the wall surface.
    pub point: Vec2,
    /// Unit normal pointing from the wall into the free side.
    pub normal: Vec2,
}

impl Wall {
    /// A wall through `point` with the given (not necessarily unit) normal.
    /// Returns `None` for a zero or non-finite normal.
    pub fn new(point: Vec2, normal: Vec2) -> Option<Self> {
        let len = normal.norm();
        (len > 0.0 && len.is_finite()).then(|| Wall {
            point,
            normal: normal / len,
        })
    }

    /// Signed distance of `x` from the wall surface (positive on the free side).
    #[inline(always)]
    pub fn distance(&self, x: Vec2) -> f64 {
        (x - self.point).dot(&self.normal)
    }
}
