//! The ensemble check of issue 7 ("Remove the damping limit"), shortened: Delta-S of packing
//! (j) with the study's second-order scheme at its dt = 1e-4 s lies within the spread of an
//! ensemble of the thesis scheme at dt = 1e-6 s (five copies, positions perturbed by 1e-9 m).
//! The full check is `cargo run --release -- slopes --ensemble-check` (reports/ensemble.md).
//! Needs the packing files of `packings/` (`dem slopes --packings-only`).
//!
//! Status: this is the acceptance criterion and it does NOT hold yet. The full check
//! (3 s, reports/ensemble.md) puts the study's mean 4.7 % below the dt = 1e-6 s reference,
//! outside its min-max range, and the thesis scheme at dt = 1e-5 s equally far; the test is
//! kept as the criterion to meet, not weakened.

use std::path::Path;

use dem_validation::packing::file;
use dem_validation::slope::ensemble::{check, Config};

#[test]
#[ignore = "slow (five runs of 1.5e6 steps at dt = 1e-6 s, ~10 min) and currently failing: see reports/ensemble.md"]
fn study_dt_lies_within_the_fine_ensemble_spread() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("packings/packing_j.toml");
    let text = std::fs::read_to_string(&path).expect("packings/packing_j.toml");
    let packing = file::from_toml(&text).expect("packing file");
    let config = Config::short();
    let out = check(&config, &packing, &|_| {}).expect("ensemble runs");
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
