//! Ablations of the choices the study makes where the thesis is silent: each choice replaced
//! by one alternative reading, the affected runs rerun (or, for a choice of measure, the
//! stored runs re-read), and every finding of the side-by-side table computed again
//! ([`super::findings`]), so the page can say how far each choice moves each finding and
//! which readings bring which findings to the thesis's numbers.
//!
//! Most reruns are of the identical-envelope set, both drags (30 runs, or fewer where the
//! alternative leaves a run unchanged): it carries the eight envelope-rule findings. The
//! breaking speed acts only where springs break, so its reruns are of the random and
//! identical-linear sets' breakable runs, and it is read on their findings. Every finding read
//! has perturbed-copy uncertainties, against which a shift is read.

use dem_kernel::{MassModel, Material};

use super::findings::{distance, findings, format, one_realisation, study_runs, Finding};
use crate::packing::design;
use crate::packing::study::{DISK_SUFFIX, GRAVITY};
use crate::slope::ensemble::DT_THESIS;
use crate::slope::study::{is_rerun, ABLATION_PREFIX};
use dem_pages::markdown::Table;
use dem_scene::scene::{Scheme, SlidingSplit};
use dem_scene::slope::pattern::Pattern;
use dem_scene::slope::spec::{RunResult, RunSpec};
use dem_scene::slope::surface::SurfaceRule;

/// The set whose runs most ablations rerun.
pub const SET: &str = "identical-envelope";
/// The sets with breakable springs, which the breaking-speed ablations rerun.
const BREAKABLE_SETS: &[&str] = &["random", "identical-linear"];
/// The sets the pulling dashpot reruns: every set whose findings the page reads.
const PULLING_SETS: &[&str] = &[SET, "identical-linear", "random"];
/// The sets of 5.2.2 (the identical particles), whose run length the thesis does not give.
const IDENTICAL_SETS: &[&str] = &[SET, "identical-linear"];
/// How much shorter the `shorter-run` reading's runs are, s (3 s -> 2.5 s).
const SHORTER_BY: f64 = 0.5;

/// The silent choices of the page's list that have no column, and why; the mass-model
/// figures behind the `disk-mass` column's thickness, from [`mass_readings`].
fn not_ablated() -> String {
    let m = mass_readings();
    format!(
        "\nNot ablated here: **when the surface is evaluated** (every 0.01 s, as 5.2.2 \
         says; the `linear-rule` column changes the rule and evaluates it every step).\n\nThe \
         `disk-mass` column's thickness: a disk 1 m thick (the plane-strain \
         convention, and the mass 5.1's figures fit, `reports/errata.md`) of the largest \
         radius, {r_mm} mm, would sink {disk_1m:.2} r into the floor under its own weight on \
         Table 4-1's K_n = {kn} N/m (the sphere: {sphere:.4} r), so no heap of such disks \
         holds. A disk of one size weighs what its sphere does {thick_mm:.1} mm thick (4 r / \
         3); over a packing's sizes the thickness that keeps its total weight, and so its \
         balance with the drag, is 4/3 sum r^3 / sum r^2 (`packings_disk.md` gives it for \
         packing (j)). The thesis names no thickness; with it the weights grow as r^2 instead \
         of r^3, so the packings are settled anew (with their body-force searches) before \
         the runs are made on them.\n",
        r_mm = design::R_MAX * 1e3,
        kn = Material::table_4_1().kn,
        disk_1m = m.disk_1m_deflection,
        sphere = m.sphere_deflection,
        thick_mm = m.equal_weight_thickness * 1e3,
    )
}

/// The slopes the disk-mass packings settled at against the study's packings' (empty before
/// their reruns exist): they are other packings of the same disks, so the `disk-mass` column
/// moves by what resettling moves too, which the copies (of one packing) do not measure.
fn resettled(all: &[RunResult]) -> String {
    let slopes = |set: &str| -> Vec<(String, f64)> {
        let mut v: Vec<(String, f64)> = all
            .iter()
            .filter(|r| r.spec.set == set && r.spec.perturbation.is_none())
            .map(|r| (r.spec.packing.clone(), r.slope_deg))
            .collect();
        v.sort_by(|a, b| a.0.cmp(&b.0));
        v.dedup_by(|a, b| a.0 == b.0);
        v
    };
    let disk = slopes(&format!("{ABLATION_PREFIX}disk-mass"));
    let study = slopes(SET);
    let pairs: Vec<String> = disk
        .iter()
        .filter_map(|(name, d)| {
            let own = name.strip_suffix(DISK_SUFFIX)?;
            let (_, s) = study.iter().find(|(n, _)| n == own)?;
            Some(format!("{own} {d:.2} deg (sphere mass {s:.2})"))
        })
        .collect();
    if pairs.is_empty() {
        return String::new();
    }
    format!(
        "\nThe disk-mass packings settled at: {}. They are other packings of the same disks \
         from the same start, so the `disk-mass` column moves each finding by what resettling \
         moves it too, which the copies' spread (one packing, perturbed) does not measure: \
         its shifts are mass and resettling together.\n",
        pairs.join(", ")
    )
}

/// What each mass model implies for the largest disk of the packings under Table 4-1's
/// stiffness: its static deflection `m g / K_n` on the floor over its radius.
struct MassReadings {
    /// The deflection over the radius with sphere mass.
    sphere_deflection: f64,
    /// The deflection over the radius with the mass of a disk 1 m thick.
    disk_1m_deflection: f64,
    /// The thickness at which the disk weighs what the sphere does, m.
    equal_weight_thickness: f64,
}

fn mass_readings() -> MassReadings {
    let m = Material::table_4_1();
    let r = design::R_MAX;
    let g = GRAVITY.norm();
    let deflection = |model: MassModel| model.mass(r, m.density) * g / m.kn / r;
    let disk_1m = MassModel::Disk { thickness: 1.0 };
    MassReadings {
        sphere_deflection: deflection(MassModel::Sphere),
        disk_1m_deflection: deflection(disk_1m),
        equal_weight_thickness: design::equal_weight_thickness(std::iter::once(r)),
    }
}

/// Changes a spec in place; `false` when the alternative leaves the run alone.
type Alter = fn(&mut RunSpec) -> bool;

/// How an alternative enters the runs.
#[derive(Clone, Copy)]
enum Change {
    /// The run is made again with the spec changed in place; `false`: the alternative does
    /// not touch this run, which is then the study's own.
    Rerun(Alter),
    /// The stored run is read differently.
    Measure(fn(&mut RunResult)),
    /// Several of the single readings together (their names): the reruns apply every
    /// rerun part, then every measure part reads them.
    Together(&'static [&'static str]),
}

/// One silent choice, the study's reading and one alternative.
pub struct Ablation {
    /// Short name, in the run ids and `--ablation NAME`.
    pub name: &'static str,
    /// The study's sets whose runs it reruns (and whose findings it is read on).
    pub sets: &'static [&'static str],
    /// The study's choice.
    pub study: &'static str,
    /// The alternative reading run here.
    pub alternative: &'static str,
    change: Change,
}

impl Ablation {
    /// The single readings it is made of: itself, or the parts of a combination.
    fn parts(&self) -> Vec<Ablation> {
        match self.change {
            Change::Together(names) => singles()
                .into_iter()
                .filter(|ab| names.contains(&ab.name))
                .collect(),
            Change::Rerun(alter) => vec![self.single(Change::Rerun(alter))],
            Change::Measure(read) => vec![self.single(Change::Measure(read))],
        }
    }

    fn single(&self, change: Change) -> Ablation {
        Ablation {
            name: self.name,
            sets: self.sets,
            study: self.study,
            alternative: self.alternative,
            change,
        }
    }

    /// The alterations of the spec its reruns make (none: it only reads stored runs).
    fn alterations(&self) -> Vec<(&'static str, Alter)> {
        self.parts()
            .iter()
            .filter_map(|p| match p.change {
                Change::Rerun(alter) => Some((p.name, alter)),
                _ => None,
            })
            .collect()
    }

    /// The set name of its reruns: named by its rerun parts, so a combination with one rerun
    /// part (and measure parts) reads that part's reruns instead of making them again.
    fn set(&self) -> String {
        let names: Vec<&str> = self.alterations().iter().map(|a| a.0).collect();
        format!("{ABLATION_PREFIX}{}", names.join("+"))
    }

    /// Whether the alternative needs runs of its own.
    pub fn reruns(&self) -> bool {
        !self.alterations().is_empty()
    }
}

/// The combinations run, each of readings that moved findings towards the thesis alone.
fn combinations() -> Vec<Ablation> {
    vec![
        Ablation {
            name: "all-particles+end-value",
            sets: &[SET],
            study: "the surface set, time-averaged",
            alternative: "every particle, Delta-S at t = 3 s",
            change: Change::Together(&["all-particles", "end-value"]),
        },
        Ablation {
            name: "all-particles+springs-push",
            sets: &[SET],
            study: "the surface set; cables",
            alternative: "every particle; springs that also push",
            change: Change::Together(&["all-particles", "springs-push"]),
        },
        Ablation {
            name: "all-particles+spring-split",
            sets: &[SET],
            study: "the surface set; the spring unloads to the limit",
            alternative: "every particle; the Cundall-Strack split",
            change: Change::Together(&["all-particles", "spring-split"]),
        },
    ]
}

/// The ablations: the single readings, then their combinations.
pub fn ablations() -> Vec<Ablation> {
    let mut all = singles();
    all.extend(combinations());
    all
}

/// The single readings, in the order of the page's list of choices.
fn singles() -> Vec<Ablation> {
    vec![
        Ablation {
            name: "linear-rule",
            sets: &[SET],
            study: "surface by the upper envelope, every 0.01 s",
            alternative: "the linear rule of 5.2.2's first set, every step",
            change: Change::Rerun(|a| {
                a.rule = SurfaceRule::LinearEveryStep;
                true
            }),
        },
        Ablation {
            name: "end-value",
            sets: &[SET],
            study: "`<dS>` the time average of Delta-S(t) over the run",
            alternative: "Delta-S at t = 3 s",
            change: Change::Measure(|r| r.ds_time_avg = r.ds_end),
        },
        Ablation {
            name: "all-particles",
            sets: &[SET],
            study: "Delta-S over the surface set of each step (5.2.1's definition)",
            alternative: "Delta-S over every particle (5.2.2's text on Figs. 5-27 and 5-30, lines 879 and 894)",
            change: Change::Rerun(|a| {
                a.readings.all_particles = true;
                true
            }),
        },
        Ablation {
            name: "drag-per-cm",
            sets: &[SET],
            study: "H in N/m, as 4.4 and 5.2 print it",
            alternative:
                "H in N/cm (100 x the force), the reading that gives 4.4's flow velocities",
            change: Change::Rerun(|a| {
                a.h *= 100.0;
                true
            }),
        },
        Ablation {
            name: "springs-push",
            sets: &[SET],
            study: "springs resist tension only (cables)",
            alternative: "springs that also push (resist compression)",
            change: Change::Rerun(|a| {
                a.resists_compression = true;
                a.pattern != Pattern::None
            }),
        },
        Ablation {
            name: "deeper-anchors",
            sets: &[SET],
            study: "a deep anchor the disk nearest 6 cm below (about four diameters)",
            alternative: "nearest 10 cm below (about seven diameters)",
            change: Change::Rerun(|a| {
                a.readings.deep_depth = Some(0.10);
                a.pattern == Pattern::Deep25
            }),
        },
        Ablation {
            name: "wider-net",
            sets: &[SET],
            study: "the net ties surface particles whose surfaces are within 2.5 mm",
            alternative: "within 5 mm (one smallest radius)",
            change: Change::Rerun(|a| {
                a.readings.net_gap = Some(5e-3);
                a.pattern == Pattern::Net
            }),
        },
        Ablation {
            name: "disk-mass",
            sets: &[SET],
            study: "sphere mass, m = 4/3 pi r^3 rho (the thesis's numbers), on packings settled \
                with it",
            alternative: "disk mass, m = pi r^2 t rho, at the thickness t that gives packing (j) \
                its sphere weight, on packings (j), (j) + 0.25 m g and (j) + 0.57 m g settled \
                anew with it (`packings_disk.md`)",
            change: Change::Rerun(|a| {
                a.packing.push_str(DISK_SUFFIX);
                true
            }),
        },
        Ablation {
            name: "spring-split",
            sets: &[SET],
            study: "sliding: the spring unloads to the limit, the dashpot takes the rest",
            alternative: "the Cundall-Strack split (the whole limit in the spring, dashpot off)",
            change: Change::Rerun(|a| {
                a.sliding = SlidingSplit::Spring;
                true
            }),
        },
        Ablation {
            name: "thesis-scheme",
            sets: &[SET],
            study: "the second-order scheme (implicit centred dashpots) at dt = 1e-4 s",
            alternative: "the thesis's explicit scheme (lagged dashpots, v(0) start, springs \
                from zero) at its dt = 1e-6 s",
            change: Change::Rerun(|a| {
                a.scheme = Scheme::Thesis;
                a.dt = DT_THESIS;
                true
            }),
        },
        Ablation {
            name: "dashpot-pulls",
            sets: PULLING_SETS,
            study: "no tension: the total normal force F_n + D_n is clamped so it never pulls \
                (3.5's no-tension spring-dashpot)",
            alternative: "the dashpot pulls while the disks overlap and the contact ends with \
                the overlap (5.1's analytic model, which `errata.md` infers behind 5.1's \
                numbers; `material.normal_law = \"dashpot_pulls\"`)",
            change: Change::Rerun(|a| {
                a.readings.dashpot_pulls = true;
                true
            }),
        },
        Ablation {
            name: "shorter-run",
            sets: IDENTICAL_SETS,
            study: "3 s, 5.2.1's length (5.2.2 gives none; the time average grows with it)",
            alternative: "2.5 s (the drag ramped over 1 s, held 1.5 s): shorter, as the text \
                allows (5.2.2 on Fig. 5-26 has the flow change at about t = 2 s and that change \
                lower the run's average, so the runs went on past 2 s)",
            change: Change::Rerun(|a| {
                a.t_end -= SHORTER_BY;
                true
            }),
        },
        Ablation {
            name: "random-envelope",
            sets: &["random"],
            study: "the random set's surface: 5.2.2's linear rule at t = 0, kept (the surface \
                counts at t = 0 are in the table of all runs)",
            alternative: "the upper envelope every 0.01 s, 5.2.2's better rule (many more \
                surface disks, so more springs and more drag)",
            change: Change::Rerun(|a| {
                a.rule = SurfaceRule::Envelope;
                true
            }),
        },
        Ablation {
            name: "spread-starts",
            sets: PULLING_SETS,
            study: "the anchored patterns tie the middle surface disk of each of m equal blocks \
                along x (\"distributed evenly\", 4.3)",
            alternative: "the first of each block, from the crest (as evenly distributed, half a \
                block over: which disks get springs, not how many)",
            change: Change::Rerun(|a| {
                a.readings.spread_starts = true;
                matches!(
                    a.pattern,
                    Pattern::Shallow25 | Pattern::Deep25 | Pattern::Shallow50
                )
            }),
        },
        Ablation {
            name: "slower-break",
            sets: BREAKABLE_SETS,
            study: "a breakable spring breaks when either end moves faster than 2 cm/s (4.3)",
            alternative: "at 1 cm/s (4.3: the limit was \"adjusted based on simulation results\")",
            change: Change::Rerun(|a| break_at(a, 0.01)),
        },
        Ablation {
            name: "faster-break",
            sets: BREAKABLE_SETS,
            study: "a breakable spring breaks when either end moves faster than 2 cm/s (4.3)",
            alternative: "at 4 cm/s",
            change: Change::Rerun(|a| break_at(a, 0.04)),
        },
    ]
}

/// Breakable springs break at `speed` (m/s); `false` for a run none of whose springs can break.
fn break_at(a: &mut RunSpec, speed: f64) -> bool {
    a.readings.break_speed = Some(speed);
    a.breakable && a.pattern != Pattern::None
}

/// The rerun of `spec` under `ab`, renamed into the ablation's set (`None`: not rerun).
fn rerun_of(ab: &Ablation, spec: &RunSpec) -> Option<RunSpec> {
    let alterations = ab.alterations();
    if alterations.is_empty()
        || !ab.sets.contains(&spec.set.as_str())
        || spec.perturbation.is_some()
    {
        return None;
    }
    // Each part alters the runs it touches (and leaves the others alone); the run is redone
    // when any part changes it.
    let mut a = spec.clone();
    let mut changed = false;
    for (_, alter) in &alterations {
        let mut trial = a.clone();
        if alter(&mut trial) {
            a = trial;
            changed = true;
        }
    }
    if !changed {
        return None;
    }
    a.set = ab.set();
    a.id = format!("{}_{}", spec.id, a.set);
    Some(a)
}

/// The reruns of the ablations named in `names` (all when empty) for the study's `specs`.
/// A rerun shared by several ablations (a combination with one rerun part) is listed once.
pub fn reruns(specs: &[RunSpec], names: &[String]) -> Vec<RunSpec> {
    let mut out: Vec<RunSpec> = Vec::new();
    for ab in ablations()
        .iter()
        .filter(|ab| names.is_empty() || names.iter().any(|n| n == ab.name))
    {
        for rerun in specs.iter().filter_map(|s| rerun_of(ab, s)) {
            if !out.contains(&rerun) {
                out.push(rerun);
            }
        }
    }
    out
}

/// The study's runs of `all` with the alternative of `ab`: each run it changes replaced by its
/// rerun, renamed back into the study's set (`None` when a rerun is missing).
fn with_alternative(all: &[RunResult], ab: &Ablation) -> Option<Vec<RunResult>> {
    let mut runs = study_runs(all);
    runs.retain(|r| !is_rerun(&r.spec));
    let parts = ab.parts();
    for r in runs.iter_mut() {
        if let Some(spec) = rerun_of(ab, &r.spec) {
            let mut alt = all.iter().find(|x| x.spec == spec)?.clone();
            alt.spec = r.spec.clone();
            *r = alt;
        }
        for p in &parts {
            if let Change::Measure(read) = p.change {
                read(r);
            }
        }
    }
    Some(runs)
}

/// With any rerun of `ab` stopped by the kernel: how many of those present, and the first
/// one's reason (a finding over partial runs would mislead, so none is computed).
fn stopped_reruns(all: &[RunResult], ab: &Ablation) -> Option<String> {
    let set = ab.set();
    let mine: Vec<&RunResult> = all.iter().filter(|r| r.spec.set == set).collect();
    let failed: Vec<&RunResult> = mine
        .iter()
        .copied()
        .filter(|r| r.failure.is_some())
        .collect();
    let first = failed.first()?;
    Some(format!(
        "{} of {} reruns stopped by the kernel (first: {} at H = {}: {})",
        failed.len(),
        mine.len(),
        first.spec.packing,
        first.spec.h,
        first.failure.as_deref().unwrap_or_default()
    ))
}

/// Whether `ab` is read on finding `f`: every set the finding reads is one it reruns.
fn reads_on(ab: &Ablation, f: &Finding) -> bool {
    f.reads.iter().all(|(set, _)| ab.sets.contains(set))
}

/// The findings the ablations can move: those that some ablation is read on.
fn affected(abs: &[Ablation]) -> Vec<Finding> {
    findings()
        .into_iter()
        .filter(|f| abs.iter().any(|ab| reads_on(ab, f)))
        .collect()
}

/// Counts one finding judged (`.1`) and whether it is within 2 sd of the thesis (`.0`).
fn tally(count: &mut (usize, usize), distance: f64) {
    count.1 += 1;
    if distance <= NOISE_SD {
        count.0 += 1;
    }
}

/// One finding under one alternative.
enum Cell {
    /// The finding reads a set the alternative does not rerun.
    OtherSet,
    /// Some rerun of the alternative was stopped by the kernel.
    Stopped,
    /// Its reruns are not all there.
    Missing,
    /// The alternative does not change this finding.
    Unchanged,
    /// The finding with the alternative: its distance from the thesis and its shift from the
    /// study's run, in sd of one realisation.
    Moved {
        value: Vec<f64>,
        to_thesis: f64,
        shift: f64,
    },
    /// The finding with the alternative, with no copies to measure it against.
    Bare(Vec<f64>),
}

/// How the readings run here leave one finding: what the page's conclusion says of it.
pub struct Judged {
    /// The finding.
    pub name: &'static str,
    /// The study's reading's distance from the thesis, sd of one realisation.
    pub study: f64,
    /// The alternatives within 2 sd of the thesis: name, distance, and how far they moved
    /// the finding from the study's run; nearest first.
    pub within: Vec<(&'static str, f64, f64)>,
    /// The nearest alternative, with its distance, if any was judged.
    pub nearest: Option<(&'static str, f64)>,
}

/// Shifts below this many sd of one realisation are within what one realisation moves.
const NOISE_SD: f64 = 2.0;

/// The ablation table (a row per affected finding, a column per ablation: the finding with
/// the alternative, its distance from the thesis and its shift from the study's run in sd of
/// one realisation) and the conclusions drawn from it; and how each finding is left
/// ([`Judged`], for the page's conclusion).
pub fn section(all: &[RunResult]) -> (String, Vec<Judged>) {
    let abs = ablations();
    let alternatives: Vec<Option<Vec<RunResult>>> =
        abs.iter().map(|ab| with_alternative(all, ab)).collect();
    let stopped: Vec<Option<String>> = abs.iter().map(|ab| stopped_reruns(all, ab)).collect();
    let mut head = vec![
        "finding".to_string(),
        "thesis".to_string(),
        "the study's run; one realisation (mean ± sd over it, its copies and the other \
         specimens), sd from the thesis"
            .to_string(),
    ];
    head.extend(abs.iter().map(|ab| format!("`{}`", ab.name)));
    let head: Vec<&str> = head.iter().map(String::as_str).collect();
    let mut t = Table::new(&head);
    let base = study_runs(all);
    let mut conclusions = Vec::new();
    // Per reading (the study's first, then each column): findings within 2 sd of the thesis,
    // of those it was judged on.
    let mut within = vec![(0usize, 0usize); abs.len() + 1];
    let mut unreproduced = Vec::new();
    let mut judged = Vec::new();
    for f in affected(&abs) {
        // The yardstick of the whole page: the distribution of one realisation (the study's
        // runs, their copies and the other specimens), its mean for the study's reading, its sd
        // for every distance.
        let one = one_realisation(all, &f);
        let sd: Option<Vec<f64>> = one.as_ref().map(|o| o.sd.clone());
        let own = (f.values)(&base);
        let own_distance = one.as_ref().map(|o| o.distance(&f.thesis));
        let cells: Vec<Cell> = abs
            .iter()
            .zip(alternatives.iter().zip(&stopped))
            .map(|(ab, (runs, stop))| {
                let value = runs.as_ref().and_then(|r| (f.values)(r));
                match (value, &sd, &own) {
                    _ if !reads_on(ab, &f) => Cell::OtherSet,
                    _ if stop.is_some() => Cell::Stopped,
                    (None, ..) => Cell::Missing,
                    (Some(v), _, Some(o)) if v == *o => Cell::Unchanged,
                    (Some(v), Some(sd), Some(o)) => Cell::Moved {
                        to_thesis: distance(&v, &f.thesis, sd),
                        shift: distance(&v, o, sd),
                        value: v,
                    },
                    (Some(v), ..) => Cell::Bare(v),
                }
            })
            .collect();
        let mut row = vec![
            f.name.to_string(),
            f.quote.clone(),
            match (&own, &one, own_distance) {
                (Some(v), Some(o), Some(d)) => format!(
                    "{}; one realisation {} ({}), {d:.1} sd from the thesis",
                    format(f.shape, v, None),
                    format(f.shape, &o.mean, Some(&o.sd)),
                    o.n,
                ),
                (Some(v), ..) => format(f.shape, v, None),
                (None, ..) => "–".into(),
            },
        ];
        row.extend(cells.iter().map(|c| match c {
            Cell::OtherSet => "–".into(),
            Cell::Stopped => "runs stopped (below)".into(),
            Cell::Missing => "not run yet".into(),
            Cell::Unchanged => "unchanged".into(),
            Cell::Moved {
                value,
                to_thesis,
                shift,
            } => format!(
                "{}; {to_thesis:.1} sd from the thesis, moved {shift:.1} sd",
                format(f.shape, value, None)
            ),
            Cell::Bare(v) => format(f.shape, v, None),
        }));
        t.row(row);
        let Some(now) = own_distance else { continue };
        tally(&mut within[0], now);
        for (w, c) in within[1..].iter_mut().zip(&cells) {
            match c {
                Cell::Moved { to_thesis, .. } => tally(w, *to_thesis),
                Cell::Unchanged => tally(w, now),
                _ => {}
            }
        }
        let best = abs
            .iter()
            .zip(&cells)
            .filter_map(|(ab, c)| match c {
                Cell::Moved {
                    to_thesis, shift, ..
                } => Some((*to_thesis, *shift, ab.name)),
                _ => None,
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let moved: Vec<String> = abs
            .iter()
            .zip(&cells)
            .filter_map(|(ab, c)| match c {
                Cell::Moved { shift, .. } if *shift > NOISE_SD => {
                    Some(format!("`{}` ({shift:.1} sd)", ab.name))
                }
                _ => None,
            })
            .collect();
        let moved = if moved.is_empty() {
            "no alternative moves it beyond one realisation's spread".to_string()
        } else {
            format!(
                "moved beyond one realisation's spread by {}",
                moved.join(", ")
            )
        };
        let nearest = match best {
            _ if now <= NOISE_SD => {
                format!("the study's reading is within 2 sd already ({now:.1} sd)")
            }
            Some((d, shift, name)) if d <= NOISE_SD => format!(
                "`{name}` brings it within 2 sd ({d:.1} sd; the study's reading {now:.1} sd; a \
                 move of {shift:.1} sd)"
            ),
            Some((d, _, name)) if d < now => {
                format!("nearest with `{name}`, {d:.1} sd (the study's reading {now:.1} sd)")
            }
            _ => format!("no alternative comes nearer than the study's reading ({now:.1} sd)"),
        };
        if now > NOISE_SD && best.is_none_or(|(d, ..)| d > NOISE_SD) {
            unreproduced.push(f.name);
        }
        let mut within: Vec<(&'static str, f64, f64)> = abs
            .iter()
            .zip(&cells)
            .filter_map(|(ab, c)| match c {
                Cell::Moved {
                    to_thesis, shift, ..
                } if *to_thesis <= NOISE_SD => Some((ab.name, *to_thesis, *shift)),
                _ => None,
            })
            .collect();
        within.sort_by(|a, b| a.1.total_cmp(&b.1));
        judged.push(Judged {
            name: f.name,
            study: now,
            within,
            nearest: best.map(|(d, _, name)| (name, d)),
        });
        conclusions.push(format!("- {}: {nearest}; {moved}.", f.name));
    }
    let mut out = String::from(
        "Each choice the study makes where the thesis is silent, replaced by one alternative \
         reading; the identical-envelope runs (both drags) are made again with it (`dem slopes \
         --ablation [NAME...]`), or, for a choice of measure, the stored runs are read \
         differently, and every envelope-rule finding is computed again. The breaking speed \
         acts only where springs break: its alternatives rerun the breakable runs of the random \
         and identical-linear sets and are read on their findings; the pulling dashpot and the \
         spread of the anchored springs rerun all three sets (the spread only the anchored \
         patterns' runs), the run length both identical sets, the random set's surface rule \
         that set, each read on the findings of the sets it reruns (`–`: a finding a column's \
         reruns do not reach). One yardstick, the side-by-side table's: distances are in \
         standard deviations of one realisation (the sample sd of the finding over the \
         study's runs, their perturbed copies and the other specimen sets; the largest over \
         the finding's numbers). The study's \
         reading is placed at its realisations' mean, as in the side-by-side table; an \
         alternative has one realisation only (no copies or other specimens of its reruns), so \
         its run is its \
         best estimate: a cell gives the finding with the alternative, its distance from the \
         thesis's numbers and how far it moved from the study's run. A reading reproduces a \
         thesis number when within 2 sd of it, and moves a finding when by more than 2 sd. The \
         single readings come first, then combinations (`a+b`: both at once) of the readings \
         that moved findings towards the thesis alone. \
         An alternative that changes the measure (`end-value`, `all-particles`) has a spread of \
         its own, which the study's copies do not give: its distances are read in the \
         surface measure's sd.\n\n",
    );
    let mut list = Table::new(&["name", "the study's choice", "the alternative run"]);
    for ab in &abs {
        list.row(vec![
            format!("`{}`", ab.name),
            ab.study.into(),
            ab.alternative.into(),
        ]);
    }
    out.push_str(&list.render());
    out.push_str(&not_ablated());
    out.push_str(&resettled(all));
    out.push('\n');
    out.push_str(&t.render());
    for (ab, stop) in abs.iter().zip(&stopped) {
        if let Some(why) = stop {
            out.push_str(&format!("\n`{}`: {why}.\n", ab.name));
        }
    }
    if !conclusions.is_empty() {
        out.push_str("\nWhat each reading does to each finding:\n\n");
        out.push_str(&conclusions.join("\n"));
        out.push('\n');
        let counts: Vec<String> = std::iter::once("the study's reading")
            .chain(abs.iter().map(|ab| ab.name))
            .zip(&within)
            .filter(|(_, (_, of))| *of > 0)
            .map(|(name, (k, of))| {
                let name = if name.starts_with("the ") {
                    name.to_string()
                } else {
                    format!("`{name}`")
                };
                format!("{name} {k} of {of}")
            })
            .collect();
        out.push_str(&format!(
            "\nFindings within 2 sd of the thesis at once, under each reading (of those it was \
             judged on): {}.\n",
            counts.join(", ")
        ));
        out.push_str(&if unreproduced.is_empty() {
            "\nEvery finding is within 2 sd of the thesis under the study's reading or one \
             alternative or combination.\n"
                .to_string()
        } else {
            format!(
                "\nReproduced by no reading run here, alone or combined (the study's and every \
                 alternative more than 2 sd from the thesis): {}.\n",
                unreproduced.join("; ")
            )
        });
    }
    (out, judged)
}

/// The directional claims under every reading whose reruns reach them
/// ([`super::claims::under_readings`]), readings that only re-read a measure included.
pub fn claims_under_readings(all: &[RunResult]) -> String {
    let abs = ablations();
    let readings: Vec<super::claims::Reading<'_>> = abs
        .iter()
        .map(|ab| {
            let complete = stopped_reruns(all, ab).is_none();
            (
                ab.name,
                ab.sets,
                with_alternative(all, ab).filter(|_| complete),
            )
        })
        .collect();
    format!(
        "Each directional claim under each reading of the ablations (the rule on that reading's \
         one realisation of its runs; a reading that does not rerun every set a claim reads is \
         not listed for it):\n\n{}",
        super::claims::under_readings(all, &readings)
    )
}

/// The page's conclusion, from how the readings leave each finding: reproduced as the study
/// reads the thesis, reproduced under a named reading (the readings that bring it within 2 sd,
/// and by how much each moved it), or not reproduced by any reading tried (the nearest).
pub fn conclusion(judged: &[Judged], by_chance: f64) -> String {
    let (mut as_read, mut under, mut none) = (Vec::new(), Vec::new(), Vec::new());
    for j in judged {
        if j.study <= NOISE_SD {
            as_read.push(format!("{} ({:.1} sd)", j.name, j.study));
        } else if let Some(&(name, d, shift)) = j.within.first() {
            let also: Vec<String> = j.within[1..]
                .iter()
                .map(|(n, d, _)| format!("`{n}` {d:.1} sd"))
                .collect();
            under.push(format!(
                "{}: `{name}` moves it {shift:.1} sd, to {d:.1} sd (the study's reading {:.1}){}",
                j.name,
                j.study,
                if also.is_empty() {
                    String::new()
                } else {
                    format!("; also within 2 sd: {}", also.join(", "))
                }
            ));
        } else {
            none.push(format!(
                "{}: no reading tried explains it (the study's reading {:.1} sd{})",
                j.name,
                j.study,
                j.nearest
                    .map_or(String::new(), |(n, d)| format!(", nearest `{n}` {d:.1} sd"))
            ));
        }
    }
    let list = |v: &[String]| v.iter().map(|x| format!("- {x}\n")).collect::<String>();
    // Each reading by the findings it brings within 2 sd, most first (then by name).
    let mut counts: std::collections::BTreeMap<&str, usize> = Default::default();
    for j in judged {
        for w in &j.within {
            *counts.entry(w.0).or_default() += 1;
        }
    }
    let mut ranked: Vec<(&str, usize)> = counts.into_iter().collect();
    ranked.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    let ranked: Vec<String> = ranked
        .iter()
        .take(4)
        .map(|(n, k)| format!("`{n}` {k}"))
        .collect();
    format!(
        "Of the {} numeric findings of 5.2 and chapter 6 (the side-by-side table; each judged \
         by the distance of the thesis's numbers from the distribution of one of our \
         realisations, within 2 sd, the ablation table's readings alike):\n\n\
         **Reproduced as the study reads the thesis ({}):**\n{}\n\
         **Reproduced under a named reading ({}):**\n{}\n\
         **Not reproduced by any reading tried ({}):**\n{}\n\
         The readings that bring the most findings within 2 sd of the thesis (of the {}): {} \
         (`dashpot-pulls` is the dashpot that pulls while the disks overlap, the model \
         `errata.md` infers behind 5.1's numbers). Caveats: the spread of one realisation \
         includes the other specimen sets (the side-by-side table sets the sd over specimens \
         beside that over copies), but a reading is one realisation of each run, on the \
         study's specimens only (no copies or other specimens of the reruns); and at 2 sd about \
         {by_chance:.1} of these findings read \"differs\" by chance alone (the side-by-side \
         table's count). The directional claims are judged in their own tables below, under the \
         study's reading and under each of these readings.\n",
        judged.len(),
        as_read.len(),
        list(&as_read),
        under.len(),
        list(&under),
        none.len(),
        list(&none),
        judged.len(),
        if ranked.is_empty() {
            "none".to_string()
        } else {
            ranked.join(", ")
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slope::findings::synthetic_envelope_study;

    fn named(name: &str) -> Ablation {
        ablations()
            .into_iter()
            .find(|ab| ab.name == name)
            .expect("an ablation of that name")
    }

    /// The mass figures of the page's note against their closed forms: `pi r^2 rho t = 4/3 pi
    /// r^3 rho` gives `t = 4 r / 3`; a 1 m disk deflects `pi r rho g / K_n` radii, the sphere
    /// `4/3 pi r^2 rho g / K_n`, and only the first exceeds one radius (no heap holds).
    #[test]
    fn mass_readings_follow_from_the_mass_models() {
        let m = mass_readings();
        let mat = Material::table_4_1();
        let (r, g) = (design::R_MAX, 9.81);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert!(close(m.equal_weight_thickness, 4.0 * r / 3.0));
        let disk = std::f64::consts::PI * r * mat.density * g / mat.kn;
        assert!(
            close(m.disk_1m_deflection, disk),
            "{}",
            m.disk_1m_deflection
        );
        let sphere = 4.0 / 3.0 * std::f64::consts::PI * r * r * mat.density * g / mat.kn;
        assert!(close(m.sphere_deflection, sphere));
        assert!(m.disk_1m_deflection > 1.0 && m.sphere_deflection < 0.1);
        assert!(not_ablated().contains(&format!("{:.2} r", m.disk_1m_deflection)));
    }

    #[test]
    fn reruns_are_renamed_and_skip_what_the_alternative_leaves_alone() {
        let all = synthetic_envelope_study(&[Pattern::None, Pattern::Net], |seed, _, s, _| {
            (seed == 0).then_some(0.01 * s)
        });
        let specs: Vec<RunSpec> = all.iter().map(|r| r.spec.clone()).collect();
        let push = reruns(&specs, &["springs-push".into()]);
        assert_eq!(push.len(), 3, "only the three net runs have springs");
        assert!(push.iter().all(|s| s.resists_compression && is_rerun(s)));
        assert!(push[0].id.ends_with("_ablation-springs-push"));
        assert_eq!(reruns(&specs, &["end-value".into()]).len(), 0);
        let ts = named("thesis-scheme");
        // Its texts name the steps the study and the reruns take.
        assert!(ts
            .study
            .contains(&format!("dt = {:e} s", crate::slope::study::DT)));
        assert!(ts.alternative.contains(&format!("dt = {DT_THESIS:e} s")));
        let thesis = reruns(&specs, &["thesis-scheme".into()]);
        assert_eq!(thesis.len(), 6, "every run");
        assert!(thesis
            .iter()
            .all(|s| s.scheme == Scheme::Thesis && s.dt == 1e-6 && s.steps() == 3_000_000));
        // The disk-mass reruns are the same runs on the disk-mass packings of the same names.
        let disk = reruns(&specs, &["disk-mass".into()]);
        assert_eq!(disk.len(), 6, "every run");
        for (d, s) in disk.iter().zip(&specs) {
            assert_eq!(d.packing, format!("{}_disk", s.packing));
            assert_eq!(
                RunSpec {
                    packing: s.packing.clone(),
                    id: s.id.clone(),
                    set: s.set.clone(),
                    ..d.clone()
                },
                *s
            );
        }
        // The shorter runs are half a second shorter, 2.5 s at the study's dt.
        let shorter = reruns(&specs, &["shorter-run".into()]);
        assert_eq!(shorter.len(), 6, "every run");
        assert!(shorter
            .iter()
            .all(|s| s.t_end == 2.5 && s.steps() == 25_000));
        // linear-rule, all-particles, drag-per-cm, disk-mass, spring-split, thesis-scheme,
        // dashpot-pulls, shorter-run: every run; springs-push, wider-net: the net runs;
        // deeper-anchors, spread-starts: none here (no anchored pattern), random-envelope: none
        // (another set); the combinations with all-particles: every run, once each
        // (all-particles+end-value reads all-particles's).
        assert_eq!(reruns(&specs, &[]).len(), 8 * 6 + 3 + 3 + 2 * 6);
    }

    /// The conclusion sorts each finding by how the readings leave it: within 2 sd as read,
    /// within 2 sd under a reading (named, with its move), or by none (with the nearest).
    #[test]
    fn the_conclusion_names_what_reproduces_each_finding() {
        let judged = [
            Judged {
                name: "as read",
                study: 1.5,
                within: vec![],
                nearest: Some(("spring-split", 1.8)),
            },
            Judged {
                name: "under a reading",
                study: 5.1,
                within: vec![("dashpot-pulls", 1.9, 4.4), ("spring-split", 2.0, 3.0)],
                nearest: Some(("dashpot-pulls", 1.9)),
            },
            Judged {
                name: "by none",
                study: 6.7,
                within: vec![],
                nearest: Some(("disk-mass", 3.8)),
            },
        ];
        let text = conclusion(&judged, 0.9);
        let after = |head: &str| text.split(head).nth(1).expect(head).to_string();
        assert!(after("as the study reads the thesis (1)").contains("- as read (1.5 sd)"));
        assert!(after("under a named reading (1)").contains(
            "- under a reading: `dashpot-pulls` moves it 4.4 sd, to 1.9 sd (the study's \
             reading 5.1); also within 2 sd: `spring-split` 2.0 sd"
        ));
        assert!(after("any reading tried (1)").contains(
            "- by none: no reading tried explains it (the study's reading 6.7 sd, nearest \
             `disk-mass` 3.8 sd)"
        ));
        assert!(
            text.contains("`dashpot-pulls` 1, `spring-split` 1"),
            "{text}"
        );
    }

    /// The pulling dashpot reruns every run of the three sets with the pulling normal law and
    /// is read on every finding of the side-by-side table.
    #[test]
    fn the_pulling_dashpot_reruns_every_set_and_is_read_on_every_finding() {
        let mut specs: Vec<RunSpec> = Vec::new();
        for set in PULLING_SETS {
            let all = synthetic_envelope_study(&[Pattern::None, Pattern::Net], |seed, _, s, _| {
                (seed == 0).then_some(0.01 * s)
            });
            specs.extend(all.into_iter().map(|r| RunSpec {
                set: (*set).into(),
                id: format!("{set}_{}", r.spec.id),
                ..r.spec
            }));
        }
        let pulls = reruns(&specs, &["dashpot-pulls".into()]);
        assert_eq!(pulls.len(), specs.len());
        assert!(pulls
            .iter()
            .all(|s| s.readings.dashpot_pulls && is_rerun(s)));
        let ab = named("dashpot-pulls");
        assert!(findings().iter().all(|f| reads_on(&ab, f)));
    }

    /// The breaking-speed ablations rerun the breakable reinforced runs of the random and
    /// identical-linear sets only, and are read on those sets' findings alone.
    #[test]
    fn the_breaking_speed_reruns_only_runs_whose_springs_can_break() {
        let mut specs: Vec<RunSpec> = Vec::new();
        for (set, breakable) in [("random", true), ("identical-linear", true), (SET, false)] {
            for pattern in [Pattern::None, Pattern::Net, Pattern::Deep25] {
                let all = synthetic_envelope_study(&[pattern], |seed, _, s, _| {
                    (seed == 0).then_some(0.01 * s)
                });
                specs.extend(all.into_iter().map(|r| RunSpec {
                    set: set.into(),
                    id: format!("{set}_{}", r.spec.id),
                    breakable,
                    ..r.spec
                }));
            }
        }
        let slower = reruns(&specs, &["slower-break".into()]);
        let reinforced = |set: &str| {
            specs
                .iter()
                .filter(|s| s.set == set && s.pattern != Pattern::None)
                .count()
        };
        assert_eq!(
            slower.len(),
            reinforced("random") + reinforced("identical-linear")
        );
        assert!(slower
            .iter()
            .all(|s| s.readings.break_speed == Some(0.01) && s.breakable && is_rerun(s)));
        let ab = named("faster-break");
        let read: Vec<&str> = findings()
            .iter()
            .filter(|f| reads_on(&ab, f))
            .map(|f| f.name)
            .collect();
        assert!(
            read.iter().any(|n| n.starts_with("random packings")),
            "{read:?}"
        );
        assert!(findings()
            .iter()
            .filter(|f| f.reads.iter().any(|(s, _)| *s == SET))
            .all(|f| !reads_on(&ab, f)));
    }

    /// A combination applies every part: both alterations in one rerun, named by its rerun
    /// parts; a measure part reads the reruns of its rerun part, made once.
    #[test]
    fn a_combination_applies_every_part() {
        let all = synthetic_envelope_study(&[Pattern::None, Pattern::Net], |seed, _, s, _| {
            (seed == 0).then_some(0.01 * s)
        });
        let specs: Vec<RunSpec> = all.iter().map(|r| r.spec.clone()).collect();
        let both = reruns(&specs, &["all-particles+springs-push".into()]);
        assert_eq!(both.len(), 6, "all-particles changes every run");
        for s in &both {
            assert!(s.readings.all_particles);
            assert_eq!(s.resists_compression, s.pattern == Pattern::Net, "{}", s.id);
            assert!(
                s.id.ends_with("_ablation-all-particles+springs-push"),
                "{}",
                s.id
            );
        }
        let single = reruns(&specs, &["all-particles".into()]);
        let shared = reruns(&specs, &["all-particles+end-value".into()]);
        assert_eq!(
            shared, single,
            "the measure part reads the single reading's reruns"
        );
        let mut with_reruns = all.clone();
        for spec in single {
            let mut r = all[0].clone();
            r.spec = spec;
            r.ds_time_avg = 1.0;
            r.ds_end = 2.0;
            with_reruns.push(r);
        }
        let alt = with_alternative(&with_reruns, &named("all-particles+end-value"))
            .expect("the all-particles reruns are there");
        assert!(
            alt.iter().all(|r| r.ds_time_avg == 2.0),
            "end values of the reruns"
        );
    }

    #[test]
    fn an_alternative_replaces_the_runs_it_changes_and_nothing_else() {
        let mut all = synthetic_envelope_study(&[Pattern::None, Pattern::Net], |seed, _, s, _| {
            (seed == 0).then_some(0.01 * s)
        });
        let ab = &named("springs-push");
        assert!(with_alternative(&all, ab).is_none(), "reruns missing");
        let specs: Vec<RunSpec> = all.iter().map(|r| r.spec.clone()).collect();
        for spec in reruns(&specs, &["springs-push".into()]) {
            let mut r = all[0].clone();
            r.spec = spec;
            r.ds_time_avg = 1.0;
            all.push(r);
        }
        let alt = with_alternative(&all, ab).expect("every rerun present");
        assert_eq!(alt.len(), 6);
        for r in &alt {
            let expect = if r.spec.pattern == Pattern::Net {
                1.0
            } else {
                0.01 * r.slope_deg
            };
            assert_eq!(r.ds_time_avg, expect, "{}", r.spec.id);
            assert_eq!(r.spec.set, SET);
        }
        // A choice of measure reads the stored runs: the end value in place of the average.
        let end = with_alternative(&all, &named("end-value")).expect("no reruns needed");
        assert!(end.iter().all(|r| r.ds_time_avg == r.ds_end));
        // A rerun the kernel stopped voids the column: no finding over partial runs.
        all.last_mut().expect("a rerun").failure = Some("overlap at t = 0.2 s".into());
        let (page, _) = section(&all);
        let row = page
            .lines()
            .find(|l| l.contains("H = 3.2 (6, Fig. 5-27)"))
            .expect("the H = 3.2 fit row");
        assert!(row.contains("| runs stopped (below) |"), "{row}");
        assert!(
            page.contains(
                "`springs-push`: 1 of 3 reruns stopped by the kernel (first: packing_j at H = 3.2: overlap at t = 0.2 s)."
            ),
            "{page}"
        );
    }

    /// A reading is counted on the findings it was judged on: within 2 sd or not.
    #[test]
    fn tally_counts_within_two_sd() {
        let mut c = (0, 0);
        for d in [0.5, 2.0, 2.1, 40.0] {
            tally(&mut c, d);
        }
        assert_eq!(c, (2, 4));
    }

    #[test]
    fn distance_is_the_largest_in_standard_errors() {
        assert_eq!(distance(&[1.0, 5.0], &[0.0, 1.0], &[0.5, 1.0]), 4.0);
    }
}
