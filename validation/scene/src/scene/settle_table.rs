//! `[settle]` and `[body_force]`: the settling runs of thesis 4.1 as scenes. `[settle]` stops
//! the run at the first check at which the packing is at rest ([`Criterion`]: unbalanced-force
//! ratio and largest speed below their thresholds, from `t_min` on; `time.t_end` is the latest
//! time it may take), and `dem run` then writes the state as a packing file. `[body_force]` is
//! the horizontal body force of thesis 4.1 that flattens a heap while it settles
//! ([`HorizontalBodyForce`]).

use dem_kernel::Vec2;
use serde::Deserialize;

use super::error::{Key, SceneError};
use super::time::whole_steps;
use crate::settle::{Criterion, HorizontalBodyForce};

/// `[settle]` as written.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SettleFile {
    pub check_every: Option<f64>,
    pub force_ratio: Option<f64>,
    pub max_speed: Option<f64>,
    pub t_min: Option<f64>,
}

/// `[body_force]` as written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BodyForceFile {
    pub line_slope: f64,
    pub line_intercept: f64,
    pub peak: f64,
    pub ramp: Option<f64>,
}

/// A validated `[settle]`: the criterion (its `t_max` is the run's `t_end`) and the steps
/// between two checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settle {
    /// When the packing counts as settled.
    pub criterion: Criterion,
    /// Steps between two checks, `check_every / dt`.
    pub check_steps: u64,
}

/// Validates `[settle]` with the run's `dt` and `t_end`: `check_every` a whole number of steps
/// (default 0.01 s), positive thresholds (defaults those of the packings, 1e-3 and 1e-4 m/s),
/// `0 <= t_min < t_end` (default 0).
/// A `check_every` no shorter than the time from `t_min` to `t_end` never checks: noted in
/// `warnings`.
pub(super) fn settle(
    file: &SettleFile,
    (dt, t_end): (f64, f64),
    warnings: &mut Vec<String>,
) -> Result<Settle, SceneError> {
    let key = |name| Key::of("settle", name);
    let defaults = Criterion::packing(0.0, t_end);
    let check_every = file.check_every.unwrap_or(defaults.check_every);
    let check_steps = whole_steps(key("check_every"), check_every, dt)?;
    let t_min = key("t_min").non_negative(file.t_min.unwrap_or(0.0))?;
    if t_min >= t_end {
        return Err(key("t_min").error(format!(
            "must be before time.t_end = {t_end} s, got {t_min} s"
        )));
    }
    if check_every > t_end - t_min {
        warnings.push(format!(
            "settle.check_every = {check_every} s: has no effect: longer than the {} s from \
             settle.t_min to time.t_end, so the criterion is never checked",
            t_end - t_min
        ));
    }
    Ok(Settle {
        criterion: Criterion {
            check_every,
            force_ratio: key("force_ratio")
                .positive(file.force_ratio.unwrap_or(defaults.force_ratio))?,
            max_speed: key("max_speed").positive(file.max_speed.unwrap_or(defaults.max_speed))?,
            t_min,
            t_max: t_end,
        },
        check_steps,
    })
}

/// Validates `[body_force]`: a finite line, a peak fraction of the weight `>= 0`, a ramp
/// `> 0` (default the thesis's 1 s); `g` is the scene's gravity.
pub(super) fn body_force(
    file: &BodyForceFile,
    gravity: Vec2,
) -> Result<HorizontalBodyForce, SceneError> {
    let key = |name| Key::of("body_force", name);
    Ok(HorizontalBodyForce {
        slope: key("line_slope").finite(file.line_slope)?,
        intercept: key("line_intercept").finite(file.line_intercept)?,
        peak: key("peak").non_negative(file.peak)?,
        g: gravity.norm(),
        ramp: key("ramp").positive(file.ramp.unwrap_or(1.0))?,
    })
}
