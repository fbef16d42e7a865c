//! Which particles are "surface particles", exposed to the flow (thesis 4.4, 5.2.2).
//!
//! Three rules:
//!
//! - [`SurfaceRule::LinearFixed`]: the linear rule of section 5.2.2 evaluated once, at t = 0,
//!   and kept for the whole run (the surface highlighted in Fig. 4-3 "before flow-generated
//!   forces are applied"). Our reading of the ten random packings of 5.2.1: the thesis says the
//!   16.5 degree packing's results differ between 5.2.1 and 5.2.2 "due to the different
//!   approaches for selecting the surface particles", and 5.2.2 introduces the per-step update
//!   as the rule of its "first set of simulations", so 5.2.1 did not update.
//! - [`SurfaceRule::LinearEveryStep`]: the same rule re-evaluated at every step, as 5.2.2's
//!   first set of identical-particle runs does. The rule itself is
//!   [`crate::packing::measure::surface_particles`]: the highest centre with `x < 4 cm`, the
//!   highest with `x > W - 4 cm`, and every particle whose *centre* lies on or above the line
//!   through those two centres.
//! - [`SurfaceRule::Envelope`]: the "more advanced algorithm" of 5.2.2, which the thesis only
//!   names (updated every 0.01 s). Ours follows the exposed surface itself: the upper envelope
//!   of the disks, `y_top(x) = max_i (y_i + sqrt(r_i^2 - (x - x_i)^2))` over `|x - x_i| < r_i`,
//!   sampled at `x_k = (k + 1/2) dx` across the box with `dx = r_min / 10 = 0.5 mm`; a disk is
//!   a surface particle when it is the topmost disk at one sample at least, i.e. when at least
//!   about half a millimetre of its top is exposed to a flow coming from above. Ties go to the
//!   lower index. The set is one disk thick wherever the surface is, follows dips and bumps, and
//!   cannot become "very thin or thick" as the line rule can.

use dem_kernel::Vec2;

use crate::packing::measure::surface_particles;

/// Sampling interval of the envelope rule, m (a tenth of the smallest radius, 5 mm).
pub const ENVELOPE_DX: f64 = 5e-4;
/// Update interval of the envelope rule, s (thesis 5.2.2: "every 0.01 sec").
pub const ENVELOPE_EVERY: f64 = 0.01;

/// How the surface particles are chosen during a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum SurfaceRule {
    /// The linear rule of 5.2.2 at t = 0, kept fixed.
    LinearFixed,
    /// The linear rule of 5.2.2 at every step.
    LinearEveryStep,
    /// The upper envelope of the disks, every [`ENVELOPE_EVERY`].
    Envelope,
}

impl SurfaceRule {
    /// Short name used in run identifiers and tables.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceRule::LinearFixed => "linear-fixed",
            SurfaceRule::LinearEveryStep => "linear-step",
            SurfaceRule::Envelope => "envelope",
        }
    }

    /// The surface set at the given positions (sorted indices). `width` is the box width.
    pub fn select(self, pos: &[Vec2], radius: &[f64], width: f64) -> Vec<usize> {
        match self {
            SurfaceRule::LinearFixed | SurfaceRule::LinearEveryStep => {
                surface_particles(pos, width).unwrap_or_default()
            }
            SurfaceRule::Envelope => envelope(pos, radius, width, ENVELOPE_DX),
        }
    }

    /// Whether the set is recomputed at step `k` (positions at `k dT`) of a run with step `dt`.
    pub fn updates_at(self, k: u64, dt: f64) -> bool {
        match self {
            SurfaceRule::LinearFixed => false,
            SurfaceRule::LinearEveryStep => true,
            SurfaceRule::Envelope => {
                let every = dem_kernel::interval_steps(ENVELOPE_EVERY, dt);
                k.is_multiple_of(every)
            }
        }
    }
}

/// The disks forming the upper envelope, sampled every `dx` over `[0, width]` (sorted indices).
pub fn envelope(pos: &[Vec2], radius: &[f64], width: f64, dx: f64) -> Vec<usize> {
    let samples = (width / dx).ceil().max(1.0) as usize;
    let mut best: Vec<(f64, usize)> = vec![(f64::NEG_INFINITY, usize::MAX); samples];
    for (i, (&p, &r)) in pos.iter().zip(radius).enumerate() {
        // Samples with |x_k - x_i| < r: k from ceil((x - r)/dx - 1/2) to floor((x + r)/dx - 1/2).
        let lo = ((p.x - r) / dx - 0.5).ceil().max(0.0);
        let hi = ((p.x + r) / dx - 0.5).floor().min(samples as f64 - 1.0);
        if lo.partial_cmp(&hi).is_none_or(|o| o.is_gt()) {
            continue;
        }
        for (k, b) in best
            .iter_mut()
            .enumerate()
            .take(hi as usize + 1)
            .skip(lo as usize)
        {
            let xk = (k as f64 + 0.5) * dx;
            let h2 = r * r - (xk - p.x) * (xk - p.x);
            if h2 < 0.0 {
                continue;
            }
            let top = p.y + h2.sqrt();
            if top > b.0 {
                *b = (top, i);
            }
        }
    }
    let mut set: Vec<usize> = best
        .into_iter()
        .filter(|b| b.1 != usize::MAX)
        .map(|b| b.1)
        .collect();
    set.sort_unstable();
    set.dedup();
    set
}

/// Box width from the walls: the x of the wall whose normal points to -x (the right wall).
pub fn box_width(walls: &[dem_kernel::Wall]) -> Option<f64> {
    walls.iter().find(|w| w.normal.x < -0.5).map(|w| w.point.x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_of_a_row_with_a_buried_disk() {
        // Three touching disks in a row and one hidden below the middle one.
        let pos = vec![
            Vec2::new(0.01, 0.01),
            Vec2::new(0.03, 0.01),
            Vec2::new(0.05, 0.01),
            Vec2::new(0.03, -0.005),
        ];
        let r = vec![0.01, 0.01, 0.01, 0.004];
        assert_eq!(envelope(&pos, &r, 0.06, 1e-4), vec![0, 1, 2]);
        // Raise the buried one above the others: it covers part of the middle disk only.
        let mut pos2 = pos.clone();
        pos2[3] = Vec2::new(0.03, 0.0205);
        assert_eq!(envelope(&pos2, &r, 0.06, 1e-4), vec![0, 1, 2, 3]);
    }

    #[test]
    fn envelope_updates_every_hundredth_of_a_second() {
        let rule = SurfaceRule::Envelope;
        assert!(rule.updates_at(0, 1e-4) && rule.updates_at(100, 1e-4));
        assert!(!rule.updates_at(50, 1e-4));
        assert!(!SurfaceRule::LinearFixed.updates_at(0, 1e-4));
    }
}
