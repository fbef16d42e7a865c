//! `[slope]`: a run of the slope study of thesis 5.2 as a scene. A scene with this table runs
//! the study's loop, from a packing file's saved state (`format_version`, resumed) or from a
//! plain scene's t = 0 (started fresh): the drag of thesis 5.2.1 on
//! the surface set the rule picks (ramped over its first second), the reinforcement springs of
//! the pattern, and the Delta-S measure, with `[time]` and `material.sliding` giving the
//! study's dt, run length, scheme and sliding split. `dem slopes --scene ID --out FILE` writes
//! the scene of one study run; `dem run FILE` reproduces it.

use dem_kernel::{Vec2, Wall};
use serde::Deserialize;

use super::error::{Key, SceneError};
use super::time::TimeFile;

/// `slope.surface_rule`: how the surface particles that feel the drag are chosen (thesis 5.2.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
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

/// `slope.pattern`: the reinforcing pattern (thesis 4.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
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

/// `slope.delta_s_over`: the particles whose path Delta-S averages.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum DeltaSOver {
    /// The surface set of each step (thesis 5.2.1's definition).
    #[serde(rename = "surface")]
    Surface,
    /// Every particle (5.2.2's text on Figs. 5-27 and 5-30, lines 879 and 894).
    #[serde(rename = "all")]
    All,
}

/// `slope.spring_spread`: which surface particle of each equal block an anchored pattern ties.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum SpreadName {
    /// The middle one (the study's reading).
    #[serde(rename = "middles")]
    Middles,
    /// The first one, from the crest at x = 0.
    #[serde(rename = "starts")]
    Starts,
}

/// `[slope]`, as written and, once [`slope_table`] has accepted it, validated.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlopeTable {
    /// The study's run id, if the scene was exported from the study (informational).
    pub id: Option<String>,
    /// The surface rule.
    pub surface_rule: SurfaceRuleName,
    /// The reinforcing pattern.
    pub pattern: PatternName,
    /// Spring stiffness K_r as a multiple of `material.kn`.
    pub kr_over_kn: f64,
    /// Whether a spring breaks when either end moves faster than the breaking speed.
    pub breakable: bool,
    /// The breaking speed, m/s (`None`: thesis 4.3's 2 cm/s).
    pub break_speed: Option<f64>,
    /// Duration of the drag's linear ramp, s (`None`: thesis 4.4's 1 s).
    pub drag_ramp: Option<f64>,
    /// Over which particles Delta-S averages (`None`: the surface set).
    pub delta_s_over: Option<DeltaSOver>,
    /// Depth of a deep anchor below its surface particle's centre, m (`None`: 6 cm).
    pub deep_anchor_depth: Option<f64>,
    /// Largest gap between the surfaces of two surface particles the net ties, m (`None`:
    /// 2.5 mm).
    pub net_gap: Option<f64>,
    /// Which surface particles the anchored patterns tie (`None`: the middle of each block).
    pub spring_spread: Option<SpreadName>,
    /// Whether the springs also push (resist compression), not only pull.
    pub resists_compression: bool,
    /// Drag coefficient H, N/m: the drag on a surface particle of radius r is H r.
    pub drag_h: f64,
    /// Seed of a perturbation of the initial centres (with `perturbation_amplitude`).
    pub perturbation_seed: Option<u64>,
    /// Largest displacement per coordinate of that perturbation, m.
    pub perturbation_amplitude: Option<f64>,
}

impl SlopeTable {
    /// `(seed, amplitude)` of the perturbation, if the table asks for one.
    pub fn perturbation(&self) -> Option<(u64, f64)> {
        self.perturbation_seed.zip(self.perturbation_amplitude)
    }
}

/// Validates `[slope]`: the box the surface rules read (a wall `x = 0` with normal `[1, 0]`
/// and a wall `x = W > 0` with normal `[-1, 0]`), the plain scheme of `[time]` (no
/// per-ingredient overrides), finite non-negative numbers and both perturbation keys or
/// neither. Optional keys the table's other choices make idle (`break_speed` of springs that
/// do not break, `deep_anchor_depth` without deep anchors, `net_gap` without a net) are noted
/// in `warnings`.
pub(super) fn slope_table(
    file: &SlopeTable,
    time: &TimeFile,
    walls: &[Wall],
    warnings: &mut Vec<String>,
) -> Result<SlopeTable, SceneError> {
    let left = walls
        .iter()
        .any(|w| w.normal == Vec2::new(1.0, 0.0) && w.point.x == 0.0);
    // The box width is read from the first wall facing -x (`surface::box_width`).
    let right = walls
        .iter()
        .find(|w| w.normal.x < -0.5)
        .is_some_and(|w| w.normal == Vec2::new(-1.0, 0.0) && w.point.x > 0.0);
    if !(left && right) {
        return Err(Key::of("slope", "").error(
            "the surface rules read the box [0, W] (thesis 4.1): [slope] needs a wall at \
             x = 0 with normal [1, 0] and one at x = W > 0 with normal [-1, 0]",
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
    match (file.perturbation_seed, file.perturbation_amplitude) {
        (Some(_), None) => {
            return Err(Key::of("slope", "perturbation_amplitude")
                .error("required with slope.perturbation_seed"))
        }
        (None, Some(_)) => {
            return Err(Key::of("slope", "perturbation_seed")
                .error("required with slope.perturbation_amplitude"))
        }
        (_, Some(a)) => {
            Key::of("slope", "perturbation_amplitude").non_negative(a)?;
        }
        (None, None) => {}
    }
    Key::of("slope", "kr_over_kn").non_negative(file.kr_over_kn)?;
    for (name, v) in [
        ("break_speed", file.break_speed),
        ("deep_anchor_depth", file.deep_anchor_depth),
        ("net_gap", file.net_gap),
    ] {
        if let Some(v) = v {
            Key::of("slope", name).positive(v)?;
        }
    }
    let springs = file.pattern != PatternName::None;
    for (name, given, idle, because) in [
        (
            "break_speed",
            file.break_speed.is_some(),
            !(springs && file.breakable),
            "the springs do not break (slope.breakable = false or pattern = \"none\")",
        ),
        (
            "deep_anchor_depth",
            file.deep_anchor_depth.is_some(),
            file.pattern != PatternName::Deep25,
            "only pattern = \"25d\" has deep anchors",
        ),
        (
            "net_gap",
            file.net_gap.is_some(),
            file.pattern != PatternName::Net,
            "only pattern = \"net\" ties surface particles together",
        ),
        (
            "spring_spread",
            file.spring_spread.is_some(),
            matches!(file.pattern, PatternName::None | PatternName::Net),
            "only the anchored patterns (\"25s\", \"25d\", \"50s\") choose surface particles",
        ),
    ] {
        if given && idle {
            warnings.push(format!("slope.{name}: has no effect: {because}"));
        }
    }
    Key::of("slope", "drag_h").non_negative(file.drag_h)?;
    if let Some(v) = file.drag_ramp {
        Key::of("slope", "drag_ramp").non_negative(v)?;
    }
    Ok(file.clone())
}
