//! Nothing of a slope study is lost and resumed runs are bit for bit the uninterrupted ones
//! (library level, on a small synthetic heap):
//! - a run stopped twice and resumed from its checkpoints gives a result identical in every
//!   field, energy ledger included, to the run in one piece;
//! - a checkpoint that parses but does not fit the run (particle count, contact keys, order,
//!   surface set, a NaN), or whose checksum does not match its contents, is not used: the run
//!   starts over instead of panicking or resuming from an edited state;
//! - a run that fails with non-finite figures is recorded as a failed result, read back, not
//!   recomputed, and shown on the page;
//! - two shards merged give the report of the unsharded study, byte for byte.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use dem_pages::page::Provenance;
use dem_scene::packing::PackingState;
use dem_scene::scene::Scheme;
use dem_scene::slope::*;
use dem_study::slope::study::{self, checkpoint_path, result_path};
use dem_study::slope::{page, synthetic};

fn heap() -> &'static PackingState {
    static HEAP: OnceLock<PackingState> = OnceLock::new();
    HEAP.get_or_init(|| synthetic::heap(170, 9.0, 5, 1.0).expect("synthetic heap"))
}

/// A fresh directory for one test, removed at the end.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Self {
        let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join("nothing_lost_runs")
            .join(tag);
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A 0.4 s run with breakable springs on the surface rule that changes every step.
fn spec(pattern: Pattern) -> RunSpec {
    RunSpec {
        id: format!("lost_{}", pattern.name()),
        set: "test".into(),
        packing: "synthetic".into(),
        rule: SurfaceRule::LinearEveryStep,
        pattern,
        kr_over_kn: 0.2,
        breakable: true,
        resists_compression: false,
        h: 4.0,
        t_end: 0.4,
        dt: study::DT,
        scheme: Scheme::SecondOrder,
        perturbation: None,
        sliding: Default::default(),
        readings: Default::default(),
        specimen: None,
    }
}

/// Every field of a result, as the JSON text a result file holds (exact: floats are written
/// in their shortest round-trip form), with the wall-clock time left out.
fn fields(r: &RunResult) -> String {
    serde_json::to_string_pretty(&RunResult {
        wall_s: 0.0,
        ..r.clone()
    })
    .unwrap()
}

fn checkpointing(path: &Path, stop_after: Option<u64>) -> Checkpointing<'_> {
    Checkpointing {
        path: Some(path),
        every: 0.1,
        stop_after,
    }
}

#[test]
fn a_twice_resumed_run_is_the_uninterrupted_run_in_every_field() {
    let dir = Scratch::new("resume");
    let ck = dir.0.join("ck.json");
    let s = spec(Pattern::Net);
    let whole = run(&s, heap(), Checkpointing::none()).unwrap();
    // Stopped between checkpoints (the last one at 2000 steps) and on one (at 3000).
    for stop in [2500, 3000] {
        assert!(matches!(
            run(&s, heap(), checkpointing(&ck, Some(stop))),
            Err(RunError::Stopped(k)) if k == stop
        ));
    }
    let resumed = run(&s, heap(), checkpointing(&ck, None)).unwrap();
    assert!(whole.failure.is_none() && whole.energy.friction > 0.0);
    assert_eq!(fields(&resumed), fields(&whole));
    // The CSV row of the report, every column.
    assert_eq!(
        page::csv(std::slice::from_ref(&resumed)),
        page::csv(std::slice::from_ref(&whole))
    );
}

/// A change to a checkpoint's JSON.
type Doctor = dyn Fn(&mut serde_json::Value);

/// The JSON of a checkpoint file (after its checksum line).
fn checkpoint_json(file: &str) -> &str {
    let (line, json) = file.split_once('\n').unwrap();
    assert!(line.starts_with("checksum "), "{line}");
    json
}

/// Rewrites the checkpoint file's JSON with `doctor`, under a checksum that matches the edit
/// (a deliberate one: what the consistency checks are for).
fn doctored(path: &Path, good: &str, doctor: impl Fn(&mut serde_json::Value)) {
    let mut v: serde_json::Value = serde_json::from_str(checkpoint_json(good)).unwrap();
    doctor(&mut v);
    let json = serde_json::to_string(&v).unwrap();
    let sum = spec::digest(&[json.as_bytes()]);
    std::fs::write(path, format!("checksum {sum:016x}\n{json}")).unwrap();
}

#[test]
fn an_inconsistent_checkpoint_restarts_the_run_instead_of_crashing_it() {
    let dir = Scratch::new("doctored");
    let ck = dir.0.join("ck.json");
    let mut s = spec(Pattern::Net);
    s.t_end = 0.2;
    let fresh = fields(&run(&s, heap(), Checkpointing::none()).unwrap());
    assert!(run(&s, heap(), checkpointing(&ck, Some(1500))).is_err());
    let good = std::fs::read_to_string(&ck).unwrap();
    let cases: [(&str, Box<Doctor>); 9] = [
        (
            "a particle fewer",
            Box::new(|v| {
                for k in ["pos", "vel", "theta", "omega"] {
                    v[k].as_array_mut().unwrap().pop();
                }
            }),
        ),
        (
            "a pair key out of range",
            Box::new(|v| v["pairs"][0][1] = 100_000.into()),
        ),
        (
            "unsorted pairs",
            Box::new(|v| v["pairs"].as_array_mut().unwrap().swap(0, 1)),
        ),
        (
            "i >= j",
            Box::new(|v| v["pairs"][0][0] = v["pairs"][0][1].clone()),
        ),
        (
            "a wall out of range",
            Box::new(|v| v["walls"][0][0] = 7.into()),
        ),
        (
            "a surface particle out of range",
            Box::new(|v| v["surface"].as_array_mut().unwrap().push(100_000.into())),
        ),
        (
            "a spring fewer",
            Box::new(|v| {
                v["springs"].as_array_mut().unwrap().pop();
            }),
        ),
        (
            "a NaN position",
            Box::new(|v| v["pos"][3][0] = f64::NAN.to_bits().into()),
        ),
        ("past the end", Box::new(|v| v["steps"] = 5000.into())),
    ];
    for (what, doctor) in cases {
        doctored(&ck, &good, doctor);
        let r = run(&s, heap(), checkpointing(&ck, None)).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(fields(&r), fresh, "{what}: not run from t = 0");
    }
    // An edit the checksum does not cover: one position moved by an ulp, consistent with the
    // run in every other way, so only the checksum can tell (it was resumed silently).
    let json = checkpoint_json(&good);
    let at = json.find("\"pos\":[[").unwrap() + 8;
    let digits = json[at..].find(|c: char| !c.is_ascii_digit()).unwrap();
    let bits: u64 = json[at..at + digits].parse().unwrap();
    let edited = format!("{}{}{}", &json[..at], bits + 1, &json[at + digits..]);
    let line = good.split_once('\n').unwrap().0;
    std::fs::write(&ck, format!("{line}\n{edited}")).unwrap();
    let r = run(&s, heap(), checkpointing(&ck, None)).unwrap();
    assert_eq!(fields(&r), fresh, "an edited checkpoint was resumed");
    // The good checkpoint is still taken (and gives the same run).
    std::fs::write(&ck, &good).unwrap();
    let r = run(&s, heap(), checkpointing(&ck, None)).unwrap();
    assert_eq!(fields(&r), fresh);
}

#[test]
fn a_run_with_non_finite_figures_is_a_failed_result_that_reads_back() {
    let dir = Scratch::new("unstable");
    // Springs of 1e300 K_n blow the run up at once; their stored energy overflows to inf.
    let s = RunSpec {
        id: "lost_unstable".into(),
        kr_over_kn: 1e300,
        t_end: 0.05,
        ..spec(Pattern::Net)
    };
    let packings = BTreeMap::from([("synthetic".to_string(), heap().clone())]);
    let specs = std::slice::from_ref(&s);
    assert_eq!(
        study::execute(specs, &packings, &dir.0, &|_| {}).unwrap(),
        1
    );
    let dirs = std::slice::from_ref(&dir.0);
    let read = study::collect(specs, &packings, dirs).expect("the failed run reads back");
    let r = &read[0];
    let reason = r.failure.clone().expect("recorded as failed");
    assert!(r.energy.reinforcement_stored.is_infinite(), "{r:?}");
    let text = std::fs::read_to_string(result_path(&dir.0, &s.id)).unwrap();
    let file: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(file["energy"]["reinforcement_stored"], "inf", "{text}");
    assert!(!checkpoint_path(&dir.0, &s.id).exists());
    assert_eq!(
        study::execute(specs, &packings, &dir.0, &|_| {}).unwrap(),
        0
    );
    // The page lists it with its reason.
    let prov = Provenance {
        command: "test".into(),
        revision: "test".into(),
    };
    let md = page::page(&read, &packings, &prov, true).markdown;
    assert!(md.contains(&reason) && md.contains("inf"), "{md}");
    assert!(page::csv(&read).contains(&reason));

    // NaN and -inf anywhere among the figures read back too; finite figures keep the
    // number text serde_json writes for an f64.
    let mut odd = r.clone();
    odd.energy.kinetic_change = f64::NAN;
    odd.series[0][1] = f64::NEG_INFINITY;
    odd.ds_end = 0.1 + 0.2;
    let json = serde_json::to_string(&odd).unwrap();
    assert!(json.contains(&format!(
        "\"ds_end\":{}",
        serde_json::to_string(&odd.ds_end).unwrap()
    )));
    let back: RunResult = serde_json::from_str(&json).unwrap();
    assert!(back.energy.kinetic_change.is_nan());
    assert_eq!(back.series[0][1], f64::NEG_INFINITY);
    assert_eq!(back.ds_end.to_bits(), odd.ds_end.to_bits());
}

/// The quick study's runs, shortened to 0.03 s, on the synthetic heap standing in for every
/// packing they name.
fn short_quick_study() -> (Vec<RunSpec>, BTreeMap<String, PackingState>) {
    let specs: Vec<RunSpec> = study::runs(true)
        .into_iter()
        .map(|s| RunSpec { t_end: 0.03, ..s })
        .collect();
    let packings = study::needed_packings(&specs)
        .into_iter()
        .map(|n| (n, heap().clone()))
        .collect();
    (specs, packings)
}

/// Every file of the quick page (Markdown, figures, CSV) by name.
fn report(
    results: &[RunResult],
    packings: &BTreeMap<String, PackingState>,
) -> BTreeMap<String, String> {
    let prov = Provenance {
        command: "cargo run --release -- slopes --quick".into(),
        revision: "test".into(),
    };
    let page = page::page(results, packings, &prov, true);
    let mut files: BTreeMap<String, String> =
        page.figures.into_iter().map(|f| (f.file, f.svg)).collect();
    files.insert(page.file, page.markdown);
    files
}

#[test]
fn two_shards_merged_give_the_unsharded_report_byte_for_byte() {
    let (specs, packings) = short_quick_study();
    let dir = Scratch::new("shards");
    let (whole, one, two) = (dir.0.join("whole"), dir.0.join("s1"), dir.0.join("s2"));
    study::execute(&specs, &packings, &whole, &|_| {}).unwrap();
    for (k, d) in [(1, &one), (2, &two)] {
        let mine = study::shard(specs.clone(), Some((k, 2)));
        study::execute(&mine, &packings, d, &|_| {}).unwrap();
    }
    assert!(study::collect(&specs, &packings, std::slice::from_ref(&one)).is_err());
    let unsharded = study::collect(&specs, &packings, &[whole]).unwrap();
    let merged = study::collect(&specs, &packings, &[one, two]).unwrap();
    let (a, b) = (report(&unsharded, &packings), report(&merged, &packings));
    assert!(
        a.len() > 2 && a.contains_key("slopes.csv"),
        "{:?}",
        a.keys()
    );
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, text) in &a {
        assert!(*text == b[name], "{name} differs");
    }
}
