//! Contact geometry of thesis section 3.5.

use crate::math::{tangent_of, Vec2};
use crate::wall::Wall;

/// Where two bodies touch: unit normal `n` from body i to body j, tangent `t = (n_y, -n_x)`,
/// and the overlap `r_i + r_j - d` (> 0 in contact).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactGeometry {
    /// Unit normal from i to j.
    pub n: Vec2,
    /// Unit tangent, `n` rotated 90 degrees clockwise.
    pub t: Vec2,
    /// Overlap, m.
    pub overlap: f64,
}

impl ContactGeometry {
    /// Two disks are in contact while `d = |P(j) - P(i)| < r(i) + r(j)`. Coincident centres
    /// (d = 0) have no normal and are reported as no contact; the scene validator rejects them.
    #[inline(always)]
    pub fn disks(pi: Vec2, ri: f64, pj: Vec2, rj: f64) -> Option<Self> {
        let dx = pj - pi;
        let reach = ri + rj;
        let d2 = dx.norm_squared();
        if d2 >= reach * reach || d2 == 0.0 {
            return None;
        }
        let d = d2.sqrt();
        let n = dx / d;
        Some(ContactGeometry {
            n,
            t: tangent_of(n),
            overlap: reach - d,
        })
    }

    /// A disk touches a wall while its centre is closer than `r` to the wall surface. The wall
    /// is a particle of infinite radius; `n` points from the disk into the wall.
    #[inline(always)]
    pub fn wall(p: Vec2, r: f64, wall: &Wall) -> Option<Self> {
        let dist = wall.distance(p);
        if dist >= r {
            return None;
        }
        let n = -wall.normal;
        Some(ContactGeometry {
            n,
            t: tangent_of(n),
            overlap: r - dist,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exactly touching disks and coincident centres are no contact; overlapping ones give
    /// the unit normal from i to j, its tangent and the overlap.
    #[test]
    fn disks_touch_only_when_closer_than_their_reach() {
        let at = |x: f64, y: f64| Vec2::new(x, y);
        assert!(ContactGeometry::disks(at(0.0, 0.0), 0.5, at(1.0, 0.0), 0.5).is_none());
        assert!(ContactGeometry::disks(at(1.0, 1.0), 0.5, at(1.0, 1.0), 0.5).is_none());
        let g = ContactGeometry::disks(at(0.0, 0.0), 0.5, at(0.0, 0.75), 0.5).unwrap();
        assert_eq!((g.n, g.t, g.overlap), (at(0.0, 1.0), at(1.0, 0.0), 0.25));
    }
}
