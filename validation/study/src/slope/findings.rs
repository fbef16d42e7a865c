//! The side-by-side table: each finding the thesis states (quotes from
//! [`dem_oracles::thesis_quotes`]) beside the same quantity computed from our runs, and, where
//! the study's runs were repeated on perturbed copies of their packings
//! ([`super::study::uncertainty_copies`]), the distribution of one realisation and a verdict.
//!
//! A finding is a statistic of a whole set of runs (a fit over packings, a range over patterns,
//! a count), so its uncertainty is taken over *realisations* of the study: every run replaced
//! by its copy k (the same spec, positions perturbed with seed k), or by its run on another
//! specimen set (other heaps, [`super::study::specimen_runs`]); the finding is computed on each
//! realisation whose runs it reads are all present.
//! The thesis's number is one realisation of its model, so it is held against the distribution
//! of one of ours ([`OneRealisation`]: the study's runs, every complete set of copies and every
//! complete other specimen set, their mean and sample sd), the same yardstick in every table
//! of the page.

use dem_oracles::thesis_quotes as q;

use super::analysis::{at_drag, baseline, change_vs_unreinforced, most_reducing, percent};
use super::study::{on_specimen, uncertainty_copy, SPECIMEN_SEEDS, UNCERTAINTY_COPIES};
use crate::stats::{fit, fit_origin, mean_sd, range};
use dem_pages::markdown::Table;
use dem_scene::slope::pattern::Pattern;
use dem_scene::slope::spec::{RunResult, RunSpec};

/// How a finding's numbers are printed.
#[derive(Clone, Copy)]
pub(super) enum Shape {
    /// `a x slope`, the fit through the origin.
    FitOrigin,
    /// `a x slope + b`.
    Fit,
    /// A range `lo to hi` with a unit, numbers to `decimals` places.
    Range { unit: &'static str, decimals: usize },
    /// A count of runs.
    Count,
}

/// One row: what the thesis states and how to compute it from a set of runs.
pub(super) struct Finding {
    pub(super) name: &'static str,
    /// The thesis's statement as printed.
    pub(super) quote: String,
    /// The thesis's numbers, in the order [`Finding::values`] returns ours.
    pub(super) thesis: Vec<f64>,
    pub(super) shape: Shape,
    /// The (set, H) whose runs the finding reads.
    pub(super) reads: &'static [(&'static str, f64)],
    /// Our numbers from one realisation of the study (`None`: runs missing).
    pub(super) values: fn(&[RunResult]) -> Option<Vec<f64>>,
    /// Extra text after our numbers (the unperturbed study only).
    note: fn(&[RunResult]) -> String,
}

/// The runs of `set` at drag `h` that finished.
pub(super) fn of_set<'a>(all: &'a [RunResult], set: &str, h: f64) -> Vec<&'a RunResult> {
    all.iter()
        .filter(|r| r.spec.set == set && r.spec.h == h && r.failure.is_none())
        .collect()
}

/// Percent changes by reinforcement of the reinforced runs among `runs`.
pub(super) fn changes(all: &[RunResult], runs: &[&RunResult]) -> Vec<f64> {
    runs.iter()
        .filter(|r| r.spec.pattern != Pattern::None)
        .filter_map(|r| change_vs_unreinforced(all, r))
        .collect()
}

/// The reinforced runs among `runs` whose `<dS>` is their unreinforced run's to the bit: a net
/// with no spring, or springs that carry no load, leave the run as it was, and such a run
/// counts as "not reduced" though reinforcement did nothing. Named with why.
pub(super) fn unchanged_by_reinforcement(all: &[RunResult], runs: &[&RunResult]) -> Vec<String> {
    runs.iter()
        .filter(|r| r.spec.pattern != Pattern::None)
        .filter(|r| baseline(all, r).is_some_and(|b| b.ds_time_avg == r.ds_time_avg))
        .map(|r| {
            format!(
                "{} {}: {}",
                r.spec.packing,
                r.spec.pattern.label(),
                if r.springs == 0 {
                    "no spring".to_string()
                } else {
                    format!(
                        "{} springs, largest tension {:.1e} N",
                        r.springs, r.max_tension
                    )
                }
            )
        })
        .collect()
}

/// Percent change of `<dS>` of each run of `set` at drag `h` against the same run at `from`.
pub(super) fn drag_increases(all: &[RunResult], set: &str, h: f64, from: f64) -> Vec<f64> {
    of_set(all, set, h)
        .iter()
        .filter_map(|r| at_drag(all, r, from).map(|b| percent(r.ds_time_avg, b.ds_time_avg)))
        .collect()
}

fn unreinforced(runs: &[&RunResult]) -> Vec<(f64, f64)> {
    runs.iter()
        .filter(|r| r.spec.pattern == Pattern::None)
        .map(|r| (r.slope_deg, 100.0 * r.ds_time_avg))
        .collect()
}

fn span(values: Vec<f64>) -> Option<Vec<f64>> {
    range(values).map(|(a, b)| vec![a, b])
}

fn negative_range(r: (f64, f64)) -> Vec<f64> {
    vec![-r.1, -r.0]
}

/// A range of percentages.
const PERCENT: Shape = Shape::Range {
    unit: " %",
    decimals: 1,
};

const ENV32: &[(&str, f64)] = &[("identical-envelope", 3.2)];
const ENV40: &[(&str, f64)] = &[("identical-envelope", 4.0)];
const ENV: &[(&str, f64)] = &[("identical-envelope", 3.2), ("identical-envelope", 4.0)];
const LIN40: &[(&str, f64)] = &[("identical-linear", 4.0)];
const LIN: &[(&str, f64)] = &[("identical-linear", 4.0), ("identical-linear", 4.4)];
const RANDOM: &[(&str, f64)] = &[("random", 4.0)];

fn nothing(_: &[RunResult]) -> String {
    String::new()
}

/// A reduction by reinforcement that the thesis quotes as `-hi to -lo %` from `quoted =
/// (lo, hi)`.
fn reduction(
    name: &'static str,
    quoted: (f64, f64),
    reads: &'static [(&'static str, f64)],
    values: fn(&[RunResult]) -> Option<Vec<f64>>,
) -> Finding {
    Finding {
        name,
        quote: format!("-{} to -{} %", quoted.1, quoted.0),
        thesis: negative_range(quoted),
        shape: PERCENT,
        reads,
        values,
        note: nothing,
    }
}

/// Every finding of the side-by-side table, in its order.
pub(super) fn findings() -> Vec<Finding> {
    vec![
        Finding {
            name: "Delta-S vs slope, unreinforced identical packings, H = 3.2 (6, Fig. 5-27)",
            quote: format!("{} x slope (cm, deg)", q::FIT_H32_SLOPE),
            thesis: vec![q::FIT_H32_SLOPE],
            shape: Shape::FitOrigin,
            reads: ENV32,
            values: |all| {
                fit_origin(&unreinforced(&of_set(all, "identical-envelope", 3.2))).map(|a| vec![a])
            },
            note: |_| " (fit through 0)".into(),
        },
        Finding {
            name: "Delta-S vs slope, H = 4.0 (6, Fig. 5-30)",
            quote: format!("{} x slope + {}", q::FIT_H40.0, q::FIT_H40.1),
            thesis: vec![q::FIT_H40.0, q::FIT_H40.1],
            shape: Shape::Fit,
            reads: ENV40,
            values: |all| {
                fit(&unreinforced(&of_set(all, "identical-envelope", 4.0))).map(|(a, b)| vec![a, b])
            },
            note: nothing,
        },
        reduction(
            "change by reinforcement, envelope rule, H = 3.2 (5.2.2, Fig. 5-28)",
            q::REDUCTION_H32,
            ENV32,
            |all| span(changes(all, &of_set(all, "identical-envelope", 3.2))),
        ),
        reduction(
            "... on the 8.7 degree packing",
            q::REDUCTION_H32_LOWEST_SLOPE,
            ENV32,
            |all| {
                let low: Vec<&RunResult> = of_set(all, "identical-envelope", 3.2)
                    .into_iter()
                    .filter(|r| r.spec.packing == "packing_j_bf057")
                    .collect();
                span(changes(all, &low))
            },
        ),
        reduction(
            "change by reinforcement, envelope rule, H = 4.0 (5.2.2, Fig. 5-31)",
            q::REDUCTION_H40,
            ENV40,
            |all| span(changes(all, &of_set(all, "identical-envelope", 4.0))),
        ),
        Finding {
            note: |all| {
                format!(
                    "; best pattern per run: {}",
                    best_patterns(
                        all,
                        &of_set(all, "identical-envelope", 3.2),
                        &of_set(all, "identical-envelope", 4.0)
                    )
                )
            },
            ..reduction(
                "25 % deep and 50 % shallow, most effective (6)",
                q::REDUCTION_BEST_PATTERNS,
                ENV,
                |all| {
                    let mut runs = of_set(all, "identical-envelope", 3.2);
                    runs.extend(of_set(all, "identical-envelope", 4.0));
                    runs.retain(|r| matches!(r.spec.pattern, Pattern::Deep25 | Pattern::Shallow50));
                    span(changes(all, &runs))
                },
            )
        },
        Finding {
            name: "+25 % drag (3.2 -> 4.0), envelope rule (5.2.2, Fig. 5-32)",
            quote: format!(
                "+{} to +{} %",
                q::INCREASE_25_PERCENT_DRAG.0,
                q::INCREASE_25_PERCENT_DRAG.1
            ),
            thesis: vec![q::INCREASE_25_PERCENT_DRAG.0, q::INCREASE_25_PERCENT_DRAG.1],
            shape: PERCENT,
            reads: ENV,
            values: |all| span(drag_increases(all, "identical-envelope", 4.0, 3.2)),
            note: nothing,
        },
        Finding {
            name: "maximum spring force, K_r = 100 K_n (5.2.2, Fig. 5-29)",
            quote: format!("{} to {} N", q::MAX_SPRING_FORCE.0, q::MAX_SPRING_FORCE.1),
            thesis: vec![q::MAX_SPRING_FORCE.0, q::MAX_SPRING_FORCE.1],
            shape: Shape::Range {
                unit: " N",
                decimals: 2,
            },
            reads: ENV,
            values: |all| {
                let mut runs = of_set(all, "identical-envelope", 3.2);
                runs.extend(of_set(all, "identical-envelope", 4.0));
                span(
                    runs.iter()
                        .filter(|r| r.springs > 0)
                        .map(|r| r.max_tension)
                        .collect(),
                )
            },
            note: nothing,
        },
        reduction(
            "linear rule, 8.7 and 12.9 deg: change by reinforcement (5.2.2, Fig. 5-24)",
            q::REDUCTION_LINEAR_RULE,
            LIN40,
            |all| {
                let low: Vec<&RunResult> = of_set(all, "identical-linear", 4.0)
                    .into_iter()
                    .filter(|r| r.spec.packing != "packing_j")
                    .collect();
                span(changes(all, &low))
            },
        ),
        Finding {
            name: "+10 % drag (4.0 -> 4.4), linear rule (5.2.2, Fig. 5-25)",
            quote: format!(
                "+{} to +{} % (one -{} %)",
                q::INCREASE_10_PERCENT_DRAG.0,
                q::INCREASE_10_PERCENT_DRAG.1,
                -q::DECREASE_10_PERCENT_DRAG_12_9
            ),
            thesis: vec![
                q::DECREASE_10_PERCENT_DRAG_12_9,
                q::INCREASE_10_PERCENT_DRAG.1,
            ],
            shape: PERCENT,
            reads: LIN,
            values: |all| span(drag_increases(all, "identical-linear", 4.4, 4.0)),
            note: nothing,
        },
        Finding {
            name: "random packings: runs where reinforcement reduced Delta-S (6)",
            quote: format!(
                "{} of {}",
                q::RANDOM_REDUCED_RUNS.0,
                q::RANDOM_REDUCED_RUNS.1
            ),
            thesis: vec![q::RANDOM_REDUCED_RUNS.0 as f64],
            shape: Shape::Count,
            reads: RANDOM,
            values: |all| {
                let rc = changes(all, &of_set(all, "random", 4.0));
                (!rc.is_empty()).then(|| vec![rc.iter().filter(|&&c| c < 0.0).count() as f64])
            },
            note: |all| {
                let runs = of_set(all, "random", 4.0);
                let rc = changes(all, &runs);
                let r = range(rc.iter().copied())
                    .map_or("–".into(), |(a, b)| format!("{a:.1} to {b:.1} %"));
                let same = unchanged_by_reinforcement(all, &runs);
                let reduced = rc.iter().filter(|&&c| c < 0.0).count();
                let can_differ = rc.len() - same.len();
                if same.is_empty() {
                    format!(" of {} ({r})", rc.len())
                } else {
                    format!(
                        " of {} ({r}); {} cannot differ from their unreinforced run, bit for \
                         bit the same ({}): {reduced} of the {can_differ} that can",
                        rc.len(),
                        same.len(),
                        same.join("; ")
                    )
                }
            },
        },
    ]
}

/// Our numbers `v` in the finding's shape, each with its standard error where `se` is given.
pub(super) fn format(shape: Shape, v: &[f64], se: Option<&[f64]>) -> String {
    let num = |i: usize, d: usize| match se {
        Some(se) => format!("{:.d$} ± {:.d$}", v[i], se[i]),
        None => format!("{:.d$}", v[i]),
    };
    match (shape, v.len()) {
        (Shape::FitOrigin, 1) if se.is_some() => format!("({}) x slope", num(0, 3)),
        (Shape::FitOrigin, 1) => format!("{} x slope", num(0, 3)),
        (Shape::Fit, 2) if se.is_some() => format!("({}) x slope + ({})", num(0, 3), num(1, 2)),
        (Shape::Fit, 2) => format!(
            "{} x slope {} {:.2}",
            num(0, 3),
            if v[1] < 0.0 { "-" } else { "+" },
            v[1].abs()
        ),
        (Shape::Range { unit, decimals }, 2) => {
            format!("{} to {}{unit}", num(0, decimals), num(1, decimals))
        }
        (Shape::Count, 1) => num(0, if se.is_some() { 1 } else { 0 }),
        _ => "–".into(),
    }
}

/// Where a realisation of the study comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Origin {
    /// Copy k ([`uncertainty_copy`]) of every run: the study's heaps, perturbed by 1e-4 m.
    Copy,
    /// Every run on the packings of another specimen set ([`on_specimen`]): other heaps of
    /// the same generation, settling and targets.
    Specimen,
}

/// The realisations a finding can be computed on besides the study's own runs: for each copy
/// seed, copy k ([`uncertainty_copy`]) of every study run it reads, and for each other
/// specimen set ([`SPECIMEN_SEEDS`]) every such run on that set's packings ([`on_specimen`]),
/// where all of them are present.
pub(super) fn realisations(
    all: &[RunResult],
    reads: &[(&str, f64)],
) -> Vec<(Origin, Vec<RunResult>)> {
    let base: Vec<RunResult> = study_runs(all)
        .into_iter()
        .filter(|r| reads.iter().any(|&(s, h)| r.spec.set == s && r.spec.h == h))
        .collect();
    let complete = |variant: &dyn Fn(&RunSpec) -> RunSpec| -> Option<Vec<RunResult>> {
        base.iter()
            .map(|b| {
                let v = variant(&b.spec);
                all.iter().find(|r| r.spec == v).cloned()
            })
            .collect()
    };
    let copies = (1..=UNCERTAINTY_COPIES)
        .filter_map(|seed| complete(&|s| uncertainty_copy(s, seed)))
        .map(|runs| (Origin::Copy, runs));
    let specimens = SPECIMEN_SEEDS
        .into_iter()
        .filter_map(|seed| complete(&|s| on_specimen(s, seed)))
        .map(|runs| (Origin::Specimen, runs));
    copies.chain(specimens).collect()
}

/// Verdict of the thesis's numbers against the distribution of one of our realisations.
fn verdict(thesis: &[f64], ours: &OneRealisation) -> &'static str {
    let each = |ok: &dyn Fn(usize) -> bool| (0..thesis.len()).all(ok);
    if ours.distance(thesis) <= WITHIN_SD {
        "within 2 sd of one realisation"
    } else if each(&|i| thesis[i].signum() == ours.mean[i].signum()) {
        "same sign, differs in size"
    } else {
        "contradicts (a sign differs)"
    }
}

/// The study's own runs of `all`: no perturbed copy, no run on another specimen set.
pub(super) fn study_runs(all: &[RunResult]) -> Vec<RunResult> {
    all.iter()
        .filter(|r| r.spec.perturbation.is_none() && r.spec.specimen.is_none())
        .cloned()
        .collect()
}

/// The distribution of one realisation of a finding: over every realisation there is, the
/// study's own runs, each complete set of copies and each other specimen set, the mean and the
/// sample sd of one realisation (the yardstick of the whole page: the thesis's number is one
/// realisation too).
pub(super) struct OneRealisation {
    /// Mean over the realisations, per number of the finding.
    pub(super) mean: Vec<f64>,
    /// Sample sd of one realisation, per number.
    pub(super) sd: Vec<f64>,
    /// How many realisations (the study's runs, the copies and the other specimens).
    pub(super) n: usize,
    /// How many of them are other specimen sets.
    pub(super) specimens: usize,
    /// The largest over the numbers of the sd over the study's runs and the other specimens
    /// divided by the sd over the study's runs and their copies (`None`: fewer than two of
    /// either, or no spread among the copies).
    pub(super) specimens_over_copies: Option<f64>,
}

impl OneRealisation {
    /// How far `v` is from the mean, in sd of one realisation: the largest over the numbers.
    pub(super) fn distance(&self, v: &[f64]) -> f64 {
        distance(v, &self.mean, &self.sd)
    }
}

/// The largest `|v_i - t_i| / sd_i`.
pub(super) fn distance(v: &[f64], t: &[f64], sd: &[f64]) -> f64 {
    v.iter()
        .zip(t)
        .zip(sd)
        .map(|((v, t), sd)| (v - t).abs() / sd)
        .fold(0.0, f64::max)
}

/// [`OneRealisation`] of finding `f` over the runs of `all` (`None` with fewer than three
/// realisations, or without the study's own runs).
pub(super) fn one_realisation(all: &[RunResult], f: &Finding) -> Option<OneRealisation> {
    let own = (f.values)(&study_runs(all)).filter(|v| v.len() == f.thesis.len())?;
    let values: Vec<(Option<Origin>, Vec<f64>)> = std::iter::once((None, own))
        .chain(
            realisations(all, f.reads)
                .iter()
                .filter_map(|(origin, runs)| Some((Some(*origin), (f.values)(runs)?)))
                .filter(|(_, v)| v.len() == f.thesis.len()),
        )
        .collect();
    // Per number, the mean and sample sd over the realisations `keep` admits, and their count.
    let stats = |keep: &dyn Fn(Option<Origin>) -> bool| -> (Vec<(f64, f64)>, usize) {
        let kept: Vec<&Vec<f64>> = values
            .iter()
            .filter(|(o, _)| keep(*o))
            .map(|(_, v)| v)
            .collect();
        let per_number = (0..f.thesis.len())
            .map(|i| mean_sd(&kept.iter().map(|v| v[i]).collect::<Vec<f64>>()))
            .collect();
        (per_number, kept.len())
    };
    let (all_of_them, n) = stats(&|_| true);
    let (of_copies, copies) = stats(&|o| o != Some(Origin::Specimen));
    let (of_specimens, with_specimens) = stats(&|o| o != Some(Origin::Copy));
    let specimens_over_copies = (copies >= 3 && with_specimens >= 3)
        .then(|| {
            of_copies
                .iter()
                .zip(&of_specimens)
                .map(|(&(_, c), &(_, s))| (c > 0.0).then_some(s / c))
                .collect::<Option<Vec<f64>>>()
        })
        .flatten()
        .map(|ratios| ratios.into_iter().fold(0.0, f64::max));
    (n >= 3).then(|| {
        let (mean, sd) = all_of_them.into_iter().unzip();
        OneRealisation {
            mean,
            sd,
            n,
            // The study's own runs count among both groups.
            specimens: with_specimens - 1,
            specimens_over_copies,
        }
    })
}

/// The criterion of the page: within this many sd of one realisation.
pub(super) const WITHIN_SD: f64 = 2.0;

/// The chance that one number of a realisation falls outside [`WITHIN_SD`] sd of its
/// distribution's mean, were that distribution normal: `erfc(2 / sqrt 2)` = 4.55 %.
pub(super) const OUTSIDE_BY_CHANCE: f64 = 0.0455;

/// What the page's yardstick judges: findings with a distribution of one realisation, their
/// numbers, and how many of those findings would read "differs" by chance alone were our
/// model the thesis's (each number outside with [`OUTSIDE_BY_CHANCE`], independently).
pub(super) struct Comparisons {
    pub(super) findings: usize,
    pub(super) numbers: usize,
    pub(super) by_chance: f64,
}

/// [`Comparisons`] of the runs in `all`.
pub(super) fn comparisons(all: &[RunResult]) -> Comparisons {
    let judged: Vec<usize> = findings()
        .iter()
        .filter(|f| one_realisation(all, f).is_some())
        .map(|f| f.thesis.len())
        .collect();
    Comparisons {
        findings: judged.len(),
        numbers: judged.iter().sum(),
        by_chance: judged
            .iter()
            .map(|&k| 1.0 - (1.0 - OUTSIDE_BY_CHANCE).powi(k as i32))
            .sum(),
    }
}

/// The Markdown table; with copies in `all`, the distribution of one realisation and a
/// verdict; then how many comparisons it makes and what the criterion lets through by chance.
pub fn table(all: &[RunResult]) -> String {
    let base = study_runs(all);
    let mut t = Table::new(&[
        "finding (section)",
        "thesis (quote)",
        "ours (the study's runs)",
        "ours, one realisation (mean ± sd over the study's runs, their copies and the other specimens)",
        "sd over specimens / over copies",
        "sd from the thesis",
        "verdict",
    ]);
    for f in findings() {
        let ours = (f.values)(&base).map_or("– (runs missing)".into(), |v| {
            format!("{}{}", format(f.shape, &v, None), (f.note)(&base))
        });
        let (spread, ratio, distance, verdict) = match one_realisation(all, &f) {
            None => (
                "not run yet (`dem slopes --uncertainty`)".to_string(),
                "–".to_string(),
                "–".to_string(),
                "–".to_string(),
            ),
            Some(one) => (
                format!(
                    "{} ({} realisations, {} of them other specimens)",
                    format(f.shape, &one.mean, Some(&one.sd)),
                    one.n,
                    one.specimens
                ),
                one.specimens_over_copies
                    .map_or("–".into(), |r| format!("{r:.1}")),
                format!("{:.1}", one.distance(&f.thesis)),
                verdict(&f.thesis, &one).to_string(),
            ),
        };
        t.row(vec![
            f.name.into(),
            f.quote,
            ours,
            spread,
            ratio,
            distance,
            verdict,
        ]);
    }
    let mut out = t.render();
    let Comparisons {
        findings: findings_judged,
        numbers,
        by_chance,
    } = comparisons(all);
    if findings_judged > 0 {
        out.push_str(&format!(
            "\nComparisons: {findings_judged} findings, {numbers} numbers, each judged within \
             {WITHIN_SD} sd of one realisation. Were our model the thesis's, each number would \
             fall outside by chance with probability {:.1} % (a normal spread), so about {:.1} \
             of the {findings_judged} findings would read \"differs\" by chance alone; and a \
             criterion this wide lets through any reading whose mean lies within 2 sd of the \
             thesis's number, so two readings closer than that are not told apart by it.\n",
            100.0 * OUTSIDE_BY_CHANCE,
            by_chance
        ));
    }
    out
}

fn best_patterns(all: &[RunResult], a: &[&RunResult], b: &[&RunResult]) -> String {
    let out: Vec<String> = [a, b]
        .into_iter()
        .filter_map(|runs| Some((runs.first()?.spec.h, most_reducing(all, runs))))
        .flat_map(|(h, best)| {
            best.into_iter()
                .map(move |(p, pat, c)| format!("{p} H={h}: {} ({c:.0} %)", pat.label()))
        })
        .collect();
    if out.is_empty() {
        "–".into()
    } else {
        out.join("; ")
    }
}

/// A synthetic identical-envelope study at H = 3.2 for tests, built on a stored run: the three
/// packings (index k: 8.6, 12.9, 16.3 deg) with `patterns`, `<dS>` in m from `ds(seed, k,
/// slope, pattern)` (`None`: the run left out); seed 0 is the study's run, seeds 1..=5 its
/// copies ([`uncertainty_copy`]).
#[cfg(test)]
pub(super) fn synthetic_envelope_study(
    patterns: &[Pattern],
    ds: impl Fn(u64, usize, f64, Pattern) -> Option<f64>,
) -> Vec<RunResult> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../slopes/runs/identical-envelope_packing_j_none_H3.2.json"
    );
    let text = std::fs::read_to_string(path).expect("a stored run");
    let template: RunResult = serde_json::from_str(&text).expect("a run result");
    let mut all = Vec::new();
    for seed in 0..=UNCERTAINTY_COPIES {
        for (k, (packing, slope)) in [
            ("packing_j_bf057", 8.6),
            ("packing_j_bf025", 12.9),
            ("packing_j", 16.3),
        ]
        .into_iter()
        .enumerate()
        {
            for &pattern in patterns {
                let Some(value) = ds(seed, k, slope, pattern) else {
                    continue;
                };
                let mut r = template.clone();
                r.spec.packing = packing.into();
                r.spec.pattern = pattern;
                r.slope_deg = slope;
                r.ds_time_avg = value;
                if seed > 0 {
                    r.spec = uncertainty_copy(&r.spec, seed);
                }
                all.push(r);
            }
        }
    }
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three unreinforced runs on the line Delta-S = 0.52 x slope (cm, deg), the thesis's
    /// H = 3.2 fit, with five copies each scattered by +-1 %; `missing_copy` (seed, packing)
    /// leaves one copy out.
    fn study(missing_copy: Option<(u64, usize)>) -> Vec<RunResult> {
        synthetic_envelope_study(&[Pattern::None], |seed, k, slope, _| {
            let scatter = 1.0 + 0.01 * (((seed * 7 + k as u64 * 3) % 5) as f64 - 2.0) / 2.0;
            (missing_copy != Some((seed, k)))
                .then_some(0.0052 * slope * if seed == 0 { 1.0 } else { scatter })
        })
    }

    /// The H = 3.2 fit's row of `table`, which must give the study's own fit, 0.520.
    fn own_fit_row(table: &str) -> &str {
        let row = table
            .lines()
            .find(|l| l.contains("H = 3.2 (6, Fig. 5-27)"))
            .expect("the H = 3.2 fit row");
        assert!(row.contains("0.520 x slope (fit through 0)"), "{row}");
        row
    }

    #[test]
    fn findings_carry_one_realisations_distribution_and_a_verdict() {
        let table = table(&study(None));
        let row = own_fit_row(&table);
        assert!(
            row.contains("(6 realisations, 0 of them other specimens)")
                && row.contains("within 2 sd of one realisation"),
            "{row}"
        );
        let other = table
            .lines()
            .find(|l| l.contains("Fig. 5-31"))
            .expect("the H = 4.0 change row");
        assert!(
            other.contains("– (runs missing)") && other.contains("not run"),
            "{other}"
        );
        // A realisation that lacks one run's copy is left out, not computed on two runs.
        let partial = super::table(&study(Some((3, 1))));
        assert!(
            partial.contains("(5 realisations, 0 of them other specimens)"),
            "{partial}"
        );
        assert!(
            partial.contains("Comparisons: 1 findings, 1 numbers"),
            "{partial}"
        );
    }

    /// Runs on other specimen sets are realisations of their own: counted apart, their spread
    /// set beside the copies', and never taken for the study's own runs.
    #[test]
    fn other_specimens_widen_one_realisation_and_stay_out_of_the_study_runs() {
        let mut all = study(None);
        let own: Vec<RunResult> = study_runs(&all);
        for (j, seed) in SPECIMEN_SEEDS.into_iter().enumerate() {
            for r in &own {
                let mut s = r.clone();
                s.spec = on_specimen(&r.spec, seed);
                // Other heaps: +-10 % instead of the copies' +-1 %.
                s.ds_time_avg *= 1.0 + 0.1 * (j as f64 - 1.5) / 1.5;
                all.push(s);
            }
        }
        assert_eq!(study_runs(&all).len(), own.len());
        let table = table(&all);
        let row = own_fit_row(&table);
        assert!(
            row.contains("(10 realisations, 4 of them other specimens)"),
            "{row}"
        );
        let f = findings()
            .into_iter()
            .find(|f| f.name.contains("H = 3.2 (6, Fig. 5-27)"))
            .unwrap();
        let one = one_realisation(&all, &f).unwrap();
        let ratio = one.specimens_over_copies.unwrap();
        assert!(ratio > 5.0, "{ratio}");
        // A specimen set that lacks a run is left out whole.
        all.retain(|r| r.spec.id != on_specimen(&own[0].spec, SPECIMEN_SEEDS[0]).id);
        assert_eq!(one_realisation(&all, &f).unwrap().specimens, 3);
    }

    /// A reinforced run whose time average is its unreinforced run's to the bit is named (it
    /// cannot differ), one that differs by a rounding is not.
    #[test]
    fn runs_reinforcement_leaves_alone_are_named() {
        let all = synthetic_envelope_study(&[Pattern::None, Pattern::Net], |seed, k, s, p| {
            let base = 0.01 * s;
            (seed == 0).then_some(match (k, p) {
                (1, Pattern::Net) => base,
                (2, Pattern::Net) => base * (1.0 + f64::EPSILON),
                (_, Pattern::Net) => 0.5 * base,
                _ => base,
            })
        });
        let runs: Vec<&RunResult> = all.iter().collect();
        let same = unchanged_by_reinforcement(&all, &runs);
        assert_eq!(same.len(), 1, "{same:?}");
        assert!(same[0].contains("net"), "{same:?}");
    }

    /// The chance a normal number lies beyond 2 sd, `1 - 2 int_0^2 phi`, by Simpson's rule
    /// on the standard normal density: the constant to its printed digits.
    #[test]
    fn outside_by_chance_is_the_normal_tail_beyond_two_sd() {
        let phi = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let n = 1000;
        let h = WITHIN_SD / n as f64;
        let inner: f64 = (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * phi(i as f64 * h)
            })
            .sum::<f64>()
            * h
            / 3.0;
        let tail = 1.0 - 2.0 * inner;
        assert!((tail - OUTSIDE_BY_CHANCE).abs() < 5e-5, "{tail}");
    }

    #[test]
    fn verdicts_hold_the_thesis_against_one_realisations_spread() {
        let one = |mean: &[f64], sd: &[f64]| OneRealisation {
            mean: mean.to_vec(),
            sd: sd.to_vec(),
            n: 6,
            specimens: 0,
            specimens_over_copies: None,
        };
        // 1.7 sd: within; with the standard error of six (sd / 2.45) it would not be.
        assert_eq!(
            verdict(&[0.5], &one(&[0.6], &[0.06])),
            "within 2 sd of one realisation"
        );
        assert_eq!(
            verdict(&[0.5], &one(&[0.8], &[0.06])),
            "same sign, differs in size"
        );
        assert_eq!(
            verdict(&[-10.0, -65.0], &one(&[5.0, -40.0], &[1.0, 2.0])),
            "contradicts (a sign differs)"
        );
    }
}
