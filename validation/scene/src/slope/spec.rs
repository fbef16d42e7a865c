//! What one run of the study is ([`RunSpec`]) and what it gives ([`RunResult`]).

use serde::{Deserialize, Serialize};

use super::pattern::{Pattern, Reach, Spread};
use super::surface::SurfaceRule;
use crate::packing::{file, PackingState};
use crate::scene::{Scheme, SlidingSplit};
use dem_kernel::{Material, NormalLaw};

/// A perturbed copy of a run: every centre coordinate moved by `amplitude * u`, u uniform in
/// [-1, 1) from a seeded generator (for the ensemble statistics of the regression tests).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Perturbation {
    /// Seed of the generator.
    pub seed: u64,
    /// Largest displacement per coordinate, m.
    pub amplitude: f64,
}

impl Perturbation {
    /// Moves the centres `pos` as the run's initial state does ([`crate::perturb`]).
    pub fn displace(&self, pos: &mut [dem_kernel::Vec2]) {
        crate::perturb::displace(self.seed, self.amplitude, pos);
    }
}

/// The version of what a [`RunResult`] holds, part of [`RunSpec::key`]: results of an older
/// format are run again rather than read with missing figures (2: `EnergyBook::carried`).
const RESULT_FORMAT: &[u8] = b"result format 2\n";

/// One run of the parametric study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Unique identifier, also the file stem of its result and checkpoint.
    pub id: String,
    /// Which set of the study it belongs to (table grouping).
    pub set: String,
    /// Packing name (file stem of the packing file).
    pub packing: String,
    /// Surface rule.
    pub rule: SurfaceRule,
    /// Reinforcing pattern.
    pub pattern: Pattern,
    /// Spring stiffness as a multiple of K_n.
    pub kr_over_kn: f64,
    /// Whether springs break at 2 cm/s.
    pub breakable: bool,
    /// Whether springs also resist compression.
    pub resists_compression: bool,
    /// Drag coefficient H, N/m.
    pub h: f64,
    /// Run length, s.
    pub t_end: f64,
    /// Time step, s.
    pub dt: f64,
    /// Scheme (stored by its variant's name, `"SecondOrder"`).
    #[serde(with = "scheme_by_variant")]
    pub scheme: Scheme,
    /// Optional perturbation of the initial positions.
    pub perturbation: Option<Perturbation>,
    /// How sliding contacts split their force (default: dissipative). Result files written
    /// before the key existed ran the spring split, which is what its absence reads as.
    #[serde(default = "SlidingSplit::spring")]
    pub sliding: SlidingSplit,
    /// Alternative readings of choices the thesis leaves open (the ablations); the study's
    /// own reading is the default and is left out of the spec's text, so its keys stand.
    #[serde(default, skip_serializing_if = "Readings::is_study")]
    pub readings: Readings,
    /// Seed of the specimen set the packing comes from (`None`: the study's own specimens,
    /// `packings/`; `Some(s)`: the packing of the same name generated and settled from base
    /// seed `s`, [`RunSpec::packing_key`]). Left out of the spec's text when `None`, so the
    /// study's keys stand.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specimen: Option<u64>,
}

/// Alternative readings of the study's silent choices, for the ablations
/// ([`dem_study::slope::ablation`]). The default is the study's reading.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Readings {
    /// Delta-S over every particle rather than the step's surface set (5.2.2's text on
    /// Figs. 5-27 and 5-30, lines 879 and 894, says "all particles"; their captions do not).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub all_particles: bool,
    /// Depth of a deep anchor below its surface particle's centre, m (`None`:
    /// [`super::pattern::DEEP_DEPTH`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deep_depth: Option<f64>,
    /// Largest gap between the surfaces of two surface particles that the net ties, m
    /// (`None`: [`super::pattern::NET_GAP`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub net_gap: Option<f64>,
    /// Speed of either end above which a breakable spring breaks, m/s (`None`:
    /// [`super::springs::BREAK_SPEED`], thesis 4.3's 2 cm/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub break_speed: Option<f64>,
    /// Duration of the drag's linear ramp, s (`None`: [`super::drag::RAMP`], thesis 4.4's
    /// 1 s; 0: the full drag from the first step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag_ramp: Option<f64>,
    /// The normal dashpot may pull while the disks overlap ([`dem_kernel::NormalLaw::
    /// DashpotPulls`], the model `reports/errata.md` infers behind 5.1's numbers) instead of
    /// the no-tension contact of thesis 3.5.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub dashpot_pulls: bool,
    /// The anchored patterns tie the first surface particle of each block instead of the
    /// middle one ([`Spread::Starts`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub spread_starts: bool,
}

impl Readings {
    /// Whether these are the study's own readings.
    pub fn is_study(&self) -> bool {
        *self == Readings::default()
    }

    /// The material of a run on a packing of material `m`: `m`, with the dashpot that pulls
    /// where these readings say so.
    pub fn material(&self, m: Material) -> Material {
        if self.dashpot_pulls {
            Material {
                normal_law: NormalLaw::DashpotPulls,
                ..m
            }
        } else {
            m
        }
    }

    /// The pattern geometry these readings give.
    pub fn reach(&self) -> Reach {
        let study = Reach::STUDY;
        Reach {
            net_gap: self.net_gap.unwrap_or(study.net_gap),
            deep_depth: self.deep_depth.unwrap_or(study.deep_depth),
            spread: if self.spread_starts {
                Spread::Starts
            } else {
                Spread::Middles
            },
            ..study
        }
    }
}

/// Prefix of the directory of a specimen set under the specimens directory (`seed101/`).
pub const SPECIMEN_PREFIX: &str = "seed";

impl RunSpec {
    /// The name its packing is loaded and looked up by: the packing's own name for the
    /// study's specimens, `seed<s>/<packing>` for those of specimen set `s`.
    pub fn packing_key(&self) -> String {
        match self.specimen {
            None => self.packing.clone(),
            Some(s) => format!("{SPECIMEN_PREFIX}{s}/{}", self.packing),
        }
    }

    /// Number of steps (t_end / dt, rounded).
    pub fn steps(&self) -> u64 {
        dem_kernel::steps_in(self.t_end, self.dt)
    }

    /// What a saved result or checkpoint must match to be reused: a 64-bit FNV-1a digest of
    /// this spec, of the kernel options its scheme stands for, of the revision of their
    /// arithmetic ([`dem_kernel::SchemeOptions::numerics`]) and of the packing's file text (so
    /// a regenerated packing, a checkpoint left by a run of another spec under the same id, or
    /// a result of an earlier kernel is never taken for this run).
    pub fn key(&self, packing: &PackingState) -> u64 {
        let spec = serde_json::to_string(self).expect("a RunSpec serialises");
        let options = self.scheme.options();
        let options = format!("{options:?}\n{}\n", options.numerics());
        let packing = file::to_toml(packing, "");
        digest(&[
            RESULT_FORMAT,
            spec.as_bytes(),
            b"\n",
            options.as_bytes(),
            packing.as_bytes(),
        ])
    }
}

/// The 64-bit FNV-1a digest of `parts` one after another: the run key's ([`RunSpec::key`])
/// and a checkpoint's checksum. It finds edits and damage, not forgeries.
pub fn digest(parts: &[&[u8]]) -> u64 {
    parts
        .iter()
        .flat_map(|b| b.iter())
        .fold(0xcbf2_9ce4_8422_2325, |h: u64, &b| {
            (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
        })
}

/// Where the work done on the particles went over a run, J (thesis 3.7 energy identity, see
/// [`dem_kernel::ledger`]). Losses are positive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyBook {
    /// Work of the drag.
    #[serde(with = "real")]
    pub drag_work: f64,
    /// Work of gravity (potential energy released).
    #[serde(with = "real")]
    pub gravity_work: f64,
    /// Work of the reinforcement springs on the particles.
    #[serde(with = "real")]
    pub reinforcement_work: f64,
    /// Work of the contact springs on the particles.
    #[serde(with = "real")]
    pub contact_spring_work: f64,
    /// Dissipated by the contact dashpots.
    #[serde(with = "real")]
    pub dashpot: f64,
    /// Dissipated by Coulomb sliding.
    #[serde(with = "real")]
    pub friction: f64,
    /// Dissipated by global damping.
    #[serde(with = "real")]
    pub global: f64,
    /// Elastic energy of reinforcement springs lost when they broke.
    #[serde(with = "real")]
    pub broken_springs: f64,
    /// Kinetic energy at the end minus at the start.
    #[serde(with = "real")]
    pub kinetic_change: f64,
    /// Elastic energy in the contact springs at the end minus at the start.
    #[serde(with = "real")]
    pub contact_stored_change: f64,
    /// Elastic energy in the intact reinforcement springs at the end.
    #[serde(with = "real")]
    pub reinforcement_stored: f64,
    /// Stored energy the contact springs gained by carrying their history onto turned normals
    /// (kernel `LedgerTotals::carried`; part of `-W_contact - dE_contact`, worked by no force).
    #[serde(with = "real")]
    pub carried: f64,
}

impl EnergyBook {
    /// `W_drag + W_gravity - (dK + dE_contact + E_reinf + D_dashpot + D_friction + D_global +
    /// D_broken)`: zero to the scheme's accuracy (the ledger closes exactly; the spring
    /// energies match their work only to O(dt)).
    pub fn residual(&self) -> f64 {
        self.drag_work + self.gravity_work
            - (self.kinetic_change
                + self.contact_stored_change
                + self.reinforcement_stored
                + self.dashpot
                + self.friction
                + self.global
                + self.broken_springs)
    }
}

/// The outcome of one run: a finished run, or one that stopped early (`failure`) with its
/// figures as they stood then, any of which may be non-finite.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// What was run.
    pub spec: RunSpec,
    /// [`RunSpec::key`] of the spec and packing it ran (0 in files written before the key).
    #[serde(default)]
    pub key: u64,
    /// Surface slope of the packing at t = 0 (regression of the linear-rule surface centres,
    /// thesis 4.1), degrees.
    #[serde(with = "real")]
    pub slope_deg: f64,
    /// Particle count.
    pub particles: usize,
    /// Surface particles at t = 0.
    pub surface_initial: usize,
    /// Reinforcement springs.
    pub springs: usize,
    /// Springs broken by the end.
    pub broken: usize,
    /// Delta-S at the end of the run, m.
    #[serde(with = "real")]
    pub ds_end: f64,
    /// Time average of Delta-S(t) over [0, t_end] (trapezoidal rule over the steps), m.
    #[serde(with = "real")]
    pub ds_time_avg: f64,
    /// Largest tension in any reinforcement spring, N.
    #[serde(with = "real")]
    pub max_tension: f64,
    /// `(t, Delta-S, surface count)` every 0.01 s, from t = 0.
    #[serde(with = "real::series")]
    pub series: Vec<[f64; 3]>,
    /// The energy ledger.
    pub energy: EnergyBook,
    /// Steps taken.
    pub steps: u64,
    /// Kernel failure, if the run stopped early.
    pub failure: Option<String>,
    /// Wall-clock time of the run, s (timing only: not in the report's tables).
    pub wall_s: f64,
}

/// (De)serialises the figures of a [`RunResult`], which a run that failed can leave infinite
/// or NaN: finite numbers as JSON numbers (the text serde_json writes for an `f64`, so result
/// files of finite runs are unchanged), the others as the strings `"inf"`, `"-inf"` and
/// `"NaN"` (plain serde_json writes `null`, which does not read back as a number).
mod real {
    use serde::de::{self, Deserializer, Visitor};
    use serde::ser::{SerializeSeq, Serializer};
    use serde::{Deserialize, Serialize};

    /// One figure.
    struct Real(f64);

    impl Serialize for Real {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            match self.0 {
                x if x.is_finite() => s.serialize_f64(x),
                x if x.is_nan() => s.serialize_str("NaN"),
                x if x > 0.0 => s.serialize_str("inf"),
                _ => s.serialize_str("-inf"),
            }
        }
    }

    impl<'de> Deserialize<'de> for Real {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            struct Figure;
            impl Visitor<'_> for Figure {
                type Value = f64;
                fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                    f.write_str("a number, \"inf\", \"-inf\" or \"NaN\"")
                }
                fn visit_f64<E: de::Error>(self, x: f64) -> Result<f64, E> {
                    Ok(x)
                }
                fn visit_u64<E: de::Error>(self, x: u64) -> Result<f64, E> {
                    Ok(x as f64)
                }
                fn visit_i64<E: de::Error>(self, x: i64) -> Result<f64, E> {
                    Ok(x as f64)
                }
                fn visit_str<E: de::Error>(self, t: &str) -> Result<f64, E> {
                    match t {
                        "inf" => Ok(f64::INFINITY),
                        "-inf" => Ok(f64::NEG_INFINITY),
                        "NaN" => Ok(f64::NAN),
                        _ => Err(E::invalid_value(de::Unexpected::Str(t), &self)),
                    }
                }
            }
            d.deserialize_any(Figure).map(Real)
        }
    }

    /// Writes one figure.
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        Real(*x).serialize(s)
    }

    /// Reads one figure.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Real::deserialize(d).map(|r| r.0)
    }

    /// The same for the `(t, Delta-S, n)` samples.
    pub mod series {
        use super::*;

        /// Writes the samples.
        pub fn serialize<S: Serializer>(v: &[[f64; 3]], s: S) -> Result<S::Ok, S::Error> {
            let mut seq = s.serialize_seq(Some(v.len()))?;
            for x in v {
                seq.serialize_element(&x.map(Real))?;
            }
            seq.end()
        }

        /// Reads the samples.
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 3]>, D::Error> {
            Vec::<[Real; 3]>::deserialize(d)
                .map(|v| v.into_iter().map(|x| x.map(|r| r.0)).collect())
        }
    }
}

/// A [`Scheme`] as a study run's stored spec spells it, by its variant's name (`"Thesis"`,
/// `"SecondOrder"`): what `slopes/runs/*.json` hold and their keys digest
/// (`#[serde(with = "scheme_by_variant")]`).
mod scheme_by_variant {
    use crate::scene::Scheme;
    use serde::{Deserialize, Deserializer, Serializer};

    const NAMES: [(&str, Scheme); 2] = [
        ("Thesis", Scheme::Thesis),
        ("SecondOrder", Scheme::SecondOrder),
    ];

    /// Writes the variant's name.
    pub fn serialize<S: Serializer>(scheme: &Scheme, s: S) -> Result<S::Ok, S::Error> {
        let (name, _) = NAMES
            .iter()
            .find(|n| n.1 == *scheme)
            .expect("every scheme named");
        s.serialize_str(name)
    }

    /// Reads it back.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Scheme, D::Error> {
        let text = String::deserialize(d)?;
        NAMES
            .iter()
            .find(|n| n.0 == text)
            .map(|n| n.1)
            .ok_or_else(|| serde::de::Error::unknown_variant(&text, &["Thesis", "SecondOrder"]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The study's readings leave a spec's text, and so its key, as it was before readings
    /// existed; any other reading is written and read back.
    #[test]
    fn study_readings_are_left_out_of_the_spec_text() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../slopes/runs/identical-envelope_packing_j_net_H4.0.json"
        );
        let stored: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).expect("a stored run"))
                .expect("json");
        let spec: RunSpec = serde_json::from_value(stored["spec"].clone()).expect("a spec");
        assert!(spec.readings.is_study());
        assert_eq!(serde_json::to_value(&spec).expect("json"), stored["spec"]);
        let mut other = spec.clone();
        other.readings.net_gap = Some(5e-3);
        let text = serde_json::to_string(&other).expect("json");
        assert!(text.contains("\"readings\":{\"net_gap\":0.005}"), "{text}");
        let back: RunSpec = serde_json::from_str(&text).expect("read back");
        assert_eq!(back, other);
        assert_eq!(other.readings.reach().net_gap, 5e-3);
        assert_eq!(other.readings.reach().deep_depth, Reach::STUDY.deep_depth);
    }
}
