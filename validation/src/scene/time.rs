//! `[time]`: the time step, the run length and the output interval as whole numbers of steps,
//! and the scheme options.

use super::error::{Key, SceneError};
use super::file::{DampingName, OnsetName, Scheme, Start, TangentialHistory, TimeFile};

/// Relative tolerance on "a whole number of steps".
const WHOLE_TOLERANCE: f64 = 1e-9;

/// The largest step count accepted: beyond 2^53 steps a count is no longer exact in f64.
const MAX_STEPS: f64 = 9_007_199_254_740_992.0;

/// The validated `[time]` table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Timing {
    pub dt: f64,
    pub steps: u64,
    pub output_steps: u64,
    pub scheme: Scheme,
    pub start: Start,
    pub history: TangentialHistory,
    pub onset: OnsetName,
    pub damping: DampingName,
}

/// Defaults: dt = 1e-6 s, t_end = 1 s, output_every = 0.01 s, the thesis readings.
pub(super) fn timing(file: &TimeFile) -> Result<Timing, SceneError> {
    let key = |name| Key::of("time", name);
    let dt = key("dt").positive(file.dt.unwrap_or(1e-6))?;
    let scheme = file.scheme.unwrap_or_default();
    let (start, onset, damping) = match scheme {
        Scheme::Thesis => (Start::Thesis, OnsetName::Increment, DampingName::Lagged),
        Scheme::SecondOrder => (Start::HalfStep, OnsetName::Overlap, DampingName::LStable),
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

/// `span / dt` when it is a whole number (to [`WHOLE_TOLERANCE`] relative) of at least one step.
fn whole_steps(key: Key, span: f64, dt: f64) -> Result<u64, SceneError> {
    let span = key.positive(span)?;
    let ratio = span / dt;
    let n = ratio.round();
    if n > MAX_STEPS {
        return Err(key.error(format!(
            "{span} s is {ratio} steps of time.dt = {dt} s, more than the 2^53 a run can count"
        )));
    }
    if n < 1.0 {
        return Err(key.error(format!(
            "must be at least one step of time.dt = {dt} s, got {span} s"
        )));
    }
    if (ratio - n).abs() > WHOLE_TOLERANCE * n {
        return Err(key.error(format!(
            "must be a whole number of steps of time.dt = {dt} s, got {span} s = {ratio} steps"
        )));
    }
    Ok(n as u64)
}
