//! The scheme options the kernel offers ([`dem_kernel::SchemeOptions`]), as a list to sweep.
//!
//! The list is built from the option enums below; the `match`es are exhaustive, so a variant
//! added to the kernel fails to compile here until it is named and listed. [`HistoryUpdate`]
//! does not act on the section 5.1 scenes (the contact normal never turns; tested bit for bit),
//! so the list varies the start, the onset rule and the dashpot reading. (The onset rule does
//! act, although both scenes start exactly touching: measured by the tests.)

use dem_kernel::{Damping, HistoryUpdate, Onset, SchemeOptions, StartVelocity};

/// A named scheme option set.
#[derive(Clone, Debug, PartialEq)]
pub struct SchemeVariant {
    /// Name for tables and legends, e.g. `half_step/overlap/implicit` (start/onset/damping).
    pub name: String,
    /// The options.
    pub options: SchemeOptions,
}

/// Name of a start convention.
pub fn start_name(s: StartVelocity) -> &'static str {
    match s {
        StartVelocity::Thesis => "thesis",
        StartVelocity::HalfStep => "half_step",
    }
}

/// Name of a dashpot reading.
pub fn damping_name(d: Damping) -> &'static str {
    match d {
        Damping::Lagged => "lagged",
        Damping::Trapezoidal => "trapezoidal",
        Damping::LStable => "l_stable",
    }
}

/// Name of an onset rule (inert in the section 5.1 scenes).
pub fn onset_name(o: Onset) -> &'static str {
    match o {
        Onset::Increment => "increment",
        Onset::Overlap => "overlap",
    }
}

/// Name of a history update (inert in the section 5.1 scenes).
pub fn history_name(h: HistoryUpdate) -> &'static str {
    match h {
        HistoryUpdate::Project => "project",
        HistoryUpdate::Rotate => "rotate",
    }
}

/// Every start convention.
pub const STARTS: [StartVelocity; 2] = [StartVelocity::Thesis, StartVelocity::HalfStep];
/// Every dashpot reading.
pub const DAMPINGS: [Damping; 3] = [Damping::Lagged, Damping::Trapezoidal, Damping::LStable];
/// Every onset rule.
pub const ONSETS: [Onset; 2] = [Onset::Increment, Onset::Overlap];
/// Every history update.
pub const HISTORIES: [HistoryUpdate; 2] = [HistoryUpdate::Project, HistoryUpdate::Rotate];

/// The scheme variants that act on the section 5.1 scenes: every start convention, onset rule
/// and dashpot reading (the history update at its default); the thesis reading first. Named
/// `start/onset/damping`.
pub fn variants() -> Vec<SchemeVariant> {
    let mut v = Vec::new();
    for start in STARTS {
        for onset in ONSETS {
            for damping in DAMPINGS {
                v.push(SchemeVariant {
                    name: format!(
                        "{}/{}/{}",
                        start_name(start),
                        onset_name(onset),
                        damping_name(damping)
                    ),
                    options: SchemeOptions {
                        start,
                        onset,
                        damping,
                        ..SchemeOptions::thesis()
                    },
                });
            }
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::CaseOptions;
    use crate::sweep::runner;

    #[test]
    fn names_agree_with_the_options() {
        let v = variants();
        for s in &v {
            assert!(s.name.contains(start_name(s.options.start)));
            assert!(s.name.contains(onset_name(s.options.onset)));
            assert!(s.name.contains(damping_name(s.options.damping)));
        }
        assert_eq!(v[0].options, SchemeOptions::thesis());
        assert_eq!(v.len(), STARTS.len() * ONSETS.len() * DAMPINGS.len());
    }

    /// The history update does not change the section 5.1 scenes, bit for bit; the onset rule
    /// does change the wall (so it is swept).
    #[test]
    fn history_is_inert_here_and_onset_is_not() {
        let run = |opt: &CaseOptions| {
            (
                runner::wall(opt, 600).unwrap(),
                runner::collision(opt, 300).unwrap(),
            )
        };
        for base in variants() {
            let mut opt = CaseOptions::thesis(1e-4, 0.001, 0.0);
            opt.scheme = base.options;
            let reference = run(&opt);
            for history in HISTORIES {
                opt.scheme.history = history;
                assert!(
                    run(&opt) == reference,
                    "{} {}",
                    base.name,
                    history_name(history)
                );
            }
        }
        let mut opt = CaseOptions::thesis(1e-4, 0.001, 0.0);
        let increment = runner::wall(&opt, 600).unwrap();
        opt.scheme.onset = Onset::Overlap;
        assert!(runner::wall(&opt, 600).unwrap() != increment);
    }
}
