//! How far each specimen's settled slope lands from its target: the study's own specimens
//! (`packings/`) and the other specimen sets ([`super::study::SPECIMEN_SEEDS`]), read from the
//! unreinforced runs (every run of a packing starts from the same state, so one is enough).
//! The targets are the packings step's: the ten heaps' evenly spaced slopes
//! ([`crate::packing::design::ten_targets`]) and the body-force packings' ([`BODY_FORCES`]).

use crate::packing::design::{ten_targets, PEAK_TOLERANCE_DEG, SLOPE_TOLERANCE_DEG};
use crate::packing::study::BODY_FORCES;
use dem_pages::markdown::Table;
use dem_scene::slope::pattern::Pattern;
use dem_scene::slope::spec::RunResult;

use super::study::SPECIMEN_SEEDS;

/// The target slope of packing `name`, degrees (`None`: not a packing of the study).
fn target(name: &str) -> Option<f64> {
    let [(.., flat_12), (.., flat_8)] = BODY_FORCES;
    match name {
        "packing_j_bf025" => Some(flat_12),
        "packing_j_bf057" => Some(flat_8),
        _ => ten_targets()
            .into_iter()
            .find(|t| name == format!("packing_{}", t.label))
            .map(|t| t.slope_deg),
    }
}

/// The slope of packing `name` of specimen set `specimen` (`None`: the study's own) in `all`.
fn slope(all: &[RunResult], name: &str, specimen: Option<u64>) -> Option<f64> {
    all.iter()
        .find(|r| {
            r.spec.packing == name
                && r.spec.specimen == specimen
                && r.spec.pattern == Pattern::None
                && r.spec.perturbation.is_none()
                && !super::study::is_rerun(&r.spec)
        })
        .map(|r| r.slope_deg)
}

/// The table of slopes against targets, with the largest and the rms miss over every specimen
/// present (empty when no other specimen set has run).
pub fn table(all: &[RunResult]) -> String {
    let mut names: Vec<&str> = all
        .iter()
        .filter(|r| r.spec.specimen.is_some())
        .map(|r| r.spec.packing.as_str())
        .filter(|n| target(n).is_some())
        .collect();
    names.sort_unstable();
    names.dedup();
    if names.is_empty() {
        return String::new();
    }
    let sets: Vec<Option<u64>> = std::iter::once(None)
        .chain(SPECIMEN_SEEDS.map(Some))
        .collect();
    let mut header = vec!["packing".to_string(), "target (deg)".to_string()];
    header.extend(sets.iter().map(|s| match s {
        None => "the study's (seed 1)".to_string(),
        Some(seed) => format!("seed {seed}"),
    }));
    let mut t = Table::new(&header);
    let mut misses = Vec::new();
    for name in names {
        let goal = target(name).expect("filtered");
        let mut row = vec![name.to_string(), format!("{goal:.2}")];
        for &s in &sets {
            row.push(slope(all, name, s).map_or("–".into(), |v| {
                misses.push(v - goal);
                format!("{v:.2} ({:+.2})", v - goal)
            }));
        }
        t.row(row);
    }
    let largest = misses.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
    let rms = (misses.iter().map(|d| d * d).sum::<f64>() / misses.len() as f64).sqrt();
    format!(
        "{}\nSettled slopes (deg; in brackets the miss from the target) of {} specimens: the \
         largest miss {largest:.2} deg, the rms {rms:.2} deg. The packings step keeps a heap \
         within {SLOPE_TOLERANCE_DEG} deg of its target where its tries get there, and a \
         body-force packing within {PEAK_TOLERANCE_DEG} deg where its search does.\n",
        t.render(),
        misses.len()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_are_the_packings_steps() {
        assert_eq!(target("packing_a"), Some(7.6));
        assert_eq!(target("packing_j"), Some(16.5));
        assert_eq!(target("packing_j_bf025"), Some(12.9));
        assert_eq!(target("packing_j_bf057"), Some(8.7));
        assert_eq!(target("packing_j_disk"), None);
    }
}
