//! Stage 0, once: the contacts that exist at t = 0 start with `F_n = -K_n overlap`
//! (compression) and `F_t = 0` (docs/files.md, Scene files), so a packing built with overlaps
//! starts at rest instead of with springs that are not yet loaded.
//!
//! Inputs: the detector, the particles and walls, `K_n`. Outputs: the histories and the
//! number of contacts started.

use super::walls::each_touching;
use crate::contact::store::{pair_key, wall_key, ContactStore, Histories};
use crate::contact::{ContactGeometry, SpringHistory};
use crate::detect::PairDetector;
use crate::particles::Particles;
use crate::wall::Wall;

/// Starts the contacts present in `p` against each other (found by `detector`, with
/// `candidates` as its scratch list) and against `walls`, into `histories`; returns how many
/// there are. With no `histories` they are only counted (a simulation that loads a saved
/// history instead, [`crate::Builder::history`]); the detector is called the same way.
pub(crate) fn start_contacts<D: PairDetector>(
    detector: &mut D,
    p: &Particles,
    walls: &[Wall],
    kn: f64,
    candidates: &mut Vec<(u32, u32)>,
    mut histories: Option<&mut Histories>,
) -> usize {
    if let Some(h) = histories.as_deref_mut() {
        h.pairs.begin();
        h.walls.begin();
    }
    let mut started = 0;
    // Counts a contact of t = 0 and, where the histories are kept, starts it there.
    let mut start = |store: fn(&mut Histories) -> &mut ContactStore, key, geo: ContactGeometry| {
        started += 1;
        if let Some(h) = histories.as_deref_mut() {
            let initial = SpringHistory {
                f_n: -kn * geo.overlap,
                f_t: 0.0,
                n: geo.n,
            };
            store(h).keep(key, initial);
        }
    };
    if D::ACTIVE {
        detector.candidates(&p.pos, &p.radius, candidates);
        for &(i, j) in candidates.iter() {
            let (i, j) = (i as usize, j as usize);
            if let Some(geo) = ContactGeometry::disks(p.pos[i], p.radius[i], p.pos[j], p.radius[j])
            {
                start(|h| &mut h.pairs, pair_key(i, j), geo);
            }
        }
    }
    each_touching(p, walls, |w, i, geo| {
        start(|h| &mut h.walls, wall_key(w, i), geo)
    });
    if let Some(h) = histories {
        h.pairs.finish();
        h.walls.finish();
    }
    started
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::{AllPairs, NoPairs};
    use crate::math::Vec2;
    use crate::testing::two_disks;

    /// Two overlapping disks on a floor that one of them presses into: two contacts, each
    /// compressed by `K_n` times its own overlap, with no tangential force; without a pair
    /// detector only the wall contact starts.
    #[test]
    fn contacts_at_t0_start_compressed() {
        let (mut p, physics) = two_disks(0.0195);
        p.pos[0].y = 0.0098;
        p.pos[1].y = 0.0102;
        let floor = Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).unwrap();
        let start = |pairs: bool, h: Option<&mut Histories>| {
            let walls = [floor];
            let candidates = &mut Vec::new();
            match pairs {
                true => start_contacts(&mut AllPairs, &p, &walls, physics.kn, candidates, h),
                false => start_contacts(&mut NoPairs, &p, &walls, physics.kn, candidates, h),
            }
        };
        let mut h = Histories::default();
        assert_eq!(start(true, Some(&mut h)), 2);
        assert_eq!((h.pairs.len(), h.walls.len()), (1, 1));
        let (_, pair) = h.pairs.iter().next().unwrap();
        let geo = ContactGeometry::disks(p.pos[0], 0.01, p.pos[1], 0.01).unwrap();
        assert_eq!(pair.f_n, -physics.kn * geo.overlap);
        assert_eq!((pair.f_t, pair.n), (0.0, geo.n));
        let (key, wall) = h.walls.iter().next().unwrap();
        assert_eq!(key, wall_key(0, 0));
        assert!((wall.f_n + physics.kn * 2e-4).abs() < 1e-12 * physics.kn);

        let mut h = Histories::default();
        assert_eq!(start(false, Some(&mut h)), 1);
        // Counted only: the same number, nothing kept.
        assert_eq!(start(true, None), 2);
    }
}
