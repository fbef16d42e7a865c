//! Stage 5: `P += V dT`, `theta += omega dT` (thesis 3.7), and the guard rails on the new
//! state ([`crate::guard`]): a non-finite value or a step longer than [`MAX_STEP_FRACTION`]
//! of a radius stops the run with a [`Failure`] naming the first such particle.
//!
//! Inputs: the half-step velocities, dT, the step count after this step. Output: positions and
//! orientations, or the failure.

use crate::guard::{Failure, MAX_STEP_FRACTION};
use crate::particles::Particles;

/// Advances `p` by `dt`; `steps_after` (the steps taken once this one is done) dates a
/// failure.
pub(crate) fn advance_positions(
    p: &mut Particles,
    dt: f64,
    steps_after: u64,
) -> Result<(), Failure> {
    // Checked per particle with two compares; the first offender (lowest index) is reported.
    let mut non_finite = None;
    let mut too_fast = None;
    for i in 0..p.len() {
        let (v, w) = (p.vel[i], p.omega[i]);
        p.pos[i] += v * dt;
        p.theta[i] += w * dt;
        let reach = MAX_STEP_FRACTION * p.radius[i];
        if !(p.pos[i].x + p.pos[i].y + v.x + v.y + w + p.theta[i]).is_finite() {
            non_finite = non_finite.or(Some(i));
        } else if v.norm_squared() * (dt * dt) > reach * reach {
            too_fast = too_fast.or(Some(i));
        }
    }
    if let Some(i) = non_finite {
        let quantity = if (p.vel[i].x + p.vel[i].y + p.omega[i]).is_finite() {
            "position"
        } else {
            "velocity"
        };
        return Err(Failure::at_step("non_finite", i, quantity, steps_after, dt));
    }
    match too_fast {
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
