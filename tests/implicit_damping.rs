//! The second-order scheme (`SchemeOptions::second_order`: half-step start, onset at the overlap
//! force with the dashpot acting from the estimated touch time, dashpots solved implicitly by
//! the L-stable method, or by the trapezoidal rule under `damping`) removes the thesis scheme's
//! first-order errors and the dashpot's bound on the time step.

use dem_kernel::{Damping, Ledger, SchemeOptions, Simulation};
use dem_pages::fit::observed_order;
use dem_verify::cases::{wall, CaseOptions};
use dem_verify::compare;

fn second_order(dt: f64, beta: f64, alpha: f64) -> CaseOptions {
    with_damping(Damping::LStable, dt, beta, alpha)
}

fn with_damping(damping: Damping, dt: f64, beta: f64, alpha: f64) -> CaseOptions {
    CaseOptions {
        scheme: SchemeOptions {
            damping,
            ..SchemeOptions::second_order()
        },
        ..CaseOptions::thesis(dt, beta, alpha)
    }
}

/// Both implicit dashpot methods.
const IMPLICIT: [Damping; 2] = [Damping::Trapezoidal, Damping::LStable];

fn dts() -> Vec<f64> {
    (0..6).map(|k| 1e-4 / 2f64.powi(k)).collect()
}

/// Wall settling: every ingredient is now centred, so the leapfrog's order 2 holds with contact
/// and global damping, for both implicit methods. Tolerance +-0.15 on the fitted slope, as for
/// the thesis scheme; the strongly damped beta = 0.1 s (zeta = 10.5) is pre-asymptotic at the
/// coarse end, so its fit uses the finer four steps.
#[test]
fn wall_is_second_order_with_damping() {
    for damping in IMPLICIT {
        for (beta, alpha) in [(0.01, 0.0), (0.1, 0.0), (0.01, 3.0)] {
            let errors: Vec<f64> = dts()
                .iter()
                .map(|&dt| {
                    compare::wall::run_errors(&with_damping(damping, dt, beta, alpha), 0.1).overlap
                })
                .collect();
            let skip = if beta >= 0.1 { 2 } else { 0 };
            let fit = observed_order(&dts()[skip..], &errors[skip..]).unwrap();
            assert!(
                (fit.order - 2.0).abs() <= 0.15,
                "{damping:?} beta {beta} alpha {alpha}: {fit:?} {errors:?}"
            );
        }
    }
}

/// The target of the first second-order work: for beta = 0.001 s, sphere mass, the restitution
/// error against the no-tension oracle is at most 1e-6 relative at dt = 1e-5 s (the thesis
/// scheme: 3.6e-4). The trapezoidal rule meets it (9.3e-7); the L-stable method, whose
/// third-order error constant is 4.3 times the trapezoidal rule's (0.359 against 1/12,
/// crate::implicit), is at its edge there (1.0e-6) and held to it at dt = 5e-6 s. At
/// beta = 0.001 s the error still oscillates with the phase of the end of contact within the
/// step, so the order is fitted at beta = 0.01 s, where the decay is clean, with the same
/// +-0.15 as elsewhere, for both methods.
#[test]
fn collision_restitution_meets_the_target_and_is_second_order() {
    let relative = |opt: &CaseOptions| {
        let r = compare::collision::measure(opt, 0.03);
        ((r.restitution - r.restitution_oracle) / r.restitution_oracle).abs()
    };
    for (damping, dt) in [(Damping::Trapezoidal, 1e-5), (Damping::LStable, 5e-6)] {
        let rel = relative(&with_damping(damping, dt, 0.001, 0.0));
        assert!(
            rel <= 1e-6,
            "{damping:?}: relative restitution error {rel:e}"
        );
    }
    for damping in IMPLICIT {
        let errors: Vec<f64> = dts()
            .iter()
            .map(|&dt| relative(&with_damping(damping, dt, 0.01, 0.0)))
            .collect();
        let fit = observed_order(&dts(), &errors).unwrap();
        assert!(
            (fit.order - 2.0).abs() <= 0.15,
            "{damping:?}: {fit:?} {errors:?}"
        );
    }
}

/// Stability for beta up to 10 s at a dt chosen for the spring alone: dt = 1/omega, half the
/// undamped limit 2/omega. The thesis scheme's lagged dashpot needs
/// dt < (2/omega)(sqrt(1 + zeta^2) - zeta) ~ 1/(omega zeta): at beta >= 0.1 s (zeta >= 10.5)
/// it blows up at this dt, and the kernel's guard rails say so. The implicit scheme stays
/// bounded (0 <= overlap < 2 m g / k, the undamped peak) for 2 s; at this dt its accuracy is
/// poor (the first, free-fall half step alone errs by half the static deflection), which the
/// order test above quantifies at smaller dt.
#[test]
fn implicit_damping_is_stable_where_the_lagged_dashpot_blows_up() {
    let probe = CaseOptions::thesis(1e-4, 0.0, 0.0);
    let omega = compare::wall::oracle(&probe).omega();
    let dt = 1.0 / omega;
    let steps = dem_kernel::steps_in(2.0, dt) as usize;
    for beta in [0.1, 1.0, 10.0] {
        let opt = second_order(dt, beta, 0.0);
        let s = wall::run(&opt, steps);
        let peak = 2.0 * compare::wall::oracle(&opt).static_deflection();
        assert!(
            s.overlap
                .iter()
                .all(|x| x.is_finite() && (0.0..peak).contains(x)),
            "beta {beta}: overlap left [0, {peak})"
        );
        let mut explicit = Simulation::builder(wall::setup(&CaseOptions::thesis(dt, beta, 0.0)))
            .ledger(Ledger::default())
            .build();
        let failed = (0..steps).any(|_| explicit.step().is_err());
        assert!(
            failed,
            "the lagged dashpot at beta {beta} s and dt = 1/omega must be caught unstable"
        );
    }
}

/// The kinetic identity of the energy ledger holds in the implicit scheme too (the dashpot
/// force is recorded at the mean velocity the solve used), to the round-off bound of
/// tests/energy_ledger.rs, and the dashpots only dissipate.
#[test]
fn ledger_closes_with_implicit_damping() {
    let opt = second_order(1e-5, 0.05, 3.0);
    let mut sim = Simulation::builder(wall::setup(&opt))
        .ledger(Ledger::default())
        .build();
    let steps = 20_000;
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let t = sim.ledger();
    let m = wall::mass(&opt);
    let scale = m * wall::GRAVITY * 2.0 * compare::wall::oracle(&opt).static_deflection();
    // The CG solve stops at a relative residual of 1e-13, which enters the velocities.
    let bound = 16.0 * f64::EPSILON * steps as f64 * scale + steps as f64 * 1e-13 * scale;
    assert!(
        t.kinetic_residual().abs() <= bound,
        "{} > {bound}",
        t.kinetic_residual()
    );
    assert!(t.dissipated_dashpot > 0.0);
}

/// A disk sliding down a 65-degree incline (above the rolling limit tan(theta) <= 3.5 mu for a
/// sphere, 52 deg for mu = tan 20 deg) with implicit damping: the energy books balance.
/// Gravity's work goes into kinetic energy, the springs, the dashpots and Coulomb sliding:
/// `W_body = dK + dE_springs + D_dashpot + D_global + D_friction + r`. The friction loss is the
/// limit force times the slip of each step (about 8 % of W_body here, the analytic
/// `mu m g cos(theta)` times the slip distance); r is the scheme's mismatch between the spring
/// work (at the mean velocity) and the slip (at the lagged one), first order in dT and measured
/// at 1.3e-4 W_body. Tolerance 1e-3 W_body: it catches a mis-booked slip loss (booking the drop
/// of elastic energy of the trial stretch instead overcounts by 7 % of the loss, 6e-3 W_body).
#[test]
fn energy_books_balance_for_a_sliding_disk_with_implicit_damping() {
    use dem_kernel::{Coulomb, Material, Particles, Setup, Vec2, Wall};
    let theta = 65f64.to_radians();
    let material = Material {
        friction_angle_deg: 20.0,
        beta: 0.01,
        alpha: 0.0,
        kt: 200.0,
        ..Material::table_4_1()
    };
    let r = 0.0075;
    let m = material.mass_model.mass(r, material.density);
    let normal = Vec2::new(-theta.sin(), theta.cos());
    let rest = r - m * 9.81 * theta.cos() / material.kn;
    let mut particles = Particles::new();
    particles.push(
        normal * rest,
        Vec2::zeros(),
        0.0,
        r,
        material.density,
        material.mass_model,
    );
    let setup = Setup {
        particles,
        walls: vec![Wall::new(Vec2::zeros(), normal).unwrap()],
        material,
        gravity: Vec2::new(0.0, -9.81),
        dt: 1e-5,
        options: SchemeOptions::second_order(),
    };
    let mut sim = Simulation::builder(setup)
        .law(Coulomb)
        .ledger(Ledger::default())
        .build();
    for _ in 0..20_000 {
        sim.step().unwrap();
    }
    let t = sim.ledger();
    let out = t.kinetic - t.kinetic_initial
        + sim.stored_spring_energy()
        + t.dissipated_dashpot
        + t.dissipated_global
        + t.dissipated_friction;
    assert!(t.dissipated_friction > 0.05 * t.work_body, "{t:?}");
    assert!(
        (out - t.work_body).abs() <= 1e-3 * t.work_body,
        "books: in {} out {out} ({t:?})",
        t.work_body
    );
}

/// The restitution map's claim for the study's scheme (reports/validation.md): every beta from
/// 1e-4 to 10 s within 1e-3 (absolute, in e) of the no-tension closed form at every dt of the
/// map up to 1e-4 s; and the trapezoidal rule's failure it replaces, beta = 10 s at
/// dt = 1e-5 s, off by more than 0.5.
#[test]
fn l_stable_restitution_is_within_1e_3_for_every_beta_up_to_1e_4_s() {
    use dem_verify::sweep::restitution::{cell, BETAS, DTS};
    for beta in BETAS {
        for dt in DTS.into_iter().filter(|&dt| dt <= 1e-4) {
            let c = cell(SchemeOptions::second_order(), beta, dt);
            let e = c.error().expect("stable");
            assert!(e.abs() <= 1e-3, "beta {beta} dt {dt}: {e}");
        }
    }
    let trapezoidal = SchemeOptions {
        damping: Damping::Trapezoidal,
        ..SchemeOptions::second_order()
    };
    let e = cell(trapezoidal, 10.0, 1e-5).error().unwrap();
    assert!(e > 0.5, "{e}");
}

/// The restitution map's 5 mm pair, as `dem check` measures it (worst of five moments of
/// touch): under the L-stable dashpot it is beyond 1e-3 at the study's dt = 1e-4 s where the
/// damping is moderate (beta = 1e-2 s, the 0.0297 against 0.0281), within 1e-3 for
/// every beta of the map at dt <= 3e-5 s, and under heavy damping (beta >= 1 s) off by about
/// dt / beta, the page's first-order reading (ratio within 0.8 to 1.1).
#[test]
fn the_small_pair_map_holds_what_the_page_reads() {
    use dem_verify::sweep::restitution::{small_pair_cell, BETAS, DTS};
    let scheme = SchemeOptions::second_order();
    let moderate = small_pair_cell(scheme, 1e-2, 1e-4).error().unwrap();
    assert!(moderate.abs() > 1e-3, "{moderate}");
    for beta in BETAS {
        for dt in DTS.into_iter().filter(|&dt| dt <= 3e-5) {
            let e = small_pair_cell(scheme, beta, dt).error().unwrap();
            assert!(e.abs() <= 1e-3, "beta {beta} dt {dt}: {e}");
        }
    }
    for beta in BETAS.into_iter().filter(|&b| b >= 1.0) {
        let e = small_pair_cell(scheme, beta, 1e-4).error().unwrap();
        let ratio = e.abs() * beta / 1e-4;
        assert!((0.8..=1.1).contains(&ratio), "beta {beta}: {ratio}");
    }
}
