//! What a simulation's state holds on the heap, by part ([`crate::Simulation::heap_bytes`]):
//! the allocated capacity of each of its buffers. The resident set counts the pages written,
//! which for buffers filled to their length is about the same; a buffer's growth reserve
//! that was never written is counted here and not there.

/// Heap bytes of a simulation's state by part.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HeapBytes {
    /// Particle state: positions, velocities, orientations, spins, radii, masses, inertias.
    pub particles: usize,
    /// The step's force and torque sums and the external forces.
    pub force_sums: usize,
    /// Contact histories (keys and springs of the pair and wall contacts).
    pub contacts: usize,
    /// The pair detector's lists and scratch arrays and the step's candidate list (behind a
    /// skin: its candidate list, reference positions and grown radii).
    pub detection: usize,
    /// The energy ledger's copies of the state and its accumulators.
    pub ledger: usize,
    /// The rest: the walls' candidates, the implicit scheme's contacts and work vectors, the
    /// thread pool's ranges.
    pub other: usize,
}

impl HeapBytes {
    /// All parts together.
    pub fn total(&self) -> usize {
        self.particles + self.force_sums + self.contacts + self.detection + self.ledger + self.other
    }
}

/// The bytes `v` has allocated: its capacity times the size of one element.
pub(crate) fn of<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_vector_counts_its_capacity_and_the_total_sums_the_parts() {
        let mut v: Vec<[f64; 3]> = Vec::with_capacity(10);
        v.push([0.0; 3]);
        assert_eq!(of(&v), v.capacity() * 24);
        assert!(of(&v) >= 240);
        let h = HeapBytes {
            particles: 1,
            force_sums: 2,
            contacts: 4,
            detection: 8,
            ledger: 16,
            other: 32,
        };
        assert_eq!(h.total(), 63);
    }

    /// A cluster of 64 disks on a floor behind a skin over NBS, after a few steps: each part
    /// holds at least what it must (72 bytes of state per disk; 40 per contact, wall contacts
    /// included; the skin's reference positions, grown radii and one pair per contact), the
    /// force and torque sums, the guard's ledger its copy of the velocities; without a pool or
    /// the implicit scheme nothing beyond the walls' candidates; the minimal composition no
    /// ledger or detector arrays.
    #[test]
    fn each_part_holds_what_its_state_needs() {
        use crate::{Coulomb, GuardLedger, Nbs, Simulation, Skin};
        let (p, _) = crate::testing::cluster(64);
        let disks: Vec<_> = (0..p.len())
            .map(|k| {
                (
                    p.pos[k] + crate::math::Vec2::new(0.0, 0.0095),
                    p.vel[k],
                    0.0,
                )
            })
            .collect();
        let setup = crate::testing::on_floor(&disks);
        let n = setup.particles.len();
        let mut guarded = Simulation::builder(setup.clone())
            .detector(Skin::new(Nbs::new(), 1e-3))
            .law(Coulomb)
            .ledger(GuardLedger::default())
            .build();
        let mut bare = Simulation::builder(setup).build();
        for _ in 0..5 {
            guarded.step().expect("stable");
            bare.step().expect("stable");
        }
        let h = guarded.heap_bytes();
        let contacts = guarded.pair_contacts().count() + guarded.wall_contact_list().count();
        assert!(guarded.pair_contacts().count() > n, "a dense cluster");
        assert!(guarded.wall_contact_list().count() >= 8, "the bottom row");
        assert!(h.particles >= 72 * n, "{h:?}");
        assert!(h.force_sums >= 24 * n, "{h:?}");
        assert!(h.contacts >= 40 * contacts, "{h:?}");
        let skin_needs = 24 * n + 8 * guarded.pair_contacts().count();
        assert!(h.detection >= skin_needs, "{h:?}");
        assert!(h.ledger >= 16 * n, "{h:?}");
        assert_eq!(bare.heap_bytes().ledger, 0);
        assert_eq!(
            bare.heap_bytes().detection,
            0,
            "no pairs, no detector arrays"
        );
        assert!(h.other < 8 * n, "wall candidates only: {h:?}");
    }
}
