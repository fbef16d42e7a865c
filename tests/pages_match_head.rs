//! The committed pages are what the code at HEAD generates (issue "The 5.2 reproduction,
//! explained", item 6): a page names the revision whose code last changed its content, and
//! these tests fail when a change to the code would change a committed page that was not
//! regenerated with it.
//!
//! - The report pages (`validation.md`, `errata.md`, `stability.md` and their figures) are
//!   generated in-process with the committed run times (`reports/timings.csv`) and compared
//!   with the files, revision stamps aside; no time may be missing from the store.
//! - The study page (`slopes.md`, `slopes.csv` and figures) is rendered from the committed
//!   run results (`slopes/runs/`, the uncertainty copies present included), each of the
//!   study's own runs carrying the key that HEAD gives its run
//!   (spec, scheme options, the revision of their arithmetic, packing file), so `dem slopes` at HEAD
//!   would reuse them rather than compute anew; and one stored run, computed again, is
//!   reproduced to the last bit, so a results-changing commit that forgot to bump NUMERICS
//!   fails here.
//! - The ensemble pages name the [`dem_kernel::NUMERICS`] and
//!   [`dem_kernel::EXPLICIT_NUMERICS`] they were computed with, and they are HEAD's (their
//!   runs are too long to repeat in the default tier; the opt-in tier recomputes the shortest
//!   thesis-scheme run, whose key is [`dem_kernel::EXPLICIT_NUMERICS`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use dem_pages::page::{same_but_revision, Page, Provenance};
use dem_pages::timing;
use dem_scene::packing::{file, PackingState};
use dem_scene::scene::Scheme;
use dem_scene::slope::{RunResult, RunSpec};
use dem_study::slope::{catalog, page, study};
use dem_verify::report::{errata_page, validation_page};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Asserts that `page` is what `reports/` holds: its Markdown but for the revision stamp, its
/// figures to the byte.
fn assert_committed(page: &Page, regenerate: &str) {
    let dir = root().join("reports");
    let committed = read(&dir.join(&page.file));
    assert!(
        same_but_revision(&committed, &page.markdown),
        "reports/{} is not what HEAD generates: run `{regenerate}` and commit the page",
        page.file
    );
    for f in &page.figures {
        assert!(
            read(&dir.join(&f.file)) == f.svg,
            "reports/{} is not what HEAD generates: run `{regenerate}`",
            f.file
        );
    }
}

fn prov(command: &str) -> Provenance {
    Provenance {
        command: command.into(),
        revision: "HEAD".into(),
    }
}

#[test]
fn report_pages_are_what_head_generates() {
    let stored = read(&root().join("reports").join(timing::FILE));
    timing::load(Some(&stored), false, "HEAD").expect("reports/timings.csv reads");
    let command = "cargo run --release -- report";
    let pages = [
        validation_page(&prov(command), &|| {}),
        errata_page(&prov(command), &|| {}),
        dem_verify::stability::page::stability_page(&prov(command), &|| {}),
    ];
    assert!(
        timing::changed_file().is_none(),
        "a page quotes a time that reports/timings.csv lacks: run `{command}` and commit it"
    );
    for p in &pages {
        assert_committed(p, command);
    }
}

/// The study's packings and the ablation reruns' own (the disk-mass packings of
/// `packings-disk/`), as `dem slopes` loads them.
fn study_packings() -> BTreeMap<String, PackingState> {
    packings_of(&catalog::every_run(false))
}

/// The packings `specs` start from, read from `packings/`.
fn packings_of(specs: &[RunSpec]) -> BTreeMap<String, PackingState> {
    study::needed_packings(specs)
        .into_iter()
        .map(|n| {
            let path = dem_study::packing::study::packing_file(&root().join("packings"), &n);
            let state = file::from_toml(&read(&path)).expect("packing file");
            (n, state)
        })
        .collect()
}

#[test]
fn study_page_is_what_its_stored_runs_render() {
    let specs = study::runs(false);
    let packings = study_packings();
    let runs = root().join("slopes");
    let results = catalog::collect_with_copies(&specs, &packings, std::slice::from_ref(&runs))
        .unwrap_or_else(|e| {
            panic!("slopes/runs/ is not what HEAD would reuse ({e}): run `dem slopes`")
        });
    let page = page::page(
        &results,
        &packings,
        &prov("cargo run --release -- slopes"),
        false,
    );
    assert_committed(&page, "cargo run --release -- slopes");
}

/// Computes `spec` again and asserts that its result is the one stored under HEAD's key, bit
/// for bit but the run time.
fn assert_reproduced(spec: &RunSpec, packings: &BTreeMap<String, PackingState>) {
    let key = spec.key(&packings[&spec.packing]);
    let stored: RunResult = study::read_result(&root().join("slopes"), spec, key)
        .unwrap_or_else(|| panic!("slopes/runs/{}.json is not HEAD's", spec.id));
    let dir = std::env::temp_dir().join(format!("pages_match_head_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    study::execute(std::slice::from_ref(spec), packings, &dir, &|_| {}).expect("the run");
    let again = study::read_result(&dir, spec, key).expect("its result");
    let _ = std::fs::remove_dir_all(&dir);
    let without_clock = |r: &RunResult| RunResult {
        wall_s: 0.0,
        ..r.clone()
    };
    assert!(
        without_clock(&again) == without_clock(&stored),
        "{} computed at HEAD differs from its stored result under the same key: a change \
         moved results without bumping the revision of its scheme's arithmetic \
         (dem_kernel::SchemeOptions::numerics)",
        spec.id
    );
}

#[test]
fn a_stored_study_run_is_reproduced_to_the_last_bit() {
    // The shortest run of the study: the dt-check at 8 x DT (1250 steps of packing (j)).
    let spec = study::runs(false)
        .into_iter()
        .filter(|s| s.set == study::DT_CHECK_SET && s.perturbation.is_none())
        .max_by(|a, b| a.dt.total_cmp(&b.dt))
        .expect("a dt-check run");
    assert_reproduced(&spec, &study_packings());
}

/// The thesis-scheme runs are stored under [`dem_kernel::EXPLICIT_NUMERICS`], which outlives
/// [`dem_kernel::NUMERICS`]: the shortest of them, computed again, is its stored result
/// (opt-in: about 2 minutes of dt = 1e-6 s).
#[test]
#[ignore = "a thesis-scheme run at dt = 1e-6 s; cargo test --release -- --ignored"]
fn a_stored_thesis_scheme_run_is_reproduced_to_the_last_bit() {
    let mut thesis: Vec<RunSpec> = std::fs::read_dir(root().join("slopes").join("runs"))
        .expect("slopes/runs/")
        .map(|e| read(&e.expect("entry").path()))
        .filter_map(|text| serde_json::from_str::<RunResult>(&text).ok())
        .map(|r| r.spec)
        .filter(|s| s.scheme == Scheme::Thesis)
        .collect();
    thesis.sort_by(|a, b| (a.steps(), &a.id).cmp(&(b.steps(), &b.id)));
    let spec = thesis.first().expect("a stored thesis-scheme run");
    assert_reproduced(spec, &packings_of(std::slice::from_ref(spec)));
}

#[test]
fn ensemble_pages_name_heads_numerics() {
    let dir = root().join("reports");
    let mut pages: Vec<_> = std::fs::read_dir(&dir)
        .expect("reports/")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("ensemble") && n.ends_with(".md"))
        .collect();
    pages.sort();
    assert!(!pages.is_empty(), "no ensemble page");
    let stamp = format!(
        "kernel numerics `{}`; thesis scheme `{}`",
        dem_kernel::NUMERICS,
        dem_kernel::EXPLICIT_NUMERICS
    );
    for name in pages {
        assert!(
            read(&dir.join(&name)).contains(&stamp),
            "reports/{name} was not computed with HEAD's {stamp}: rerun its command"
        );
    }
}
