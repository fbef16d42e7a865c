//! A contact whose dashpots the step solves implicitly: its frame, trial springs and
//! statuses ([`DampedContact`]), its relative velocity at a vector of generalised velocities,
//! and the dashpot weight of its first step ([`onset_weight`]).

use crate::contact::{ContactForces, Motion, RelativeVelocity};
use crate::math::Vec2;

/// Marks a wall as body j of a contact.
pub const WALL: u32 = u32::MAX;

/// A contact whose dashpots are solved implicitly, with what its limits need.
#[derive(Clone, Copy, Debug)]
pub struct DampedContact {
    /// Body i.
    pub i: u32,
    /// Body j, or [`WALL`].
    pub j: u32,
    /// Contact normal, from i to j.
    pub n: Vec2,
    /// Contact tangent.
    pub t: Vec2,
    /// Overlap, m.
    pub overlap: f64,
    /// Radius of i.
    pub ri: f64,
    /// Radius of j (0 for a wall).
    pub rj: f64,
    /// Trial normal spring (history plus increment).
    pub f_n: f64,
    /// Trial tangential spring.
    pub f_t: f64,
    /// Position of the contact's history in the store's list for the next step.
    pub slot: usize,
    /// Share of the step over which the dashpots act: 1, except on the step a contact starts
    /// with [`crate::Onset::Overlap`], where it is `1/2 + overlap / (|dV_n| dT)` (see
    /// [`onset_weight`]).
    pub weight: f64,
    /// The applied forces and statuses of the current round.
    pub forces: ContactForces,
}

impl DampedContact {
    /// The relative velocity of j with respect to i for generalised velocities `q`
    /// (`(v_x, v_y, omega)` per disk), times the contact's dashpot weight: what its law reads.
    #[inline(always)]
    pub fn weighted_relative(&self, q: &[[f64; 3]]) -> RelativeVelocity {
        let dv = relative_velocity(q, self.i, self.j, self.ri, self.rj, (self.n, self.t));
        RelativeVelocity {
            normal: dv.normal * self.weight,
            tangential: dv.tangential * self.weight,
        }
    }
}

/// The dashpot weight of a contact first detected with `overlap` while closing at `dv_n < 0`.
///
/// The leapfrog impulse of step n covers `[t_n - dT/2, t_n + dT/2]`. A contact that started at
/// `t_c = t_n - overlap / |dV_n|` (linear estimate) had its dashpot acting from `t_c`, so the
/// dashpot impulse of this step should span `t_n + dT/2 - t_c`, i.e. a fraction
/// `1/2 + overlap / (|dV_n| dT)` of the step, in [1/2, 3/2]. Without it the jump of the dashpot
/// force at the onset costs an O(c dV dT) impulse error: first order in dT.
pub fn onset_weight(overlap: f64, dv_n: f64, dt: f64) -> f64 {
    if dv_n >= 0.0 || dt == 0.0 {
        return 1.0;
    }
    (0.5 + overlap / (-dv_n * dt)).clamp(0.5, 1.5)
}

/// [`RelativeVelocity::between`] bodies `i` and `j` (or [`WALL`]) of radii `ri`, `rj` at the
/// generalised velocities `q` (`(v_x, v_y, omega)` per disk).
#[inline(always)]
pub(super) fn relative_velocity(
    q: &[[f64; 3]],
    i: u32,
    j: u32,
    ri: f64,
    rj: f64,
    frame: (Vec2, Vec2),
) -> RelativeVelocity {
    let motion = |k: u32, r: f64| {
        let q = q[k as usize];
        Motion {
            vel: Vec2::new(q[0], q[1]),
            omega: q[2],
            r,
        }
    };
    let j = if j == WALL {
        Motion::AT_REST
    } else {
        motion(j, rj)
    };
    RelativeVelocity::between(motion(i, ri), j, frame, true)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weight is the share of the step's impulse window `[t_n - dT/2, t_n + dT/2]` that
    /// lies after the estimated touch `t_c = t_n - overlap / |dV_n|`, held to [1/2, 3/2].
    #[test]
    fn onset_weight_is_the_share_of_the_window_after_the_touch() {
        let (dt, dv) = (1e-4, -0.02);
        let share = |overlap: f64| {
            let t_c = -overlap / -dv;
            (0.5 * dt - t_c) / dt
        };
        for overlap in [0.0, 0.25e-6, 1e-6, 1.9e-6] {
            let w = onset_weight(overlap, dv, dt);
            assert!((w - share(overlap)).abs() < 1e-12, "{overlap}: {w}");
        }
        // Touching at t_n: half the window; half a step before: all of it.
        assert_eq!(onset_weight(0.0, dv, dt), 0.5);
        assert!((onset_weight(0.5 * 0.02 * dt, dv, dt) - 1.0).abs() < 1e-12);
        // An overlap the linear estimate puts more than a step back is held to 3/2.
        assert_eq!(onset_weight(1e-3, dv, dt), 1.5);
        // Opening or at rest, or a zero step: the full step.
        assert_eq!(onset_weight(1e-6, 0.01, dt), 1.0);
        assert_eq!(onset_weight(1e-6, 0.0, dt), 1.0);
        assert_eq!(onset_weight(1e-6, dv, 0.0), 1.0);
    }

    /// A disk closing on a wall at rest: the relative velocity of the wall with respect to the
    /// disk is the disk's velocity reversed along the normal; the dashpot weight scales both
    /// components.
    #[test]
    fn a_wall_is_at_rest_and_the_weight_scales_the_relative_velocity() {
        let q = [[0.0, -0.3, 0.0]];
        let c = DampedContact {
            i: 0,
            j: WALL,
            n: Vec2::new(0.0, -1.0),
            t: Vec2::new(1.0, 0.0),
            overlap: 1e-6,
            ri: 0.01,
            rj: 0.0,
            f_n: 0.0,
            f_t: 0.0,
            slot: 0,
            weight: 0.75,
            forces: ContactForces::default(),
        };
        let dv = c.weighted_relative(&q);
        assert!((dv.normal - 0.75 * -0.3).abs() < 1e-15, "{dv:?}");
        assert_eq!(dv.tangential, 0.0);
    }
}
