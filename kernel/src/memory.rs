//! What a simulation's state holds on the heap, by part ([`crate::Simulation::heap_bytes`]):
//! for each buffer the bytes in use (its length) and reserved (its capacity). The resident
//! set counts the pages written: about the bytes in use for buffers filled to their length,
//! more for scratch buffers cleared after use, never the reserve a buffer's growth left
//! unwritten.

/// Calls `f(k, entry)` for every entry of `list` from the last to the first (`k` its index),
/// emptying `list` and giving its memory back as it goes (shrunk every eighth of the way), so
/// a large list converted into another is not held whole beside it. Stops at the first error,
/// `list` then holding the entries before it.
pub fn drain_from_end<T, E>(
    list: &mut Vec<T>,
    mut f: impl FnMut(usize, T) -> Result<(), E>,
) -> Result<(), E> {
    let shrink_every = (list.len() / 8).max(1 << 16);
    while let Some(entry) = list.pop() {
        let k = list.len();
        f(k, entry)?;
        if k.is_multiple_of(shrink_every) {
            list.shrink_to_fit();
        }
    }
    Ok(())
}

/// Bytes in use (length times element size) and reserved (capacity times element size).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Bytes {
    /// Length times element size.
    pub used: usize,
    /// Capacity times element size (at least `used`).
    pub reserved: usize,
}

impl std::ops::Add for Bytes {
    type Output = Bytes;
    fn add(self, o: Bytes) -> Bytes {
        Bytes {
            used: self.used + o.used,
            reserved: self.reserved + o.reserved,
        }
    }
}

impl std::iter::Sum for Bytes {
    fn sum<I: Iterator<Item = Bytes>>(iter: I) -> Bytes {
        iter.fold(Bytes::default(), |a, b| a + b)
    }
}

/// Heap bytes of a simulation's state by part.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HeapBytes {
    /// Particle state: positions, velocities, orientations, spins, radii, masses, inertias.
    pub particles: Bytes,
    /// The step's force and torque sums and the external forces.
    pub force_sums: Bytes,
    /// Contact histories (keys and springs of the pair and wall contacts).
    pub contacts: Bytes,
    /// The pair detector's lists and scratch arrays and the step's candidate list (behind a
    /// skin: its candidate list, reference positions and grown radii).
    pub detection: Bytes,
    /// The energy ledger's copies of the state and its accumulators.
    pub ledger: Bytes,
    /// The rest: the walls' candidates, the implicit scheme's contacts and work vectors, the
    /// thread pool's ranges.
    pub other: Bytes,
}

impl HeapBytes {
    /// All parts together.
    pub fn total(&self) -> Bytes {
        self.particles + self.force_sums + self.contacts + self.detection + self.ledger + self.other
    }
}

/// What `v` holds: its length and its capacity times the size of one element.
pub(crate) fn of<T>(v: &Vec<T>) -> Bytes {
    counted::<T>(v.len(), v.capacity())
}

/// What a buffer of `len` elements of `T` in room for `capacity` holds.
pub(crate) fn counted<T>(len: usize, capacity: usize) -> Bytes {
    let size = std::mem::size_of::<T>();
    Bytes {
        used: len * size,
        reserved: capacity * size,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_vector_counts_its_length_and_capacity_and_the_total_sums_the_parts() {
        let mut v: Vec<[f64; 3]> = Vec::with_capacity(10);
        v.push([0.0; 3]);
        assert_eq!(of(&v).used, 24);
        assert_eq!(of(&v).reserved, v.capacity() * 24);
        assert!(of(&v).reserved >= 240);
        let b = |k: usize| Bytes {
            used: k,
            reserved: 2 * k,
        };
        let h = HeapBytes {
            particles: b(1),
            force_sums: b(2),
            contacts: b(4),
            detection: b(8),
            ledger: b(16),
            other: b(32),
        };
        assert_eq!(h.total(), b(63));
    }

    /// A cluster of 64 disks on a floor behind a skin over NBS, after a few steps: each part
    /// uses what it must (72 bytes of state per disk; 40 per contact, wall contacts included;
    /// at least the skin's reference positions, grown radii and one pair per contact), the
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
        assert_eq!(h.particles.used, 72 * n, "{h:?}");
        assert_eq!(h.force_sums.used, 24 * n, "{h:?}");
        assert_eq!(h.contacts.used, 40 * contacts, "{h:?}");
        let skin_needs = 24 * n + 8 * guarded.pair_contacts().count();
        assert!(h.detection.used >= skin_needs, "{h:?}");
        assert!(h.ledger.used >= 16 * n, "{h:?}");
        assert_eq!(bare.heap_bytes().ledger, Bytes::default());
        assert_eq!(
            bare.heap_bytes().detection,
            Bytes::default(),
            "no pairs, no detector arrays"
        );
        assert!(h.other.reserved < 8 * n, "wall candidates only: {h:?}");
    }
}
