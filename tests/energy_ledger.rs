//! The energy ledger closes its books.
//!
//! 1. Kinetic identity. For the leapfrog update `m (V+ - V-) = h (F - alpha m Vbar)`, multiplying
//!    by `Vbar = (V- + V+)/2` gives `dK = h F . Vbar - h alpha m Vbar^2` exactly, so
//!    `K - K_0 = W_body + W_ext + W_spring - D_dashpot - D_global` up to round-off only. Each of
//!    the N steps adds a handful of products and sums, each rounded to a relative eps, of terms
//!    no larger than the energy scale E (here the largest of K, the spring energy and m g times
//!    the largest overlap), so the residual is bounded by `c eps N E` with c = 16 terms per step.
//! 2. Spring identity. For a contact on a fixed normal that starts at step a (history zero before
//!    it) and persists to the last step b = N-1, the incremental spring `F^n = F^{n-1} - k w dT`
//!    (w the half-step velocity into the contact) and its work `W_n = F^n (w_{n-1/2} + w_{n+1/2}) dT/2`
//!    telescope: `sum W_n + F^b^2/(2k) = (dT/2) F^b w_{b+1/2}` exactly. So the ledger's spring work
//!    plus the stored energy equals that boundary term up to round-off (same bound as 1).

use dem_kernel::{Ledger, Simulation};
use dem_verify::cases::{wall, CaseOptions};

fn wall_run(beta: f64, alpha: f64, dt: f64, steps: usize) {
    let opt = CaseOptions::thesis(dt, beta, alpha);
    let mut sim = Simulation::builder(wall::setup(&opt))
        .ledger(Ledger::default())
        .build();
    let m = wall::mass(&opt);
    let mut max_overlap: f64 = 0.0;
    for _ in 0..steps {
        sim.step().unwrap();
        max_overlap = max_overlap.max(wall::RADIUS - sim.particles().pos[0].y);
    }
    let t = sim.ledger();
    let energy_scale = (m * wall::GRAVITY * max_overlap)
        .max(t.kinetic)
        .max(sim.stored_spring_energy());
    let roundoff = 16.0 * f64::EPSILON * steps as f64 * energy_scale;

    assert!(
        t.kinetic_residual().abs() <= roundoff,
        "kinetic identity: residual {} > {roundoff} (beta {beta}, alpha {alpha})",
        t.kinetic_residual()
    );

    let (_, _, h) = sim
        .wall_contact_list()
        .next()
        .expect("the disk rests on the wall");
    let force_on_disk = h.n * h.f_n;
    let boundary = 0.5 * dt * force_on_disk.dot(&sim.particles().vel[0]);
    let spring_residual = t.work_spring + sim.stored_spring_energy() - boundary;
    assert!(
        spring_residual.abs() <= roundoff,
        "spring identity: residual {spring_residual} > {roundoff} (beta {beta}, alpha {alpha})"
    );
    assert!(
        t.dissipated_dashpot >= 0.0 && t.dissipated_global >= 0.0 && t.dissipated_friction == 0.0
    );
    if beta == 0.0 {
        assert_eq!(t.dissipated_dashpot, 0.0);
    }
    if alpha == 0.0 {
        assert_eq!(t.dissipated_global, 0.0);
    }
}

#[test]
fn ledger_closes_for_the_settling_disk() {
    // The damped cases stay in contact from step 1 on (the total force never vanishes), so the
    // spring identity applies over the whole run; beta = 0 bounces and is covered by the
    // kinetic identity alone below.
    for (beta, alpha) in [(0.01, 0.0), (0.1, 0.0), (0.01, 3.0), (0.0, 3.0)] {
        wall_run(beta, alpha, 1e-5, 20_000);
    }
}

#[test]
fn kinetic_identity_holds_through_bounces() {
    // Undamped, the thesis start makes the disk leave the wall briefly at each top; contacts end
    // and restart, and the kinetic identity must still close to round-off.
    let opt = CaseOptions::thesis(1e-4, 0.0, 0.0);
    let mut sim = Simulation::builder(wall::setup(&opt))
        .ledger(Ledger::default())
        .build();
    let steps = 20_000;
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let t = sim.ledger();
    let m = wall::mass(&opt);
    let scale = m * wall::GRAVITY * 2.0 * m * wall::GRAVITY / 200.0 * 4.0;
    assert!(t.kinetic_residual().abs() <= 16.0 * f64::EPSILON * steps as f64 * scale);
}
