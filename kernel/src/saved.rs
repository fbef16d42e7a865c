//! A simulation's contact history as data: what a packing file, a checkpoint or a stability
//! probe saves and what [`crate::Simulation::load_history`] resumes from, one type for all.

use crate::contact::SpringHistory;

/// The contact history of a running simulation after its last step, each list sorted by its
/// key without duplicates (thesis sign: force on `i`, compression `f_n < 0`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SavedContacts {
    /// Disk-disk contacts `(i, j, history)`, `i < j`, sorted by `(i, j)`.
    pub pairs: Vec<(usize, usize, SpringHistory)>,
    /// Disk-wall contacts `(wall, particle, history)`, sorted by `(wall, particle)`.
    pub walls: Vec<(usize, usize, SpringHistory)>,
}

impl SavedContacts {
    /// Contacts in both lists.
    pub fn len(&self) -> usize {
        self.pairs.len() + self.walls.len()
    }

    /// Whether there are no contacts.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty() && self.walls.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use crate::testing::on_floor;
    use crate::{AllPairs, Coulomb, Particles, Setup, Simulation, Vec2};

    /// Three disks stacked slightly askew on a floor, each moving at `vel`.
    fn stack(vel: Vec2) -> Setup {
        let disks: Vec<(Vec2, Vec2, f64)> = [0.0099, 0.0297, 0.0494]
            .into_iter()
            .enumerate()
            .map(|(k, y)| (Vec2::new(0.001 * k as f64, y), vel, 0.0))
            .collect();
        on_floor(&disks)
    }

    /// A run saved after 40 steps and resumed in a new simulation from its particles and
    /// [`super::SavedContacts`] continues to the bit as the run that was never stopped.
    #[test]
    fn a_saved_history_resumes_bitwise() {
        let setup = stack(Vec2::zeros());
        let build = |particles: Particles| {
            Simulation::builder(Setup {
                particles,
                ..setup.clone()
            })
            .detector(AllPairs)
            .law(Coulomb)
            .build()
        };
        let particles = setup.particles.clone();
        let mut whole = build(particles);
        for _ in 0..40 {
            whole.step().unwrap();
        }
        let saved = whole.saved_contacts();
        assert_eq!(saved.len(), 3, "two pair contacts and the floor");
        let mut resumed = build(whole.particles().clone());
        resumed.load_history(whole.steps_done(), &saved);
        for _ in 0..40 {
            whole.step().unwrap();
            resumed.step().unwrap();
        }
        assert_eq!(resumed.particles(), whole.particles());
        assert_eq!(resumed.saved_contacts(), whole.saved_contacts());
        assert_eq!(resumed.time(), whole.time());
    }

    /// A history saved as one contact ends and another persists (more contacts saved than
    /// the saved positions start: a flowing run's checkpoint) resumes whole: the persisting
    /// contact keeps its spring.
    #[test]
    fn a_history_with_an_ending_contact_resumes_bitwise() {
        let setup = on_floor(&[
            // Leaving the floor within the first step.
            (Vec2::new(0.0, 0.01 - 1e-7), Vec2::new(0.0, 0.1), 0.0),
            // Pressed into it, and staying.
            (Vec2::new(0.05, 0.0099), Vec2::new(0.01, 0.0), 0.0),
        ]);
        let mut whole = Simulation::builder(setup.clone()).law(Coulomb).build();
        whole.step().unwrap();
        let saved = whole.saved_contacts();
        assert_eq!(saved.walls.len(), 2);
        let at_save = Setup {
            particles: whole.particles().clone(),
            ..setup
        };
        let mut resumed = Simulation::builder(at_save).law(Coulomb).build();
        assert_eq!(
            resumed.initial_contacts(),
            1,
            "only the pressed disk overlaps"
        );
        resumed.load_history(whole.steps_done(), &saved);
        assert_eq!(resumed.saved_contacts(), saved);
        for _ in 0..20 {
            whole.step().unwrap();
            resumed.step().unwrap();
        }
        assert_eq!(resumed.particles(), whole.particles());
    }

    /// A simulation built with the saved history ([`crate::Builder::history`]) is the one
    /// built and then loaded at step 0: the same contacts counted at t = 0, the same history,
    /// and the same particles to the bit after steps that turn the springs.
    #[test]
    fn building_with_a_history_is_building_then_loading_it() {
        let setup = stack(Vec2::new(0.01, 0.0));
        let mut first = Simulation::builder(setup.clone())
            .detector(AllPairs)
            .law(Coulomb)
            .build();
        for _ in 0..40 {
            first.step().unwrap();
        }
        let saved = first.saved_contacts();
        assert!(
            saved.pairs.iter().any(|(_, _, h)| h.f_t != 0.0),
            "{saved:?}"
        );
        let at_end = Setup {
            particles: first.particles().clone(),
            ..setup
        };
        let builder = || {
            Simulation::builder(at_end.clone())
                .detector(AllPairs)
                .law(Coulomb)
        };
        let mut loaded = builder().build();
        loaded.load_history(0, &saved);
        let mut built = builder().history(saved.clone()).build();
        assert_eq!(built.initial_contacts(), loaded.initial_contacts());
        assert_eq!(built.initial_contacts(), 3);
        assert_eq!(built.saved_contacts(), saved);
        for _ in 0..40 {
            loaded.step().unwrap();
            built.step().unwrap();
        }
        assert_eq!(built.particles(), loaded.particles());
        assert_eq!(built.saved_contacts(), loaded.saved_contacts());
        assert_ne!(built.saved_contacts(), saved, "the contacts moved on");
    }
}
