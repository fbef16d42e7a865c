//! Per-contact spring history, kept in a list sorted by contact key and merged each step.
//!
//! Contacts are keyed by the pair (i, j) with i < j (or by (wall, particle)), never by their
//! position in a list, so the history survives re-detection every step. Detection delivers the
//! contacts of a step in increasing key order; the store walks its previous list alongside
//! (a merge, O(contacts)), carries the history of contacts that persist, starts new ones at
//! zero, and drops the ones that ended. No hashing, so iteration order is defined.

use super::apply::Other;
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

/// Key of the contact of disk `i` with wall `w` (sorted by wall, then disk).
#[inline(always)]
pub fn wall_key(w: usize, i: usize) -> u64 {
    ((w as u64) << 32) | i as u64
}

/// The two indices packed in a key.
#[inline(always)]
pub fn unpack_key(key: u64) -> (usize, usize) {
    ((key >> 32) as usize, (key & 0xffff_ffff) as usize)
}

/// Sorted contact histories, merged in place each pass.
///
/// One list serves as both the previous pass's histories (read ahead of a cursor) and the new
/// pass's (written behind it). A contact that starts where no old entry has been consumed
/// yet would overwrite an unread one: that old entry moves to a small queue of pending entries
/// first (their keys all precede the unread rest of the list, so the merge stays ordered). The
/// queue holds at most the contacts started ahead of the ended ones in a pass, a handful,
/// where a second list cost 40 bytes per contact (about 100 bytes per particle at 2.4 contacts
/// per disk; peak memory at 10^6 disks fell from 439 to 307-341 bytes per particle).
#[derive(Clone, Debug, Default)]
pub struct ContactStore {
    keys: Vec<u64>,
    hist: Vec<SpringHistory>,
    /// Unread entries of the previous pass moved out of the way of new ones, in key order.
    pending: std::collections::VecDeque<(u64, SpringHistory)>,
    /// First unread entry of the previous pass in `keys` / `hist`.
    read: usize,
    /// Next entry of this pass (entries before it are this pass's).
    write: usize,
    /// End of the previous pass's entries.
    old_len: usize,
}

impl ContactStore {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts a detection pass.
    #[inline(always)]
    pub fn begin(&mut self) {
        self.pending.clear();
        self.read = 0;
        self.write = 0;
        self.old_len = self.keys.len();
    }

    /// The history of contact `key` carried from the previous pass, or `None` for a contact that
    /// starts now. Keys must be asked for in strictly increasing order within a pass, each one
    /// followed by its [`Self::keep`]; entries passed over are dropped (contacts that ended).
    #[inline(always)]
    pub fn previous(&mut self, key: u64) -> Option<SpringHistory> {
        debug_assert!(self.write == 0 || self.keys[self.write - 1] < key);
        while let Some(&(k, h)) = self.pending.front() {
            if k > key {
                return None;
            }
            self.pending.pop_front();
            if k == key {
                return Some(h);
            }
        }
        while self.read < self.old_len && self.keys[self.read] < key {
            self.read += 1;
        }
        if self.read < self.old_len && self.keys[self.read] == key {
            self.read += 1;
            return Some(self.hist[self.read - 1]);
        }
        None
    }

    /// A read-only cursor over the previous pass's histories starting at the first key not
    /// below `key`, for looking keys up from several threads at once (each thread a contiguous,
    /// increasing range of keys). Call between [`Self::begin`] and the first [`Self::keep`].
    pub fn reader_from(&self, key: u64) -> HistoryReader<'_> {
        debug_assert!(self.write == 0 && self.pending.is_empty());
        let keys = &self.keys[..self.old_len];
        HistoryReader {
            keys,
            hist: &self.hist[..self.old_len],
            cursor: keys.partition_point(|&k| k < key),
        }
    }

    /// Records the history of an active contact for the next pass.
    #[inline(always)]
    pub fn keep(&mut self, key: u64, hist: SpringHistory) {
        let w = self.write;
        if w == self.keys.len() {
            self.keys.push(key);
            self.hist.push(hist);
        } else {
            if w == self.read && w < self.old_len {
                // The slot holds an unread old entry: move it out of the way.
                self.pending.push_back((self.keys[w], self.hist[w]));
                self.read += 1;
            }
            self.keys[w] = key;
            self.hist[w] = hist;
        }
        self.write = w + 1;
    }

    /// The slots of all `len` contacts this pass keeps, to be filled at once in key order
    /// instead of by [`Self::keep`] (the threaded pass, which reads every previous history
    /// before it keeps any); [`Self::finish`] then ends the pass.
    pub(crate) fn keep_all(&mut self, len: usize) -> (&mut [u64], &mut [SpringHistory]) {
        debug_assert!(self.write == 0 && self.pending.is_empty());
        let blank = SpringHistory {
            f_n: 0.0,
            f_t: 0.0,
            n: Vec2::zeros(),
        };
        self.keys.resize(len, 0);
        self.hist.resize(len, blank);
        self.read = self.old_len;
        self.write = len;
        (&mut self.keys, &mut self.hist)
    }

    /// Number of contacts kept so far in this pass (the slot the next [`Self::keep`] fills).
    #[inline(always)]
    pub fn kept(&self) -> usize {
        self.write
    }

    /// After [`Self::finish`], the active contact that was kept in `slot` (see [`Self::kept`]).
    #[inline(always)]
    pub fn active_mut(&mut self, slot: usize) -> &mut SpringHistory {
        &mut self.hist[slot]
    }

    /// Ends the pass: contacts not kept are dropped.
    #[inline(always)]
    pub fn finish(&mut self) {
        self.keys.truncate(self.write);
        self.hist.truncate(self.write);
        self.pending.clear();
        self.old_len = self.write;
        self.read = self.write;
    }

    /// Number of active contacts.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// Bytes its keys and histories (and the merge's queue) hold on the heap.
    pub fn heap_bytes(&self) -> crate::memory::Bytes {
        crate::memory::of(&self.keys)
            + crate::memory::of(&self.hist)
            + crate::memory::counted::<(u64, SpringHistory)>(
                self.pending.len(),
                self.pending.capacity(),
            )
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
        // Every entry is this pass's (finish keeps the first `write`).
        self.write = self.keys.len();
        self.finish();
    }

    /// As [`Self::load`], taking the entries out of `list` (sorted by the key `entry` gives)
    /// and leaving it empty. The store's old entries are freed first and `list` gives its
    /// memory back as it empties (it is read from its end and shrunk every eighth), so a large
    /// history is not held twice at once (a packing file's: 48 bytes per contact beside the
    /// store's 40). The result is [`Self::load`]'s.
    pub fn load_draining<T>(
        &mut self,
        list: &mut Vec<T>,
        entry: impl Fn(T) -> (u64, SpringHistory),
    ) {
        self.keys = Vec::with_capacity(list.len());
        self.hist = Vec::with_capacity(list.len());
        let Ok(()) = crate::memory::drain_from_end(list, |_, e| {
            let (k, h) = entry(e);
            assert!(
                self.keys.last().is_none_or(|&later| k < later),
                "contact keys must be sorted and unique"
            );
            self.keys.push(k);
            self.hist.push(h);
            Ok::<_, std::convert::Infallible>(())
        });
        self.keys.reverse();
        self.hist.reverse();
        self.write = self.keys.len();
        self.finish();
    }
}

/// The contact histories of one simulation: disk-disk pairs (keys [`pair_key`]) and
/// disk-wall contacts (keys [`wall_key`]).
#[derive(Clone, Debug, Default)]
pub(crate) struct Histories {
    /// Disk-disk contacts.
    pub pairs: ContactStore,
    /// Disk-wall contacts.
    pub walls: ContactStore,
}

impl Histories {
    /// The store of contacts with `other`: the pair store for a particle, the wall store
    /// for a wall.
    #[inline(always)]
    pub fn with(&mut self, other: Other) -> &mut ContactStore {
        match other {
            Other::Particle(..) => &mut self.pairs,
            Other::Wall => &mut self.walls,
        }
    }

    /// Bytes both stores hold on the heap.
    pub fn heap_bytes(&self) -> crate::memory::Bytes {
        self.pairs.heap_bytes() + self.walls.heap_bytes()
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

    /// A loaded history replaces the store whole, whatever the last pass left in it (more
    /// entries than it had or fewer), by either loader; the next pass reads it.
    #[test]
    fn a_load_replaces_the_store_whatever_it_held() {
        let entries = |n: u64| {
            (0..n)
                .map(|k| (3 * k + 1, h(-(k as f64))))
                .collect::<Vec<_>>()
        };
        for (before, loaded) in [(1, 4), (4, 1), (0, 3), (3, 0)] {
            for draining in [false, true] {
                let mut s = ContactStore::new();
                s.begin();
                for (k, x) in entries(before) {
                    s.keep(k + 100, x);
                }
                s.finish();
                if draining {
                    let mut list = entries(loaded);
                    s.load_draining(&mut list, |e| e);
                    assert!(list.is_empty());
                } else {
                    s.load(entries(loaded));
                }
                let got: Vec<_> = s.iter().map(|(k, x)| (k, *x)).collect();
                assert_eq!(
                    got,
                    entries(loaded),
                    "{before} -> {loaded}, draining {draining}"
                );
                s.begin();
                for (k, x) in entries(loaded) {
                    assert_eq!(s.previous(k), Some(x));
                    s.keep(k, x);
                }
                s.finish();
                assert_eq!(s.len(), loaded as usize);
            }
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

    /// Random passes (contacts ending, starting and persisting anywhere in the list) against a
    /// map-based model of what the merge must give.
    #[test]
    fn in_place_merge_matches_a_map_over_random_passes() {
        use std::collections::BTreeMap;
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut store = ContactStore::new();
        let mut model: BTreeMap<u64, f64> = BTreeMap::new();
        for pass in 0..2000 {
            // Each pass: a random subset of 0..64 (density varies from pass to pass).
            let density = next() % 64;
            let keys: Vec<u64> = (0..64).filter(|_| next() % 64 < density).collect();
            store.begin();
            let mut new_model = BTreeMap::new();
            for &k in &keys {
                let got = store.previous(k).map(|x| x.f_n);
                assert_eq!(got, model.get(&k).copied(), "pass {pass}, key {k}");
                let f = (pass * 100 + k as usize) as f64;
                store.keep(k, h(f));
                new_model.insert(k, f);
            }
            store.finish();
            model = new_model;
            let listed: Vec<(u64, f64)> = store.iter().map(|(k, x)| (k, x.f_n)).collect();
            let expected: Vec<(u64, f64)> = model.iter().map(|(&k, &f)| (k, f)).collect();
            assert_eq!(listed, expected, "pass {pass}");
        }
    }

    #[test]
    fn keys_pack_and_unpack() {
        assert_eq!(unpack_key(pair_key(3, 70_000)), (3, 70_000));
        assert!(pair_key(1, 2) < pair_key(1, 3) && pair_key(1, 3) < pair_key(2, 3));
    }
}
