//! Stage 5: `P += V dT`, `theta += omega dT` (thesis 3.7), and the guard rails on the new
//! state ([`crate::guard`]): a non-finite value or a step longer than [`MAX_STEP_FRACTION`]
//! of a radius stops the run with a [`Failure`] naming the first such particle.
//!
//! Inputs: the half-step velocities, dT, the step count after this step. Output: positions and
//! orientations, or the failure.

use crate::guard::{Failure, MAX_STEP_FRACTION};
use crate::math::Vec2;
use crate::particles::Particles;

/// Advances `p` by `dt`; `steps_after` (the steps taken once this one is done) dates a
/// failure.
pub(crate) fn advance_positions(
    p: &mut Particles,
    dt: f64,
    steps_after: u64,
) -> Result<(), Failure> {
    let moving = Moving {
        vel: &p.vel,
        omega: &p.omega,
        radius: &p.radius,
    };
    let found = advance_range(&mut p.pos, &mut p.theta, &moving, dt);
    found.report(p, dt, steps_after)
}

/// What a range of particles moves with: their half-step velocities and radii.
pub(crate) struct Moving<'a> {
    pub vel: &'a [Vec2],
    pub omega: &'a [f64],
    pub radius: &'a [f64],
}

/// The first particle (lowest index) of a range that left the guard rails, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Offenders {
    non_finite: Option<usize>,
    too_fast: Option<usize>,
}

impl Offenders {
    /// The first offenders of two ranges together (the lowest index of each kind).
    pub fn and(self, other: Offenders) -> Offenders {
        let first = |a: Option<usize>, b: Option<usize>| a.into_iter().chain(b).min();
        Offenders {
            non_finite: first(self.non_finite, other.non_finite),
            too_fast: first(self.too_fast, other.too_fast),
        }
    }

    /// The offenders of a range read from `first` on, renumbered from particle `first`.
    pub fn shifted(self, first: usize) -> Offenders {
        Offenders {
            non_finite: self.non_finite.map(|i| i + first),
            too_fast: self.too_fast.map(|i| i + first),
        }
    }

    /// The failure to report, the first non-finite particle before the first too fast one.
    pub fn report(self, p: &Particles, dt: f64, steps_after: u64) -> Result<(), Failure> {
        if let Some(i) = self.non_finite {
            let quantity = if (p.vel[i].x + p.vel[i].y + p.omega[i]).is_finite() {
                "position"
            } else {
                "velocity"
            };
            return Err(Failure::at_step("non_finite", i, quantity, steps_after, dt));
        }
        match self.too_fast {
            Some(i) => Err(Failure::at_step(
                "too_fast",
                i,
                "displacement per step",
                steps_after,
                dt,
            )),
            None => Ok(()),
        }
    }
}

/// `P += V dT`, `theta += omega dT` for a range of particles (`pos`, `theta` and `moving`
/// its slices; the offenders numbered within it), checked per particle with two compares.
#[inline(always)]
pub(crate) fn advance_range(
    pos: &mut [Vec2],
    theta: &mut [f64],
    moving: &Moving,
    dt: f64,
) -> Offenders {
    let mut found = Offenders::default();
    for (i, (x, angle)) in pos.iter_mut().zip(theta.iter_mut()).enumerate() {
        let (v, w) = (moving.vel[i], moving.omega[i]);
        *x += v * dt;
        *angle += w * dt;
        let reach = MAX_STEP_FRACTION * moving.radius[i];
        if !(x.x + x.y + v.x + v.y + w + *angle).is_finite() {
            found.non_finite = found.non_finite.or(Some(i));
        } else if v.norm_squared() * (dt * dt) > reach * reach {
            found.too_fast = found.too_fast.or(Some(i));
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;
    use crate::testing::two_disks;

    /// A sound step moves every disk by `V dT`; a disk faster than a quarter radius per step
    /// and a non-finite velocity are each named, the non-finite one first, at the step's end.
    #[test]
    fn moves_and_names_the_first_offender() {
        let (p, _) = two_disks(0.05);
        let dt = 1e-3;
        let mut q = p.clone();
        q.vel[1] = Vec2::new(1.0, 0.0);
        q.omega[0] = 2.0;
        assert_eq!(advance_positions(&mut q, dt, 1), Ok(()));
        assert_eq!(q.pos[1], p.pos[1] + Vec2::new(1e-3, 0.0));
        assert_eq!(q.theta[0], 2e-3);

        q.vel[1] = Vec2::new(3.0, 0.0);
        let too_fast = advance_positions(&mut q, dt, 2).unwrap_err();
        assert_eq!(
            (too_fast.reason, too_fast.particle, too_fast.t),
            ("too_fast", 1, 2e-3)
        );

        q.vel[1] = Vec2::new(3.0, 0.0);
        q.vel[0] = Vec2::new(f64::NAN, 0.0);
        let nan = advance_positions(&mut q, dt, 3).unwrap_err();
        assert_eq!(
            (nan.reason, nan.particle, nan.quantity),
            ("non_finite", 0, "velocity")
        );
    }
}
