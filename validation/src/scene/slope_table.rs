//! `[slope]`: a run of the slope study of thesis 5.2 as a scene. A packing file (a saved state,
//! `format_version`) with this table runs the study's loop on it: the drag of thesis 5.2.1 on
//! the surface set the rule picks (ramped over its first second), the reinforcement springs of
//! the pattern, and the Delta-S measure, with `[time]` and `material.sliding` giving the
//! study's dt, run length, scheme and sliding split. `dem slopes --scene ID --out FILE` writes
//! the scene of one study run; `dem run FILE` reproduces it.

use serde::{Deserialize, Serialize};

use super::error::{Key, SceneError};
use super::file::TimeFile;

/// `[slope]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SlopeFile {
    pub id: Option<String>,
    pub surface_rule: SurfaceRuleName,
    pub pattern: PatternName,
    pub kr_over_kn: f64,
    pub breakable: bool,
    pub resists_compression: bool,
    pub drag_h: f64,
    pub perturbation_seed: Option<u64>,
    pub perturbation_amplitude: Option<f64>,
}

/// `slope.surface_rule`: how the surface particles that feel the drag are chosen (thesis 5.2.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
pub enum SurfaceRuleName {
    /// The linear rule at t = 0, kept fixed.
    #[serde(rename = "linear-fixed")]
    LinearFixed,
    /// The linear rule at every step.
    #[serde(rename = "linear-step")]
    LinearEveryStep,
    /// The upper envelope of the disks, re-evaluated during the run.
    #[serde(rename = "envelope")]
    Envelope,
}

/// `slope.pattern`: the reinforcing pattern (thesis 5.2.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
pub enum PatternName {
    /// No springs.
    #[serde(rename = "none")]
    None,
    /// Neighbouring surface particles tied together.
    #[serde(rename = "net")]
    Net,
    /// 25 % of the surface particles tied to shallow anchors.
    #[serde(rename = "25s")]
    Shallow25,
    /// The same 25 % tied to deep anchors.
    #[serde(rename = "25d")]
    Deep25,
    /// 50 % of the surface particles tied to shallow anchors.
    #[serde(rename = "50s")]
    Shallow50,
}

/// A validated `[slope]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct SlopeTable {
    /// The study's run id, if the scene was exported from the study (informational).
    pub id: Option<String>,
    /// The surface rule.
    pub surface_rule: SurfaceRuleName,
    /// The reinforcing pattern.
    pub pattern: PatternName,
    /// Spring stiffness K_r as a multiple of `material.kn`.
    pub kr_over_kn: f64,
    /// Whether a spring breaks when its ends separate faster than the breaking speed.
    pub breakable: bool,
    /// Whether the springs also push (resist compression), not only pull.
    pub resists_compression: bool,
    /// Drag coefficient H, N/m: the drag on a surface particle of radius r is H r.
    pub drag_h: f64,
    /// `(seed, amplitude)` of a perturbation of the initial centres, if any.
    pub perturbation: Option<(u64, f64)>,
}

/// Validates `[slope]`: only in a saved state (the study continues a settled packing), with
/// the plain scheme of `[time]` (no per-ingredient overrides), finite non-negative numbers and
/// both perturbation keys or neither.
pub(super) fn slope_table(
    file: &SlopeFile,
    is_saved: bool,
    time: &TimeFile,
) -> Result<SlopeTable, SceneError> {
    if !is_saved {
        return Err(Key::of("slope", "").error(
            "a slope run continues a settled packing: [slope] needs a packing file \
             (format_version, particles with their half-step velocities, [[contacts]])",
        ));
    }
    let overrides = [
        ("start", time.start.is_some()),
        ("tangential_history", time.tangential_history.is_some()),
        ("onset", time.onset.is_some()),
        ("damping", time.damping.is_some()),
    ];
    if let Some((name, _)) = overrides.iter().find(|(_, given)| *given) {
        return Err(Key::of("time", name).error(
            "a slope run uses the plain `scheme` (\"thesis\" or \"second_order\") without \
             per-ingredient overrides",
        ));
    }
    let perturbation = match (file.perturbation_seed, file.perturbation_amplitude) {
        (None, None) => None,
        (Some(seed), Some(a)) => Some((
            seed,
            Key::of("slope", "perturbation_amplitude").non_negative(a)?,
        )),
        (Some(_), None) => {
            return Err(Key::of("slope", "perturbation_amplitude")
                .error("required with slope.perturbation_seed"))
        }
        (None, Some(_)) => {
            return Err(Key::of("slope", "perturbation_seed")
                .error("required with slope.perturbation_amplitude"))
        }
    };
    Ok(SlopeTable {
        id: file.id.clone(),
        surface_rule: file.surface_rule,
        pattern: file.pattern,
        kr_over_kn: Key::of("slope", "kr_over_kn").non_negative(file.kr_over_kn)?,
        breakable: file.breakable,
        resists_compression: file.resists_compression,
        drag_h: Key::of("slope", "drag_h").non_negative(file.drag_h)?,
        perturbation,
    })
}
