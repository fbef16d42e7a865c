//! The relative velocity at a contact point (thesis 3.5), the one formula of the kernel: the
//! explicit pair and wall passes, the implicit scheme's status correction and its dashpot
//! operator all call [`RelativeVelocity::between`].
//!
//! With `P(i)` the centre of body i, the contact point lies at `P(i) + r(i) n` on i and at
//! `P(j) - r(j) n` on j. A rigid disk's point at offset `d` moves with `V + omega k x d`, and
//! `k x n = -t` for the tangent `t = (n_y, -n_x)`, so the contact point of i moves with
//! `V(i) - omega(i) r(i) t` and that of j with `V(j) + omega(j) r(j) t`. Their difference,
//! j with respect to i, has the components
//!
//! `dV_n = (V(j) - V(i)) . n`, `dV_t = (V(j) - V(i)) . t + omega(i) r(i) + omega(j) r(j)`.
//!
//! A wall is a body j at rest of radius 0 ([`Motion::AT_REST`]).

use crate::math::Vec2;

/// Relative velocity of body j with respect to body i at the contact point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RelativeVelocity {
    /// Normal component `dV_n`.
    pub normal: f64,
    /// Tangential component `dV_t` (zero when the tangential law is inactive).
    pub tangential: f64,
}

/// The motion of one body of a contact: its velocity, angular velocity and radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Velocity of the centre, m/s.
    pub vel: Vec2,
    /// Angular velocity, rad/s, counter-clockwise.
    pub omega: f64,
    /// Radius, m (0 for a wall).
    pub r: f64,
}

impl Motion {
    /// A wall: at rest, its contact point on its surface.
    pub const AT_REST: Motion = Motion {
        vel: Vec2::new(0.0, 0.0),
        omega: 0.0,
        r: 0.0,
    };
}

impl RelativeVelocity {
    /// The relative velocity of `j` with respect to `i` at a contact of normal `n` and
    /// tangent `t` (module doc); without `spin` (no tangential law) the tangential part is 0.
    #[inline(always)]
    pub fn between(i: Motion, j: Motion, (n, t): (Vec2, Vec2), spin: bool) -> Self {
        let dv = j.vel - i.vel;
        RelativeVelocity {
            normal: dv.dot(&n),
            tangential: if spin {
                dv.dot(&t) + i.omega * i.r + j.omega * j.r
            } else {
                0.0
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactGeometry;
    use crate::math::tangent_of;

    fn geometry(angle: f64) -> ContactGeometry {
        let n = Vec2::new(angle.cos(), angle.sin());
        ContactGeometry {
            n,
            t: tangent_of(n),
            overlap: 1e-4,
        }
    }

    /// The velocity of a rigid disk's material point at offset `d` from its centre,
    /// `V + omega k x d`, written out independently of the module's formula.
    fn point_velocity(m: Motion, d: Vec2) -> Vec2 {
        m.vel + Vec2::new(-m.omega * d.y, m.omega * d.x)
    }

    /// The formula equals the difference of the two contact points' rigid-body velocities,
    /// projected on n and t, for any motions and normal.
    #[test]
    fn equals_the_difference_of_the_contact_points_velocities() {
        for k in 0..12 {
            let s = k as f64;
            let geo = geometry(0.5 * s - 2.0);
            let i = Motion {
                vel: Vec2::new(0.3 * s - 1.0, 2.0 - 0.1 * s),
                omega: 4.0 - s,
                r: 0.01 + 0.001 * s,
            };
            let j = Motion {
                vel: Vec2::new(-0.7 + 0.05 * s, 0.2 * s),
                omega: 0.5 * s - 3.0,
                r: 0.02 - 0.001 * s,
            };
            let on_i = point_velocity(i, geo.n * i.r);
            let on_j = point_velocity(j, -geo.n * j.r);
            let expected = on_j - on_i;
            let dv = RelativeVelocity::between(i, j, (geo.n, geo.t), true);
            let tol = 1e-14 * (1.0 + expected.norm());
            assert!(
                (dv.normal - expected.dot(&geo.n)).abs() < tol,
                "{k}: {dv:?}"
            );
            assert!(
                (dv.tangential - expected.dot(&geo.t)).abs() < tol,
                "{k}: {dv:?}"
            );
        }
    }

    /// A disk rolling without slip on a floor has no tangential slip at its contact, and
    /// without a tangential law the tangential part is not computed.
    #[test]
    fn rolling_on_a_wall_does_not_slip() {
        let (v, r) = (0.8, 0.01);
        // Floor below the disk: n points from the disk into the wall, downwards.
        let n = Vec2::new(0.0, -1.0);
        let geo = ContactGeometry {
            n,
            t: tangent_of(n),
            overlap: 1e-5,
        };
        let rolling = Motion {
            vel: Vec2::new(v, -0.1),
            omega: -v / r,
            r,
        };
        let dv = RelativeVelocity::between(rolling, Motion::AT_REST, (geo.n, geo.t), true);
        assert!(dv.tangential.abs() < 1e-15, "{dv:?}");
        assert_eq!(dv.normal, -0.1, "approaching the floor at 0.1 m/s");
        let frictionless =
            RelativeVelocity::between(rolling, Motion::AT_REST, (geo.n, geo.t), false);
        assert_eq!(frictionless.tangential, 0.0);
    }
}
