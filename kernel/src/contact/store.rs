//! Per-contact spring history, kept in a list sorted by contact key and merged each step.
//!
//! Contacts are keyed by the pair (i, j) with i < j (or by (wall, particle)), never by their
//! position in a list, so the history survives re-detection every step. Detection delivers the
//! contacts of a step in increasing key order; the store walks its previous list alongside
//! (a merge, O(contacts)), carries the history of contacts that persist, starts new ones at
//! zero, and drops the ones that ended. No hashing, so iteration order is defined.

use crate::math::Vec2;

/// The spring part of a contact force at the end of the last step it was active, in the
/// thesis's sign convention (force on body i: `F_n n + F_t t`, so compression is `F_n < 0`),
/// with the normal it was computed for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringHistory {
    /// Normal spring force on i along n, N.
    pub f_n: f64,
    /// Tangential spring force on i along t, N.
    pub f_t: f64,
    /// The contact normal when the history was written.
    pub n: Vec2,
}

/// Key of a disk-disk contact, `i < j`.
#[inline(always)]
pub fn pair_key(i: usize, j: usize) -> u64 {
    debug_assert!(i < j);
    ((i as u64) << 32) | j as u64
}

/// The two indices packed in a key.
#[inline(always)]
pub fn unpack_key(key: u64) -> (usize, usize) {
    ((key >> 32) as usize, (key & 0xffff_ffff) as usize)
}

/// Sorted contact histories with a merge cursor.
#[derive(Clone, Debug, Default)]
pub struct ContactStore {
    keys: Vec<u64>,
    hist: Vec<SpringHistory>,
    next_keys: Vec<u64>,
    next_hist: Vec<SpringHistory>,
    cursor: usize,
}

impl ContactStore {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts a detection pass.
    #[inline(always)]
    pub fn begin(&mut self) {
        self.next_keys.clear();
        self.next_hist.clear();
        self.cursor = 0;
    }

    /// The history of contact `key` carried from the previous pass, or `None` for a contact that
    /// starts now. Keys must be asked for in strictly increasing order within a pass.
    #[inline(always)]
    pub fn previous(&mut self, key: u64) -> Option<SpringHistory> {
        debug_assert!(self.next_keys.last().is_none_or(|&k| k < key));
        while self.cursor < self.keys.len() && self.keys[self.cursor] < key {
            self.cursor += 1;
        }
        (self.cursor < self.keys.len() && self.keys[self.cursor] == key)
            .then(|| self.hist[self.cursor])
    }

    /// A read-only cursor over the previous pass's histories starting at the first key not
    /// below `key`, for looking keys up from several threads at once (each thread a contiguous,
    /// increasing range of keys). Call between [`Self::begin`] and the first [`Self::keep`].
    pub fn reader_from(&self, key: u64) -> HistoryReader<'_> {
        HistoryReader {
            keys: &self.keys,
            hist: &self.hist,
            cursor: self.keys.partition_point(|&k| k < key),
        }
    }

    /// Records the history of an active contact for the next pass.
    #[inline(always)]
    pub fn keep(&mut self, key: u64, hist: SpringHistory) {
        self.next_keys.push(key);
        self.next_hist.push(hist);
    }

    /// Number of contacts kept so far in this pass (the slot the next [`Self::keep`] fills).
    #[inline(always)]
    pub fn kept(&self) -> usize {
        self.next_keys.len()
    }

    /// After [`Self::finish`], the active contact that was kept in `slot` (see [`Self::kept`]).
    #[inline(always)]
    pub fn active_mut(&mut self, slot: usize) -> &mut SpringHistory {
        &mut self.hist[slot]
    }

    /// Ends the pass: contacts not kept are dropped.
    #[inline(always)]
    pub fn finish(&mut self) {
        std::mem::swap(&mut self.keys, &mut self.next_keys);
        std::mem::swap(&mut self.hist, &mut self.next_hist);
    }

    /// Number of active contacts.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// Whether no contact is active.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// Active contacts in key order.
    pub fn iter(&self) -> impl Iterator<Item = (u64, &SpringHistory)> {
        self.keys.iter().copied().zip(self.hist.iter())
    }

    /// Replaces the whole store (used to load a saved contact history); `entries` must be
    /// sorted by key without duplicates.
    pub fn load(&mut self, entries: impl IntoIterator<Item = (u64, SpringHistory)>) {
        self.keys.clear();
        self.hist.clear();
        for (k, h) in entries {
            assert!(
                self.keys.last().is_none_or(|&last| last < k),
                "contact keys must be sorted and unique"
            );
            self.keys.push(k);
            self.hist.push(h);
        }
    }
}

/// A merge cursor over the histories of the previous pass ([`ContactStore::reader_from`]).
#[derive(Clone, Debug)]
pub struct HistoryReader<'a> {
    keys: &'a [u64],
    hist: &'a [SpringHistory],
    cursor: usize,
}

impl HistoryReader<'_> {
    /// As [`ContactStore::previous`]: keys in strictly increasing order.
    #[inline(always)]
    pub fn previous(&mut self, key: u64) -> Option<SpringHistory> {
        while self.cursor < self.keys.len() && self.keys[self.cursor] < key {
            self.cursor += 1;
        }
        (self.cursor < self.keys.len() && self.keys[self.cursor] == key)
            .then(|| self.hist[self.cursor])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn h(f: f64) -> SpringHistory {
        SpringHistory {
            f_n: f,
            f_t: 0.0,
            n: Vec2::new(1.0, 0.0),
        }
    }

    #[test]
    fn merge_carries_persisting_contacts_drops_ended_and_starts_new_at_none() {
        let mut s = ContactStore::new();
        s.begin();
        for (k, f) in [(1, -1.0), (5, -5.0), (9, -9.0)] {
            assert!(s.previous(k).is_none());
            s.keep(k, h(f));
        }
        s.finish();
        s.begin();
        assert!(s.previous(2).is_none());
        s.keep(2, h(-2.0));
        assert_eq!(s.previous(5).map(|x| x.f_n), Some(-5.0));
        s.keep(5, h(-5.5));
        assert_eq!(s.previous(9).map(|x| x.f_n), Some(-9.0));
        s.keep(9, h(-9.5));
        s.finish();
        let got: Vec<_> = s.iter().map(|(k, x)| (k, x.f_n)).collect();
        assert_eq!(got, vec![(2, -2.0), (5, -5.5), (9, -9.5)]);
    }

    #[test]
    fn keys_pack_and_unpack() {
        assert_eq!(unpack_key(pair_key(3, 70_000)), (3, 70_000));
        assert!(pair_key(1, 2) < pair_key(1, 3) && pair_key(1, 3) < pair_key(2, 3));
    }
}
