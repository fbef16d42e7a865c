//! `[time]`: the time step, the run length and the output interval as whole numbers of steps,
//! and the scheme options.

use dem_kernel::StepsError;

use super::error::{Key, SceneError};
use dem_kernel::{Damping, HistoryUpdate, Onset, StartVelocity};

use super::file::{Scheme, TimeFile};

/// The validated `[time]` table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Timing {
    pub dt: f64,
    pub steps: u64,
    pub output_steps: u64,
    pub scheme: Scheme,
    pub start: StartVelocity,
    pub history: HistoryUpdate,
    pub onset: Onset,
    pub damping: Damping,
}

/// Defaults: dt = 1e-6 s, t_end = 1 s, output_every = 0.01 s, the thesis readings.
pub(super) fn timing(file: &TimeFile) -> Result<Timing, SceneError> {
    let key = |name| Key::of("time", name);
    let dt = key("dt").positive(file.dt.unwrap_or(1e-6))?;
    let scheme = file.scheme.unwrap_or_default();
    let (start, onset, damping) = match scheme {
        Scheme::Thesis => (StartVelocity::Thesis, Onset::Increment, Damping::Lagged),
        Scheme::SecondOrder => (StartVelocity::HalfStep, Onset::Overlap, Damping::LStable),
    };
    Ok(Timing {
        dt,
        steps: whole_steps(key("t_end"), file.t_end.unwrap_or(1.0), dt)?,
        output_steps: whole_steps(key("output_every"), file.output_every.unwrap_or(0.01), dt)?,
        scheme,
        start: file.start.unwrap_or(start),
        history: file.tangential_history.unwrap_or_default(),
        onset: file.onset.unwrap_or(onset),
        damping: file.damping.unwrap_or(damping),
    })
}

/// `span / dt` when it is a whole number of at least one step ([`dem_kernel::whole_steps`]),
/// or the error naming the key.
pub(super) fn whole_steps(key: Key, span: f64, dt: f64) -> Result<u64, SceneError> {
    let span = key.positive(span)?;
    dem_kernel::whole_steps(span, dt).map_err(|e| {
        key.error(match e {
            StepsError::TooMany { ratio } => format!(
                "{span} s is {ratio} steps of time.dt = {dt} s, more than the 2^53 a run can count"
            ),
            StepsError::BelowOneStep => {
                format!("must be at least one step of time.dt = {dt} s, got {span} s")
            }
            StepsError::NotWhole { ratio } => format!(
                "must be a whole number of steps of time.dt = {dt} s, got {span} s = {ratio} steps"
            ),
        })
    })
}
