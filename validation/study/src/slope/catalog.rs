//! Every run the study stores: its own ([`super::study::runs`]), the uncertainty copies of
//! every set ([`super::study::uncertainty_copies`]), the runs on the other specimen sets
//! ([`super::study::specimen_runs`]) and the ablation reruns ([`super::ablation::reruns`]),
//! and the results of them a page shows.

use std::collections::BTreeMap;
use std::path::PathBuf;

use dem_scene::packing::PackingState;
use dem_scene::slope::spec::{RunResult, RunSpec};

use super::ablation::reruns;
use super::study::{collect, keyed, read_result, runs, specimen_runs, uncertainty_copies};

/// Every run the study makes: its own runs, the uncertainty copies of every set, the runs on
/// the other specimen sets and the ablation reruns (what `dem slopes --scene ID` can export).
pub fn every_run(quick: bool) -> Vec<RunSpec> {
    let own = runs(quick);
    let mut all = own.clone();
    all.extend(uncertainty_copies(&own, &[]).into_iter().flatten());
    all.extend(specimen_runs(&own));
    all.extend(reruns(&own, &[]));
    all
}

/// What the study page shows: the finished results of `specs` ([`collect`]: all must be
/// there) and the uncertainty copies, the runs on other specimen sets and the ablation reruns
/// ([`reruns`]) of them present in any of `dirs`, which the page shows as far as they have run
/// (a run on a packing that is not loaded, the disk-mass packings or a specimen set not made
/// yet, counts as not run).
pub fn collect_with_copies(
    specs: &[RunSpec],
    packings: &BTreeMap<String, PackingState>,
    dirs: &[PathBuf],
) -> Result<Vec<RunResult>, String> {
    let mut out = collect(specs, packings, dirs)?;
    let mut copies: Vec<RunSpec> = uncertainty_copies(specs, &[])
        .into_iter()
        .flatten()
        .collect();
    copies.extend(
        specimen_runs(specs)
            .into_iter()
            .chain(reruns(specs, &[]))
            .filter(|r| packings.contains_key(&r.packing_key())),
    );
    out.extend(
        keyed(&copies, packings)?
            .into_iter()
            .filter_map(|(s, _, key)| dirs.iter().find_map(|d| read_result(d, s, key))),
    );
    Ok(out)
}
