//! Blow-up detection: a run that goes unstable stops with a description, never with garbage.

use std::fmt;

/// Why and where a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// Short machine-readable reason, e.g. `"non_finite"`.
    pub reason: &'static str,
    /// The particle concerned.
    pub particle: usize,
    /// Simulated time of the step that failed, s.
    pub t: f64,
    /// The quantity that failed the check, e.g. `"velocity"`.
    pub quantity: &'static str,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "run went unstable: {} {} of particle {} at t = {} s",
            self.reason, self.quantity, self.particle, self.t
        )
    }
}

impl std::error::Error for Failure {}
