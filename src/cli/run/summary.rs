//! `summary.json` (docs/files.md, "Run outputs"). Everything but the two measurements at the end,
//! `wall_clock_s` and `peak_rss_bytes`, is the same from run to run and for any `--threads`.

use dem_kernel::{Failure, MassModel, Named};
use dem_scene::limits::advice;
use dem_scene::limits::Prediction;
use dem_scene::run::{output_time, Outcome};
use dem_scene::scene::{Scene, Scheme, SlidingSplit};
use serde::Serialize;

/// What contacts present at t = 0 start with (docs/files.md, "Scene files").
const INITIAL_CONTACTS_NOTE: &str =
    "contacts present at t = 0 start at F_n = k_n * overlap (compression) and F_t = 0";

/// The summary of one run.
#[derive(Serialize)]
pub struct Summary {
    scheme: Scheme,
    start: &'static str,
    tangential_history: &'static str,
    onset: &'static str,
    damping: &'static str,
    sliding: SlidingSplit,
    dt: f64,
    steps: u64,
    t_end: f64,
    output_every: f64,
    mass_model: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    thickness: Option<f64>,
    particles: usize,
    walls: usize,
    pair_detection: &'static str,
    tangential_law: &'static str,
    stable: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    failure: Option<FailureSummary>,
    initial_contacts: usize,
    initial_contacts_note: &'static str,
    steps_taken: u64,
    output_times: u64,
    warnings: Vec<String>,
    /// A `[slope]` scene's time-averaged Delta-S, m (`slopes.csv` column of the same name).
    #[serde(skip_serializing_if = "Option::is_none")]
    ds_time_avg_m: Option<f64>,
    /// A `[slope]` scene's Delta-S at `t_end`, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    ds_end_m: Option<f64>,
    /// A `[settle]` scene's verdict.
    #[serde(skip_serializing_if = "Option::is_none")]
    settle: Option<SettleSummary>,
    /// From the start of `dem run` to this summary: reading the scene, its prediction, the
    /// run and the outputs, s.
    wall_clock_s: f64,
    /// The process's peak resident set so far (reading the scene file included), bytes;
    /// `null` where the system does not say (Linux's `VmHWM`).
    peak_rss_bytes: Option<u64>,
}

/// How a `[settle]` scene ended: whether and when it came to rest (`packing.toml` then holds
/// that state) and the residuals of its last check.
#[derive(Serialize)]
struct SettleSummary {
    settled: bool,
    settled_t: Option<f64>,
    checks: usize,
    last_force_ratio: Option<f64>,
    last_max_speed_m_s: Option<f64>,
}

/// Where and why a run stopped, with a time step to retry with (`null` when the cause is not
/// the time step, and `cause` says what it is: `dem_scene::limits::advice`).
#[derive(Serialize)]
struct FailureSummary {
    reason: &'static str,
    particle: usize,
    t: f64,
    quantity: &'static str,
    suggested_dt: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    cause: Option<String>,
}

impl Summary {
    /// The summary of `scene` run to `outcome` in `wall_clock_s`, with `prediction` its
    /// [`dem_scene::limits::predict_scene`] at t = 0. Of the scene's particles
    /// it reads only their count (a run that took them leaves the end state).
    pub fn new(
        scene: &Scene,
        prediction: &Prediction,
        outcome: &Outcome,
        wall_clock_s: f64,
    ) -> Self {
        let setup = scene.setup();
        let model = setup.material.mass_model;
        let composition = scene.composition();
        Summary {
            scheme: scene.scheme(),
            start: scene.start().name(),
            tangential_history: scene.tangential_history().name(),
            onset: scene.onset().name(),
            damping: scene.damping().name(),
            sliding: scene.sliding(),
            dt: scene.dt(),
            steps: scene.steps(),
            t_end: output_time(scene.steps(), scene.dt()),
            output_every: output_time(scene.output_steps(), scene.dt()),
            mass_model: model.name(),
            thickness: match model {
                MassModel::Disk { thickness } => Some(thickness),
                MassModel::Sphere => None,
            },
            particles: setup.particles.len(),
            walls: setup.walls.len(),
            pair_detection: outcome.detection.name(),
            tangential_law: match (composition.friction, composition.dissipative) {
                (false, _) => "frictionless",
                (true, false) => "coulomb",
                (true, true) => "dissipative_coulomb",
            },
            stable: outcome.stable(),
            failure: outcome.failure.as_ref().map(|f: &Failure| {
                let advice = advice(scene, prediction, f);
                FailureSummary {
                    reason: f.reason,
                    particle: f.particle,
                    t: f.t,
                    quantity: f.quantity,
                    suggested_dt: advice.suggested_dt,
                    cause: advice.cause,
                }
            }),
            initial_contacts: outcome.initial_contacts,
            initial_contacts_note: INITIAL_CONTACTS_NOTE,
            steps_taken: outcome.steps_taken,
            output_times: outcome.frames,
            warnings: warnings(scene, prediction, outcome.stable()),
            ds_time_avg_m: outcome.slope.as_ref().map(|r| r.ds_time_avg),
            ds_end_m: outcome.slope.as_ref().map(|r| r.ds_end),
            settle: outcome.settling.as_ref().map(|s| {
                let last = s.history.last();
                SettleSummary {
                    settled: s.settled.is_some(),
                    settled_t: s.settled.as_ref().map(|(k, _)| output_time(*k, scene.dt())),
                    // From t_min on (docs/files.md): the residuals before it are kept
                    // for the record, not judged.
                    checks: scene.settle().map_or(0, |settle| {
                        let dt = scene.dt();
                        s.history
                            .iter()
                            .filter(|r| settle.criterion.due(r.t, dt))
                            .count()
                    }),
                    last_force_ratio: last.map(|r| r.force_ratio),
                    last_max_speed_m_s: last.map(|r| r.max_speed),
                }
            }),
            wall_clock_s,
            peak_rss_bytes: dem_bench::memory::peak_rss(),
        }
    }

    /// The summary as pretty-printed JSON with a final newline.
    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).expect("a summary always serialises");
        text.push('\n');
        text
    }
}

/// The scene's own warnings and those of its time step for its scheme (what `dem check`
/// prints, from `prediction`): every warning of a run, in `summary.json`; a run that
/// `finished` is not said to be expected to blow up ([`Prediction::warnings_of_finished_run`]).
pub fn warnings(scene: &Scene, prediction: &Prediction, finished: bool) -> Vec<String> {
    let mut all = scene.warnings().to_vec();
    all.extend(if finished {
        prediction.warnings_of_finished_run(scene.dt())
    } else {
        prediction.warnings(scene.dt())
    });
    all
}
