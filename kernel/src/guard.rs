//! Blow-up detection: a run that goes unstable stops with a description, never with garbage.

use std::fmt;

/// A contact whose overlap reaches this fraction of the smaller radius (a disk centre inside the
/// other disk, or behind a wall) stops the run. Settled Table 4-1 packings reach 0.6-0.9 r in
/// their bottom layers, so the threshold sits above that, at r itself: beyond it the normal has
/// lost its meaning and no physical run gets there.
pub const MAX_OVERLAP_FRACTION: f64 = 1.0;

/// A particle that moves more than this fraction of its radius in one step stops the run:
/// contacts could be skipped (a disk passing through a neighbour or a wall between two
/// detections). A quarter radius leaves a margin of four steps before a head-on pass.
pub const MAX_STEP_FRACTION: f64 = 0.25;

/// Why and where a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// Short machine-readable reason, e.g. `"non_finite"`.
    pub reason: &'static str,
    /// The particle concerned.
    pub particle: usize,
    /// Simulated time of the state that failed the check, s (the step's start for contacts,
    /// its end for the updated velocities and positions).
    pub t: f64,
    /// The quantity that failed the check, e.g. `"velocity"`.
    pub quantity: &'static str,
}

impl Failure {
    /// The failure of the state after `steps` steps of `dt`.
    pub(crate) fn at_step(
        reason: &'static str,
        particle: usize,
        quantity: &'static str,
        steps: u64,
        dt: f64,
    ) -> Self {
        Failure {
            reason,
            particle,
            t: crate::clock::StepClock::at(steps, dt).t,
            quantity,
        }
    }
}

impl Failure {
    /// The failure's time as text: to 12 significant digits, then in its shortest form, so a
    /// time `n dt` prints as the decimals of `dt` give it (`0.4352`, not the
    /// `0.43520000000000003` of its binary product) for any `dt` of up to 12 significant digits.
    pub fn time_text(&self) -> String {
        let rounded: f64 = format!("{:.11e}", self.t).parse().unwrap_or(self.t);
        format!("{rounded}")
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "run went unstable: {} {} of particle {} at t = {} s",
            self.reason,
            self.quantity,
            self.particle,
            self.time_text()
        )
    }
}

impl std::error::Error for Failure {}

#[cfg(test)]
mod tests {
    use super::*;

    /// A time of whole steps prints as the step's decimals give it, not as its binary product.
    #[test]
    fn failure_times_print_to_the_decimals_of_the_step() {
        let at = |steps: u64, dt: f64| Failure::at_step("non_finite", 0, "velocity", steps, dt);
        assert_eq!(4352.0 * 1e-4, 0.43520000000000003);
        assert_eq!(at(4352, 1e-4).time_text(), "0.4352");
        assert_eq!(at(2522, 1e-4).time_text(), "0.2522");
        assert_eq!(at(3, 2.5e-5).time_text(), "0.000075");
        assert_eq!(at(0, 1e-4).time_text(), "0");
        assert!(at(4352, 1e-4).to_string().ends_with("at t = 0.4352 s"));
    }
}
