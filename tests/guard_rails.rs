//! A run that goes unstable stops with a named failure instead of producing garbage
//! (kernel/src/guard.rs): non-finite state, a contact deeper than the smaller radius, or a
//! particle moving more than a quarter radius in one step.

use dem_kernel::guard::{MAX_OVERLAP_FRACTION, MAX_STEP_FRACTION};
use dem_kernel::{Failure, Simulation, Vec2};
use dem_verify::cases::{wall, CaseOptions};

/// The wall scene with the disk's centre at `height` above the floor and velocity `v`.
fn run_until_failure(height: f64, v: Vec2, dt: f64, steps: usize) -> Option<Failure> {
    let opt = CaseOptions::thesis(dt, 0.0, 0.0);
    let mut setup = wall::setup(&opt);
    setup.particles.pos[0].y = height;
    setup.particles.vel[0] = v;
    let mut sim = Simulation::builder(setup).build();
    (0..steps).find_map(|_| sim.step().err())
}

#[test]
fn non_finite_velocity_is_reported() {
    let f = run_until_failure(wall::RADIUS, Vec2::new(f64::NAN, 0.0), 1e-4, 3).expect("fails");
    assert_eq!(
        (f.reason, f.particle, f.quantity),
        ("non_finite", 0, "velocity")
    );
    assert_eq!(f.t, 1e-4, "the state after the first step is the bad one");
}

#[test]
fn a_disk_driven_through_the_wall_is_stopped_at_its_centre() {
    // 10 m/s down, dt = 1e-4 s: 1 mm per step = 0.13 r, below the step limit. The soft spring
    // (200 N/m on 4.5 g) cannot stop it: the overlap passes r within a few steps.
    let f = run_until_failure(2.0 * wall::RADIUS, Vec2::new(0.0, -10.0), 1e-4, 100).expect("fails");
    assert_eq!(
        (f.reason, f.quantity),
        ("overlap", "contact depth (beyond the smaller radius)")
    );
    // The overlap reaches MAX_OVERLAP_FRACTION r when the centre is at (1 - fraction) r above the
    // floor, about (2 - (1 - fraction)) r / (10 m/s) after the start (the spring slows it a
    // little): the failure is at most two 1e-4 s steps from there.
    let reached = (2.0 - (1.0 - MAX_OVERLAP_FRACTION)) * wall::RADIUS / 10.0;
    assert!(
        (f.t - reached).abs() <= 2e-4,
        "t = {}, expected about {reached}",
        f.t
    );
}

#[test]
fn a_step_longer_than_a_quarter_radius_is_reported() {
    // 100 m/s with dt = 1e-4 s moves 1 cm per step > 0.25 r = 1.9 mm.
    let f = run_until_failure(0.5, Vec2::new(100.0, 0.0), 1e-4, 2).expect("fails");
    assert_eq!(
        (f.reason, f.quantity),
        ("too_fast", "displacement per step")
    );
    // Just below the limit passes.
    let v = (MAX_STEP_FRACTION - 0.01) * wall::RADIUS / 1e-4;
    assert!(run_until_failure(0.5, Vec2::new(v, 0.0), 1e-4, 10).is_none());
}
