//! The scene file as written: serde structures mirroring the TOML tables of docs/files.md
//! ("Scene files"). Every table rejects unknown keys; optional keys are `Option`s so the
//! validator can tell "given" from "defaulted" (and warn about keys that have no effect).

use serde::{Deserialize, Deserializer, Serialize};

use super::pair::Pair;
use super::time::TimeFile;

/// The whole file. Only `particles` is required.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SceneFile {
    pub format_version: Option<i64>,
    pub particle_count: Option<i64>,
    pub contact_count: Option<i64>,
    pub tables: Option<Vec<String>>,
    pub gravity: Option<Pair>,
    #[serde(default)]
    pub material: MaterialFile,
    #[serde(default)]
    pub time: TimeFile,
    #[serde(default)]
    pub walls: Vec<WallFile>,
    pub particles: Vec<ParticleFile>,
    #[serde(default)]
    pub contacts: Vec<ContactFile>,
    pub slope: Option<super::slope_table::SlopeTable>,
    pub settle: Option<super::settle_table::SettleFile>,
    pub body_force: Option<super::settle_table::BodyForceFile>,
}

/// `[material]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialFile {
    pub density: Option<f64>,
    pub kn: Option<f64>,
    pub kt: Option<f64>,
    pub friction_angle_deg: Option<f64>,
    pub cohesion: Option<f64>,
    pub beta: Option<f64>,
    pub damping_ratio: Option<f64>,
    pub damping_ratio_radius: Option<f64>,
    pub alpha: Option<f64>,
    pub mass_model: Option<MassModelName>,
    pub thickness: Option<f64>,
    pub sliding: Option<SlidingSplit>,
    pub normal_law: Option<NormalLawName>,
}

/// One `[[walls]]` entry.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct WallFile {
    pub point: Pair,
    pub normal: Pair,
}

/// One `[[particles]]` entry.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ParticleFile {
    pub x: f64,
    pub y: f64,
    pub r: f64,
    #[serde(default)]
    pub vx: f64,
    #[serde(default)]
    pub vy: f64,
    #[serde(default)]
    pub omega: f64,
    #[serde(default)]
    pub theta: f64,
}

/// One `[[contacts]]` entry of a packing file (saved contact history): `i` and `j` for a disk
/// pair, `i` and `wall` for a disk-wall contact. 64 bytes (a 10^6-disk packing file holds
/// about 2.4 million of them while it is read; 96 with `Option`s and the flagged pair).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ContactFile {
    pub i: usize,
    #[serde(default)]
    pub j: OptionalIndex,
    #[serde(default)]
    pub wall: OptionalIndex,
    pub f_n: f64,
    pub f_t: f64,
    pub n: Pair,
}

/// An `Option<usize>` in the 8 bytes of a `usize`: `usize::MAX` is "not given", a value no
/// file can hold (TOML's integers are i64, and a value that does not fit usize is a parse
/// error). Reads and shows (`Debug`) as the `Option` it stands for.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) struct OptionalIndex(usize);

impl OptionalIndex {
    /// Not given.
    pub const NONE: Self = OptionalIndex(usize::MAX);

    /// The index, if given.
    pub fn get(self) -> Option<usize> {
        (self != Self::NONE).then_some(self.0)
    }
}

impl From<Option<usize>> for OptionalIndex {
    /// `None` for `Some(usize::MAX)` too, which no file holds (type doc).
    fn from(index: Option<usize>) -> Self {
        index.map_or(Self::NONE, OptionalIndex)
    }
}

impl Default for OptionalIndex {
    fn default() -> Self {
        Self::NONE
    }
}

impl std::fmt::Debug for OptionalIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.get().fmt(f)
    }
}

impl<'de> Deserialize<'de> for OptionalIndex {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        Option::<usize>::deserialize(deserializer).map(OptionalIndex::from)
    }
}

/// `material.mass_model`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum MassModelName {
    /// m = 4/3 pi r^3 rho.
    #[default]
    Sphere,
    /// m = pi r^2 rho t.
    Disk,
}

/// `material.normal_law`: whether the normal dashpot may pull while the disks overlap
/// ([`dem_kernel::NormalLaw`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum NormalLawName {
    /// The total normal force never pulls (thesis 3.5).
    #[default]
    NoTension,
    /// The dashpot may pull while the disks overlap (the thesis's analytic model of 5.1).
    DashpotPulls,
}

/// `material.sliding`: how a sliding contact's capped tangential force is split between its
/// spring and its dashpot (kernel [`dem_kernel::Coulomb`] and [`dem_kernel::DissipativeCoulomb`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SlidingSplit {
    /// The spring carries the limit, the dashpot is off (the Cundall-Strack convention; a
    /// dominant dashpot then loads the spring up or reverses it, creating stored energy).
    Spring,
    /// The spring only unloads to the limit, the dashpot carries the rest (cannot gain energy).
    /// The default: thesis 3.5 is silent on the split.
    #[default]
    Dissipative,
}

impl SlidingSplit {
    /// [`SlidingSplit::Spring`], as a function (the serde default of older result files).
    pub fn spring() -> Self {
        SlidingSplit::Spring
    }
}
