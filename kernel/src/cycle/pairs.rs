//! Stage 2 for disk-disk contacts: every detected candidate pair that overlaps is resolved
//! and recorded ([`super::record`]), in candidate order, on the calling thread or on a
//! thread pool ([`PairPool`]) with the same result to the bit.
//!
//! Inputs: [`ContactInput`] and the candidate pairs of stage 1 (sorted, `i < j`). Outputs:
//! [`ContactOutput`], with the pair histories merged ([`crate::contact::ContactStore`]), and
//! the first disk of a contact deeper than [`MAX_OVERLAP_FRACTION`] of the smaller radius.

use super::record::{ContactInput, ContactOutput, ResolvedContact};
use crate::contact::apply::{load_first, load_second, on_first, Other};
use crate::contact::law::CarriedChange;
use crate::contact::store::{pair_key, unpack_key};
use crate::contact::tangential::TangentialLaw;
use crate::contact::{ContactGeometry, Motion, RelativeVelocity};
use crate::guard::MAX_OVERLAP_FRACTION;
use crate::ledger::EnergyLedger;
use crate::particles::Particles;
use rayon::prelude::*;

/// Chunks of the candidate list per thread in the threaded pass (load balance against the
/// cost of starting each chunk's history cursor, a binary search).
const CHUNKS_PER_THREAD: usize = 8;

/// Below this many candidates the pass stays on the calling thread (the same results): the
/// pool's two round trips per step cost more than they save. On 2 shared cores (2026-12-21)
/// two threads ran the 350-disk bench packing (860 candidates behind the 1 mm skin) at
/// 0.43-0.53x of one thread and the 1000-disk one (2478) at 0.74-0.91x in four runs of five;
/// from 10^4 disks (24981) on they were 0.8-1.3x, the host's noise hiding the crossover in
/// between. The bench packings have 2.5 candidates per disk: the bound is about 1650 disks.
const MIN_THREADED_CANDIDATES: usize = 4096;

/// The pair contacts of `candidates`, recorded into `out`; on `pool` when one is given and
/// the scheme is explicit (`DEFERRED = false`). Returns the first particle (in candidate
/// order) of a contact deeper than allowed.
pub(crate) fn pass<T: TangentialLaw, L: EnergyLedger, const DEFERRED: bool>(
    input: &ContactInput,
    candidates: &[(u32, u32)],
    pool: Option<&mut PairPool>,
    out: &mut ContactOutput<L>,
) -> Option<usize> {
    out.histories.pairs.begin();
    let too_deep = match pool {
        Some(pool) if !DEFERRED && candidates.len() >= pool.min_candidates => {
            pool.run::<T, L>(input, candidates, out)
        }
        _ => serial::<T, L, DEFERRED>(input, candidates, out),
    };
    out.histories.pairs.finish();
    too_deep
}

/// The pair contacts of `candidates` on the calling thread.
fn serial<T: TangentialLaw, L: EnergyLedger, const DEFERRED: bool>(
    input: &ContactInput,
    candidates: &[(u32, u32)],
    out: &mut ContactOutput<L>,
) -> Option<usize> {
    let p = input.particles;
    let mut too_deep = None;
    for &(i, j) in candidates {
        let (i, j) = (i as usize, j as usize);
        let Some((geo, dv)) = pair_contact::<T>(p, i, j) else {
            continue;
        };
        too_deep = too_deep.or_else(|| too_deep_member(p, i, j, &geo));
        let key = pair_key(i, j);
        let previous = out.histories.pairs.previous(key);
        let other = Other::Particle(j, p.radius[j]);
        out.record::<T, DEFERRED>(input, i, other, &geo, dv, previous, key);
    }
    too_deep
}

/// One pair contact of the threaded pass as its two particles' workers load it: its key, its
/// force on i (`on_first`), the tangential part for the torques and the history it keeps
/// (64 bytes: what the pass writes and reads back per contact is most of its cost).
#[derive(Clone, Copy, Debug)]
struct PairLoad {
    key: u64,
    on_i: crate::math::Vec2,
    f_t: f64,
    history: crate::contact::SpringHistory,
}

/// The candidates of one range of particles (every candidate whose i lies in it) and the
/// contacts a worker found among them, in candidate order.
#[derive(Clone, Debug, Default)]
struct PairChunk {
    /// The range of particles, `first..end`.
    first: usize,
    end: usize,
    /// The range of candidates.
    candidates: std::ops::Range<usize>,
    loads: Vec<PairLoad>,
    /// With a ledger that books contacts, each contact's geometry and resolution.
    booked: Vec<(ContactGeometry, ResolvedContact)>,
    /// With a ledger that books only carried energy, the carried changes in order.
    carried: Vec<CarriedChange>,
    /// The contacts whose j lies beyond `end`: the range j lies in and the contact's position
    /// in `loads`, sorted by range and within one range in candidate order (so a range finds
    /// the reactions it receives from this one without reading the others').
    outgoing: Vec<(u32, u32)>,
    too_deep: Option<usize>,
}

/// A private thread pool for the explicit pair pass ([`crate::Builder::threads`]), with the
/// serial pass's results to the bit.
///
/// The particles are cut into ranges, each holding the candidates whose i lies in it (a
/// contiguous run of the sorted list), about [`CHUNKS_PER_THREAD`] per worker. Each range is
/// resolved on a worker, which also sorts the contacts whose j lies beyond it by the range j
/// lies in; then each range's worker sums into its own particles, first the reactions of the
/// contacts of earlier ranges whose j lies in it (range by range, each in candidate order),
/// then its own contacts, in candidate order. A particle's sum is the serial pass's in the
/// serial order: every contact of an earlier range precedes in key order every contact whose
/// i lies in the particle's range. The histories are written at their final slots, the ledger booked in candidate
/// order on the calling thread.
pub(crate) struct PairPool {
    pool: rayon::ThreadPool,
    threads: usize,
    chunks: Vec<PairChunk>,
    /// The first particle of each range, in order (to find the range a particle lies in).
    firsts: Vec<usize>,
    /// Fewer candidates than this run serially ([`MIN_THREADED_CANDIDATES`]).
    min_candidates: usize,
}

/// A pool of worker threads that could not be started ([`crate::Builder::try_build`]): the
/// count asked for and the operating system's reason.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PoolError {
    /// The workers asked for.
    pub threads: usize,
    /// Why they could not be started.
    pub reason: String,
}

impl std::fmt::Display for PoolError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "could not start {} worker threads for the contact pass: {}",
            self.threads, self.reason
        )
    }
}

impl std::error::Error for PoolError {}

impl PairPool {
    /// A pool of `threads` workers; `Ok(None)` for one thread (the pass runs serially), an
    /// error when the workers cannot be started (a thread count asked for is never quietly
    /// dropped).
    pub fn new(threads: usize) -> Result<Option<Self>, PoolError> {
        Self::start(threads, rayon::ThreadPoolBuilder::new())
    }

    /// [`PairPool::new`] from `builder` (the tests give one that cannot start).
    fn start(threads: usize, builder: rayon::ThreadPoolBuilder) -> Result<Option<Self>, PoolError> {
        if threads < 2 {
            return Ok(None);
        }
        let pool = builder
            .num_threads(threads)
            .build()
            .map_err(|e| PoolError {
                threads,
                reason: e.to_string(),
            })?;
        Ok(Some(PairPool {
            pool,
            threads,
            chunks: Vec::new(),
            firsts: Vec::new(),
            min_candidates: MIN_THREADED_CANDIDATES,
        }))
    }

    /// Its worker count.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Bytes its ranges' contact loads hold on the heap.
    pub fn heap_bytes(&self) -> crate::memory::Bytes {
        use crate::memory::of;
        of(&self.chunks)
            + self
                .chunks
                .iter()
                .map(|c| of(&c.loads) + of(&c.booked) + of(&c.carried) + of(&c.outgoing))
                .sum::<crate::memory::Bytes>()
    }

    /// Runs `work` on the pool (for the other stages that share it,
    /// [`super::threaded_update`]).
    pub fn install<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        self.pool.install(work)
    }

    /// Cuts the particles into ranges of about equal candidate counts (a range starts at the
    /// first candidate of its i; the last one ends at particle `n`).
    fn cut(&mut self, candidates: &[(u32, u32)], n: usize) {
        let per = candidates
            .len()
            .div_ceil(self.threads * CHUNKS_PER_THREAD)
            .max(1);
        // (first candidate, first particle) of each range.
        let mut starts = vec![(0, 0)];
        for k in (per..candidates.len()).step_by(per) {
            let i = candidates[k].0;
            let s = candidates.partition_point(|c| c.0 < i);
            if s > starts[starts.len() - 1].0 {
                starts.push((s, i as usize));
            }
        }
        let ends = starts
            .iter()
            .skip(1)
            .copied()
            .chain([(candidates.len(), n)]);
        self.chunks.resize_with(starts.len(), PairChunk::default);
        for ((chunk, &(s, first)), (e, end)) in self.chunks.iter_mut().zip(&starts).zip(ends) {
            (chunk.first, chunk.end, chunk.candidates) = (first, end, s..e);
        }
        self.firsts.clear();
        self.firsts.extend(starts.iter().map(|&(_, first)| first));
    }

    /// Returns what [`serial`] returns, bitwise (explicit scheme only).
    fn run<T: TangentialLaw, L: EnergyLedger>(
        &mut self,
        input: &ContactInput,
        candidates: &[(u32, u32)],
        out: &mut ContactOutput<L>,
    ) -> Option<usize> {
        let p = input.particles;
        self.cut(candidates, p.len());
        let pairs = &out.histories.pairs;
        let (chunks, firsts) = (&mut self.chunks, &self.firsts);
        // Resolve every range's contacts from the previous histories.
        self.pool.install(|| {
            chunks.par_iter_mut().for_each(|chunk| {
                chunk.loads.clear();
                chunk.booked.clear();
                chunk.carried.clear();
                chunk.outgoing.clear();
                chunk.too_deep = None;
                let cands = &candidates[chunk.candidates.clone()];
                let Some(&(i0, j0)) = cands.first() else {
                    return;
                };
                let mut history = pairs.reader_from(pair_key(i0 as usize, j0 as usize));
                for &(i, j) in cands {
                    let (i, j) = (i as usize, j as usize);
                    let Some((geo, dv)) = pair_contact::<T>(p, i, j) else {
                        continue;
                    };
                    chunk.too_deep = chunk.too_deep.or_else(|| too_deep_member(p, i, j, &geo));
                    let key = pair_key(i, j);
                    let previous = history.previous(key);
                    let resolved = ResolvedContact::new::<T>(input, &geo, dv, previous, L::ACTIVE);
                    if j >= chunk.end {
                        let range = firsts.partition_point(|&first| first <= j) - 1;
                        chunk
                            .outgoing
                            .push((range as u32, chunk.loads.len() as u32));
                    }
                    let f = &resolved.contact.forces;
                    let f_t = f.tangential();
                    chunk.loads.push(PairLoad {
                        key,
                        on_i: on_first(geo.n, geo.t, f.normal(), f_t),
                        f_t,
                        history: resolved.contact.history(&geo),
                    });
                    if L::BOOKS_CONTACTS {
                        chunk.booked.push((geo, resolved));
                    } else if let Some(change) = resolved.carried {
                        chunk.carried.push(change);
                    }
                }
                // By range, then position: candidate order within each range (no scratch
                // allocation, unlike a stable sort by range alone).
                chunk.outgoing.sort_unstable();
            });
        });
        // Sum into each range's particles and keep its histories at their slots.
        let kept: usize = self.chunks.iter().map(|c| c.loads.len()).sum();
        let (mut keys, mut hist) = out.histories.pairs.keep_all(kept);
        let turns = !out.torque.is_empty();
        let mut views = Vec::with_capacity(self.chunks.len());
        let (mut force, mut torque) = (&mut out.force[..], &mut out.torque[..]);
        for chunk in &self.chunks {
            let len = chunk.end - chunk.first;
            let (f, rest_f) = force.split_at_mut(len);
            let (t, rest_t) = torque.split_at_mut(if turns { len } else { 0 });
            let (k, rest_k) = keys.split_at_mut(chunk.loads.len());
            let (h, rest_h) = hist.split_at_mut(chunk.loads.len());
            views.push((f, t, k, h));
            (force, torque, keys, hist) = (rest_f, rest_t, rest_k, rest_h);
        }
        let chunks = &self.chunks;
        self.pool.install(|| {
            views
                .par_iter_mut()
                .enumerate()
                .for_each(|(c, (force, torque, keys, hist))| {
                    let chunk = &chunks[c];
                    let at = |k: usize| k - chunk.first;
                    for earlier in &chunks[..c] {
                        let sent = &earlier.outgoing;
                        let from = sent.partition_point(|&(range, _)| (range as usize) < c);
                        let into_this = sent[from..].iter().take_while(|s| s.0 as usize == c);
                        for &(_, o) in into_this {
                            let load = &earlier.loads[o as usize];
                            let j = unpack_key(load.key).1;
                            let tau = turns.then(|| &mut torque[at(j)]);
                            load_second(&mut force[at(j)], tau, load.on_i, load.f_t, p.radius[j]);
                        }
                    }
                    for (s, c) in chunk.loads.iter().enumerate() {
                        let (i, j) = unpack_key(c.key);
                        let tau = turns.then(|| &mut torque[at(i)]);
                        load_first(&mut force[at(i)], tau, c.on_i, c.f_t, p.radius[i]);
                        if j < chunk.end {
                            let tau = turns.then(|| &mut torque[at(j)]);
                            load_second(&mut force[at(j)], tau, c.on_i, c.f_t, p.radius[j]);
                        }
                        keys[s] = c.key;
                        hist[s] = c.history;
                    }
                });
        });
        let mut too_deep = None;
        for chunk in &self.chunks {
            too_deep = too_deep.or(chunk.too_deep);
            // In candidate order, as the serial pass books them.
            for ((geo, resolved), c) in chunk.booked.iter().zip(&chunk.loads) {
                let (i, j) = unpack_key(c.key);
                out.book(input, i, Other::Particle(j, p.radius[j]), geo, resolved);
            }
            for &change in &chunk.carried {
                out.ledger.carried(change, input.physics);
            }
        }
        too_deep
    }
}

/// Geometry and relative velocity (j with respect to i, at the half-step velocities) of disks
/// i and j, or `None` when they do not overlap.
#[inline(always)]
fn pair_contact<T: TangentialLaw>(
    p: &Particles,
    i: usize,
    j: usize,
) -> Option<(ContactGeometry, RelativeVelocity)> {
    let (ri, rj) = (p.radius[i], p.radius[j]);
    let geo = ContactGeometry::disks(p.pos[i], ri, p.pos[j], rj)?;
    let motion = |k: usize, r: f64| Motion {
        vel: p.vel[k],
        omega: p.omega[k],
        r,
    };
    let dv = RelativeVelocity::between(motion(i, ri), motion(j, rj), (geo.n, geo.t), T::ACTIVE);
    Some((geo, dv))
}

/// The smaller disk of a contact deeper than [`MAX_OVERLAP_FRACTION`] of its radius, if any.
#[inline(always)]
fn too_deep_member(p: &Particles, i: usize, j: usize, geo: &ContactGeometry) -> Option<usize> {
    let (ri, rj) = (p.radius[i], p.radius[j]);
    (geo.overlap >= MAX_OVERLAP_FRACTION * ri.min(rj)).then_some(if ri <= rj { i } else { j })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::tangential::Coulomb;
    use crate::detect::{AllPairs, PairDetector};
    use crate::particles::Particles;
    use crate::testing::{cluster, input, Scratch};

    /// `cluster(n)` with its particles renumbered by a fixed shuffle, so most contacts join
    /// particles of distant ranges (the threaded pass's cross-range reactions).
    fn shuffled_cluster(n: usize) -> (Particles, crate::material::ContactPhysics) {
        let (p, physics) = cluster(n);
        let order: Vec<usize> = (0..n).map(|k| (k * 37 + 11) % n).collect();
        fn pick<T: Copy>(v: &[T], order: &[usize]) -> Vec<T> {
            order.iter().map(|&k| v[k]).collect()
        }
        let q = Particles {
            pos: pick(&p.pos, &order),
            vel: pick(&p.vel, &order),
            theta: pick(&p.theta, &order),
            omega: pick(&p.omega, &order),
            radius: pick(&p.radius, &order),
            mass: pick(&p.mass, &order),
            inertia: pick(&p.inertia, &order),
        };
        (q, physics)
    }

    /// A pool whose workers cannot start is an error naming the count and the reason; one
    /// thread needs no pool.
    #[test]
    fn a_pool_that_cannot_start_is_an_error() {
        // No worker can get a stack of half the address space.
        let unstartable = rayon::ThreadPoolBuilder::new().stack_size(usize::MAX / 2);
        let e = PairPool::start(3, unstartable).err().expect("an error");
        assert_eq!(e.threads, 3);
        assert!(!e.reason.is_empty());
        assert!(
            e.to_string()
                .starts_with("could not start 3 worker threads"),
            "{e}"
        );
        assert!(PairPool::new(1).unwrap().is_none());
        assert!(PairPool::new(2).unwrap().is_some());
    }

    /// The threaded pass gives the serial pass's forces, torques, histories and deepest
    /// contact to the bit on 2 to 5 threads, on the step after too (histories carried): on a
    /// cluster in grid order and on one shuffled so that most contacts cross ranges.
    #[test]
    fn threaded_pass_equals_serial_bitwise() {
        for (p, physics) in [cluster(40), shuffled_cluster(96)] {
            let mut candidates = Vec::new();
            AllPairs.candidates(&p.pos, &p.radius, &mut candidates);
            let inp = input(&p, &physics);
            for threads in 2..=5 {
                let mut pool = PairPool::new(threads).unwrap().expect("a pool");
                pool.min_candidates = 0;
                let (mut serial, mut threaded) = (Scratch::new(p.len()), Scratch::new(p.len()));
                for _ in 0..2 {
                    serial.force.fill(Default::default());
                    threaded.force.fill(Default::default());
                    let a =
                        pass::<Coulomb, _, false>(&inp, &candidates, None, &mut serial.output());
                    let b = pass::<Coulomb, _, false>(
                        &inp,
                        &candidates,
                        Some(&mut pool),
                        &mut threaded.output(),
                    );
                    assert_eq!(a, b);
                    assert_eq!(serial.force, threaded.force, "{threads} threads");
                    assert_eq!(serial.torque, threaded.torque, "{threads} threads");
                    assert!(serial.histories.pairs.len() > p.len());
                    assert!(serial
                        .histories
                        .pairs
                        .iter()
                        .eq(threaded.histories.pairs.iter()));
                }
                assert!(pool.chunks.len() > 2, "{} ranges", pool.chunks.len());
                let crossing: usize = pool.chunks.iter().map(|c| c.outgoing.len()).sum();
                assert!(crossing > 40, "{crossing} contacts across ranges");
            }
        }
    }

    /// A simulation with the full energy ledger, and one with the guard's, on 1 and 3
    /// threads: the same particles and the same ledger totals to the bit after steps with
    /// contacts starting and ending.
    #[test]
    fn threaded_steps_keep_state_and_ledger_bitwise() {
        // All pairs of 96 disks are enough candidates for the pool to be used.
        let (p, _) = shuffled_cluster(96);
        const { assert!(96 * 95 / 2 >= MIN_THREADED_CANDIDATES) };
        let disks: Vec<_> = (0..p.len())
            .map(|k| {
                (
                    p.pos[k] + crate::math::Vec2::new(0.0, 0.011),
                    p.vel[k],
                    p.omega[k],
                )
            })
            .collect();
        let setup = crate::testing::on_floor(&disks);
        fn run<L: EnergyLedger + Default>(
            setup: &crate::Setup,
            threads: usize,
        ) -> (Particles, crate::LedgerTotals) {
            let mut sim = crate::Simulation::builder(setup.clone())
                .detector(AllPairs)
                .law(Coulomb)
                .ledger(L::default())
                .threads(threads)
                .build();
            for _ in 0..200 {
                sim.step().expect("stable");
            }
            (sim.particles().clone(), sim.ledger())
        }
        let (one, three) = (
            run::<crate::Ledger>(&setup, 1),
            run::<crate::Ledger>(&setup, 3),
        );
        assert_eq!(one, three);
        assert_ne!(one.1.work_spring, 0.0);
        let (one, three) = (
            run::<crate::ledger::GuardLedger>(&setup, 1),
            run::<crate::ledger::GuardLedger>(&setup, 3),
        );
        assert_eq!(one, three);
        assert_ne!(
            one.1.carried, 0.0,
            "contacts turned and carried their springs"
        );
    }

    /// A contact deeper than the smaller radius names its smaller disk.
    #[test]
    fn too_deep_names_the_smaller_disk() {
        let (mut p, physics) = cluster(2);
        p.pos[0] = crate::math::Vec2::new(0.0, 0.0);
        p.pos[1] = crate::math::Vec2::new(0.0025, 0.0);
        p.radius[0] = 0.01;
        p.radius[1] = 0.002;
        let inp = input(&p, &physics);
        let mut s = Scratch::new(2);
        let deep = pass::<Coulomb, _, false>(&inp, &[(0, 1)], None, &mut s.output());
        assert_eq!(deep, Some(1));
        let mut q = p.clone();
        q.pos[1].x = 0.0105;
        let inp = input(&q, &physics);
        let mut s = Scratch::new(2);
        assert_eq!(
            pass::<Coulomb, _, false>(&inp, &[(0, 1)], None, &mut s.output()),
            None
        );
    }
}
