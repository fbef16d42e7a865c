//! The ensemble check of issue 7 ("Remove the damping limit"), shortened: Delta-S of packing
//! (j) with the study's second-order scheme at its dt = 1e-4 s lies within the spread of an
//! ensemble of the thesis scheme at dt = 1e-6 s (five copies, 1.5 s). The full checks are
//! `cargo run --release -- slopes --ensemble-check [--amplitude M]` (reports/ensemble.md,
//! reports/ensemble_a1e-4.md). Needs the packing files of `packings/`
//! (`dem slopes --packings-only`).
//!
//! The criterion is the settled yardstick: copies perturbed by 1e-4 m (a tenth of a typical
//! overlap), under which the full check (3 s, fifteen copies, reports/ensemble_a1e-4.md) has
//! every arm within 2 SE (the study's dt -1.70 % at a02be55). Copies perturbed by 1e-9 m share
//! their early evolution, so their mean is a narrower, conditional statistic: the shortened
//! check at 1e-9 m put the study's mean at 6.61 cm against a reference range of 6.87-7.04 cm
//! (a02be55) and its verdicts flip with details at this level (the spring sliding split,
//! last session's packings). That page (reports/ensemble.md) is kept as evidence; it is not
//! tested here, since a test of a statistic known not to be the criterion could only be
//! ignored or wrong.

use std::path::Path;

use dem_scene::packing::file;
use dem_study::slope::ensemble::{check, Config};

/// Runs the shortened check with copies perturbed by up to `amplitude` metres and asserts that
/// every judged arm's mean time-averaged Delta-S lies within the reference's min-max range.
fn shortened_check_holds(amplitude: f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("packings/packing_j.toml");
    let text = std::fs::read_to_string(&path).expect("packings/packing_j.toml");
    let packing = file::from_toml(&text).expect("packing file");
    let mut config = Config::short();
    config.amplitude = amplitude;
    let out = check(&config, &packing, None, &|_| {}).expect("ensemble runs");
    let reference = out.reference();
    assert_eq!(
        reference.time_avg.n, config.copies as usize,
        "reference runs ok"
    );
    for k in 1..out.arms.len() {
        let a = &out.arms[k];
        assert_eq!(a.failures(), 0, "{} failed", a.arm.name);
        let (avg, _) = out.verdicts(k);
        assert!(
            avg.within_range,
            "{}: mean time-averaged Delta-S {} m outside the reference range [{}, {}] m",
            a.arm.name, a.time_avg.mean, reference.time_avg.min, reference.time_avg.max
        );
    }
}

#[test]
#[ignore = "slow (five runs of 1.5e6 steps at dt = 1e-6 s, ~2-4 min on 2 cores)"]
fn study_dt_lies_within_the_spread_of_copies_perturbed_by_a_tenth_of_an_overlap() {
    shortened_check_holds(1e-4);
}
