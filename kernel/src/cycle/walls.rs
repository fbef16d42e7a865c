//! Stage 2 for disk-wall contacts: every disk touching every wall, resolved and recorded
//! ([`super::record`]) in key order (wall, then disk). The disks examined are each wall's
//! [`WallCandidates`]: behind the pair detector's skin, those within `r + s / 2` of the wall at
//! the skin's last build (a wall's distance changes by at most a disk's displacement, which
//! stays below `s / 2` until the skin rebuilds), so a settled packing scans its walls once
//! instead of every step; without a skin, every disk, every step.
//!
//! Inputs: [`ContactInput`], the walls and the detector's promise
//! ([`crate::detect::PairDetector::kept_since`]). Outputs: [`ContactOutput`], with the wall
//! histories merged, and the first disk whose centre reached a wall (an overlap of
//! [`MAX_OVERLAP_FRACTION`] of its radius).

use super::record::{ContactInput, ContactOutput};
use crate::contact::apply::Other;
use crate::contact::store::wall_key;
use crate::contact::tangential::TangentialLaw;
use crate::contact::{ContactGeometry, Motion, RelativeVelocity};
use crate::guard::MAX_OVERLAP_FRACTION;
use crate::ledger::EnergyLedger;
use crate::particles::Particles;
use crate::wall::Wall;

/// The disks that may touch each wall, in increasing order, and the skin build they hold for.
#[derive(Clone, Debug, Default)]
pub(crate) struct WallCandidates {
    lists: Vec<Vec<u32>>,
    /// The detector's build they were made at, for `particles` disks.
    made_at: Option<(u64, usize)>,
}

impl WallCandidates {
    /// Bytes its lists hold on the heap.
    pub fn heap_bytes(&self) -> crate::memory::Bytes {
        crate::memory::of(&self.lists)
            + self
                .lists
                .iter()
                .map(crate::memory::of)
                .sum::<crate::memory::Bytes>()
    }

    /// The lists, made anew unless they were made at the detector's current build (`kept`,
    /// [`crate::detect::PairDetector::kept_since`]) for as many disks: every disk within
    /// `r + s / 2` of each wall. `None` without a skin (every disk is examined).
    #[inline]
    fn refresh(
        &mut self,
        p: &Particles,
        walls: &[Wall],
        kept: Option<(u64, f64)>,
    ) -> Option<&[Vec<u32>]> {
        let (build, skin) = kept?;
        let current = Some((build, p.len()));
        if current != self.made_at || self.lists.len() != walls.len() {
            self.made_at = current;
            self.lists.resize_with(walls.len(), Vec::new);
            for (list, wall) in self.lists.iter_mut().zip(walls) {
                list.clear();
                list.extend(
                    (0..p.len())
                        .filter(|&i| wall.distance(p.pos[i]) < p.radius[i] + 0.5 * skin)
                        .map(|i| i as u32),
                );
            }
        }
        Some(&self.lists)
    }
}

/// The wall contacts, recorded into `out`; returns the first disk (in key order) of a contact
/// deeper than allowed. `kept` is the pair detector's promise, for `candidates`.
pub(crate) fn pass<T: TangentialLaw, L: EnergyLedger, const DEFERRED: bool>(
    input: &ContactInput,
    (walls, candidates, kept): (&[Wall], &mut WallCandidates, Option<(u64, f64)>),
    out: &mut ContactOutput<L>,
) -> Option<usize> {
    let p = input.particles;
    let mut too_deep = None;
    out.histories.walls.begin();
    let lists = candidates.refresh(p, walls, kept);
    for (w, wall) in walls.iter().enumerate() {
        // The wall's candidates, or every disk without a skin: one loop either way.
        let (list, every) = lists.map_or((&[][..], p.len()), |l| (&l[w][..], 0));
        for i in list.iter().map(|&i| i as usize).chain(0..every) {
            let Some(geo) = ContactGeometry::wall(p.pos[i], p.radius[i], wall) else {
                continue;
            };
            let r = p.radius[i];
            if too_deep.is_none() && geo.overlap >= MAX_OVERLAP_FRACTION * r {
                too_deep = Some(i);
            }
            let disk = Motion {
                vel: p.vel[i],
                omega: p.omega[i],
                r,
            };
            let dv = RelativeVelocity::between(disk, Motion::AT_REST, (geo.n, geo.t), T::ACTIVE);
            let key = wall_key(w, i);
            let previous = out.histories.walls.previous(key);
            out.record::<T, DEFERRED>(input, i, Other::Wall, &geo, dv, previous, key);
        }
    }
    out.histories.walls.finish();
    too_deep
}

/// Calls `f(w, i, geometry)` for every disk `i` touching wall `w`, in key order (wall, then
/// disk), scanning every disk: the contacts started at t = 0 ([`super::start`]).
#[inline(always)]
pub(crate) fn each_touching(
    p: &Particles,
    walls: &[Wall],
    mut f: impl FnMut(usize, usize, ContactGeometry),
) {
    for (w, wall) in walls.iter().enumerate() {
        for i in 0..p.len() {
            if let Some(geo) = ContactGeometry::wall(p.pos[i], p.radius[i], wall) {
                f(w, i, geo);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::tangential::Frictionless;
    use crate::math::Vec2;
    use crate::testing::{input, two_disks, Scratch};

    /// Two disks on a floor, one pressing in: only it gets a force, straight up, and its
    /// history is kept under the floor's key; a disk whose centre is below the floor is
    /// reported.
    #[test]
    fn a_pressed_disk_is_pushed_out_along_the_wall_normal() {
        let (mut p, physics) = two_disks(0.05);
        p.pos[0].y = 0.0099;
        p.pos[1].y = 0.0101;
        // A new contact's spring starts at zero: disk 0 is moving into the floor.
        p.vel[0].y = -0.1;
        let floor = Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).unwrap();
        let inp = input(&p, &physics);
        let mut s = Scratch::new(2);
        assert_eq!(
            pass::<Frictionless, _, false>(
                &inp,
                (&[floor], &mut WallCandidates::default(), None),
                &mut s.output()
            ),
            None
        );
        assert_eq!(s.force[0].x, 0.0);
        assert!(s.force[0].y > 0.0, "{}", s.force[0]);
        assert_eq!(s.force[1], Vec2::zeros());
        let keys: Vec<u64> = s.histories.walls.iter().map(|(k, _)| k).collect();
        assert_eq!(keys, vec![wall_key(0, 0)]);

        let mut q = p.clone();
        q.pos[1].y = -1e-4;
        let inp = input(&q, &physics);
        let mut s = Scratch::new(2);
        assert_eq!(
            pass::<Frictionless, _, false>(
                &inp,
                (&[floor], &mut WallCandidates::default(), None),
                &mut s.output()
            ),
            Some(1)
        );
    }
}
