//! Derived quantities of a set of finished runs: percent changes against the unreinforced run,
//! the drag-increase effects, the packings by slope and the patterns that reduce Delta-S most
//! (the statistics over them are [`crate::stats`]).

use dem_scene::slope::pattern::Pattern;
use dem_scene::slope::spec::RunResult;

/// The unreinforced run matching `r` (same set, packing, specimen set, H, step and
/// perturbation).
pub fn baseline<'a>(all: &'a [RunResult], r: &RunResult) -> Option<&'a RunResult> {
    all.iter().find(|b| {
        b.spec.pattern == Pattern::None
            && b.spec.set == r.spec.set
            && b.spec.packing == r.spec.packing
            && b.spec.specimen == r.spec.specimen
            && b.spec.h == r.spec.h
            && b.spec.dt == r.spec.dt
            && b.spec.perturbation == r.spec.perturbation
    })
}

/// `100 (a - b) / b`.
pub fn percent(a: f64, b: f64) -> f64 {
    100.0 * (a - b) / b
}

/// Percent change of the time-averaged Delta-S of `r` against its unreinforced run.
pub fn change_vs_unreinforced(all: &[RunResult], r: &RunResult) -> Option<f64> {
    baseline(all, r).map(|b| percent(r.ds_time_avg, b.ds_time_avg))
}

/// The run of the same set, packing, specimen set and pattern at drag `h`.
pub fn at_drag<'a>(all: &'a [RunResult], r: &RunResult, h: f64) -> Option<&'a RunResult> {
    all.iter().find(|b| {
        b.spec.set == r.spec.set
            && b.spec.packing == r.spec.packing
            && b.spec.specimen == r.spec.specimen
            && b.spec.pattern == r.spec.pattern
            && b.spec.h == h
            && b.spec.dt == r.spec.dt
            && b.spec.perturbation == r.spec.perturbation
    })
}

/// The packings of `runs` by slope, lowest first (ties in order of their first run).
pub fn packings_by_slope(runs: &[&RunResult]) -> Vec<String> {
    let mut seen: Vec<(f64, String)> = Vec::new();
    for r in runs {
        if !seen.iter().any(|(_, p)| *p == r.spec.packing) {
            seen.push((r.slope_deg, r.spec.packing.clone()));
        }
    }
    seen.sort_by(|a, b| a.0.total_cmp(&b.0));
    seen.into_iter().map(|(_, p)| p).collect()
}

/// For each packing of `runs` (lowest slope first), its most reducing pattern and that
/// pattern's percent change against the unreinforced run.
pub fn most_reducing(all: &[RunResult], runs: &[&RunResult]) -> Vec<(String, Pattern, f64)> {
    packings_by_slope(runs)
        .into_iter()
        .filter_map(|p| {
            runs.iter()
                .filter(|r| r.spec.packing == p && r.spec.pattern != Pattern::None)
                .filter_map(|r| change_vs_unreinforced(all, r).map(|c| (r.spec.pattern, c)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(pattern, c)| (p, pattern, c))
        })
        .collect()
}
