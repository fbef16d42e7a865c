//! The generation domain: the region of the box that the specimen fills before settling.
//!
//! The thesis's packings (Fig. 4-3) are heaps that are high at the left wall and fall towards
//! the right one; the body-force lines of section 4.1 (`y = -0.24 x + 12` cm) and the
//! surface-line rule of section 5.2.2 (`x < 4` cm, `x > 48` cm) both fit such heaps in a box
//! about 52 cm wide. The domain is therefore a trapezoid over the whole box width: floor
//! `y = 0` from `x = 0` to `x = width`, the left wall up to `left_height`, the right wall up to
//! `right_height`, and a straight top between them. A right height of zero gives a triangle.

use dem_kernel::Vec2;

/// A convex polygon, vertices counter-clockwise.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// Vertices, counter-clockwise, without repeating the first.
    pub vertices: Vec<Vec2>,
}

impl Domain {
    /// The trapezoidal heap `(0, 0), (width, 0), (width, right_height), (0, left_height)`;
    /// a right height of zero gives the triangle `(0, 0), (width, 0), (0, left_height)`.
    /// Returns `None` unless `width > 0`, `left_height > 0` and `0 <= right_height`.
    pub fn heap(width: f64, left_height: f64, right_height: f64) -> Option<Self> {
        let ok = width > 0.0 && left_height > 0.0 && right_height >= 0.0;
        let ok = ok && width.is_finite() && left_height.is_finite() && right_height.is_finite();
        ok.then(|| {
            let mut vertices = vec![Vec2::new(0.0, 0.0), Vec2::new(width, 0.0)];
            if right_height > 0.0 {
                vertices.push(Vec2::new(width, right_height));
            }
            vertices.push(Vec2::new(0.0, left_height));
            Domain { vertices }
        })
    }

    /// The edges `(a, b)` in order.
    pub fn edges(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |k| (self.vertices[k], self.vertices[(k + 1) % n]))
    }

    /// Signed clearance of `p`: the distance to the nearest edge line, positive inside. For a
    /// convex polygon a disk of radius `r` centred at `p` lies inside iff `clearance(p) >= r`.
    pub fn clearance(&self, p: Vec2) -> f64 {
        self.edges()
            .map(|(a, b)| {
                let e = b - a;
                // Inward normal of a counter-clockwise polygon: e rotated by +90 degrees.
                let n = Vec2::new(-e.y, e.x) / e.norm();
                (p - a).dot(&n)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The area (shoelace formula).
    pub fn area(&self) -> f64 {
        0.5 * self
            .edges()
            .map(|(a, b)| a.x * b.y - b.x * a.y)
            .sum::<f64>()
    }

    /// The axis-aligned bounding box `(min, max)`.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = -lo;
        for v in &self.vertices {
            lo = Vec2::new(lo.x.min(v.x), lo.y.min(v.y));
            hi = Vec2::new(hi.x.max(v.x), hi.y.max(v.y));
        }
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_area_clearance_and_triangle() {
        let d = Domain::heap(0.52, 0.2, 0.04).unwrap();
        assert!((d.area() - 0.52 * 0.12).abs() < 1e-15);
        assert!((d.clearance(Vec2::new(0.01, 0.05)) - 0.01).abs() < 1e-15);
        assert!(d.clearance(Vec2::new(0.3, 0.5)) < 0.0);
        assert_eq!(Domain::heap(0.52, 0.2, 0.0).unwrap().vertices.len(), 3);
        assert!(Domain::heap(0.52, 0.0, 0.1).is_none());
    }
}
