//! A Verlet skin over any pair detector: the candidate list is built for radii grown by half a
//! skin and kept until some particle has moved far enough that a pair outside it could touch.
//!
//! Built at positions `P0` with radii `r + s/2`, the list holds every pair with
//! `|P0_j - P0_i| < r_i + r_j + s`. A pair outside it can overlap later only after the two
//! centres closed by `s`, i.e. after one of them moved by `s/2`. The list is rebuilt when any
//! particle has moved more than [`REBUILD_FRACTION`] `s` (below `s/2`, a margin for rounding in
//! the displacement test), or when the number of particles or a radius changed. The list is a
//! superset of the overlapping pairs, in increasing `(i, j)` order; the contact loop keeps those
//! that overlap, so a simulation's results are bitwise those of the inner detector.
//!
//! Measured (dense settled 10^4..10^6-disk Table 4-1 packings, skin 1 mm): NBS costs about
//! 75 ns per particle per call; behind the skin the per-step cost is the displacement test,
//! about 1 ns per particle, and the settled packing never rebuilds.

use crate::detect::PairDetector;
use crate::math::Vec2;

/// Rebuild once a particle has moved this fraction of the skin since the last build (the
/// guarantee needs less than 1/2).
pub const REBUILD_FRACTION: f64 = 0.4;

/// A Verlet skin over the pair detector `D` (see the module documentation).
#[derive(Clone, Debug, Default)]
pub struct Skin<D: PairDetector> {
    inner: D,
    skin: f64,
    /// Radii plus half the skin, as passed to `inner` at the last build.
    grown: Vec<f64>,
    /// Positions at the last build.
    anchor: Vec<Vec2>,
    /// Candidate pairs of the last build.
    list: Vec<(u32, u32)>,
    /// Whether `list` is lent out ([`PairDetector::lend`]) and not yet given back.
    lent: bool,
    builds: u64,
    calls: u64,
}

impl<D: PairDetector> Skin<D> {
    /// `inner` behind a skin of `skin` metres (`skin >= 0`; 0 rebuilds whenever anything moved).
    pub fn new(inner: D, skin: f64) -> Self {
        assert!(
            skin >= 0.0 && skin.is_finite(),
            "skin must be finite and >= 0"
        );
        Skin {
            inner,
            skin,
            grown: Vec::new(),
            anchor: Vec::new(),
            list: Vec::new(),
            lent: false,
            builds: 0,
            calls: 0,
        }
    }

    /// The skin, m.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// The inner detector.
    pub fn inner(&self) -> &D {
        &self.inner
    }

    /// How many times the list was built, and how many calls asked for it.
    pub fn builds_and_calls(&self) -> (u64, u64) {
        (self.builds, self.calls)
    }

    /// Whether the list of the last build still covers every overlapping pair at `pos`.
    fn still_valid(&self, pos: &[Vec2], radius: &[f64]) -> bool {
        if self.lent || self.anchor.len() != pos.len() || self.grown.len() != radius.len() {
            return false;
        }
        let half = 0.5 * self.skin;
        let limit = REBUILD_FRACTION * self.skin;
        let limit2 = limit * limit;
        // Written as a fold without early exit so it vectorises; NaN counts as moved.
        let moved = pos.iter().zip(&self.anchor).fold(false, |m, (p, a)| {
            let d2 = (p - a).norm_squared();
            m | d2.is_nan() | (d2 > limit2)
        });
        let resized = radius
            .iter()
            .zip(&self.grown)
            .fold(false, |m, (r, g)| m | (r + half != *g));
        !(moved || resized)
    }

    fn build(&mut self, pos: &[Vec2], radius: &[f64]) {
        let half = 0.5 * self.skin;
        self.grown.clear();
        self.grown.extend(radius.iter().map(|r| r + half));
        self.anchor.clear();
        self.anchor.extend_from_slice(pos);
        self.inner.candidates(pos, &self.grown, &mut self.list);
        // The list is kept until the next build, the inner detector's scratch is not needed
        // until then: with NBS about 50 bytes per particle of a dense packing.
        self.inner.release_scratch();
        self.builds += 1;
    }

    fn refresh(&mut self, pos: &[Vec2], radius: &[f64]) {
        self.calls += 1;
        if !self.still_valid(pos, radius) {
            self.lent = false;
            self.build(pos, radius);
        }
    }
}

impl<D: PairDetector> PairDetector for Skin<D> {
    const ACTIVE: bool = D::ACTIVE;

    /// The pairs within `r_i + r_j + skin` at the last build (a copy of the kept list).
    fn candidates(&mut self, pos: &[Vec2], radius: &[f64], out: &mut Vec<(u32, u32)>) {
        self.refresh(pos, radius);
        out.clear();
        out.extend_from_slice(&self.list);
    }

    /// As [`Self::candidates`], but swaps the kept list into `out` instead of copying it (about
    /// 2 ns per particle and 24 bytes per particle of memory saved in a dense packing).
    fn lend(&mut self, pos: &[Vec2], radius: &[f64], out: &mut Vec<(u32, u32)>) {
        self.refresh(pos, radius);
        std::mem::swap(&mut self.list, out);
        self.lent = true;
    }

    fn give_back(&mut self, list: &mut Vec<(u32, u32)>) {
        if self.lent {
            std::mem::swap(&mut self.list, list);
            self.lent = false;
        }
    }

    /// The list holds while no particle moved [`REBUILD_FRACTION`] `s` (< `s / 2`) since its
    /// build.
    fn kept_since(&self) -> Option<(u64, f64)> {
        (self.builds > 0).then_some((self.builds, self.skin))
    }

    /// The kept list, reference positions and grown radii, and the inner detector's arrays.
    fn heap_bytes(&self) -> crate::memory::Bytes {
        use crate::memory::of;
        of(&self.grown) + of(&self.anchor) + of(&self.list) + self.inner.heap_bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::AllPairs;
    use crate::nbs::Nbs;

    fn overlapping(pos: &[Vec2], radius: &[f64]) -> Vec<(u32, u32)> {
        let mut all = Vec::new();
        AllPairs.candidates(pos, radius, &mut all);
        all.retain(|&(i, j)| {
            let (i, j) = (i as usize, j as usize);
            let reach = radius[i] + radius[j];
            (pos[j] - pos[i]).norm_squared() < reach * reach
        });
        all
    }

    /// Random walk of a jittered lattice: at every step the skin's list, filtered by overlap,
    /// equals the overlapping pairs, and it rebuilds only after displacements near the skin.
    #[test]
    fn filtered_list_is_the_overlapping_pairs_while_particles_move() {
        let mut state = 12345u64;
        let mut unit = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut pos: Vec<Vec2> = (0..150)
            .map(|k| Vec2::new((k % 15) as f64 * 0.9, (k / 15) as f64 * 0.9))
            .collect();
        let radius: Vec<f64> = (0..150)
            .map(|k| 0.4 + 0.1 * ((k * 7) % 5) as f64 / 4.0)
            .collect();
        let mut skin = Skin::new(Nbs::new(), 0.2);
        let mut out = Vec::new();
        for step in 0..300 {
            for p in pos.iter_mut() {
                *p += Vec2::new(unit(), unit()) * 0.02;
            }
            if step % 2 == 0 {
                skin.lend(&pos, &radius, &mut out);
            } else {
                skin.candidates(&pos, &radius, &mut out);
            }
            assert!(out.windows(2).all(|w| w[0] < w[1]), "sorted, no duplicates");
            let mut kept = out.clone();
            kept.retain(|&(i, j)| {
                let (i, j) = (i as usize, j as usize);
                let reach = radius[i] + radius[j];
                (pos[j] - pos[i]).norm_squared() < reach * reach
            });
            assert_eq!(kept, overlapping(&pos, &radius), "step {step}");
            // Between builds the inner detector holds no scratch (it rebuilds it each time).
            assert_eq!(skin.inner().heap_bytes().reserved, 0, "step {step}");
            if step % 2 == 0 {
                skin.give_back(&mut out);
            }
        }
        let (builds, calls) = skin.builds_and_calls();
        assert!(
            builds > 1 && builds < calls / 2,
            "{builds} builds in {calls} calls"
        );
    }

    #[test]
    fn a_list_not_given_back_is_rebuilt() {
        let pos = [Vec2::new(0.0, 0.0), Vec2::new(0.9, 0.0)];
        let r = [0.5, 0.5];
        let mut skin = Skin::new(Nbs::new(), 0.1);
        let mut out = Vec::new();
        skin.lend(&pos, &r, &mut out);
        assert_eq!(out, vec![(0, 1)]);
        out.clear();
        let mut again = Vec::new();
        skin.lend(&pos, &r, &mut again);
        assert_eq!(again, vec![(0, 1)]);
        assert_eq!(skin.builds_and_calls(), (2, 2));
    }
}
