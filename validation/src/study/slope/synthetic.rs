//! Small packings made quickly, for tests and development: a heap specimen from the packing
//! generator ([`crate::study::packing::design::heap_specimen`]) settled under gravity with the
//! second-order scheme at a large step for a fixed time (no rest criterion). Not the study's
//! packings (those are `dem slopes --packings-only`'s files).

use dem_kernel::{NoExternal, SchemeOptions, Setup};

use crate::scenes::packing::state::{box_walls, particles_at_rest, settling_sim};
use crate::scenes::packing::PackingState;
use crate::study::packing::design::{heap_specimen, material, Target, SLOPE_RETENTION};
use crate::study::packing::study::GRAVITY;

/// Step of the quick settling, s.
pub const SETTLE_DT: f64 = 1e-4;

/// A heap of about `count` disks generated for `slope_deg`, settled for `settle` seconds.
pub fn heap(count: usize, slope_deg: f64, seed: u64, settle: f64) -> Result<PackingState, String> {
    let target = Target {
        label: 's',
        count,
        slope_deg,
    };
    let specimen = heap_specimen(&target, SLOPE_RETENTION, seed).map_err(|e| e.to_string())?;
    let m = material(false);
    let setup = Setup {
        particles: particles_at_rest(specimen.disks.iter().map(|d| (d.centre, d.r)), &m),
        walls: box_walls(crate::study::packing::design::BOX_WIDTH),
        material: m,
        gravity: GRAVITY,
        dt: SETTLE_DT,
        options: SchemeOptions::second_order(),
    };
    let mut sim = settling_sim(setup, NoExternal);
    for _ in 0..(settle / SETTLE_DT).round() as u64 {
        sim.step()
            .map_err(|f| format!("settling failed: {}", f.reason))?;
    }
    Ok(PackingState::capture(&sim, GRAVITY))
}
