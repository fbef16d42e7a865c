//! The ensemble check of issue 7 ("Remove the damping limit"), shortened: Delta-S of packing
//! (j) with the study's second-order scheme at its dt = 1e-4 s lies within the spread of an
//! ensemble of the thesis scheme at dt = 1e-6 s (five copies, positions perturbed by 1e-9 m).
//! The full check is `cargo run --release -- slopes --ensemble-check` (reports/ensemble.md).
//! Needs the packing files of `packings/` (`dem slopes --packings-only`).
//!
//! Status: this is the acceptance criterion and it does NOT hold yet. Here (1.5 s, five
//! copies) the study's mean time-averaged Delta-S is 7.13 cm against a reference range of
//! 7.26-7.63 cm (run at 86e9b49). The full check (3 s, fifteen copies, reports/ensemble.md)
//! puts the study's mean inside the reference range but 3.5 % (3 standard errors) below its
//! mean; the second-order scheme at dt = 2.5e-5 s is still 2.1 % low, so the bias falls with dt
//! far more slowly than a second-order error. Its cause is the default sliding split
//! (`Coulomb`), whose energy creation depends on dt: with `DissipativeCoulomb`
//! (`--sliding dissipative`) the 15-copy means were 13.34 cm (reference) and 13.49 cm (study's
//! dt), within two standard errors. The test is kept as the criterion to meet, not weakened;
//! whether it passes with the dissipative split as the default is the next thing to run.

use std::path::Path;

use dem_validation::packing::file;
use dem_validation::slope::ensemble::{check, Config};

#[test]
#[ignore = "slow (five runs of 1.5e6 steps at dt = 1e-6 s, ~2-4 min on 2 cores) and currently failing: see reports/ensemble.md"]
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
