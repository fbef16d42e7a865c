//! The ensemble check of issue 7 ("Remove the damping limit"): what the implicit scheme does to
//! the slope study. Delta-S of one unreinforced run of packing (j) at H = 4.0 N/m (the `random`
//! set's run: linear surface rule fixed at t = 0) with the study's scheme and step
//! ([`Scheme::SecondOrder`], [`DT`]) against the thesis's scheme at the thesis's dt = 1e-6 s,
//! each as an ensemble of copies whose initial positions are perturbed by up to
//! [`PERTURBATION`] per coordinate. Granular flow is chaotic, so the spread of an ensemble is
//! the yardstick: the coarse mean is judged against the reference ensemble's min-max range and
//! against twice the combined standard error of the two means.
//!
//! Every run is one [`RunSpec`] of the study's run machinery ([`run`]); all runs of all arms go
//! through one rayon `par_iter` (longest first), each run sequential and deterministic, so the
//! results do not depend on the thread count.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

use rayon::prelude::*;

use super::study::{self, DT, PERTURBATION};
use crate::stats::{mean_sd, range};
use dem_pages::markdown::Table;
use dem_pages::page::{Page, Provenance, Section};
use dem_pages::plot::{Legend, LinePlot, Scale, Series, Style};
use dem_scene::packing::PackingState;
use dem_scene::scene::Scheme;
use dem_scene::scene::SlidingSplit;
use dem_scene::slope::pattern::Pattern;
use dem_scene::slope::run::{packing_slope, run, Checkpointing};
use dem_scene::slope::spec::{Perturbation, RunResult, RunSpec};
use dem_scene::slope::surface::SurfaceRule;

/// The packing of the check (thesis Fig. 4-3 (j), 350 disks).
pub const PACKING: &str = "packing_j";
/// Drag coefficient of the check, N/m.
pub const H: f64 = 4.0;
/// Run length of the full check, s: the study's 3 s (drag ramped over 1 s, then held).
pub const T_END: f64 = 3.0;
/// Run length of the shortened check (the `#[ignore]`d test and `--quick`), s.
pub const T_END_SHORT: f64 = 1.5;
/// Perturbed copies per arm of the shortened check (the minimum).
pub const COPIES: u64 = 5;
/// Perturbed copies per arm of the full check. Five proved too few for a 3 s run: the first
/// five reference copies averaged 14.30 cm, fifteen 13.9 cm (the sample sd of five is itself
/// uncertain by a third), so the full check runs fifteen.
pub const COPIES_FULL: u64 = 15;
/// The thesis's time step, s.
pub const DT_THESIS: f64 = 1e-6;

/// One ensemble: a scheme at a time step.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    /// Short name (run ids, tables).
    pub name: String,
    /// Scheme.
    pub scheme: Scheme,
    /// Time step, s.
    pub dt: f64,
}

/// What the check runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Packing name (file stem).
    pub packing: String,
    /// Surface rule.
    pub rule: SurfaceRule,
    /// Drag coefficient, N/m.
    pub h: f64,
    /// Run length, s.
    pub t_end: f64,
    /// Copies per arm (seeds 1..=copies, all perturbed).
    pub copies: u64,
    /// Largest displacement per coordinate, m.
    pub amplitude: f64,
    /// The sliding split of every run (default: dissipative, as in the study).
    pub sliding: SlidingSplit,
    /// The reference arm (first) and the arms judged against it.
    pub arms: Vec<Arm>,
}

impl Config {
    /// The check with run length `t_end`: reference = thesis scheme at [`DT_THESIS`]; judged =
    /// the study's second-order scheme at [`DT`] and, with `middle`, the thesis scheme at
    /// 1e-5 s (near its dashpot limit) and the second-order scheme at [`DT`] / 4.
    pub fn new(t_end: f64, middle: bool, copies: u64) -> Self {
        let arm = |scheme: Scheme, dt: f64| Arm {
            name: format!(
                "{}_dt{:.0}us",
                match scheme {
                    Scheme::Thesis => "thesis",
                    Scheme::SecondOrder => "second-order",
                },
                dt * 1e6
            ),
            scheme,
            dt,
        };
        let mut arms = vec![arm(Scheme::Thesis, DT_THESIS), arm(Scheme::SecondOrder, DT)];
        if middle {
            arms.push(arm(Scheme::Thesis, 1e-5));
            arms.push(arm(Scheme::SecondOrder, DT / 4.0));
        }
        Config {
            packing: PACKING.into(),
            rule: SurfaceRule::LinearFixed,
            h: H,
            t_end,
            copies,
            amplitude: PERTURBATION,
            sliding: SlidingSplit::default(),
            arms,
        }
    }

    /// The full check: [`T_END`], with the middle points, [`COPIES_FULL`] copies.
    pub fn full() -> Self {
        Self::new(T_END, true, COPIES_FULL)
    }

    /// The shortened check: [`T_END_SHORT`], reference and the study's step only, [`COPIES`]
    /// copies.
    pub fn short() -> Self {
        Self::new(T_END_SHORT, false, COPIES)
    }

    /// The run of `arm`, copy `copy` (1-based seed).
    pub fn spec(&self, arm: &Arm, copy: u64) -> RunSpec {
        RunSpec {
            id: format!("ensemble{}_{}_copy{copy}", page_suffix(self), arm.name),
            set: "ensemble".into(),
            packing: self.packing.clone(),
            rule: self.rule,
            pattern: Pattern::None,
            kr_over_kn: 0.2,
            breakable: true,
            resists_compression: false,
            h: self.h,
            t_end: self.t_end,
            dt: arm.dt,
            scheme: arm.scheme,
            perturbation: Some(Perturbation {
                seed: copy,
                amplitude: self.amplitude,
            }),
            sliding: self.sliding,
            readings: Default::default(),
            specimen: None,
        }
    }

    /// Every run, arm by arm, copy by copy.
    pub fn specs(&self) -> Vec<RunSpec> {
        self.arms
            .iter()
            .flat_map(|a| (1..=self.copies).map(move |c| self.spec(a, c)))
            .collect()
    }
}

/// Mean, sample standard deviation, smallest and largest of a list.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// Number of values.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

impl Stats {
    /// The statistics of `v` (NaN for an empty list).
    pub fn of(v: &[f64]) -> Self {
        let (mean, sd) = if v.is_empty() {
            (f64::NAN, f64::NAN)
        } else {
            mean_sd(v)
        };
        let (min, max) = range(v.iter().copied()).unwrap_or((f64::NAN, f64::NAN));
        Stats {
            n: v.len(),
            mean,
            sd,
            min,
            max,
        }
    }

    /// Standard error of the mean.
    pub fn se(&self) -> f64 {
        self.sd / (self.n as f64).sqrt()
    }
}

/// One arm's runs and their statistics (over the runs that finished without failure).
#[derive(Clone, Debug)]
pub struct ArmResult {
    /// The arm.
    pub arm: Arm,
    /// Its runs, by copy.
    pub runs: Vec<RunResult>,
    /// Time-averaged Delta-S, m.
    pub time_avg: Stats,
    /// Final Delta-S, m.
    pub end: Stats,
    /// Wall time per run, s.
    pub wall: Stats,
}

impl ArmResult {
    fn new(arm: Arm, runs: Vec<RunResult>) -> Self {
        let ok: Vec<&RunResult> = runs.iter().filter(|r| r.failure.is_none()).collect();
        let pick = |f: fn(&RunResult) -> f64| ok.iter().map(|r| f(r)).collect::<Vec<f64>>();
        ArmResult {
            time_avg: Stats::of(&pick(|r| r.ds_time_avg)),
            end: Stats::of(&pick(|r| r.ds_end)),
            wall: Stats::of(&runs.iter().map(|r| r.wall_s).collect::<Vec<_>>()),
            arm,
            runs,
        }
    }

    /// Runs that stopped early.
    pub fn failures(&self) -> usize {
        self.runs.iter().filter(|r| r.failure.is_some()).count()
    }
}

/// A judged ensemble against the reference, for one quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    /// Judged mean minus reference mean, m.
    pub diff: f64,
    /// Combined standard error `sqrt(se_a^2 + se_ref^2)`, m.
    pub combined_se: f64,
    /// `|diff| <= 2 combined_se`.
    pub within_2se: bool,
    /// The judged mean lies in the reference's `[min, max]`.
    pub within_range: bool,
}

impl Verdict {
    /// `judged` against `reference`.
    pub fn of(judged: &Stats, reference: &Stats) -> Self {
        let diff = judged.mean - reference.mean;
        let combined_se = (judged.se().powi(2) + reference.se().powi(2)).sqrt();
        Verdict {
            diff,
            combined_se,
            within_2se: diff.abs() <= 2.0 * combined_se,
            within_range: judged.mean >= reference.min && judged.mean <= reference.max,
        }
    }
}

/// The outcome of the check.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// What was run.
    pub config: Config,
    /// One per arm, the reference first.
    pub arms: Vec<ArmResult>,
    /// Particles in the packing.
    pub particles: usize,
    /// Surface particles (the linear rule at t = 0 of the unperturbed packing's first copy).
    pub surface: usize,
    /// Surface slope of the packing, degrees.
    pub slope_deg: f64,
    /// Wall time of the whole check, s.
    pub wall_s: f64,
    /// Runs computed by this check (the others were read from its store).
    pub computed: usize,
}

impl Outcome {
    /// The reference arm.
    pub fn reference(&self) -> &ArmResult {
        &self.arms[0]
    }

    /// Verdicts `(time-averaged, final)` of arm `k >= 1` against the reference.
    pub fn verdicts(&self, k: usize) -> (Verdict, Verdict) {
        let (a, r) = (&self.arms[k], self.reference());
        (
            Verdict::of(&a.time_avg, &r.time_avg),
            Verdict::of(&a.end, &r.end),
        )
    }
}

/// Runs the check on `packing`, all runs in parallel (rayon, longest first); `progress` is told
/// each run computed. With a `store` (the CLI's `slopes/ensemble/`), the runs go through the
/// study's result store ([`study::execute`]): a run finished earlier under the same key (spec,
/// packing and the revision of its scheme's arithmetic) is read instead of computed, so a
/// change to the implicit scheme recomputes its arms and not the thesis scheme's at 1e-6 s.
/// Errors if a run returns no result.
pub fn check(
    config: &Config,
    packing: &PackingState,
    store: Option<&Path>,
    progress: &(dyn Fn(&RunResult) + Sync),
) -> Result<Outcome, String> {
    let clock = std::time::Instant::now();
    let specs = config.specs();
    let (results, computed) = match store {
        Some(dir) => {
            let packings = BTreeMap::from([(config.packing.clone(), packing.clone())]);
            let computed = study::execute(&specs, &packings, dir, progress)?;
            let results = study::collect(&specs, &packings, &[dir.to_path_buf()])?;
            (results, computed)
        }
        None => {
            let mut order: Vec<usize> = (0..specs.len()).collect();
            order.sort_by(|&a, &b| {
                let (a, b) = (&specs[a], &specs[b]);
                b.steps().cmp(&a.steps()).then(a.id.cmp(&b.id))
            });
            let mut done: Vec<(usize, RunResult)> = order
                .par_iter()
                .map(|&k| {
                    let s = &specs[k];
                    let r = run(s, packing, Checkpointing::none())
                        .map_err(|e| format!("{}: {e}", s.id))?;
                    progress(&r);
                    Ok((k, r))
                })
                .collect::<Result<_, String>>()?;
            done.sort_by_key(|(k, _)| *k);
            (done.into_iter().map(|(_, r)| r).collect(), specs.len())
        }
    };
    let copies = config.copies as usize;
    let arms = config
        .arms
        .iter()
        .zip(results.chunks(copies.max(1)))
        .map(|(a, runs)| ArmResult::new(a.clone(), runs.to_vec()))
        .collect();
    Ok(Outcome {
        config: config.clone(),
        arms,
        particles: packing.particles.len(),
        surface: results.first().map_or(0, |r| r.surface_initial),
        slope_deg: packing_slope(packing),
        wall_s: clock.elapsed().as_secs_f64(),
        computed,
    })
}

fn cm(x: f64) -> String {
    format!("{:.4}", 100.0 * x)
}

fn scheme_name(s: Scheme) -> &'static str {
    match s {
        Scheme::Thesis => "thesis (lagged dashpots)",
        Scheme::SecondOrder => "second-order (implicit dashpots)",
    }
}

/// Mean wall time per step of an arm, s.
fn per_step(a: &ArmResult) -> f64 {
    let steps = a.runs.first().map_or(0, |r| r.steps).max(1);
    a.wall.mean / steps as f64
}

fn stats_table(o: &Outcome, pick: fn(&ArmResult) -> &Stats) -> String {
    let mut t = Table::new(&[
        "scheme",
        "dt (s)",
        "steps",
        "runs ok",
        "mean (cm)",
        "sd (cm)",
        "min (cm)",
        "max (cm)",
        "wall per run (s)",
        "wall per step (us)",
    ]);
    for a in &o.arms {
        let s = pick(a);
        t.row(vec![
            scheme_name(a.arm.scheme).into(),
            format!("{:.1e}", a.arm.dt),
            a.runs.first().map_or(0, |r| r.steps).to_string(),
            format!("{}/{}", s.n, a.runs.len()),
            cm(s.mean),
            cm(s.sd),
            cm(s.min),
            cm(s.max),
            format!("{:.1}", a.wall.mean),
            format!("{:.0}", 1e6 * per_step(a)),
        ]);
    }
    t.render()
}

fn verdict_table(o: &Outcome) -> String {
    let r = o.reference();
    let mut t = Table::new(&[
        "judged ensemble",
        "quantity",
        "mean - ref. mean (cm)",
        "2 x combined SE (cm)",
        "within 2 SE",
        "ref. min-max (cm)",
        "mean within ref. min-max",
    ]);
    for k in 1..o.arms.len() {
        let a = &o.arms[k];
        let (va, ve) = o.verdicts(k);
        for (q, v, s) in [
            ("time-averaged Delta-S", va, &r.time_avg),
            ("final Delta-S", ve, &r.end),
        ] {
            t.row(vec![
                format!("{}, dt = {:.1e} s", scheme_name(a.arm.scheme), a.arm.dt),
                q.into(),
                format!("{:+.4}", 100.0 * v.diff),
                cm(2.0 * v.combined_se),
                yes(v.within_2se).into(),
                format!("{}-{}", cm(s.min), cm(s.max)),
                yes(v.within_range).into(),
            ]);
        }
    }
    t.render()
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

fn runs_table(o: &Outcome) -> String {
    let mut t = Table::new(&[
        "scheme",
        "dt (s)",
        "copy (seed)",
        "time-averaged Delta-S (cm)",
        "final Delta-S (cm)",
        "wall (s)",
        "failure",
    ]);
    for a in &o.arms {
        for r in &a.runs {
            t.row(vec![
                scheme_name(a.arm.scheme).into(),
                format!("{:.1e}", a.arm.dt),
                r.spec.perturbation.map_or(0, |p| p.seed).to_string(),
                cm(r.ds_time_avg),
                cm(r.ds_end),
                format!("{:.1}", r.wall_s),
                r.failure.clone().unwrap_or_else(|| "none".into()),
            ]);
        }
    }
    t.render()
}

/// Spread of Delta-S(t) across each ensemble at a few times (the growth of the chaotic
/// divergence from the copies' initial perturbation).
fn spread_table(o: &Outcome) -> String {
    let times: Vec<f64> = (1..=((o.config.t_end / 0.25).round() as usize))
        .map(|k| k as f64 * 0.25)
        .collect();
    let mut header = vec!["scheme, dt".to_string()];
    header.extend(
        times
            .iter()
            .map(|t| format!("t = {t:.2} s: mean ± sd (cm)")),
    );
    let mut t = Table::new(&header);
    for a in &o.arms {
        let mut row = vec![format!("{}, {:.1e} s", scheme_name(a.arm.scheme), a.arm.dt)];
        for &tt in &times {
            let v: Vec<f64> = a
                .runs
                .iter()
                .filter(|r| r.failure.is_none())
                .filter_map(|r| sample_at(r, tt))
                .collect();
            let s = Stats::of(&v);
            row.push(format!("{} ± {}", cm(s.mean), cm(s.sd)));
        }
        t.row(row);
    }
    t.render()
}

/// Delta-S at the sample nearest `t` (samples every 0.01 s).
fn sample_at(r: &RunResult, t: f64) -> Option<f64> {
    r.series
        .iter()
        .min_by(|a, b| (a[0] - t).abs().total_cmp(&(b[0] - t).abs()))
        .filter(|s| (s[0] - t).abs() < 0.006)
        .map(|s| s[1])
}

/// Delta-S(t) of each arm as its mean over the finished copies (solid, in the legend) and the
/// band between their least and greatest values (dashed, same colour).
fn figure(o: &Outcome) -> String {
    let mut series = Vec::new();
    // Delta-S rises with time: the lower right is empty.
    let mut style = Style {
        legend: Legend::LowerRight,
        ..Style::default()
    };
    for (k, a) in o.arms.iter().enumerate() {
        let runs: Vec<&RunResult> = a.runs.iter().filter(|r| r.failure.is_none()).collect();
        let Some(first) = runs.first() else { continue };
        let mut mean = Vec::new();
        let mut low = Vec::new();
        let mut high = Vec::new();
        for sample in &first.series {
            let t = sample[0];
            let v: Vec<f64> = runs.iter().filter_map(|r| sample_at(r, t)).collect();
            let s = Stats::of(&v);
            mean.push((t, 100.0 * s.mean));
            low.push((t, 100.0 * s.min));
            high.push((t, 100.0 * s.max));
        }
        let name = match a.arm.scheme {
            Scheme::Thesis => "thesis",
            Scheme::SecondOrder => "2nd order",
        };
        series.push(Series {
            label: format!(
                "{name} {:.1e} s: mean of {}, band min-max",
                a.arm.dt,
                runs.len()
            ),
            points: mean,
        });
        for band in [low, high] {
            style.dashed.push(series.len());
            series.push(Series {
                label: String::new(),
                points: band,
            });
        }
        style.colours.extend([k; 3]);
    }
    LinePlot {
        title: "Delta-S(t) of each ensemble".into(),
        x_label: "t (s)".into(),
        y_label: "Delta-S (cm)".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
    }
    .to_svg_styled(&style)
}

/// The conclusion sentence for the study's arm (index 1), computed from the verdicts.
pub fn conclusion(o: &Outcome) -> String {
    let mut s = String::new();
    let r = o.reference();
    for k in 1..o.arms.len() {
        let a = &o.arms[k];
        let (va, ve) = o.verdicts(k);
        let _ = write!(
            s,
            "{} at dt = {:.1e} s ({} times the thesis's step): the mean time-averaged Delta-S \
             differs from the reference's by {:+.4} cm ({:+.2} % of it), {} twice the combined \
             standard error ({} cm), and lies {} the reference's min-max range; the mean final \
             Delta-S differs by {:+.4} cm ({:+.2} %), {} 2 SE ({} cm), {} the range. ",
            scheme_name(a.arm.scheme),
            a.arm.dt,
            (a.arm.dt / r.arm.dt).round(),
            100.0 * va.diff,
            100.0 * va.diff / r.time_avg.mean,
            if va.within_2se { "within" } else { "outside" },
            cm(2.0 * va.combined_se),
            if va.within_range { "inside" } else { "outside" },
            100.0 * ve.diff,
            100.0 * ve.diff / r.end.mean,
            if ve.within_2se { "within" } else { "outside" },
            cm(2.0 * ve.combined_se),
            if ve.within_range { "inside" } else { "outside" },
        );
    }
    if let Some(a) = o.arms.get(1) {
        let _ = write!(
            s,
            "A run at the study's step took {:.1} times less wall time than one at the thesis's \
             step: {:.0} times fewer steps, each {:.1} times as costly (the implicit solve).",
            r.wall.mean / a.wall.mean,
            a.arm.dt / r.arm.dt,
            per_step(a) / per_step(r)
        );
    }
    s
}

/// What the page and figure names add for a check that is not the default one: `_spring` for
/// the spring sliding split, `_a<amplitude>` (e.g. `_a1e-4`) for another perturbation size.
fn page_suffix(c: &Config) -> String {
    let mut s = String::new();
    if c.sliding == SlidingSplit::Spring {
        s.push_str("_spring");
    }
    if c.amplitude != PERTURBATION {
        s.push_str(&format!("_a{:e}", c.amplitude));
    }
    s
}

/// The page `ensemble.md` (with [`page_suffix`] for a check that is not the default one).
pub fn page(o: &Outcome, prov: &Provenance) -> Page {
    let c = &o.config;
    let r = o.reference();
    let mut setup = Section::new("Setup");
    let length = if (c.t_end - T_END).abs() < 1e-12 {
        format!(
            "Run length {} s, as in the study (the 1 s drag ramp, then held).",
            c.t_end
        )
    } else {
        format!(
            "Run length {} s, shortened from the study's {} s alike for every ensemble (the 1 s \
             drag ramp, then {} s held).",
            c.t_end,
            T_END,
            (c.t_end - 1.0).max(0.0)
        )
    };
    let judged: Vec<String> = o.arms[1..]
        .iter()
        .map(|a| format!("{} at dt = {:.1e} s", scheme_name(a.arm.scheme), a.arm.dt))
        .collect();
    setup.push(&format!(
        "Packing `{}` ({} disks, surface slope {:.2} deg), unreinforced, drag H = {} N/m, surface \
         rule `{}` (the linear rule of thesis 5.2.2 evaluated at t = 0 and kept, as the study's \
         `random` set uses for this packing; {} surface particles). Each ensemble is {} copies of \
         the packing with every centre coordinate moved by `a u`, u uniform in [-1, 1), \
         a = {:.0e} m, seeds 1 to {} (the same initial states in every ensemble). Sliding \
         contacts: {}. {length}\n\n\
         Reference: the thesis's scheme (section 3.7: full-step start, onset by increment, \
         dashpots lagged by half a step) at the thesis's dt = {:.0e} s. Judged: {}. The study \
         runs the second-order scheme (half-step start, onset at the overlap force, dashpots and \
         global damping solved by the L-stable three-stage SDIRK method, sliding forces \
         corrected once at the solved velocity) at dt = {:.0e} s.\n\n\
         Delta-S is the cumulative mean path length of the surface particles (thesis 5.2.1); its \
         time average is over [0, t_end]. Wall times are per run, with all runs of the check \
         sharing the machine's cores (and whatever else ran on it), so they compare the arms \
         only roughly; the whole check took {:.0} s of wall time, for the {} of its {} runs \
         computed then (the others read from the runs it stores, computed earlier with the \
         same revision of their scheme's arithmetic).",
        c.packing,
        o.particles,
        o.slope_deg,
        c.h,
        c.rule.name(),
        o.surface,
        c.copies,
        c.amplitude,
        c.copies,
        match c.sliding {
            SlidingSplit::Spring => "the spring carries the Coulomb limit, the dashpot is off (`Coulomb`, the Cundall-Strack split, `--sliding spring`; it creates stored energy when the dashpot carries a contact over the limit)",
            SlidingSplit::Dissipative => "the spring only unloads to the limit, the dashpot carries the rest (`DissipativeCoulomb`, the study's split: it cannot create energy)",
        },
        r.arm.dt,
        judged.join("; "),
        DT,
        o.wall_s,
        o.computed,
        c.specs().len(),
    ));
    let mut results = Section::new("Results");
    results.push(&format!(
        "Time-averaged Delta-S over [0, {} s]:\n\n{}",
        c.t_end,
        stats_table(o, |a| &a.time_avg)
    ));
    results.push(&format!(
        "Final Delta-S, at t = {} s:\n\n{}",
        c.t_end,
        stats_table(o, |a| &a.end)
    ));
    results.push(&format!(
        "Each judged ensemble against the reference (thesis scheme, dt = {:.0e} s). The \
         combined standard error is `sqrt(sd_a^2/n_a + sd_ref^2/n_ref)`.\n\n{}",
        r.arm.dt,
        verdict_table(o)
    ));
    results.push(&format!("**Conclusion.** {}", conclusion(o)));
    let mut detail = Section::new("Every run");
    detail.push(&runs_table(o));
    detail.push(&format!(
        "Delta-S(t) across each ensemble (mean ± sample sd over its copies): the spread grows \
         from the {:e} m perturbation as the flow develops.\n\n{}",
        o.config.amplitude,
        spread_table(o)
    ));
    let suffix = page_suffix(&o.config);
    detail.figure(
        &format!("figures/ensemble{suffix}_delta_s.svg"),
        "Delta-S(t) of every run of every ensemble",
        figure(o),
    );
    let mut markdown = format!(
        "# Ensemble check: Delta-S of the slope study, implicit scheme at the study's dt \
         against the thesis scheme at dt = 1e-6 s\n\nGenerated by `{}` at revision `{}` \
         (kernel numerics `{}`; thesis scheme `{}`). Do not edit by hand.\n\n",
        prov.command,
        prov.revision,
        dem_kernel::NUMERICS,
        dem_kernel::EXPLICIT_NUMERICS
    );
    let mut figures = Vec::new();
    for s in [setup, results, detail] {
        markdown.push_str(&s.markdown);
        figures.extend(s.figures);
    }
    Page {
        file: format!("ensemble{suffix}.md"),
        markdown,
        figures,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdicts_and_stats() {
        let r = Stats::of(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!((r.min, r.max, r.mean), (1.0, 5.0, 3.0));
        let a = Stats::of(&[3.5, 3.6, 3.4, 3.5, 3.5]);
        let v = Verdict::of(&a, &r);
        assert!(v.within_range && v.within_2se);
        let far = Stats::of(&[9.0, 9.1, 8.9, 9.0, 9.0]);
        let v = Verdict::of(&far, &r);
        assert!(!v.within_range && !v.within_2se);
    }

    #[test]
    fn pages_of_other_checks_get_their_own_names() {
        let mut c = Config::full();
        assert_eq!(page_suffix(&c), "");
        c.sliding = SlidingSplit::Spring;
        assert_eq!(page_suffix(&c), "_spring");
        c.amplitude = 1e-4;
        assert_eq!(page_suffix(&c), "_spring_a1e-4");
    }

    #[test]
    fn config_names_distinct_runs() {
        let c = Config::full();
        let runs = 4 * COPIES_FULL as usize;
        let mut ids: Vec<String> = c.specs().iter().map(|s| s.id.clone()).collect();
        assert_eq!(ids.len(), runs);
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), runs);
        assert!(c.specs().iter().all(|s| s.perturbation.is_some()));
    }
}
