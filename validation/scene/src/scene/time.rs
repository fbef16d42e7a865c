//! `[time]` as written ([`TimeFile`], the scheme by its name, [`Scheme`]) and validated: the
//! time step, the run length and the output interval as whole numbers of steps, and the scheme
//! options.

use dem_kernel::{Damping, HistoryUpdate, Named, Onset, SchemeOptions, StartVelocity, StepsError};
use serde::{Deserialize, Deserializer, Serialize};

use super::error::{Key, SceneError};

/// `[time]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TimeFile {
    pub dt: Option<f64>,
    pub t_end: Option<f64>,
    pub output_every: Option<f64>,
    pub scheme: Option<Scheme>,
    #[serde(default, deserialize_with = "named")]
    pub start: Option<StartVelocity>,
    #[serde(default, deserialize_with = "named")]
    pub tangential_history: Option<HistoryUpdate>,
    #[serde(default, deserialize_with = "named")]
    pub onset: Option<Onset>,
    #[serde(default, deserialize_with = "named")]
    pub damping: Option<Damping>,
}

/// A kernel scheme option read by its name ([`Named`]); any other text is serde's "unknown
/// variant" error, which lists the names.
fn named<'de, D: Deserializer<'de>, T: Named>(d: D) -> Result<Option<T>, D::Error> {
    let Some(text) = Option::<String>::deserialize(d)? else {
        return Ok(None);
    };
    T::from_name(&text)
        .map(Some)
        .ok_or_else(|| serde::de::Error::unknown_variant(&text, T::NAMES))
}

/// The time-integration scheme: `time.scheme` of a scene file and `summary.json`
/// (`"thesis"`, `"second_order"`), and the `scheme` of a study run (`slope::spec`, stored by its variant's name).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// The central-difference cycle of thesis section 3.7 as the thesis reads it
    /// ([`SchemeOptions::thesis`]: `start = "thesis"`, `onset = "increment"`,
    /// `damping = "lagged"`; the lagged dashpots bound dt near 1e-5 s at beta = 0.15 s).
    #[default]
    Thesis,
    /// The same cycle with every first-order ingredient removed
    /// ([`SchemeOptions::second_order`]: `start = "half_step"`, `onset = "overlap"`,
    /// `damping = "l_stable"`), stable at larger dt.
    SecondOrder,
}

impl Scheme {
    /// The kernel options the scheme stands for (a scene's `[time]` keys may override each).
    pub fn options(self) -> SchemeOptions {
        match self {
            Scheme::Thesis => SchemeOptions::thesis(),
            Scheme::SecondOrder => SchemeOptions::second_order(),
        }
    }
}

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
    let SchemeOptions {
        start,
        onset,
        damping,
        ..
    } = scheme.options();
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

/// The most rows `trajectory.csv` may get (one per particle and output time): about 100 GB at
/// the ~100 bytes a row takes. `t_end = 1e10` with `output_every = dt` asked for 1e15 rows and
/// wrote 90 MB/s until the disk was full.
pub const MAX_TRAJECTORY_ROWS: f64 = 1e9;

/// Bad input when the run's output times times its `particles` exceed [`MAX_TRAJECTORY_ROWS`].
pub(super) fn check_output_size(timing: &Timing, particles: usize) -> Result<(), SceneError> {
    let frames = (timing.steps / timing.output_steps.max(1)) as f64 + 1.0;
    let rows = frames * particles as f64;
    if rows > MAX_TRAJECTORY_ROWS {
        return Err(Key::of("time", "output_every").error(format!(
            "{frames:.3e} output times x {particles} particles = {rows:.3e} rows of \
             trajectory.csv (about {:.0e} bytes), beyond the {MAX_TRAJECTORY_ROWS:e} rows dem \
             writes: raise time.output_every or shorten time.t_end",
            rows * 100.0
        )));
    }
    Ok(())
}
