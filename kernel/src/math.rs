//! Small-vector helpers. Vectors are `nalgebra::Vector2<f64>`.

/// A 2D vector in metres, metres per second or newtons.
pub type Vec2 = nalgebra::Vector2<f64>;

/// The tangent of thesis section 3.5: the unit normal rotated 90 degrees clockwise,
/// `t = (n_y, -n_x)`.
#[inline(always)]
pub fn tangent_of(n: Vec2) -> Vec2 {
    Vec2::new(n.y, -n.x)
}
