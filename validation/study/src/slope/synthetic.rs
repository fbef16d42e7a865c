//! Small packings made quickly, for tests and development: a heap specimen from the packing
//! generator ([`crate::packing::design::heap_specimen`]) settled under gravity with the
//! second-order scheme at a large step for a fixed time (no rest criterion). Not the study's
//! packings (those are `dem slopes --packings-only`'s files).

use dem_kernel::{NoExternal, SchemeOptions, Setup};

use crate::packing::design::{heap_specimen, material, Target, SLOPE_RETENTION};
use crate::packing::study::GRAVITY;
use dem_scene::packing::state::{box_walls, particles_at_rest, settling_sim};
use dem_scene::packing::PackingState;
use dem_scene::run_loop::steps;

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
        walls: box_walls(crate::packing::design::BOX_WIDTH),
        material: m,
        gravity: GRAVITY,
        dt: SETTLE_DT,
        options: SchemeOptions::second_order(),
    };
    let mut sim = settling_sim(setup, NoExternal);
    steps(&mut sim, (settle / SETTLE_DT).round() as u64)
        .map_err(|f| format!("settling failed: {}", f.reason))?;
    Ok(PackingState::capture(&sim, GRAVITY))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_kernel::implicit::SolverHistory;
    use dem_kernel::{
        DissipativeCoulomb, EnergyLedger, Ledger, LedgerTotals, Setup, Simulation, Vec2,
    };
    use dem_scene::detection::{detector, Detector};

    fn bits(t: LedgerTotals) -> [u64; 9] {
        [
            t.kinetic,
            t.kinetic_initial,
            t.work_body,
            t.work_external,
            t.work_spring,
            t.dissipated_dashpot,
            t.dissipated_global,
            t.dissipated_friction,
            t.carried,
        ]
        .map(f64::to_bits)
    }

    /// A run of `steps` steps from `state` (a fresh start when `resumed` is `None`, else the
    /// history loaded after `resumed.0` steps), booked by `ledger`.
    fn steps<L: EnergyLedger>(
        (state, solver): (&PackingState, Option<SolverHistory>),
        (options, dt): (SchemeOptions, f64),
        ledger: L,
        resumed: Option<u64>,
        steps: u64,
    ) -> Simulation<Detector, DissipativeCoulomb, NoExternal, L> {
        let setup = Setup {
            particles: state.particles.clone(),
            walls: state.walls.clone(),
            material: state.material,
            gravity: state.gravity,
            dt,
            options,
        };
        let skin = detector(&setup.particles.radius);
        let mut sim = Simulation::builder(setup)
            .detector(skin)
            .law(DissipativeCoulomb)
            .ledger(ledger)
            .build();
        if let Some(done) = resumed {
            sim.load_history(done, &state.contacts);
        }
        if let Some(solver) = solver {
            sim.load_solver_history(solver);
        }
        for _ in 0..steps {
            sim.step().expect("the heap stays stable");
        }
        sim
    }

    /// A run whose ledger is resumed from the running sums of its first leg and whose solver
    /// from the first leg's state (what a slope run's checkpoint keeps,
    /// `dem_scene::slope::checkpoint`) ends with the sums of the run in one piece, bit for bit.
    #[test]
    fn a_resumed_ledger_ends_with_the_sums_of_the_run_in_one_piece() {
        let mut heap = heap(170, 9.0, 5, 0.2).expect("synthetic heap");
        // Shaken, so that contacts slide, open and close.
        for (k, v) in heap.particles.vel.iter_mut().enumerate() {
            *v += Vec2::new(0.05 * (k % 3) as f64, -0.04 * (k % 2) as f64);
        }
        // Each scheme at a step it is stable at (the thesis's lagged dashpots need 1e-5 s).
        for options in [
            (SchemeOptions::thesis(), 1e-5),
            (SchemeOptions::second_order(), 1e-4),
        ] {
            let whole = steps((&heap, None), options, Ledger::default(), Some(0), 400);
            assert!(whole.ledger().dissipated_friction > 0.0);
            let first = steps((&heap, None), options, Ledger::default(), Some(0), 150);
            let mid = PackingState::capture(&first, heap.gravity);
            let resumed = Ledger::resume(first.ledger());
            let solver = Some(first.solver_history().clone());
            let rest = steps((&mid, solver), options, resumed, Some(150), 250);
            assert_eq!(rest.particles().pos, whole.particles().pos, "{options:?}");
            assert_eq!(bits(rest.ledger()), bits(whole.ledger()));
        }
    }
}
