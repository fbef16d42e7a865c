//! Stage 2 for disk-disk contacts: every detected candidate pair that overlaps is resolved
//! and recorded ([`super::record`]), in candidate order, on the calling thread or on a
//! thread pool ([`PairPool`]) with the same result to the bit.
//!
//! Inputs: [`ContactInput`] and the candidate pairs of stage 1 (sorted, `i < j`). Outputs:
//! [`ContactOutput`], with the pair histories merged ([`crate::contact::ContactStore`]), and
//! the first disk of a contact deeper than [`MAX_OVERLAP_FRACTION`] of the smaller radius.

use super::record::{ContactInput, ContactOutput, ResolvedContact};
use crate::contact::apply::Other;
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
        Some(pool) if !DEFERRED => pool.run::<T, L>(input, candidates, out),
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

/// One pair contact of the threaded pass, resolved on a worker and committed on the calling
/// thread in candidate order.
#[derive(Clone, Copy, Debug)]
struct PairOut {
    key: u64,
    geo: ContactGeometry,
    resolved: ResolvedContact,
}

/// The contacts one worker found in its contiguous range of candidates, in candidate order.
#[derive(Clone, Debug, Default)]
struct PairChunk {
    out: Vec<PairOut>,
    too_deep: Option<usize>,
}

/// A private thread pool for the explicit pair pass ([`crate::Builder::threads`]): contacts
/// are resolved over fixed chunks of the candidate list and committed in candidate order, so
/// every force is summed in the order of the serial pass.
pub(crate) struct PairPool {
    pool: rayon::ThreadPool,
    threads: usize,
    chunks: Vec<PairChunk>,
}

impl PairPool {
    /// A pool of `threads` workers; `None` for one thread or when no pool can be started
    /// (the pass then runs serially, with the same results).
    pub fn new(threads: usize) -> Option<Self> {
        if threads < 2 {
            return None;
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .ok()?;
        Some(PairPool {
            pool,
            threads,
            chunks: Vec::new(),
        })
    }

    /// Its worker count.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Returns what [`serial`] returns, bitwise (explicit scheme only).
    fn run<T: TangentialLaw, L: EnergyLedger>(
        &mut self,
        input: &ContactInput,
        candidates: &[(u32, u32)],
        out: &mut ContactOutput<L>,
    ) -> Option<usize> {
        let per = candidates
            .len()
            .div_ceil(self.threads * CHUNKS_PER_THREAD)
            .max(1);
        // Exactly one chunk per slice of candidates: a chunk left over from a step with more
        // candidates would otherwise be applied again with its stale contacts.
        self.chunks
            .resize_with(candidates.len().div_ceil(per), PairChunk::default);
        let (p, pairs) = (input.particles, &out.histories.pairs);
        let chunks = &mut self.chunks;
        self.pool.install(|| {
            chunks
                .par_iter_mut()
                .zip(candidates.par_chunks(per))
                .for_each(|(chunk, cands)| {
                    chunk.out.clear();
                    chunk.too_deep = None;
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
                        let resolved =
                            ResolvedContact::new::<T>(input, &geo, dv, previous, L::ACTIVE);
                        chunk.out.push(PairOut { key, geo, resolved });
                    }
                });
        });
        let mut too_deep = None;
        for chunk in &self.chunks {
            too_deep = too_deep.or(chunk.too_deep);
            for c in &chunk.out {
                let (i, j) = unpack_key(c.key);
                let other = Other::Particle(j, p.radius[j]);
                out.commit(input, i, other, &c.geo, &c.resolved, c.key);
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
    use crate::testing::{cluster, input, Scratch};

    /// The threaded pass gives the serial pass's forces, torques and histories to the bit, on
    /// a cluster with dozens of contacts and on the step after (histories carried).
    #[test]
    fn threaded_pass_equals_serial_bitwise() {
        let (p, physics) = cluster(40);
        let mut candidates = Vec::new();
        AllPairs.candidates(&p.pos, &p.radius, &mut candidates);
        let inp = input(&p, &physics);
        let mut serial = Scratch::new(p.len());
        let mut threaded = Scratch::new(p.len());
        let mut pool = PairPool::new(3).expect("a pool of 3 threads");
        for _ in 0..2 {
            serial.force.fill(Default::default());
            threaded.force.fill(Default::default());
            let a = pass::<Coulomb, _, false>(&inp, &candidates, None, &mut serial.output());
            let b = pass::<Coulomb, _, false>(
                &inp,
                &candidates,
                Some(&mut pool),
                &mut threaded.output(),
            );
            assert_eq!(a, b);
            assert_eq!(serial.force, threaded.force);
            assert_eq!(serial.torque, threaded.torque);
            let contacts = |s: &Scratch| {
                s.histories
                    .pairs
                    .iter()
                    .map(|(k, h)| (k, *h))
                    .collect::<Vec<_>>()
            };
            assert!(
                contacts(&serial).len() > 40,
                "{} contacts",
                contacts(&serial).len()
            );
            assert_eq!(contacts(&serial), contacts(&threaded));
        }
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
