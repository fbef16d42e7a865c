//! Measured run times that the report pages quote, kept stable between runs.
//!
//! Errors are deterministic, wall-clock times are not: a page that printed fresh times on
//! every `dem report` would change on every run, and `git status` after a report on a clean
//! clone would never be clean (issue "The 5.2 reproduction, explained", item 6). So every time
//! a page quotes is looked up by a key in a committed file, `reports/timings.csv` (key,
//! median seconds, the revision that measured it), and measured only when the file lacks the
//! key or when the report is asked to measure again (`dem report --retime`). The pages say so
//! beside every time they show.
//!
//! The store is process-wide (the report's sections are plain functions run in parallel); it
//! starts empty and measuring, which is what a test or a library caller gets without
//! [`load`].

use std::collections::BTreeMap;
use std::sync::Mutex;

/// The file, relative to the report directory.
pub const FILE: &str = "timings.csv";

/// One stored time.
#[derive(Clone, Debug, PartialEq)]
struct Entry {
    seconds: f64,
    revision: String,
}

#[derive(Default)]
struct Store {
    entries: BTreeMap<String, Entry>,
    /// Measure every key again, ignoring the stored times.
    retime: bool,
    /// The revision recorded with newly measured times.
    revision: String,
    /// Whether a time was measured since [`load`].
    changed: bool,
}

static STORE: Mutex<Option<Store>> = Mutex::new(None);

fn with<R>(f: impl FnOnce(&mut Store) -> R) -> R {
    let mut guard = STORE.lock().unwrap_or_else(|e| e.into_inner());
    f(guard.get_or_insert_with(Store::default))
}

/// Reads the store from the text of a timings file (`None`: no file yet). `retime` measures
/// every key again; `revision` is recorded with each new measurement.
pub fn load(text: Option<&str>, retime: bool, revision: &str) -> Result<(), String> {
    let mut entries = BTreeMap::new();
    if let Some(text) = text {
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        for (i, row) in reader.records().enumerate() {
            let row = row.map_err(|e| format!("{FILE} row {}: {e}", i + 2))?;
            let bad = || format!("{FILE} row {}: expected key,seconds,revision", i + 2);
            let (key, seconds, rev) = match (row.get(0), row.get(1), row.get(2)) {
                (Some(k), Some(s), Some(r)) => (k, s, r),
                _ => return Err(bad()),
            };
            let seconds: f64 = seconds.parse().map_err(|_| bad())?;
            if !(seconds.is_finite() && seconds > 0.0) {
                return Err(format!(
                    "{FILE} row {}: {key}: seconds must be positive, got {seconds}",
                    i + 2
                ));
            }
            entries.insert(
                key.to_string(),
                Entry {
                    seconds,
                    revision: rev.to_string(),
                },
            );
        }
    }
    with(|s| {
        *s = Store {
            entries,
            retime,
            revision: revision.to_string(),
            changed: false,
        }
    });
    Ok(())
}

/// The stored time of `key` in seconds, or `measure()` (recorded) when there is none or the
/// report measures again. `None` from `measure` (a run that failed) is not recorded.
pub fn seconds(key: &str, measure: impl FnOnce() -> Option<f64>) -> Option<f64> {
    let stored = with(|s| (!s.retime).then(|| s.entries.get(key).map(|e| e.seconds))?);
    if stored.is_some() {
        return stored;
    }
    let measured = measure()?;
    with(|s| {
        let entry = Entry {
            seconds: measured,
            revision: s.revision.clone(),
        };
        s.entries.insert(key.to_string(), entry);
        s.changed = true;
    });
    Some(measured)
}

/// The store as a timings file, keys in order, or `None` when nothing was measured since
/// [`load`] (so an unchanged file is not rewritten).
pub fn changed_file() -> Option<String> {
    with(|s| {
        s.changed.then(|| {
            let mut w = csv::Writer::from_writer(Vec::new());
            w.write_record(["key", "seconds", "revision"])
                .expect("in memory");
            for (k, e) in &s.entries {
                w.write_record([k.as_str(), &format!("{:e}", e.seconds), &e.revision])
                    .expect("in memory");
            }
            String::from_utf8(w.into_inner().expect("in memory")).expect("utf-8")
        })
    })
}

/// What a page says beside a stored time.
pub const PROVENANCE: &str = "Times are medians stored in `reports/timings.csv` with the \
    revision that measured each (on the project's 2-core machine, while the rest of the report \
    ran in parallel): `dem report` reuses them so that its pages do not change from run to run, \
    and `dem report --retime` measures them again";

#[cfg(test)]
mod tests {
    use super::*;

    /// One test, because the store is process-wide and tests run in parallel.
    #[test]
    fn stored_times_are_reused_new_ones_recorded_and_retime_measures_again() {
        let file = "key,seconds,revision\na,2e-3,abc\n";
        load(Some(file), false, "def").unwrap();
        assert_eq!(seconds("a", || panic!("a is stored")), Some(2e-3));
        assert!(
            changed_file().is_none(),
            "nothing measured, nothing to write"
        );
        assert_eq!(seconds("b", || Some(5e-4)), Some(5e-4));
        assert_eq!(seconds("c", || None), None);
        let written = changed_file().expect("b was measured");
        assert_eq!(written, "key,seconds,revision\na,2e-3,abc\nb,5e-4,def\n");
        load(Some(&written), true, "ghi").unwrap();
        assert_eq!(seconds("a", || Some(1.0)), Some(1.0));
        assert!(changed_file().unwrap().contains("a,1e0,ghi"));
        let bad = load(Some("key,seconds,revision\na,-1,x\n"), false, "r").unwrap_err();
        assert!(bad.contains("a: seconds must be positive"), "{bad}");
        let short = load(Some("key,seconds,revision\na,1\n"), false, "r").unwrap_err();
        assert!(short.contains("row 2"), "{short}");
        load(None, false, "r").unwrap();
    }
}
