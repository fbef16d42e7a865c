//! The side-by-side table: each finding the thesis states (quotes from
//! [`dem_oracles::thesis_quotes`]) beside the same quantity computed from our runs.

use dem_oracles::thesis_quotes as q;

use super::analysis::{at_drag, change_vs_unreinforced, fit, fit_origin, percent, range};
use super::pattern::Pattern;
use super::spec::RunResult;
use crate::markdown::Table;

fn span(r: Option<(f64, f64)>, unit: &str) -> String {
    r.map_or("– (runs missing)".into(), |(a, b)| {
        format!("{a:.1} to {b:.1}{unit}")
    })
}

fn of_set<'a>(all: &'a [RunResult], set: &str, h: f64) -> Vec<&'a RunResult> {
    all.iter()
        .filter(|r| r.spec.set == set && r.spec.h == h && r.failure.is_none())
        .collect()
}

fn changes(all: &[RunResult], runs: &[&RunResult]) -> Vec<f64> {
    runs.iter()
        .filter(|r| r.spec.pattern != Pattern::None)
        .filter_map(|r| change_vs_unreinforced(all, r))
        .collect()
}

/// The Markdown table.
pub fn table(all: &[RunResult]) -> String {
    let mut t = Table::new(&["finding (section)", "thesis (quote)", "ours"]);
    let env32 = of_set(all, "identical-envelope", 3.2);
    let env40 = of_set(all, "identical-envelope", 4.0);
    let unreinforced = |runs: &[&RunResult]| -> Vec<(f64, f64)> {
        runs.iter()
            .filter(|r| r.spec.pattern == Pattern::None)
            .map(|r| (r.slope_deg, 100.0 * r.ds_time_avg))
            .collect()
    };
    let f32 = fit_origin(&unreinforced(&env32));
    let (f40a, f40b) = fit(&unreinforced(&env40)).map_or((None, None), |(a, b)| (Some(a), Some(b)));
    t.row(vec![
        "Delta-S vs slope, unreinforced identical packings, H = 3.2 (6, Fig. 5-27)".into(),
        format!("{} x slope (cm, deg)", q::FIT_H32_SLOPE),
        f32.map_or("–".into(), |a| format!("{a:.3} x slope (fit through 0)")),
    ]);
    t.row(vec![
        "Delta-S vs slope, H = 4.0 (6, Fig. 5-30)".into(),
        format!("{} x slope + {}", q::FIT_H40.0, q::FIT_H40.1),
        match (f40a, f40b) {
            (Some(a), Some(b)) => format!("{a:.3} x slope + {b:.2}"),
            _ => "–".into(),
        },
    ]);
    let c32 = changes(all, &env32);
    let low32: Vec<f64> = env32
        .iter()
        .filter(|r| r.spec.packing == "packing_j_bf057" && r.spec.pattern != Pattern::None)
        .filter_map(|r| change_vs_unreinforced(all, r))
        .collect();
    t.row(vec![
        "change by reinforcement, envelope rule, H = 3.2 (5.2.2, Fig. 5-28)".into(),
        format!("-{} to -{} %", q::REDUCTION_H32.1, q::REDUCTION_H32.0),
        span(range(c32.iter().copied()), " %"),
    ]);
    t.row(vec![
        "... on the 8.7 degree packing".into(),
        format!(
            "-{} to -{} %",
            q::REDUCTION_H32_LOWEST_SLOPE.1,
            q::REDUCTION_H32_LOWEST_SLOPE.0
        ),
        span(range(low32.iter().copied()), " %"),
    ]);
    t.row(vec![
        "change by reinforcement, envelope rule, H = 4.0 (5.2.2, Fig. 5-31)".into(),
        format!("-{} to -{} %", q::REDUCTION_H40.1, q::REDUCTION_H40.0),
        span(range(changes(all, &env40)), " %"),
    ]);
    let best: Vec<f64> = env32
        .iter()
        .chain(env40.iter())
        .filter(|r| matches!(r.spec.pattern, Pattern::Deep25 | Pattern::Shallow50))
        .filter_map(|r| change_vs_unreinforced(all, r))
        .collect();
    t.row(vec![
        "25 % deep and 50 % shallow, most effective (6)".into(),
        format!(
            "-{} to -{} %",
            q::REDUCTION_BEST_PATTERNS.1,
            q::REDUCTION_BEST_PATTERNS.0
        ),
        format!(
            "{}; best pattern per run: {}",
            span(range(best.iter().copied()), " %"),
            best_patterns(all, &env32, &env40)
        ),
    ]);
    let inc25: Vec<f64> = env40
        .iter()
        .filter_map(|r| at_drag(all, r, 3.2).map(|b| percent(r.ds_time_avg, b.ds_time_avg)))
        .collect();
    t.row(vec![
        "+25 % drag (3.2 -> 4.0), envelope rule (5.2.2, Fig. 5-32)".into(),
        format!(
            "+{} to +{} %",
            q::INCREASE_25_PERCENT_DRAG.0,
            q::INCREASE_25_PERCENT_DRAG.1
        ),
        span(range(inc25.iter().copied()), " %"),
    ]);
    let tension = env32
        .iter()
        .chain(env40.iter())
        .filter(|r| r.springs > 0)
        .map(|r| r.max_tension);
    t.row(vec![
        "maximum spring force, K_r = 100 K_n (5.2.2, Fig. 5-29)".into(),
        format!("{} to {} N", q::MAX_SPRING_FORCE.0, q::MAX_SPRING_FORCE.1),
        range(tension).map_or("–".into(), |(a, b)| format!("{a:.2} to {b:.2} N")),
    ]);
    let lin40 = of_set(all, "identical-linear", 4.0);
    let lin_low: Vec<f64> = lin40
        .iter()
        .filter(|r| r.spec.packing != "packing_j" && r.spec.pattern != Pattern::None)
        .filter_map(|r| change_vs_unreinforced(all, r))
        .collect();
    t.row(vec![
        "linear rule, 8.7 and 12.9 deg: change by reinforcement (5.2.2, Fig. 5-24)".into(),
        format!(
            "-{} to -{} %",
            q::REDUCTION_LINEAR_RULE.1,
            q::REDUCTION_LINEAR_RULE.0
        ),
        span(range(lin_low.iter().copied()), " %"),
    ]);
    let inc10: Vec<f64> = of_set(all, "identical-linear", 4.4)
        .iter()
        .filter_map(|r| at_drag(all, r, 4.0).map(|b| percent(r.ds_time_avg, b.ds_time_avg)))
        .collect();
    t.row(vec![
        "+10 % drag (4.0 -> 4.4), linear rule (5.2.2, Fig. 5-25)".into(),
        format!(
            "+{} to +{} % (one -{} %)",
            q::INCREASE_10_PERCENT_DRAG.0,
            q::INCREASE_10_PERCENT_DRAG.1,
            -q::DECREASE_10_PERCENT_DRAG_12_9
        ),
        span(range(inc10.iter().copied()), " %"),
    ]);
    let random = of_set(all, "random", 4.0);
    let rc = changes(all, &random);
    t.row(vec![
        "random packings: runs where reinforcement reduced Delta-S (6)".into(),
        format!(
            "{} of {}",
            q::RANDOM_REDUCED_RUNS.0,
            q::RANDOM_REDUCED_RUNS.1
        ),
        format!(
            "{} of {} ({})",
            rc.iter().filter(|&&c| c < 0.0).count(),
            rc.len(),
            span(range(rc.iter().copied()), " %")
        ),
    ]);
    t.render()
}

fn best_patterns(all: &[RunResult], a: &[&RunResult], b: &[&RunResult]) -> String {
    let mut out = Vec::new();
    for runs in [a, b] {
        let mut keys: Vec<(String, f64)> = runs
            .iter()
            .map(|r| (r.spec.packing.clone(), r.spec.h))
            .collect();
        keys.dedup();
        for (p, h) in keys {
            let best = runs
                .iter()
                .filter(|r| r.spec.packing == p && r.spec.h == h && r.spec.pattern != Pattern::None)
                .filter_map(|r| change_vs_unreinforced(all, r).map(|c| (r.spec.pattern, c)))
                .min_by(|x, y| x.1.total_cmp(&y.1));
            if let Some((pat, c)) = best {
                out.push(format!("{p} H={h}: {} ({c:.0} %)", pat.label()));
            }
        }
    }
    if out.is_empty() {
        "–".into()
    } else {
        out.join("; ")
    }
}
