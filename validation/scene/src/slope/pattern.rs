//! The four reinforcing patterns of thesis section 4.3 (Figs. 5-16 to 5-19), defined by a rule
//! so they apply to any packing, from the run's surface set at t = 0.
//!
//! - **Net**: every pair of surface particles that are neighbours, i.e. whose surfaces are at
//!   most [`NET_GAP`] apart at t = 0 (in contact, or nearly: settled surface disks often rest a
//!   fraction of a millimetre apart on the layer below).
//! - **25 % shallow / 50 % shallow**: `m = round(f N_s)` of the `N_s` surface particles, spread
//!   evenly along the surface: with the set ordered by `x`, the `k`-th chosen one is number
//!   `floor((k + 1/2) N_s / m)`, `k = 0..m` (the middle of each of m equal blocks; the reading
//!   [`Spread::Starts`] takes the first of each block, `floor(k N_s / m)`, instead: the thesis
//!   says only "distributed evenly"). Each gets one spring to its shallow anchor.
//! - **25 % deep**: the same surface particles as 25 % shallow, each tied to its deep anchor.
//!
//! The anchor of surface particle `s` at depth `d` is the non-surface particle whose centre is
//! nearest the point `d` vertically below the centre of `s`, `(x_s, y_s - d)`, a root growing
//! straight down. Depths: shallow [`SHALLOW_DEPTH`] = 2 cm (about one mean diameter: the disk
//! right under the surface disk), deep [`DEEP_DEPTH`] = 6 cm (about four mean diameters). Where
//! the packing is thinner than that (the low end of a steep heap), the nearest particle to the
//! target point lies on the floor and the root ends there.

use dem_kernel::Vec2;

/// Largest gap between two surface disks joined by the net pattern, m (half the smallest
/// radius).
pub const NET_GAP: f64 = 2.5e-3;
/// Depth below the surface particle's centre of a shallow anchor, m.
pub const SHALLOW_DEPTH: f64 = 0.02;
/// Depth below the surface particle's centre of a deep anchor, m.
pub const DEEP_DEPTH: f64 = 0.06;

/// A reinforcing pattern.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Pattern {
    /// No reinforcement.
    None,
    /// Neighbouring surface particles tied together.
    Net,
    /// 25 % of the surface particles tied to shallow anchors.
    Shallow25,
    /// The same 25 % tied to deep anchors.
    Deep25,
    /// 50 % of the surface particles tied to shallow anchors.
    Shallow50,
}

impl Pattern {
    /// All patterns, unreinforced first (the order of the thesis's figures).
    pub const ALL: [Pattern; 5] = [
        Pattern::None,
        Pattern::Net,
        Pattern::Shallow25,
        Pattern::Deep25,
        Pattern::Shallow50,
    ];

    /// Short name used in run identifiers and tables.
    pub fn name(self) -> &'static str {
        match self {
            Pattern::None => "none",
            Pattern::Net => "net",
            Pattern::Shallow25 => "25s",
            Pattern::Deep25 => "25d",
            Pattern::Shallow50 => "50s",
        }
    }

    /// Long name for figure legends.
    pub fn label(self) -> &'static str {
        match self {
            Pattern::None => "unreinforced",
            Pattern::Net => "net",
            Pattern::Shallow25 => "25% shallow",
            Pattern::Deep25 => "25% deep",
            Pattern::Shallow50 => "50% shallow",
        }
    }

    /// The spring pairs `(surface particle, other)` of this pattern for the surface set
    /// `surface` (sorted indices) of the packing `pos`, `radius`.
    pub fn pairs(self, surface: &[usize], pos: &[Vec2], radius: &[f64]) -> Vec<(usize, usize)> {
        self.pairs_reaching(surface, pos, radius, &Reach::STUDY)
    }

    /// [`Pattern::pairs`] with the net's reach and the anchor depths of `reach`.
    pub fn pairs_reaching(
        self,
        surface: &[usize],
        pos: &[Vec2],
        radius: &[f64],
        reach: &Reach,
    ) -> Vec<(usize, usize)> {
        match self {
            Pattern::None => Vec::new(),
            Pattern::Net => net(surface, pos, radius, reach.net_gap),
            Pattern::Shallow25 => anchored(surface, pos, 0.25, reach.shallow_depth, reach.spread),
            Pattern::Deep25 => anchored(surface, pos, 0.25, reach.deep_depth, reach.spread),
            Pattern::Shallow50 => anchored(surface, pos, 0.5, reach.shallow_depth, reach.spread),
        }
    }
}

/// Which surface particle of each of the `m` equal blocks (ordered by x) an anchored pattern
/// ties: the thesis says only that the reinforcement "is distributed evenly" (4.3, 5.2.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Spread {
    /// The middle one, `floor((k + 1/2) N_s / m)` (the study's reading).
    #[default]
    Middles,
    /// The first one, `floor(k N_s / m)`: the leftmost surface particle (at the crest) is
    /// always tied.
    Starts,
}

/// How far the patterns reach and where their springs sit: the net's largest gap and the
/// anchor depths, m, and the spread of the anchored surface particles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    /// Largest surface-to-surface gap of two surface particles the net ties.
    pub net_gap: f64,
    /// Depth of a shallow anchor below its surface particle's centre.
    pub shallow_depth: f64,
    /// Depth of a deep anchor.
    pub deep_depth: f64,
    /// Which surface particles the anchored patterns tie.
    pub spread: Spread,
}

impl Reach {
    /// The study's choices ([`NET_GAP`], [`SHALLOW_DEPTH`], [`DEEP_DEPTH`]).
    pub const STUDY: Reach = Reach {
        net_gap: NET_GAP,
        shallow_depth: SHALLOW_DEPTH,
        deep_depth: DEEP_DEPTH,
        spread: Spread::Middles,
    };
}

fn net(surface: &[usize], pos: &[Vec2], radius: &[f64], reach: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (a, &i) in surface.iter().enumerate() {
        for &j in &surface[a + 1..] {
            let gap = (pos[j] - pos[i]).norm() - radius[i] - radius[j];
            if gap <= reach {
                out.push((i, j));
            }
        }
    }
    out
}

/// The surface particles ordered by x (ties by index).
fn by_x(surface: &[usize], pos: &[Vec2]) -> Vec<usize> {
    let mut s = surface.to_vec();
    s.sort_by(|&a, &b| pos[a].x.total_cmp(&pos[b].x).then(a.cmp(&b)));
    s
}

/// `round(fraction N_s)` surface particles spread evenly along x: one of each of that many
/// equal blocks, the one `spread` says.
pub fn evenly_spread(surface: &[usize], pos: &[Vec2], fraction: f64, spread: Spread) -> Vec<usize> {
    let s = by_x(surface, pos);
    let n = s.len();
    let m = ((fraction * n as f64).round() as usize).min(n);
    let at = |k: usize| match spread {
        Spread::Middles => ((2 * k + 1) * n) / (2 * m),
        Spread::Starts => (k * n) / m,
    };
    (0..m).map(|k| s[at(k)]).collect()
}

fn anchored(
    surface: &[usize],
    pos: &[Vec2],
    fraction: f64,
    depth: f64,
    spread: Spread,
) -> Vec<(usize, usize)> {
    let is_surface = |k: usize| surface.binary_search(&k).is_ok();
    evenly_spread(surface, pos, fraction, spread)
        .into_iter()
        .filter_map(|s| {
            let target = pos[s] - Vec2::new(0.0, depth);
            (0..pos.len())
                .filter(|&k| !is_surface(k))
                .min_by(|&a, &b| {
                    (pos[a] - target)
                        .norm_squared()
                        .total_cmp(&(pos[b] - target).norm_squared())
                        .then(a.cmp(&b))
                })
                .map(|a| (s, a))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn even_spread_picks_middles_or_starts() {
        let pos: Vec<Vec2> = (0..8).map(|k| Vec2::new(k as f64, 0.0)).collect();
        let s: Vec<usize> = (0..8).collect();
        assert_eq!(evenly_spread(&s, &pos, 0.25, Spread::Middles), vec![2, 6]);
        assert_eq!(
            evenly_spread(&s, &pos, 0.5, Spread::Middles),
            vec![1, 3, 5, 7]
        );
        assert_eq!(evenly_spread(&s, &pos, 0.25, Spread::Starts), vec![0, 4]);
        assert_eq!(
            evenly_spread(&s, &pos, 0.5, Spread::Starts),
            vec![0, 2, 4, 6]
        );
        // Nine particles, a quarter of them: two blocks of 4.5.
        let pos: Vec<Vec2> = (0..9).map(|k| Vec2::new(k as f64, 0.0)).collect();
        let s: Vec<usize> = (0..9).collect();
        assert_eq!(evenly_spread(&s, &pos, 0.25, Spread::Middles), vec![2, 6]);
        assert_eq!(evenly_spread(&s, &pos, 0.25, Spread::Starts), vec![0, 4]);
    }

    #[test]
    fn anchors_are_below_and_not_on_the_surface() {
        // A column: surface disk 0 on top of 1 (2 cm below) and 2 (6 cm below).
        let pos = vec![
            Vec2::new(0.0, 0.1),
            Vec2::new(0.0, 0.08),
            Vec2::new(0.0, 0.04),
            Vec2::new(0.015, 0.1),
        ];
        let r = vec![0.0075; 4];
        let surface = vec![0, 3];
        assert_eq!(Pattern::Shallow50.pairs(&surface, &pos, &r), vec![(3, 1)]);
        assert_eq!(Pattern::Deep25.pairs(&surface, &pos, &r), vec![(3, 2)]);
        assert_eq!(Pattern::Net.pairs(&surface, &pos, &r), vec![(0, 3)]);
        // Deeper anchors reach the disk 6 cm down from a 5 cm reading too; a net whose reach
        // is below the 0 mm gap of disks 0 and 3 ties nothing.
        let other = Reach {
            net_gap: -1e-3,
            deep_depth: 0.05,
            ..Reach::STUDY
        };
        assert_eq!(
            Pattern::Deep25.pairs_reaching(&surface, &pos, &r, &other),
            vec![(3, 2)]
        );
        let deeper = Reach {
            deep_depth: 0.02,
            ..Reach::STUDY
        };
        assert_eq!(
            Pattern::Deep25.pairs_reaching(&surface, &pos, &r, &deeper),
            vec![(3, 1)]
        );
        assert!(Pattern::Net
            .pairs_reaching(&surface, &pos, &r, &other)
            .is_empty());
    }
}
