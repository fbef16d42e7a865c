//! Scene files (docs/files.md, "Scene files"): parsing, the defaults of Table 4-1,
//! validation with messages that name the offending key or particle, and what a valid scene
//! needs from the kernel (its [`Setup`] and its compile-time [`Composition`]).

mod bodies;
mod bulk;
mod error;
mod file;
mod material;
mod overlap;
mod pair;
mod placement;
mod saved;
mod settle_table;
mod slope_table;
#[cfg(test)]
mod strict_tests;
#[cfg(test)]
mod tests;
mod time;
mod wall_load;

use dem_kernel::{
    Damping, HistoryUpdate, Onset, SavedContacts, SchemeOptions, Setup, StartVelocity,
};

use crate::settle::HorizontalBodyForce;

pub use error::SceneError;
pub use file::SlidingSplit;
pub use saved::FORMAT_VERSION;
pub use settle_table::Settle;
pub use slope_table::{DeltaSOver, PatternName, SlopeTable, SpreadName, SurfaceRuleName};
pub use time::Scheme;

/// A validated scene: everything a run needs, in SI units.
#[derive(Clone, Debug)]
pub struct Scene {
    setup: Setup,
    steps: u64,
    output_steps: u64,
    scheme: Scheme,
    sliding: SlidingSplit,
    saved: Option<SavedContacts>,
    slope: Option<SlopeTable>,
    settle: Option<Settle>,
    body_force: Option<HorizontalBodyForce>,
    warnings: Vec<String>,
}

/// Which compile-time composition of the kernel a scene needs; the run dispatches on it once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Composition {
    /// Disk-disk contact detection: needed iff there is more than one particle.
    pub pairs: bool,
    /// The Coulomb tangential law: needed iff `kt > 0` and (`tan(phi) > 0` or `cohesion > 0`).
    /// Otherwise the tangential force is identically zero and the frictionless law is exact.
    pub friction: bool,
    /// With friction: the energy-consistent sliding split (`material.sliding = "dissipative"`,
    /// the default).
    pub dissipative: bool,
}

/// The file read by the fast path for its bulk ([`bulk::split`]): the entries by the bulk
/// reader, everything else by the TOML parser, with `particles = []` put first so that the
/// rest is a whole file and any `particles` or `contacts` it still holds makes the fast path
/// give up; `None` when anything is not in the fast path's form (the caller then parses the
/// text whole, which gives the same result or the TOML parser's error).
fn fast_parse(text: &str) -> Option<file::SceneFile> {
    fast_file(bulk::split(text)?)
}

/// [`fast_parse`]'s file from its split.
fn fast_file(bulk: bulk::Bulk) -> Option<file::SceneFile> {
    let mut file: file::SceneFile =
        toml::from_str(&format!("particles = []\n{}", bulk.rest)).ok()?;
    if !file.particles.is_empty() || !file.contacts.is_empty() {
        return None;
    }
    file.particles = bulk.particles;
    file.contacts = bulk.contacts;
    Some(file)
}

impl Scene {
    /// Parses and validates the bytes of a scene file: UTF-8 text (an invalid byte is a
    /// [`SceneError::Syntax`] naming its line and column), then [`Scene::from_toml_str`].
    pub fn from_toml_bytes(bytes: &[u8]) -> Result<Self, SceneError> {
        let text = std::str::from_utf8(bytes).map_err(|e| {
            let (line, column) = error::line_column(bytes, e.valid_up_to());
            let byte = bytes[e.valid_up_to()];
            SceneError::Syntax(format!(
                "not UTF-8 text: invalid byte 0x{byte:02x} at line {line}, column {column}"
            ))
        })?;
        Self::from_toml_str(text)
    }

    /// Parses and validates the text of a scene file.
    pub fn from_toml_str(text: &str) -> Result<Self, SceneError> {
        let file = match fast_parse(text) {
            Some(file) => file,
            None => toml::from_str(text).map_err(|e| {
                placement::misplaced_key(text, &e)
                    .unwrap_or_else(|| SceneError::Syntax(e.to_string().trim().into()))
            })?,
        };
        Self::from_file(file)
    }

    /// The scene `reader` reads, streamed a line at a time, when the file is in the form the
    /// fast path reads (a packing file as `dem` writes it): what [`Self::from_toml_str`] gives
    /// for its text, without holding the text. `None` when it is not in that form, not UTF-8
    /// or not readable: the caller then reads it whole with [`Self::from_toml_bytes`], which
    /// parses it as before and says what is wrong.
    pub fn from_plain_reader(reader: impl std::io::BufRead) -> Option<Result<Self, SceneError>> {
        let file = fast_file(bulk::split_reader(reader)?)?;
        Some(Self::from_file(file))
    }

    /// The validated scene of a parsed file.
    fn from_file(mut file: file::SceneFile) -> Result<Self, SceneError> {
        let is_saved = saved::is_saved_state(&file)?;
        let mut warnings = Vec::new();
        let material = material::material(&file.material, &mut warnings)?;
        let timing = time::timing(&file.time)?;
        let gravity = match &file.gravity {
            Some(g) => error::Key::top("gravity").vector(g)?,
            None => dem_kernel::Vec2::new(0.0, -9.81),
        };
        let walls = bodies::walls(&file.walls)?;
        if file.slope.is_some() {
            for (table, given) in [
                ("settle", file.settle.is_some()),
                ("body_force", file.body_force.is_some()),
            ] {
                if given {
                    return Err(error::Key::of(table, "").error(
                        "not with [slope]: a slope run has its own external forces and runs to \
                         time.t_end",
                    ));
                }
            }
        }
        // As written (`timing` holds it as whole steps).
        let t_end = file.time.t_end.unwrap_or(1.0);
        let settle = file
            .settle
            .as_ref()
            .map(|t| settle_table::settle(t, (timing.dt, t_end), &mut warnings))
            .transpose()?;
        let body_force = file
            .body_force
            .as_ref()
            .map(|t| settle_table::body_force(t, gravity))
            .transpose()?;
        let slope = file
            .slope
            .as_ref()
            .map(|t| slope_table::slope_table(t, &file.time, &walls, &mut warnings))
            .transpose()?;
        let particles = bodies::particles(&file.particles, &material, &walls)?;
        time::check_output_size(&timing, particles.len())?;
        if let Some((seed, amplitude)) = slope.as_ref().and_then(|t| t.perturbation()) {
            let mut moved = particles.pos.clone();
            crate::perturb::displace(seed, amplitude, &mut moved);
            bodies::check_placement(&moved, &particles.radius, &walls).map_err(|e| {
                error::Key::of("slope", "perturbation_amplitude").error(format!(
                    "{amplitude} m (seed {seed}) moves the particles so that {e}"
                ))
            })?;
        }
        // The entries as written are freed once converted: with the validated forms beside them
        // they made the peak memory of reading a large packing file.
        file.particles = Vec::new();
        let saved = is_saved
            .then(|| saved::saved_history(&mut file.contacts, particles.len(), walls.len()))
            .transpose()?;
        if saved.is_none() {
            let (kn, g) = (material.kn, gravity);
            warnings.extend(wall_load::unexplained_wall_overlaps(
                &particles, &walls, kn, g,
            ));
        }
        Ok(Scene {
            setup: Setup {
                particles,
                walls,
                material,
                gravity,
                dt: timing.dt,
                options: SchemeOptions {
                    start: timing.start,
                    history: timing.history,
                    onset: timing.onset,
                    damping: timing.damping,
                },
            },
            steps: timing.steps,
            output_steps: timing.output_steps,
            scheme: timing.scheme,
            sliding: file.material.sliding.unwrap_or_default(),
            saved,
            slope,
            settle,
            body_force,
            warnings,
        })
    }

    /// The kernel's starting point: particles with `v(0)`, walls, material, gravity, dt and the
    /// scheme options.
    pub fn setup(&self) -> &Setup {
        &self.setup
    }

    /// The time step dT, s.
    pub fn dt(&self) -> f64 {
        self.setup.dt
    }

    /// The number of steps of the run, `t_end / dt`.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The output interval in steps, `output_every / dt`.
    pub fn output_steps(&self) -> u64 {
        self.output_steps
    }

    /// The time-integration scheme.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// The kernel's scheme options (the scheme's, with the `[time]` keys that override them).
    pub fn options(&self) -> SchemeOptions {
        self.setup.options
    }

    /// How the first half-step velocity is set.
    pub fn start(&self) -> StartVelocity {
        self.setup.options.start
    }

    /// How the stored spring force follows a turning contact.
    pub fn tangential_history(&self) -> HistoryUpdate {
        self.setup.options.history
    }

    /// `time.onset` (after the scheme's default).
    pub fn onset(&self) -> Onset {
        self.setup.options.onset
    }

    /// `time.damping` (after the scheme's default).
    pub fn damping(&self) -> Damping {
        self.setup.options.damping
    }

    /// `material.sliding`.
    pub fn sliding(&self) -> SlidingSplit {
        self.sliding
    }

    /// The saved contact history of a packing file (`format_version` given), to be loaded
    /// with [`dem_kernel::Simulation::load_history`] so the run resumes exactly; `None` for a
    /// plain scene, whose initial contacts start from their overlaps.
    pub fn saved_history(&self) -> Option<&SavedContacts> {
        self.saved.as_ref()
    }

    /// Moves the saved contact history out, for a caller done with it once loaded
    /// ([`crate::run::run_taking_state`]); the scene holds none afterwards.
    pub fn take_saved_history(&mut self) -> Option<SavedContacts> {
        self.saved.take()
    }

    /// The kernel's starting point with the particles moved out, not copied (for
    /// [`crate::run::run_taking_state`]): the scene holds no particles until
    /// [`Self::put_particles`] gives it some.
    pub(crate) fn take_setup(&mut self) -> Setup {
        let particles = std::mem::take(&mut self.setup.particles);
        Setup {
            particles,
            ..self.setup.clone()
        }
    }

    /// Puts particles back after [`Self::take_setup`].
    pub(crate) fn put_particles(&mut self, particles: dem_kernel::Particles) {
        self.setup.particles = particles;
    }

    /// The `[slope]` table: this scene is a run of the slope study (see
    /// [`crate::slope::scene`]); `None` for a plain scene.
    pub fn slope(&self) -> Option<&SlopeTable> {
        self.slope.as_ref()
    }

    /// The `[settle]` table: the run stops once the packing is at rest; `None` without one.
    pub fn settle(&self) -> Option<&Settle> {
        self.settle.as_ref()
    }

    /// The `[body_force]` table: the horizontal body force of thesis 4.1; `None` without one.
    pub fn body_force(&self) -> Option<&HorizontalBodyForce> {
        self.body_force.as_ref()
    }

    /// Notes about keys that were accepted but have no effect, and about particles that start
    /// deeper in a wall than their load explains (see `wall_load`).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The kernel composition the scene needs (see [`Composition`]).
    pub fn composition(&self) -> Composition {
        let m = &self.setup.material;
        Composition {
            pairs: self.setup.particles.len() > 1,
            friction: m.kt > 0.0 && (m.friction_angle_deg > 0.0 || m.cohesion > 0.0),
            dissipative: self.sliding == SlidingSplit::Dissipative,
        }
    }
}
