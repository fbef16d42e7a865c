//! A run of the study as a scene file, and back: [`scene_text`] writes the packing of a
//! [`RunSpec`] with the `[slope]` table, `[time]` and `material.sliding` that say the rest of
//! the spec; [`spec_of`] reads a scene with a `[slope]` table back into the spec and the
//! initial state that [`super::run`] runs. The round trip is exact (every figure of the run
//! is bitwise the study's: `tests/slope_scenes.rs`). A plain scene (no `format_version`) with
//! a `[slope]` table runs the same loop from its t = 0 ([`Start::Fresh`]).

use std::fmt::Write;

use dem_kernel::NormalLaw;

use super::pattern::Pattern;
use super::run::Start;
use super::spec::{Perturbation, Readings, RunSpec};
use super::surface::SurfaceRule;
use crate::packing::file::{saved_state, to_toml_with, SceneExtras};
use crate::packing::PackingState;
use crate::scene::{
    self, DeltaSOver, PatternName, Scene, SlidingSplit, SpreadName, SurfaceRuleName,
};

/// Output interval of an exported study run, s.
pub const OUTPUT_EVERY: f64 = 0.05;

/// The scene file of `spec` on its packing `packing`: a packing file (format_version 2) whose
/// `[time]` is the spec's dt, run length and scheme, with its sliding split and a `[slope]`
/// table for the rest. The packing's half-step velocities are written as they are: the study
/// starts from them at the spec's dt.
pub fn scene_text(spec: &RunSpec, packing: &PackingState) -> String {
    let mut state = packing.clone();
    state.dt = spec.dt;
    // The pulling dashpot is the material's law: the scene's [material] says it.
    state.material = spec.readings.material(state.material);
    let mut tail = format!(
        "\n[slope]\nid = \"{}\"\nsurface_rule = \"{}\"\npattern = \"{}\"\nkr_over_kn = {:?}\n\
         breakable = {}\nresists_compression = {}\ndrag_h = {:?}\n",
        spec.id,
        spec.rule.name(),
        spec.pattern.name(),
        spec.kr_over_kn,
        spec.breakable,
        spec.resists_compression,
        spec.h
    );
    let r = &spec.readings;
    if r.all_particles {
        let _ = writeln!(tail, "delta_s_over = \"all\"");
    }
    if r.spread_starts {
        let _ = writeln!(tail, "spring_spread = \"starts\"");
    }
    for (key, value) in [
        ("break_speed", r.break_speed),
        ("deep_anchor_depth", r.deep_depth),
        ("net_gap", r.net_gap),
        ("drag_ramp", r.drag_ramp),
    ] {
        if let Some(v) = value {
            let _ = writeln!(tail, "{key} = {v:?}");
        }
    }
    if let Some(p) = spec.perturbation {
        let _ = writeln!(
            tail,
            "perturbation_seed = {}\nperturbation_amplitude = {:?}",
            p.seed, p.amplitude
        );
    }
    let extras = SceneExtras {
        t_end: spec.t_end,
        output_every: dem_kernel::interval_steps(OUTPUT_EVERY, spec.dt) as f64 * spec.dt,
        scheme: Some(match spec.scheme {
            scene::Scheme::Thesis => "thesis",
            scene::Scheme::SecondOrder => "second_order",
        }),
        options: None,
        sliding: Some(match spec.sliding {
            SlidingSplit::Spring => "spring",
            SlidingSplit::Dissipative => "dissipative",
        }),
        tail: &tail,
    };
    let comment = format!(
        "Slope study run {} (set {}) on {}: written by `dem slopes --scene {}`; `dem run` of \
         this file reproduces the run (README, \"Scene files\", [slope]).",
        spec.id, spec.set, spec.packing, spec.id
    );
    to_toml_with(&state, &comment, &extras)
}

/// The spec and the initial state of a scene with a `[slope]` table (`None` without one): a
/// packing file's saved state, resumed, or a plain scene's particles at t = 0 with no
/// history, started fresh. The spec's `set` is `"scene"` and its `packing` the table's id
/// (both only name the run).
pub fn spec_of(scene: &Scene) -> Option<(RunSpec, PackingState, Start)> {
    let table = scene.slope()?;
    let id = table.id.clone().unwrap_or_else(|| "scene".into());
    let spec = RunSpec {
        packing: id.clone(),
        id,
        set: "scene".into(),
        rule: match table.surface_rule {
            SurfaceRuleName::LinearFixed => SurfaceRule::LinearFixed,
            SurfaceRuleName::LinearEveryStep => SurfaceRule::LinearEveryStep,
            SurfaceRuleName::Envelope => SurfaceRule::Envelope,
        },
        pattern: match table.pattern {
            PatternName::None => Pattern::None,
            PatternName::Net => Pattern::Net,
            PatternName::Shallow25 => Pattern::Shallow25,
            PatternName::Deep25 => Pattern::Deep25,
            PatternName::Shallow50 => Pattern::Shallow50,
        },
        kr_over_kn: table.kr_over_kn,
        breakable: table.breakable,
        resists_compression: table.resists_compression,
        h: table.drag_h,
        t_end: scene.steps() as f64 * scene.dt(),
        dt: scene.dt(),
        scheme: scene.scheme(),
        perturbation: table
            .perturbation()
            .map(|(seed, amplitude)| Perturbation { seed, amplitude }),
        sliding: scene.sliding(),
        readings: Readings {
            all_particles: table.delta_s_over == Some(DeltaSOver::All),
            deep_depth: table.deep_anchor_depth,
            net_gap: table.net_gap,
            break_speed: table.break_speed,
            drag_ramp: table.drag_ramp,
            dashpot_pulls: scene.setup().material.normal_law == NormalLaw::DashpotPulls,
            spread_starts: table.spring_spread == Some(SpreadName::Starts),
        },
        specimen: None,
    };
    let start = match saved_state(scene) {
        Some(state) => (state, Start::Resume),
        None => {
            let setup = scene.setup();
            let state = PackingState {
                particles: setup.particles.clone(),
                walls: setup.walls.clone(),
                material: setup.material,
                gravity: setup.gravity,
                dt: setup.dt,
                contacts: Default::default(),
            };
            (state, Start::Fresh)
        }
    };
    Some((spec, start.0, start.1))
}
