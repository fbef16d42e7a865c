//! The thesis's directional claims of 5.2 and chapter 6 (a trend, a sign, "all cases", "most
//! effective"), each turned into one statistic of our runs and a rule for when the claim
//! holds, beside the thesis's line ([`dem_oracles::thesis_quotes::claim_lines`]).
//!
//! Like the numeric findings ([`super::findings`]), a claim is a statement about a whole set
//! of runs, so it is evaluated on the study's own runs and once per other realisation (the
//! perturbed copies and the other specimen sets); the verdict counts the realisations in which
//! it holds.

use dem_oracles::thesis_quotes::claim_lines as lines;
use dem_oracles::thesis_quotes::Line;

use super::analysis::{at_drag, change_vs_unreinforced, most_reducing, packings_by_slope, percent};
use super::findings::{changes, of_set, realisations, study_runs};
use crate::stats::{fit, mean_sd, rank_correlation};
use dem_pages::markdown::Table;
use dem_scene::slope::pattern::Pattern;
use dem_scene::slope::spec::RunResult;

/// When a claim holds, as a rule on its statistic.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rule {
    /// The statistic exceeds the bound.
    Above(f64),
    /// The statistic is below the bound.
    Below(f64),
    /// The statistic (a mean difference) lies within twice its standard error of zero.
    Zero,
}

/// One statistic of one set of runs, with its standard error within the set where the rule
/// needs one ([`Rule::Zero`]).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Measure {
    value: f64,
    se: f64,
}

impl Measure {
    fn of(value: f64) -> Self {
        Measure { value, se: 0.0 }
    }
}

/// Where a statistic known to within `2 se` stands against the rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Standing {
    Holds,
    Fails,
    NotResolved,
}

impl Rule {
    /// The rule applied to `value` with standard error `se` (zero for one set of runs under
    /// [`Rule::Above`] and [`Rule::Below`]): holds or fails when `value +- 2 se` lies wholly on
    /// one side of the bound, not resolved otherwise.
    fn standing(self, value: f64, se: f64) -> Standing {
        let beyond = |margin: f64| {
            if margin > 2.0 * se {
                Standing::Holds
            } else if margin <= -2.0 * se {
                Standing::Fails
            } else {
                Standing::NotResolved
            }
        };
        match self {
            Rule::Above(b) => beyond(value - b),
            Rule::Below(b) => beyond(b - value),
            Rule::Zero if value.abs() <= 2.0 * se => Standing::Holds,
            Rule::Zero => Standing::Fails,
        }
    }
}

/// A claim: the thesis's line, what we measure, and when the claim holds.
struct Claim {
    /// What is claimed, with the section and the runs it reads.
    name: &'static str,
    quote: Line,
    /// The statistic and the rule, in words.
    test: &'static str,
    /// The (set, H) whose runs the claim reads.
    reads: &'static [(&'static str, f64)],
    /// Decimals of the statistic.
    decimals: usize,
    rule: Rule,
    /// The statistic of one realisation (`None`: runs missing).
    measure: fn(&[RunResult]) -> Option<Measure>,
}

const RANDOM: &[(&str, f64)] = &[("random", 4.0)];
const LIN40: &[(&str, f64)] = &[("identical-linear", 4.0)];
const LIN: &[(&str, f64)] = &[("identical-linear", 4.0), ("identical-linear", 4.4)];
const ENV32: &[(&str, f64)] = &[("identical-envelope", 3.2)];
const ENV40: &[(&str, f64)] = &[("identical-envelope", 4.0)];
const ENV: &[(&str, f64)] = &[("identical-envelope", 3.2), ("identical-envelope", 4.0)];

/// Mean of `per_run` over the runs of each packing, packings lowest slope first (`None` when
/// a packing has no value, so the first entry is always the lowest packing's).
fn mean_per_packing(
    runs: &[&RunResult],
    per_run: impl Fn(&RunResult) -> Option<f64>,
) -> Option<Vec<f64>> {
    packings_by_slope(runs)
        .iter()
        .map(|p| {
            let v: Vec<f64> = runs
                .iter()
                .filter(|r| r.spec.packing == *p)
                .filter_map(|r| per_run(r))
                .collect();
            (!v.is_empty()).then(|| mean_sd(&v).0)
        })
        .collect()
}

/// The lowest-slope packing's value minus the most extreme of the others' (`toward` = -1:
/// the most negative, +1: the largest), positive when the lowest-slope packing is beyond them.
fn lowest_beyond_others(per_packing: &[f64], toward: f64) -> Option<f64> {
    let (first, rest) = per_packing.split_first()?;
    let extreme = rest.iter().copied().fold(None, |m: Option<f64>, v| {
        Some(m.map_or(toward * v, |m| m.max(toward * v)))
    })?;
    Some(toward * first - extreme)
}

/// Reinforced runs of `set` at `h` whose `<dS>` did not fall below the unreinforced run's.
fn not_reduced(all: &[RunResult], set: &str, h: f64) -> Option<Measure> {
    let c = changes(all, &of_set(all, set, h));
    (!c.is_empty()).then(|| Measure::of(c.iter().filter(|&&x| x >= 0.0).count() as f64))
}

/// Percentage points by which the lowest-slope packing's mean change by reinforcement is
/// below the lowest mean of the other packings (negative: it is reduced the most).
fn lowest_most_reduced(all: &[RunResult], set: &str, h: f64) -> Option<Measure> {
    let reinforced: Vec<&RunResult> = of_set(all, set, h)
        .into_iter()
        .filter(|r| r.spec.pattern != Pattern::None)
        .collect();
    let per = mean_per_packing(&reinforced, |r| change_vs_unreinforced(all, r))?;
    lowest_beyond_others(&per, -1.0).map(|v| Measure::of(-v))
}

/// The most reducing pattern of each packing of `runs`, lowest slope first.
fn best_patterns(all: &[RunResult], runs: &[&RunResult]) -> Vec<Pattern> {
    most_reducing(all, runs)
        .into_iter()
        .map(|(_, pattern, _)| pattern)
        .collect()
}

fn claims() -> Vec<Claim> {
    vec![
        Claim {
            name: "steeper packings more displaced, random, unreinforced (5.2.1, 6)",
            quote: lines::STEEPER_MORE,
            test: "Spearman rank correlation of `<dS>` with slope over the 10 packings; holds when > 0",
            reads: RANDOM,
            decimals: 2,
            rule: Rule::Above(0.0),
            measure: |all| {
                let pts: Vec<(f64, f64)> = of_set(all, "random", 4.0)
                    .iter()
                    .filter(|r| r.spec.pattern == Pattern::None)
                    .map(|r| (r.slope_deg, r.ds_time_avg))
                    .collect();
                rank_correlation(&pts).map(Measure::of)
            },
        },
        Claim {
            name: "reinforcement more effective on lower slopes, random (6)",
            quote: lines::LOWER_MORE_EFFECTIVE,
            test: "least-squares slope of the change by reinforcement (%) against the slope (deg), 40 reinforced runs, %/deg; holds when > 0 (reductions weaken as the slope grows)",
            reads: RANDOM,
            decimals: 2,
            rule: Rule::Above(0.0),
            measure: |all| {
                let pts: Vec<(f64, f64)> = of_set(all, "random", 4.0)
                    .iter()
                    .filter(|r| r.spec.pattern != Pattern::None)
                    .filter_map(|r| change_vs_unreinforced(all, r).map(|c| (r.slope_deg, c)))
                    .collect();
                fit(&pts).map(|(a, _)| Measure::of(a))
            },
        },
        Claim {
            name: "effectiveness of the patterns varied between random packings (6)",
            quote: lines::EFFECTIVENESS_VARIED,
            test: "how many of the four patterns are the most reducing one of some packing (10 packings); holds when >= 2",
            reads: RANDOM,
            decimals: 0,
            rule: Rule::Above(1.5),
            measure: |all| {
                let mut best = best_patterns(all, &of_set(all, "random", 4.0));
                best.sort_by_key(|p| p.label());
                best.dedup();
                (!best.is_empty()).then(|| Measure::of(best.len() as f64))
            },
        },
        Claim {
            name: "linear rule, 16.5 deg: every pattern but the net increased Delta-S (5.2.2, Fig. 5-24)",
            quote: lines::STEEPEST_ONLY_NET,
            test: "patterns of the steepest packing whose change has the other sign than claimed (claimed: net < 0, the others > 0), of 4; holds when 0",
            reads: LIN40,
            decimals: 0,
            rule: Rule::Below(0.5),
            measure: |all| {
                let runs = of_set(all, "identical-linear", 4.0);
                let steepest = packings_by_slope(&runs).pop()?;
                let signs: Vec<bool> = runs
                    .iter()
                    .filter(|r| r.spec.packing == steepest && r.spec.pattern != Pattern::None)
                    .filter_map(|r| {
                        let c = change_vs_unreinforced(all, r)?;
                        Some((r.spec.pattern == Pattern::Net) == (c < 0.0))
                    })
                    .collect();
                let wrong = signs.iter().filter(|&&s| !s).count();
                (!signs.is_empty()).then(|| Measure::of(wrong as f64))
            },
        },
        Claim {
            name: "linear rule, +10 % drag acts most on the 8.7 deg packing (5.2.2, Fig. 5-25)",
            quote: lines::DRAG_MOST_ON_LOWEST,
            test: "mean increase of `<dS>` (4.0 -> 4.4) over the five cases of the lowest packing minus the largest such mean of the other two, percentage points; holds when > 0",
            reads: LIN,
            decimals: 1,
            rule: Rule::Above(0.0),
            measure: |all| {
                let runs = of_set(all, "identical-linear", 4.4);
                let per = mean_per_packing(&runs, |r| {
                    at_drag(all, r, 4.0).map(|b| percent(r.ds_time_avg, b.ds_time_avg))
                })?;
                lowest_beyond_others(&per, 1.0).map(Measure::of)
            },
        },
        Claim {
            name: "envelope rule, H = 3.2: reinforcement reduced Delta-S in all cases (5.2.2, Fig. 5-28)",
            quote: lines::ALL_REDUCED_H32,
            test: "reinforced runs whose change is not negative, of 12; holds when 0",
            reads: ENV32,
            decimals: 0,
            rule: Rule::Below(0.5),
            measure: |all| not_reduced(all, "identical-envelope", 3.2),
        },
        Claim {
            name: "... most effective on the 8.7 deg packing",
            quote: lines::LOWEST_MOST_H32,
            test: "mean change by reinforcement of the lowest packing minus the lowest mean of the other two, percentage points; holds when < 0",
            reads: ENV32,
            decimals: 1,
            rule: Rule::Below(0.0),
            measure: |all| lowest_most_reduced(all, "identical-envelope", 3.2),
        },
        Claim {
            name: "envelope rule, H = 4.0: reinforcement reduced Delta-S in all cases (5.2.2, Fig. 5-31)",
            quote: lines::ALL_REDUCED_H40,
            test: "reinforced runs whose change is not negative, of 12; holds when 0",
            reads: ENV40,
            decimals: 0,
            rule: Rule::Below(0.5),
            measure: |all| not_reduced(all, "identical-envelope", 4.0),
        },
        Claim {
            name: "... most effective on the 8.7 deg packing",
            quote: lines::LOWEST_MOST_H40,
            test: "as for H = 3.2",
            reads: ENV40,
            decimals: 1,
            rule: Rule::Below(0.0),
            measure: |all| lowest_most_reduced(all, "identical-envelope", 4.0),
        },
        Claim {
            name: "envelope rule: 25 % deep and 50 % shallow the most effective (5.2.2, 6)",
            quote: lines::BEST_TWO,
            test: "(packing, H) cases whose most reducing pattern is neither 25 % deep nor 50 % shallow, of 6; holds when 0",
            reads: ENV,
            decimals: 0,
            rule: Rule::Below(0.5),
            measure: |all| {
                let best: Vec<Pattern> = [3.2, 4.0]
                    .iter()
                    .flat_map(|&h| best_patterns(all, &of_set(all, "identical-envelope", h)))
                    .collect();
                let other = best
                    .iter()
                    .filter(|p| !matches!(p, Pattern::Deep25 | Pattern::Shallow50))
                    .count();
                (!best.is_empty()).then(|| Measure::of(other as f64))
            },
        },
        Claim {
            name: "envelope rule: effectiveness independent of the drag (5.2.2, 6)",
            quote: lines::INDEPENDENT_OF_DRAG,
            test: "mean over the 12 (packing, pattern) pairs of change at H = 4.0 minus change at H = 3.2, percentage points; holds when within 2 standard errors of the 12 differences (paired test) of 0; over the other realisations, when their mean is within 2 SE of 0",
            reads: ENV,
            decimals: 1,
            rule: Rule::Zero,
            measure: |all| {
                let d: Vec<f64> = of_set(all, "identical-envelope", 4.0)
                    .iter()
                    .filter(|r| r.spec.pattern != Pattern::None)
                    .filter_map(|r| {
                        let low = at_drag(all, r, 3.2)?;
                        Some(change_vs_unreinforced(all, r)? - change_vs_unreinforced(all, low)?)
                    })
                    .collect();
                (d.len() > 1).then(|| {
                    let (mean, sd) = mean_sd(&d);
                    Measure {
                        value: mean,
                        se: sd / (d.len() as f64).sqrt(),
                    }
                })
            },
        },
    ]
}

fn standing_word(s: Standing) -> &'static str {
    match s {
        Standing::Holds => "holds",
        Standing::Fails => "fails",
        Standing::NotResolved => "not resolved",
    }
}

/// The Markdown table: each claim on the study's runs and, with copies in `all`, the
/// statistic's mean ± SE over realisations, the rule applied to that mean (the verdict) and
/// in how many realisations the claim holds on its own.
pub fn table(all: &[RunResult]) -> String {
    let base = study_runs(all);
    let mut t = Table::new(&[
        "claim (section)",
        "thesis (line)",
        "statistic and rule",
        "ours (the study's runs)",
        "ours over the other realisations, copies and specimens (mean ± SE)",
        "verdict (the rule on their mean ± 2 SE)",
    ]);
    for c in claims() {
        let d = c.decimals;
        let ours = (c.measure)(&base).map_or("– (runs missing)".into(), |m| {
            let standing = c.rule.standing(m.value, m.se);
            format!("{:.d$}: {}", m.value, standing_word(standing))
        });
        let measures: Vec<Measure> = realisations(all, c.reads)
            .iter()
            .filter_map(|(_, runs)| (c.measure)(runs))
            .collect();
        let (copies, verdict) = if measures.len() < 2 {
            (
                "not run yet (`dem slopes --uncertainty`)".to_string(),
                "–".to_string(),
            )
        } else {
            let n = measures.len();
            let values: Vec<f64> = measures.iter().map(|m| m.value).collect();
            let (mean, sd) = mean_sd(&values);
            let se = sd / (n as f64).sqrt();
            let held = measures
                .iter()
                .filter(|m| c.rule.standing(m.value, m.se) == Standing::Holds)
                .count();
            // Counts are integers per realisation; their mean gets one more decimal.
            let dm = d.max(1);
            (
                format!("{mean:.dm$} ± {se:.dm$} ({n} realisations)"),
                format!(
                    "{} (holds in {held} of {n} realisations)",
                    standing_word(c.rule.standing(mean, se))
                ),
            )
        };
        t.row(vec![
            c.name.into(),
            format!("line {}: \"{}\"", c.quote.number, c.quote.text),
            c.test.into(),
            ours,
            copies,
            verdict,
        ]);
    }
    t.render()
}

/// One reading's runs for [`under_readings`]: its name, the sets it reruns, and the study's
/// runs with its alternative in place (`None`: its reruns are not all there).
pub(super) type Reading<'a> = (&'a str, &'a [&'a str], Option<Vec<RunResult>>);

/// Every claim under every reading that reaches the sets it reads: where it holds, fails or is
/// not resolved (the rule on that reading's one realisation), so a reader sees which silent
/// choice, if any, a direction depends on.
pub(super) fn under_readings(all: &[RunResult], readings: &[Reading<'_>]) -> String {
    let base = study_runs(all);
    let mut t = Table::new(&[
        "claim (section)",
        "the study's runs",
        "holds under",
        "fails under",
        "not resolved under",
    ]);
    for c in claims() {
        let d = c.decimals;
        let word = |m: &Measure| c.rule.standing(m.value, m.se);
        let study = (c.measure)(&base).map_or("–".to_string(), |m| {
            format!("{:.d$}: {}", m.value, standing_word(word(&m)))
        });
        let mut by = [Vec::new(), Vec::new(), Vec::new()];
        for (name, sets, runs) in readings {
            if !c.reads.iter().all(|(set, _)| sets.contains(set)) {
                continue;
            }
            let Some(m) = runs.as_ref().and_then(|r| (c.measure)(r)) else {
                continue;
            };
            let k = match word(&m) {
                Standing::Holds => 0,
                Standing::Fails => 1,
                Standing::NotResolved => 2,
            };
            by[k].push(format!("`{name}` ({:.d$})", m.value));
        }
        let list = |v: &Vec<String>| {
            if v.is_empty() {
                "–".to_string()
            } else {
                v.join(", ")
            }
        };
        t.row(vec![
            c.name.into(),
            study,
            list(&by[0]),
            list(&by[1]),
            list(&by[2]),
        ]);
    }
    t.render()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slope::findings::synthetic_envelope_study;

    /// The identical-envelope set at H = 3.2 ([`synthetic_envelope_study`]): unreinforced
    /// `<dS>` 1, 2, 3 cm on the three packings, the four patterns reducing it by
    /// `reduction(packing, pattern)` percent, the copies equal to the runs.
    fn study(reduction: impl Fn(usize, Pattern) -> f64) -> Vec<RunResult> {
        let patterns = [
            Pattern::None,
            Pattern::Net,
            Pattern::Shallow25,
            Pattern::Deep25,
            Pattern::Shallow50,
        ];
        synthetic_envelope_study(&patterns, |_, k, _, pattern| {
            let base = 0.01 * (k + 1) as f64;
            Some(match pattern {
                Pattern::None => base,
                p => base * (1.0 - 0.01 * reduction(k, p)),
            })
        })
    }

    const LOWEST: &str = "... most effective on the 8.7 deg packing";

    fn row<'a>(table: &'a str, claim: &str) -> &'a str {
        table
            .lines()
            .find(|l| l.starts_with(&format!("| {claim}")))
            .unwrap_or_else(|| panic!("no row {claim:?} in\n{table}"))
    }

    #[test]
    fn claims_hold_or_fail_as_the_runs_say() {
        // 25 % deep reduces most everywhere, the lowest packing is reduced most.
        let good = table(&study(|k, p| {
            let by_pattern = match p {
                Pattern::Deep25 => 40.0,
                Pattern::Shallow50 => 30.0,
                _ => 10.0,
            };
            by_pattern + 10.0 * (2 - k) as f64
        }));
        let r = row(&good, "envelope rule, H = 3.2: reinforcement reduced");
        assert!(r.contains("| 0: holds |"), "{r}");
        assert!(
            r.contains("| holds (holds in 5 of 5 realisations) |"),
            "{r}"
        );
        // The first "most effective" row is H = 3.2's.
        let lowest = row(&good, LOWEST);
        // Mean reductions per packing 42.5, 32.5, 22.5 %: the lowest is 10 points below.
        assert!(lowest.contains("| -10.0: holds |"), "{lowest}");
        // The H = 4.0 rows read runs that this study does not have.
        let missing = row(&good, "envelope rule, H = 4.0: reinforcement reduced");
        assert!(missing.contains("– (runs missing)") && missing.contains("not run yet"));

        // Net reduces most on the steepest packing, and one pattern of the middle one raises.
        let bad = table(&study(|k, p| match (k, p) {
            (1, Pattern::Shallow25) => -5.0,
            (2, Pattern::Net) => 80.0,
            _ => 20.0,
        }));
        let r = row(&bad, "envelope rule, H = 3.2: reinforcement reduced");
        assert!(r.contains("| 1: fails |"), "{r}");
        assert!(
            r.contains("| 1.0 ± 0.0 (5 realisations) | fails (holds in 0 of 5"),
            "{r}"
        );
        let lowest = row(&bad, LOWEST);
        // Lowest packing 20 % mean reduction, steepest 35 %: 15 points above it.
        assert!(lowest.contains("| 15.0: fails |"), "{lowest}");
    }

    /// Under readings: a claim that holds on the study's runs is listed as failing under a
    /// reading whose runs break it, and a reading that does not rerun the claim's set is not
    /// listed for it.
    #[test]
    fn claims_are_read_under_each_reading_that_reaches_them() {
        let good = study(|_, _| 20.0);
        let bad = study(|k, p| match (k, p) {
            (1, Pattern::Shallow25) => -5.0,
            _ => 20.0,
        });
        let sets: &[&str] = &["identical-envelope"];
        let other: &[&str] = &["random"];
        let readings = [
            ("breaks-it", sets, Some(study_runs(&bad))),
            ("keeps-it", sets, Some(study_runs(&good))),
            ("elsewhere", other, Some(study_runs(&bad))),
        ];
        let text = under_readings(&good, &readings);
        let r = text
            .lines()
            .find(|l| l.contains("envelope rule, H = 3.2: reinforcement reduced"))
            .expect("the claim's row");
        assert!(
            r.contains("| 0: holds | `keeps-it` (0) | `breaks-it` (1) |"),
            "{r}"
        );
        assert!(!r.contains("elsewhere"), "{r}");
    }

    /// A statistic known to +-2 SE holds or fails only when the whole interval is on one side.
    #[test]
    fn rules_need_the_interval_on_one_side() {
        assert_eq!(Rule::Above(0.0).standing(0.3, 0.1), Standing::Holds);
        assert_eq!(Rule::Above(0.0).standing(0.3, 0.2), Standing::NotResolved);
        assert_eq!(Rule::Above(0.0).standing(-0.3, 0.1), Standing::Fails);
        assert_eq!(Rule::Below(0.5).standing(0.0, 0.0), Standing::Holds);
        assert_eq!(Rule::Below(0.5).standing(1.0, 0.0), Standing::Fails);
        assert_eq!(Rule::Below(0.5).standing(0.4, 0.1), Standing::NotResolved);
        assert_eq!(Rule::Zero.standing(1.9, 1.0), Standing::Holds);
        assert_eq!(Rule::Zero.standing(-2.1, 1.0), Standing::Fails);
    }

    #[test]
    fn the_lowest_packing_is_compared_with_the_most_extreme_other() {
        assert_eq!(lowest_beyond_others(&[5.0, 3.0, 4.0], 1.0), Some(1.0));
        assert_eq!(lowest_beyond_others(&[-5.0, -3.0, -7.0], -1.0), Some(-2.0));
        assert_eq!(lowest_beyond_others(&[1.0], 1.0), None);
    }
}
