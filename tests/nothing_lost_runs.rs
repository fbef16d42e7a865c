//! Resumed slope runs are bit for bit the uninterrupted ones (library level, on a small
//! synthetic heap): a run stopped twice and resumed from its checkpoints gives a result
//! identical in every field, energy ledger included, to the run in one piece.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use dem_validation::packing::PackingState;
use dem_validation::slope::study;
use dem_validation::slope::*;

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
