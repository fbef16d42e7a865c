//! Time in whole steps: the one place where a time span becomes a step count, and the step
//! index and time the kernel hands to external forces ([`StepClock`]).
//!
//! A run's time is always `steps * dT` (thesis 3.7: the positions of step n are at `n dT`), so
//! a span is turned into steps once, by one of three rules that say what the span means:
//! - [`steps_in`]: a duration that should be whole steps (the run length of a sweep or a
//!   case), rounded to the nearest step;
//! - [`interval_steps`]: how often something happens (output, samples, checks), the nearest
//!   step but at least one;
//! - [`steps_covering`]: a duration that must be reached (a stability trial), rounded up;
//!
//! and a scene file's spans, which a user wrote, are checked to be whole ([`whole_steps`]).

use std::fmt;

/// The step about to be taken: its index (the steps done before it) and the time of its
/// positions, `step * dT`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepClock {
    /// Steps done before this one.
    pub step: u64,
    /// Time of the positions at the start of the step, s.
    pub t: f64,
}

impl StepClock {
    /// The clock of step `step` of `dt`.
    pub fn at(step: u64, dt: f64) -> Self {
        StepClock {
            step,
            t: step as f64 * dt,
        }
    }
}

/// Relative tolerance of [`whole_steps`] on "a whole number of steps".
pub const WHOLE_TOLERANCE: f64 = 1e-9;

/// The largest step count [`whole_steps`] accepts: beyond 2^53 a count is no longer exact in
/// f64, so `steps * dT` would not name one step.
pub const MAX_STEPS: f64 = 9_007_199_254_740_992.0;

/// `span / dt` to the nearest whole number of steps. `span >= 0` and `dt > 0`, both finite,
/// or it panics (a span the code chose; a user's goes through [`whole_steps`]).
pub fn steps_in(span: f64, dt: f64) -> u64 {
    ratio(span, dt).round() as u64
}

/// [`steps_in`], but at least one step: the period of something done every so often.
pub fn interval_steps(span: f64, dt: f64) -> u64 {
    ratio(span, dt).round().max(1.0) as u64
}

/// The fewest steps that reach `span`: `span / dt` rounded up.
pub fn steps_covering(span: f64, dt: f64) -> u64 {
    ratio(span, dt).ceil() as u64
}

fn ratio(span: f64, dt: f64) -> f64 {
    assert!(
        span >= 0.0 && span.is_finite() && dt > 0.0 && dt.is_finite(),
        "a step count needs a finite span >= 0 and a time step > 0, got {span} s and {dt} s"
    );
    span / dt
}

/// Why a span is not a step count ([`whole_steps`]).
#[derive(Clone, Debug, PartialEq)]
pub enum StepsError {
    /// Shorter than half a step.
    BelowOneStep,
    /// More steps than [`MAX_STEPS`].
    TooMany {
        /// `span / dt`.
        ratio: f64,
    },
    /// Not within [`WHOLE_TOLERANCE`] of a whole number of steps.
    NotWhole {
        /// `span / dt`.
        ratio: f64,
    },
}

impl fmt::Display for StepsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepsError::BelowOneStep => write!(f, "shorter than one step"),
            StepsError::TooMany { ratio } => {
                write!(f, "{ratio} steps, more than the 2^53 a run can count")
            }
            StepsError::NotWhole { ratio } => write!(f, "{ratio} steps, not a whole number"),
        }
    }
}

/// `span / dt` when it is a whole number of steps (to [`WHOLE_TOLERANCE`] relative), at
/// least one and at most [`MAX_STEPS`]; `span` and `dt` finite and positive (checked by the
/// caller, who names the key).
pub fn whole_steps(span: f64, dt: f64) -> Result<u64, StepsError> {
    let ratio = ratio(span, dt);
    let n = ratio.round();
    if n > MAX_STEPS {
        return Err(StepsError::TooMany { ratio });
    }
    if n < 1.0 {
        return Err(StepsError::BelowOneStep);
    }
    if (ratio - n).abs() > WHOLE_TOLERANCE * n {
        return Err(StepsError::NotWhole { ratio });
    }
    Ok(n as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spans that are whole steps in decimal but not in binary (0.3 / 0.1 = 2.9999999999999996)
    /// count as whole; the three rules differ only where they should.
    #[test]
    fn the_rules_round_as_named() {
        assert_eq!(steps_in(0.3, 0.1), 3);
        assert_eq!(whole_steps(0.3, 0.1), Ok(3));
        assert_eq!(steps_covering(0.25, 0.1), 3);
        assert_eq!(steps_in(0.25, 0.1), 3, "2.5 rounds away from zero");
        assert_eq!(steps_in(0.24, 0.1), 2);
        assert_eq!(steps_in(0.01, 0.1), 0);
        assert_eq!(interval_steps(0.01, 0.1), 1);
        assert_eq!(steps_in(1.0, 1e-5), 100_000);
    }

    /// A user's span that is not whole steps, shorter than a step or too long is refused with
    /// its reason.
    #[test]
    fn whole_steps_refuses_what_is_not_a_count() {
        assert_eq!(whole_steps(0.04, 0.1), Err(StepsError::BelowOneStep));
        assert!(matches!(
            whole_steps(0.25, 0.1),
            Err(StepsError::NotWhole { .. })
        ));
        assert!(matches!(
            whole_steps(1e3, 1e-14),
            Err(StepsError::TooMany { .. })
        ));
    }

    /// The clock's time is the step index times dT, so a step count read back from it is the
    /// index (what a scene's forces need for "every k steps").
    #[test]
    fn clock_time_is_index_times_dt() {
        for step in [0, 1, 7, 123_456_789] {
            let c = StepClock::at(step, 1e-4);
            assert_eq!(c.t, step as f64 * 1e-4);
            assert_eq!(steps_in(c.t, 1e-4), step);
        }
    }

    #[test]
    #[should_panic(expected = "a step count needs")]
    fn a_negative_span_panics() {
        steps_in(-1.0, 0.1);
    }
}
