//! Contact detection: which disk pairs the contact loop examines.
//!
//! A detector delivers candidate pairs `(i, j)`, `i < j`, in increasing `(i, j)` order (the
//! history store merges on that order); the contact loop keeps those that overlap. The
//! cell-based Munjiza-NBS search (thesis 4.2) implements this same trait.

use crate::math::Vec2;

/// A broad phase for disk-disk contacts.
pub trait PairDetector: Send {
    /// Whether the scene has disk-disk contacts at all. When `false` the kernel skips the pair
    /// loop entirely (a disk on a wall pays nothing for pairs).
    const ACTIVE: bool;

    /// Fills `out` with candidate pairs in increasing `(i, j)` order, `i < j`. Every pair that
    /// overlaps (`d < r_i + r_j`) must be among them.
    fn candidates(&mut self, pos: &[Vec2], radius: &[f64], out: &mut Vec<(u32, u32)>);

    /// As [`Self::candidates`], for a caller that hands the list back unchanged with
    /// [`Self::give_back`] after use: a detector that keeps its list between calls
    /// ([`crate::Skin`]) swaps it into `out` instead of copying it. The default fills `out`.
    fn lend(&mut self, pos: &[Vec2], radius: &[f64], out: &mut Vec<(u32, u32)>) {
        self.candidates(pos, radius, out);
    }

    /// Takes back the list of the last [`Self::lend`]. The default does nothing.
    fn give_back(&mut self, list: &mut Vec<(u32, u32)>) {
        let _ = list;
    }

    /// For a detector that keeps its list between calls ([`crate::Skin`]): the number of the
    /// last build and the skin `s`, a promise that since the positions of that build no
    /// particle has moved by `s / 2` or more (as of the last call). The wall pass keeps its
    /// candidates on the same promise. `None` (the default): no such promise.
    fn kept_since(&self) -> Option<(u64, f64)> {
        None
    }

    /// Frees the scratch arrays of the last call, for a caller that calls rarely and keeps the
    /// result ([`crate::Skin`] after a build): the next call allocates them again. Results are
    /// unchanged. The default does nothing.
    fn release_scratch(&mut self) {}

    /// Bytes its lists and scratch arrays use and reserve on the heap
    /// ([`crate::HeapBytes::detection`]); none (the default) for a detector that keeps none.
    fn heap_bytes(&self) -> crate::memory::Bytes {
        crate::memory::Bytes::default()
    }
}

/// No disk-disk contacts: for scenes of one disk and walls.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoPairs;

impl PairDetector for NoPairs {
    const ACTIVE: bool = false;

    fn candidates(&mut self, _: &[Vec2], _: &[f64], out: &mut Vec<(u32, u32)>) {
        out.clear();
    }
}

/// Every pair is a candidate: O(n^2), for tiny scenes and as the reference the cell search is
/// checked against.
#[derive(Clone, Copy, Debug, Default)]
pub struct AllPairs;

impl PairDetector for AllPairs {
    const ACTIVE: bool = true;

    fn candidates(&mut self, pos: &[Vec2], _: &[f64], out: &mut Vec<(u32, u32)>) {
        out.clear();
        let n = pos.len() as u32;
        for i in 0..n {
            for j in i + 1..n {
                out.push((i, j));
            }
        }
    }
}
