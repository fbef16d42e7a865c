//! Munjiza No-Binary-Search (NBS) cell-based contact detection (thesis section 4.2; Munjiza
//! and Andrews 1998, "NBS contact detection algorithm for bodies of similar size", Int. J.
//! Numer. Meth. Engng 43:131-149).
//!
//! Space is divided into square cells at least as large as the largest particle. Particles are
//! first mapped to rows of cells with singly linked lists held in two arrays (thesis: `A` of
//! size `n_rows`, the head of each row list; `B` of size `n`, the next particle of the same
//! row). Then, row by row, the particles of the current row and of the row above are mapped to
//! cells along x with the same linked-list trick, and each cell of the current row is checked
//! against itself, its right-hand neighbour, and the three cells above it: every pair of
//! particles in the same or neighbouring cells is examined exactly once. No array of
//! `n_rows x n_cols` cells ever exists.

use crate::detect::PairDetector;
use crate::math::Vec2;

/// The "empty" link (the thesis's negative value) in the row and cell lists.
pub const NONE: u32 = u32::MAX;

/// Relative margin by which a cell is made larger than the largest diameter, so that rounding
/// in the cell index (relative error ~1e-16 of an index at most a few million) can never put
/// two overlapping particles two cells apart.
const MARGIN: f64 = 1e-6;

/// The grid of the last [`Nbs::candidates`] call (NBS, thesis 4.2): square cells of side
/// [`NbsGrid::cell`] covering the particles' bounding box from `(x_min, y_min)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NbsGrid {
    /// Smallest particle x, m: the left edge of column 0.
    pub x_min: f64,
    /// Smallest particle y, m: the bottom edge of row 0.
    pub y_min: f64,
    /// Cell side, m: `max(2 r_max (1 + 1e-6), span / (4 n + 16))`.
    pub cell: f64,
    /// Number of rows of cells (`n_y` of the thesis).
    pub rows: usize,
    /// Number of columns of cells.
    pub cols: usize,
    /// `1 / (cell / 2)`; indices are computed in half units so no subtraction can overflow.
    inv_half: f64,
}

impl NbsGrid {
    /// The `(row, column)` cell of a point. Monotone in each coordinate; saturating for points
    /// outside the box and for NaN (which lands in cell 0 and can overlap nothing).
    #[inline(always)]
    pub fn cell_of(&self, p: Vec2) -> (usize, usize) {
        (
            axis_index(p.y, self.y_min, self.inv_half, self.rows),
            axis_index(p.x, self.x_min, self.inv_half, self.cols),
        )
    }
}

#[inline(always)]
fn axis_index(v: f64, v_min: f64, inv_half: f64, count: usize) -> usize {
    // `as usize` saturates (negative and NaN give 0).
    (((0.5 * v - 0.5 * v_min) * inv_half) as usize).min(count.saturating_sub(1))
}

/// Munjiza-NBS contact detection (thesis section 4.2; Munjiza & Andrews 1998, IJNME
/// 43:131-149) as a [`PairDetector`].
///
/// Each call:
/// 1. takes the bounding box of the particles (recomputed every call, positions may move
///    anywhere) and square cells of side `s = max(2 r_max (1 + 1e-6), span / (4 n + 16))`,
///    where `span` is the larger side of the box. The second term only matters for sparse
///    scenes (particles spread over more than ~`4 n` diameters); it caps the number of rows and
///    columns at `4 n + 17`, keeping memory O(n) for any coordinates, at the price of fuller
///    cells in such scenes;
/// 2. maps the particles to rows in ascending id order: `A[row]` is the last (largest) id
///    mapped to the row, `B[i]` the next, smaller id of the same row, [`NONE`] ends a list;
/// 3. for each non-empty row, maps its particles and those of the row above into column lists
///    (heads in two arrays of size `n_cols`, links in one array of size `n`), checks each
///    particle against the rest of its cell, the cell to its right and the three cells above,
///    and then resets only the column heads that the row touched. The row above's mapping is
///    reused as the current mapping of the next row;
/// 4. keeps the pairs that overlap, `d^2 < (r_i + r_j)^2` with the arithmetic of
///    [`crate::contact::ContactGeometry::disks`] (coincident centres are kept, the contact
///    geometry rejects them), so the output is exactly the overlapping pairs;
/// 5. sorts them into increasing `(i, j)` order with a counting sort on `i` (O(n + m)) and a
///    sort of each particle's few partners `j` (O(m log k), `k` partners per particle).
///
/// Cost per call O(n + n_rows + m + examined pairs); memory O(n + n_rows + n_cols), which is
/// O(n) by the cap in step 1. There is no `n_rows x n_cols` array: the only per-cell storage is
/// the two column-head rows, reused across all rows and kept all-[`NONE`] between uses by
/// resetting just the entries a row wrote (so a row costs time proportional to its particles,
/// not to `n_cols`). For cells of side ~ the diameter, as in dense packings of similar-size
/// bodies, the number of examined pairs is O(n).
#[derive(Clone, Debug, Default)]
pub struct Nbs {
    /// Thesis array `A`: head of each row list.
    row_head: Vec<u32>,
    /// Thesis array `B`: next particle in the same row.
    row_next: Vec<u32>,
    /// Column of each particle.
    col: Vec<u32>,
    /// Next particle in the same cell (of the current or the next row).
    cell_next: Vec<u32>,
    /// Column heads of the current row and of the row above; all [`NONE`] between calls.
    col_head: [Vec<u32>; 2],
    /// Overlapping pairs as found, before sorting.
    found: Vec<(u32, u32)>,
    /// Counting-sort offsets by `i`.
    offset: Vec<usize>,
    /// The disks too large for the grid ([`LARGE`]), ascending; empty in most scenes.
    large: Vec<u32>,
    /// Scratch of the radii's median.
    radii: Vec<f64>,
    grid: NbsGrid,
}

/// A disk of more than this many times the median radius is kept out of the grid, whose cells
/// are then sized by the largest of the others, and tested against every disk instead: one
/// disk of r = 1e3 m among 10^5 of 1e-9 m made cells of the large one's size and the search
/// O(n^2) (22 s against 0.04 s). Only where the radii span more than this factor squared
/// (`r_max > LARGE^2 r_min`) is the median taken; and only up to [`MAX_LARGE`] such disks, each
/// costing O(n).
pub const LARGE: f64 = 4.0;

/// The most disks kept out of the grid ([`LARGE`]); with more, all are in it.
pub const MAX_LARGE: usize = 64;

impl Nbs {
    /// A detector with empty scratch arrays; they grow to the scene on the first call and are
    /// reused afterwards.
    pub fn new() -> Self {
        Self::default()
    }

    /// The grid used by the last call.
    pub fn grid(&self) -> NbsGrid {
        self.grid
    }

    /// Thesis array `A` of the last call: for each row, the largest particle id mapped to it,
    /// or [`NONE`] for an empty row.
    pub fn row_heads(&self) -> &[u32] {
        &self.row_head
    }

    /// Thesis array `B` of the last call: for each particle, the next (smaller) id in its row
    /// list, or [`NONE`] for the last one.
    pub fn row_links(&self) -> &[u32] {
        &self.row_next
    }

    /// Steps 1 and 2: the grid and the row lists, of the disks not in `self.large`.
    fn map_rows(&mut self, pos: &[Vec2], r_max: f64) {
        let n = pos.len();
        let (mut x_min, mut x_max) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut y_min, mut y_max) = (f64::INFINITY, f64::NEG_INFINITY);
        let large = &self.large;
        let mut next_large = large.iter().copied().peekable();
        let gridded = pos.iter().enumerate().filter(|&(i, _)| {
            let skip = next_large.peek() == Some(&(i as u32));
            if skip {
                next_large.next();
            }
            !skip
        });
        for (_, p) in gridded {
            x_min = x_min.min(p.x);
            x_max = x_max.max(p.x);
            y_min = y_min.min(p.y);
            y_max = y_max.max(p.y);
        }
        let cap = 4 * n + 16;
        // Half spans and half cell: no overflow even for coordinates near f64::MAX.
        let half_span = (0.5 * x_max - 0.5 * x_min).max(0.5 * y_max - 0.5 * y_min);
        let half_cell = (r_max * (1.0 + MARGIN)).max(half_span / cap as f64);
        let inv_half = 1.0 / half_cell;
        let inv_half = if inv_half.is_finite() { inv_half } else { 0.0 };
        let count = |hs: f64| ((hs * inv_half) as usize).min(cap).saturating_add(1);
        let grid = NbsGrid {
            x_min,
            y_min,
            cell: 2.0 * half_cell,
            rows: count(0.5 * y_max - 0.5 * y_min),
            cols: count(0.5 * x_max - 0.5 * x_min),
            inv_half,
        };
        self.grid = grid;

        self.row_head.clear();
        self.row_head.resize(grid.rows, NONE);
        self.row_next.resize(n, NONE);
        self.col.resize(n, 0);
        self.cell_next.resize(n, NONE);
        let mut next_large = self.large.iter().copied().peekable();
        for (i, p) in pos.iter().enumerate() {
            if next_large.peek() == Some(&(i as u32)) {
                next_large.next();
                continue;
            }
            let (r, c) = grid.cell_of(*p);
            self.col[i] = c as u32;
            self.row_next[i] = self.row_head[r];
            self.row_head[r] = i as u32;
        }
    }

    /// Step 3: every pair of particles in the same or neighbouring cells, `(lower id, higher
    /// id)`, exactly once.
    fn sweep(&mut self, mut visit: impl FnMut(u32, u32)) {
        let rows = self.grid.rows;
        let cols = self.grid.cols;
        let mut cur = std::mem::take(&mut self.col_head[0]);
        let mut above = std::mem::take(&mut self.col_head[1]);
        // Kept all-NONE between calls, so growing costs only the new entries.
        cur.resize(cols, NONE);
        above.resize(cols, NONE);
        let (row_head, row_next) = (&self.row_head, &self.row_next);
        let (col, cell_next) = (&self.col, &mut self.cell_next);

        let map = |head: u32, heads: &mut [u32], cell_next: &mut [u32]| {
            let mut i = head;
            while i != NONE {
                let c = col[i as usize] as usize;
                cell_next[i as usize] = heads[c];
                heads[c] = i;
                i = row_next[i as usize];
            }
        };
        let reset = |head: u32, heads: &mut [u32]| {
            let mut i = head;
            while i != NONE {
                heads[col[i as usize] as usize] = NONE;
                i = row_next[i as usize];
            }
        };
        let pair = |a: u32, b: u32| if a < b { (a, b) } else { (b, a) };

        let mut cur_mapped = false;
        for r in 0..rows {
            let head = row_head[r];
            if head == NONE {
                cur_mapped = false;
                continue;
            }
            if !cur_mapped {
                map(head, &mut cur, cell_next);
            }
            let head_above = if r + 1 < rows { row_head[r + 1] } else { NONE };
            if head_above != NONE {
                map(head_above, &mut above, cell_next);
            }
            let mut i = head;
            while i != NONE {
                let c = col[i as usize] as usize;
                // Same cell: the particles after i in the cell list.
                let mut j = cell_next[i as usize];
                while j != NONE {
                    let (a, b) = pair(i, j);
                    visit(a, b);
                    j = cell_next[j as usize];
                }
                // Right-hand cell of the same row.
                if c + 1 < cols {
                    let mut j = cur[c + 1];
                    while j != NONE {
                        let (a, b) = pair(i, j);
                        visit(a, b);
                        j = cell_next[j as usize];
                    }
                }
                // The three cells of the row above.
                if head_above != NONE {
                    for &head_cell in &above[c.saturating_sub(1)..=(c + 1).min(cols - 1)] {
                        let mut j = head_cell;
                        while j != NONE {
                            let (a, b) = pair(i, j);
                            visit(a, b);
                            j = cell_next[j as usize];
                        }
                    }
                }
                i = row_next[i as usize];
            }
            reset(head, &mut cur);
            std::mem::swap(&mut cur, &mut above);
            cur_mapped = head_above != NONE;
        }
        self.col_head = [cur, above];
    }

    /// Steps 1 to 3 for the given scene.
    fn prepare(&mut self, pos: &[Vec2], radius: &[f64]) {
        assert_eq!(pos.len(), radius.len(), "one radius per particle");
        assert!(pos.len() < NONE as usize, "particle ids must fit in u32");
        // |r| so that the filter agrees with d^2 < (r_i + r_j)^2 whatever the sign.
        let r_max = radius.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        let r_min = radius.iter().fold(f64::INFINITY, |m, r| m.min(r.abs()));
        self.large.clear();
        let mut r_grid = r_max;
        if r_max > LARGE * LARGE * r_min {
            self.radii.clear();
            self.radii.extend(radius.iter().map(|r| r.abs()));
            let half = self.radii.len() / 2;
            let median = *self.radii.select_nth_unstable_by(half, f64::total_cmp).1;
            let large = radius
                .iter()
                .enumerate()
                .filter(|(_, r)| r.abs() > LARGE * median);
            self.large
                .extend(large.map(|(i, _)| i as u32).take(MAX_LARGE + 1));
            if self.large.len() > MAX_LARGE {
                self.large.clear();
            } else {
                r_grid = radius
                    .iter()
                    .map(|r| r.abs())
                    .filter(|&r| r <= LARGE * median)
                    .fold(0.0, f64::max);
            }
        }
        self.map_rows(pos, r_grid);
    }

    /// The pairs with a disk kept out of the grid, `(lower id, higher id)`, each once: every
    /// large disk against every other disk, large against large once.
    fn visit_large(&self, n: usize, mut visit: impl FnMut(u32, u32)) {
        let large = &self.large;
        for &l in large {
            for j in 0..n as u32 {
                // A large partner below `l` had this pair when it was `l`.
                let counted = j < l && large.binary_search(&j).is_ok();
                if j != l && !counted {
                    visit(l.min(j), l.max(j));
                }
            }
        }
    }
}

impl PairDetector for Nbs {
    const ACTIVE: bool = true;

    /// The overlapping pairs, found by the NBS search and sorted by `(i, j)`; see [`Nbs`].
    fn candidates(&mut self, pos: &[Vec2], radius: &[f64], out: &mut Vec<(u32, u32)>) {
        out.clear();
        let n = pos.len();
        if n == 0 {
            self.grid = NbsGrid::default();
            self.row_head.clear();
            self.row_next.clear();
            return;
        }
        self.prepare(pos, radius);
        let mut found = std::mem::take(&mut self.found);
        found.clear();
        let mut keep = |i: u32, j: u32| {
            let (i, j) = (i as usize, j as usize);
            // ContactGeometry::disks: dx = p_j - p_i, d^2 >= (r_i + r_j)^2 means no contact.
            let dx = pos[j] - pos[i];
            let reach = radius[i] + radius[j];
            if dx.norm_squared() < reach * reach {
                found.push((i as u32, j as u32));
            }
        };
        self.sweep(&mut keep);
        self.visit_large(n, &mut keep);

        // Counting sort on i, then each particle's partners by j.
        let offset = &mut self.offset;
        offset.clear();
        offset.resize(n + 1, 0);
        for &(i, _) in &found {
            offset[i as usize + 1] += 1;
        }
        for k in 1..=n {
            offset[k] += offset[k - 1];
        }
        out.resize(found.len(), (0, 0));
        for &(i, j) in &found {
            let k = &mut offset[i as usize];
            out[*k] = (i, j);
            *k += 1;
        }
        // Now offset[i] is the end of i's segment and the start of i + 1's.
        let mut begin = 0;
        for &end in &offset[..n] {
            if end - begin > 1 {
                out[begin..end].sort_unstable_by_key(|p| p.1);
            }
            begin = end;
        }
        self.found = found;
    }

    /// Drops the row, column, cell and sort arrays and the found pairs (about 20 bytes per
    /// particle and 8 per candidate pair); the grid of the last call is kept.
    fn release_scratch(&mut self) {
        *self = Nbs {
            grid: self.grid,
            ..Nbs::default()
        };
    }

    /// The row, column, cell and sort arrays and the found pairs.
    fn heap_bytes(&self) -> crate::memory::Bytes {
        use crate::memory::of;
        [&self.row_head, &self.row_next, &self.col, &self.cell_next]
            .into_iter()
            .chain(&self.col_head)
            .map(of)
            .sum::<crate::memory::Bytes>()
            + of(&self.found)
            + of(&self.offset)
            + of(&self.large)
            + of(&self.radii)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::AllPairs;

    fn overlapping_brute(pos: &[Vec2], radius: &[f64]) -> Vec<(u32, u32)> {
        let mut all = Vec::new();
        AllPairs.candidates(pos, radius, &mut all);
        all.retain(|&(i, j)| {
            let (i, j) = (i as usize, j as usize);
            let dx = pos[j] - pos[i];
            let reach = radius[i] + radius[j];
            dx.norm_squared() < reach * reach
        });
        all
    }

    fn nbs(pos: &[Vec2], radius: &[f64]) -> (Nbs, Vec<(u32, u32)>) {
        let mut d = Nbs::new();
        let mut out = vec![(7, 7)];
        d.candidates(pos, radius, &mut out);
        (d, out)
    }

    fn check(pos: &[Vec2], radius: &[f64]) -> Vec<(u32, u32)> {
        let (d, out) = nbs(pos, radius);
        assert_eq!(out, overlapping_brute(pos, radius));
        // Every neighbour-cell pair is examined exactly once.
        let mut d = d;
        let mut seen = Vec::new();
        d.sweep(|i, j| seen.push((i, j)));
        let mut sorted = seen.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), seen.len(), "a pair was examined twice");
        let g = d.grid();
        let mut expect = Vec::new();
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                let (ri, ci) = g.cell_of(pos[i]);
                let (rj, cj) = g.cell_of(pos[j]);
                if ri.abs_diff(rj) <= 1 && ci.abs_diff(cj) <= 1 {
                    expect.push((i as u32, j as u32));
                }
            }
        }
        assert_eq!(sorted, expect);
        out
    }

    /// Walks row list `r` of the last call: A[r], B[A[r]], ...
    fn row_list(d: &Nbs, r: usize) -> Vec<u32> {
        let mut v = Vec::new();
        let mut i = d.row_heads()[r];
        while i != NONE {
            v.push(i);
            i = d.row_links()[i as usize];
        }
        v
    }

    #[test]
    fn thesis_figure_4_6_style_row_lists() {
        // 10 particles on a 5 x 5 grid of unit cells (radius 0.5, cell 1 + 1e-6). The lower-left
        // particle sits at (0.2, 0.2), the others at cell centres (c + 0.5, r + 0.5), so the
        // cell of (c + 0.5, r + 0.5) relative to the box corner is (r, c).
        let cells = [
            (2, 1),
            (0, 0),
            (4, 3),
            (1, 4),
            (2, 2),
            (1, 1),
            (4, 4),
            (2, 0),
            (1, 2),
            (0, 3),
        ];
        let pos: Vec<Vec2> = cells
            .iter()
            .map(|&(r, c)| {
                if (r, c) == (0, 0) {
                    Vec2::new(0.2, 0.2)
                } else {
                    Vec2::new(c as f64 + 0.5, r as f64 + 0.5)
                }
            })
            .collect();
        let radius = vec![0.5; pos.len()];
        check(&pos, &radius);
        let (d, _) = nbs(&pos, &radius);
        let g = d.grid();
        assert_eq!((g.rows, g.cols), (5, 5));
        for (i, &(r, c)) in cells.iter().enumerate() {
            assert_eq!(g.cell_of(pos[i]), (r, c), "particle {i}");
        }
        // Descending id lists per row (mapping in ascending id order).
        assert_eq!(row_list(&d, 0), vec![9, 1]);
        assert_eq!(row_list(&d, 1), vec![8, 5, 3]);
        assert_eq!(row_list(&d, 2), vec![7, 4, 0]);
        assert_eq!(row_list(&d, 3), Vec::<u32>::new());
        assert_eq!(row_list(&d, 4), vec![6, 2]);
        // The arrays themselves: A holds the largest id of each row, B links downwards.
        assert_eq!(d.row_heads(), &[9, 8, 7, NONE, 6]);
        assert_eq!(d.row_links(), &[NONE, NONE, NONE, NONE, 0, 3, 2, 4, 5, 1]);
    }

    #[test]
    fn released_scratch_is_rebuilt_to_the_same_pairs_and_grid() {
        let pos: Vec<Vec2> = (0..40)
            .map(|k| Vec2::new((k % 8) as f64 * 0.95, (k / 8) as f64 * 0.95))
            .collect();
        let radius = vec![0.5; pos.len()];
        let (mut d, first) = nbs(&pos, &radius);
        let grid = d.grid();
        assert!(d.heap_bytes().used > 0);
        d.release_scratch();
        assert_eq!(d.heap_bytes().reserved, 0);
        assert_eq!(d.grid(), grid);
        let mut again = Vec::new();
        d.candidates(&pos, &radius, &mut again);
        assert_eq!(again, first);
        assert_eq!(first, overlapping_brute(&pos, &radius));
    }

    #[test]
    fn empty_and_one_particle() {
        let (_, out) = nbs(&[], &[]);
        assert!(out.is_empty());
        let (d, out) = nbs(&[Vec2::new(3.0, -4.0)], &[0.1]);
        assert!(out.is_empty());
        assert_eq!((d.grid().rows, d.grid().cols), (1, 1));
        assert_eq!(d.row_heads(), &[0]);
        assert_eq!(d.row_links(), &[NONE]);
    }

    #[test]
    fn reuse_across_calls_of_different_sizes() {
        let mut d = Nbs::new();
        let mut out = Vec::new();
        let big: Vec<Vec2> = (0..200)
            .map(|k| Vec2::new((k % 20) as f64 * 0.9, (k / 20) as f64 * 0.9))
            .collect();
        let rb = vec![0.5; big.len()];
        d.candidates(&big, &rb, &mut out);
        assert_eq!(out, overlapping_brute(&big, &rb));
        let small = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.5, 0.0),
            Vec2::new(5.0, 5.0),
        ];
        d.candidates(&small, &[0.3; 3], &mut out);
        assert_eq!(out, vec![(0, 1)]);
        d.candidates(&big, &rb, &mut out);
        assert_eq!(out, overlapping_brute(&big, &rb));
    }

    #[test]
    fn one_row_and_one_column() {
        let row: Vec<Vec2> = (0..50).map(|k| Vec2::new(k as f64 * 0.95, 1.0)).collect();
        let r = vec![0.5; 50];
        let out = check(&row, &r);
        assert_eq!(out.len(), 49);
        let column: Vec<Vec2> = row.iter().map(|p| Vec2::new(p.y, p.x)).collect();
        assert_eq!(check(&column, &r).len(), 49);
    }

    #[test]
    fn border_positions_and_coincident_centres() {
        // Centres exactly on multiples of the diameter, and duplicates.
        let mut pos = Vec::new();
        for a in 0..6 {
            for b in 0..6 {
                pos.push(Vec2::new(a as f64, b as f64));
                pos.push(Vec2::new(a as f64 + 0.999_999, b as f64));
            }
        }
        pos.push(Vec2::new(2.0, 2.0));
        pos.push(Vec2::new(2.0, 2.0));
        let r = vec![0.5; pos.len()];
        let out = check(&pos, &r);
        let n = pos.len() as u32;
        assert!(
            out.contains(&(n - 2, n - 1)),
            "coincident centres are a candidate"
        );
    }

    #[test]
    fn very_unequal_radii() {
        // 0.1 mm grains around and inside 10 mm disks.
        let mut pos = vec![Vec2::new(0.0, 0.0), Vec2::new(0.0195, 0.0)];
        let mut r = vec![0.01, 0.01];
        for k in 0..60 {
            let a = k as f64 * 0.1;
            pos.push(Vec2::new(0.01 * a.cos(), 0.01 * a.sin()));
            r.push(0.0001);
            pos.push(Vec2::new(0.0005 * k as f64 - 0.015, 0.012));
            r.push(0.0001);
        }
        let out = check(&pos, &r);
        assert!(out.contains(&(0, 1)));
        assert!(out.len() > 60, "{}", out.len());
    }

    /// Disks beyond [`LARGE`] times the median radius stay out of the grid (cells sized by
    /// the small ones) and still meet every disk they overlap, each other included, once; with
    /// more than [`MAX_LARGE`] of them the grid takes them all.
    #[test]
    fn large_disks_are_searched_outside_the_grid() {
        let scene = |large_at: &[usize]| {
            let (mut pos, mut r) = (Vec::new(), Vec::new());
            for k in 0..2000 {
                let (a, b) = ((k % 45) as f64, (k / 45) as f64);
                let jitter = ((k * 7919) % 13) as f64 * 1e-4;
                pos.push(Vec2::new(0.0021 * a + jitter, 0.0021 * b - jitter));
                r.push(0.00105);
            }
            for (m, &i) in large_at.iter().enumerate() {
                pos[i] = Vec2::new(0.02 + 0.03 * (m % 3) as f64, 0.03 + 0.001 * m as f64);
                r[i] = 0.02;
            }
            (pos, r)
        };
        let (pos, r) = scene(&[5, 700, 1999]);
        let (d, out) = nbs(&pos, &r);
        assert_eq!(out, overlapping_brute(&pos, &r));
        assert!(d.grid().cell < 0.0022, "cell {}", d.grid().cell);
        assert!(out.contains(&(5, 700)) && out.contains(&(700, 1999)));
        let many: Vec<usize> = (0..MAX_LARGE + 1).map(|m| 30 * m).collect();
        let (pos, r) = scene(&many);
        let (d, out) = nbs(&pos, &r);
        assert_eq!(out, overlapping_brute(&pos, &r));
        assert!(d.grid().cell >= 0.04);
    }

    #[test]
    fn huge_and_far_apart_coordinates() {
        // A cluster far from the origin.
        let base = Vec2::new(1e12, -3e11);
        let pos: Vec<Vec2> = (0..40)
            .map(|k| base + Vec2::new((k % 7) as f64 * 0.9, (k / 7) as f64 * 0.9))
            .collect();
        check(&pos, &[0.5; 40]);
        // Clusters 1e300 apart: the grid is capped, the answer unchanged.
        let mut far = pos.clone();
        far.extend(pos.iter().map(|p| p - Vec2::new(1.7e308, -1.7e308)));
        let rf = vec![0.5; far.len()];
        let out = check(&far, &rf);
        let (d, _) = nbs(&far, &rf);
        assert!(d.grid().rows <= 4 * far.len() + 17);
        assert!(d.grid().cols <= 4 * far.len() + 17);
        assert!(!out.is_empty());
    }

    #[test]
    fn non_finite_input_does_not_panic() {
        let pos = [
            Vec2::new(0.0, 0.0),
            Vec2::new(f64::NAN, 0.0),
            Vec2::new(0.5, 0.0),
            Vec2::new(f64::INFINITY, 1.0),
        ];
        let r = [0.5; 4];
        let (_, out) = nbs(&pos, &r);
        assert_eq!(out, overlapping_brute(&pos, &r));
        let (_, out) = nbs(&pos[..3], &[0.5, f64::INFINITY, 0.0]);
        assert_eq!(
            out,
            overlapping_brute(&pos[..3], &[0.5, f64::INFINITY, 0.0])
        );
    }

    #[test]
    fn zero_radii() {
        let pos = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
        ];
        let out = check(&pos, &[0.0; 3]);
        assert!(out.is_empty());
    }
}
