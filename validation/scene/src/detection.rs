//! Pair detection: which detector a run uses, chosen by the scene's size (not by the caller),
//! and the detector of the packing, slope and benchmark runs — Munjiza's NBS behind a Verlet
//! skin ([`dem_kernel::skin`]), whose results are bitwise those of NBS alone.
//!
//! On packing (j) in the slope study (dt = 1e-4 s) NBS every step was about 6 % of a step;
//! behind the skin it is rebuilt only after some disk moved 0.4 mm.

use dem_kernel::skin::Skin;
use dem_kernel::Nbs;

/// Verlet skin, m (LAMMPS `neighbor 0.001 bin` in `bench-data/in.dem2d`; a fifth of the
/// smallest radius of the Table 4-1 disks), the most a scene gets ([`skin_for`]).
pub const SKIN: f64 = 0.001;

/// The skin as a share of the scene's smallest radius, where that is below [`SKIN`]'s.
pub const SKIN_SHARE: f64 = 0.2;

/// The detector type.
pub type Detector = Skin<Nbs>;

/// A fresh detector for disks of radii `radius`, its skin [`skin_for`] them.
pub fn detector(radius: &[f64]) -> Detector {
    Skin::new(Nbs::new(), skin_for(radius))
}

/// The skin of a scene: [`SKIN`], or a fifth of its smallest radius where that is less. A
/// fixed 1 mm around disks of 1e-9 m made every pair of a 10^4-disk scene a candidate (0.8 GB,
/// and 24 GB at 10^5 before the kernel was killed). The skin changes how often the list is
/// rebuilt, never a result (the pairs are those NBS finds at every step).
pub fn skin_for(radius: &[f64]) -> f64 {
    let r_min = radius.iter().fold(f64::INFINITY, |m, &r| m.min(r));
    SKIN.min(SKIN_SHARE * r_min).max(0.0)
}

/// Scenes with fewer particles than this test every pair each step; from this size on NBS
/// behind the skin is used. Measured with `cargo bench --bench run_detection` (`dem run`'s own
/// composition on the falling heap of [`crate::heap`], 2 shared cores, criterion medians,
/// 2026-12-17), ns per step, all pairs / skinned NBS: 360 / 201 (n = 2), 222 / 235 (3),
/// 296 / 306 (4); then 312 / 261 (8), 925 / 597 (16), 3933 / 742 (32), 7660 / 1450 (64),
/// 30072 / 2773 (128). Up to n = 4 the two are within this machine's noise of each other (the
/// n = 2 pair ran while other builds shared the cores); from 8 on NBS is faster and the gap
/// grows as n^2 / n. Below 8, all pairs is kept: no skin bookkeeping, nothing to rebuild.
pub const ALL_PAIRS_BELOW: usize = 8;

/// The pair detection of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detection {
    /// One particle: no pair loop at all.
    None,
    /// Every pair each step, O(n^2): cheapest for a handful of particles.
    AllPairs,
    /// Munjiza-NBS cells behind the [`SKIN`] Verlet list, O(n).
    NbsSkin,
}

impl Detection {
    /// The detection for a scene of `particles` particles.
    pub fn for_particles(particles: usize) -> Self {
        match particles {
            0 | 1 => Detection::None,
            n if n < ALL_PAIRS_BELOW => Detection::AllPairs,
            _ => Detection::NbsSkin,
        }
    }

    /// Its name in `summary.json` (`pair_detection`).
    pub fn name(self) -> &'static str {
        match self {
            Detection::None => "none",
            Detection::AllPairs => "all_pairs",
            Detection::NbsSkin => "nbs_skin",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_skin_is_a_fifth_of_the_smallest_radius_at_most_1_mm() {
        assert_eq!(skin_for(&[0.0075, 0.005]), SKIN);
        assert_eq!(skin_for(&[0.0075, 0.001]), 0.2 * 0.001);
        assert_eq!(skin_for(&[1e3, 1e-9]), 0.2 * 1e-9);
    }

    #[test]
    fn detection_follows_the_particle_count() {
        assert_eq!(Detection::for_particles(1), Detection::None);
        assert_eq!(Detection::for_particles(2), Detection::AllPairs);
        assert_eq!(
            Detection::for_particles(ALL_PAIRS_BELOW - 1),
            Detection::AllPairs
        );
        assert_eq!(
            Detection::for_particles(ALL_PAIRS_BELOW),
            Detection::NbsSkin
        );
        assert_eq!(Detection::for_particles(100_000).name(), "nbs_skin");
    }
}
