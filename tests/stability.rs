//! Predicted stability limits against the kernel: just below the predicted limit a run stays
//! bounded, well above it the blow-up is detected (validation/verify/src/stability/measure.rs), for
//! the wall, the two-disk collision and a settled packing; the network prediction against the
//! derived 1-DOF closed form; and the energy guard of the run layer.

use std::convert::Infallible;

use dem_oracles::derived::{natural_frequency, reduced_mass};
use dem_scene::limits::closed_form::lagged_dashpot_limit;
use dem_scene::limits::predict::network_limit;
use dem_scene::limits::predict_scene;
use dem_scene::run::run;
use dem_scene::scene::Scene;
use dem_verify::stability::measure::{
    Case, CollisionCase, PackingCase, Params, WallCase, TRIAL_LENGTH,
};
use dem_verify::stability::packing::Packing;

/// 2% below the prediction is bounded, 20% above is blown up.
fn brackets(case: &dyn Case) {
    let limit = case.predicted().max_dt;
    let t_end = TRIAL_LENGTH * limit;
    assert!(
        case.bounded(0.98 * limit, t_end),
        "0.98 x {limit} s blew up"
    );
    assert!(
        !case.bounded(1.2 * limit, t_end),
        "1.2 x {limit} s stayed bounded"
    );
}

#[test]
fn wall_limits_bracket_the_prediction() {
    for q in [
        Params::new(0.0, 0.0, 200.0, 1.0),
        Params::new(0.01, 0.0, 200.0, 1.0),
        Params::new(0.15, 3.0, 200.0, 1.0),
        Params::new(0.0, 500.0, 200.0, 1.0),
        Params::new(0.15, 3.0, 2e4, 1.0),
    ] {
        brackets(&WallCase(q));
    }
}

#[test]
fn collision_limits_bracket_the_prediction() {
    for q in [
        Params::new(0.0, 0.0, 200.0, 1.0),
        Params::new(0.15, 3.0, 200.0, 1.0),
        Params::new(0.15, 3.0, 200.0, 0.5),
        Params::new(0.15, 0.0, 2e4, 2.0),
    ] {
        brackets(&CollisionCase(q));
    }
}

#[test]
fn packing_limits_bracket_the_prediction() {
    let packing = Packing::settle(10, 10, 200.0);
    assert!(packing.residual_speed < 1e-6, "{}", packing.residual_speed);
    assert!(packing.contacts.pairs.len() > 150, "a connected packing");
    for q in [
        Params::new(0.002, 0.0, 200.0, 1.0),
        Params::new(0.15, 3.0, 200.0, 1.0),
    ] {
        brackets(&PackingCase {
            packing: packing.clone(),
            params: q,
        });
    }
}

/// One contact: the network prediction is the derived closed form with omega = sqrt(k/mu) and
/// the dashpot's zeta = beta omega/2 (the top mode, normal; the collision is frictionless).
#[test]
fn single_contact_prediction_is_the_closed_form() {
    let case = CollisionCase(Params::new(0.15, 3.0, 200.0, 0.5));
    let l = case.predicted();
    let m = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * 2560.0;
    let omega = natural_frequency(200.0, reduced_mass(m(0.0075), m(0.00375)));
    assert!((l.omega - omega).abs() <= 1e-12 * omega);
    let dt = lagged_dashpot_limit(omega, 0.5 * 0.15 * omega);
    assert!((l.max_dt - dt).abs() <= 1e-12 * dt);
}

/// In a packing the top mode binds: the limit is decreasing in omega, so the minimum over modes
/// is the top mode's; and the network is stiffer than one contact of the lightest disk.
#[test]
fn packing_prediction_is_the_top_mode() {
    let packing = Packing::settle(6, 4, 200.0);
    let net = packing.network();
    let l = network_limit(&net, 0.15, 3.0, dem_kernel::Damping::Lagged);
    let top = *l.spectrum.omegas.last().unwrap();
    assert_eq!(l.omega, top);
    let m_min = packing
        .setup
        .particles
        .mass
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    assert!(top > natural_frequency(200.0, m_min));
}

fn resting_disk(beta: f64, dt_factor: f64) -> (Scene, f64) {
    // A 7.5 mm disk resting on a floor at its static overlap m g / k_n, kicked at 1 mm/s.
    let m = 4.0 / 3.0 * std::f64::consts::PI * 0.0075f64.powi(3) * 2560.0;
    let y = 0.0075 - m * 9.81 / 200.0;
    let text = |dt: f64| {
        format!(
            "[material]\nbeta = {beta}\nalpha = 0.0\n[time]\ndt = {dt}\nt_end = {}\n\
             output_every = {}\n[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\
             [[particles]]\nx = 0.0\ny = {y}\nr = 0.0075\nvy = 0.001\n",
            2000.0 * dt,
            2000.0 * dt
        )
    };
    let limit = predict_scene(&Scene::from_toml_str(&text(1e-6)).unwrap()).max_dt;
    (
        Scene::from_toml_str(&text(dt_factor * limit)).unwrap(),
        limit,
    )
}

/// Beyond the dashpot limit the disk chatters on the floor, the no-tension clamp keeping it
/// bounded: the kernel's guards see nothing, the energy guard stops the run. Below, no alarm.
#[test]
fn the_energy_guard_stops_a_dashpot_pumped_run() {
    let (scene, limit) = resting_disk(0.15, 1.5);
    assert!(scene.dt() > limit);
    let outcome = run(&scene, |_| Ok::<_, Infallible>(())).unwrap();
    let failure = outcome.failure.expect("the dashpot pumps energy in");
    assert_eq!(
        (failure.reason, failure.quantity),
        ("energy_growth", "mechanical energy")
    );
    let (scene, _) = resting_disk(0.15, 0.9);
    let outcome = run(&scene, |_| Ok::<_, Infallible>(())).unwrap();
    assert!(outcome.stable(), "{:?}", outcome.failure);
}

/// A settled, prestressed packing at rest (100 disks, K_t = K_n/10, projected history) run on
/// at a smaller step: every contact normal turns a little, moving force between the normal and
/// the softer tangential spring, which raises the stored energy without any work (about 3e-14
/// J in the first 64 steps, far above the guard's other allowances at rest). The ledger's
/// `carried` term books it, so the guard stays quiet; the run loses energy otherwise.
#[test]
fn the_energy_guard_books_the_history_carried_onto_turned_normals() {
    use dem_kernel::Ledger;
    use dem_scene::limits::guard::EnergyGuard;
    let soft = Packing::settle(10, 10, 200.0);
    let mut setup = soft.setup.clone();
    setup.dt = 1e-5;
    let mut sim = soft.simulation(setup, Ledger::default());
    let omega = 2.0
        * (200.0
            / soft
                .setup
                .particles
                .mass
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min))
        .sqrt();
    let mut guard = EnergyGuard::new(&sim, omega);
    for _ in 0..20_000 {
        sim.step().expect("stable");
        assert_eq!(guard.check(&sim), None);
    }
    assert!(sim.ledger().carried != 0.0, "normals turned");
}

/// A column of disks of radii `radii` (bottom first, Table 4-1 material) stacked on a floor at
/// its equilibrium: each overlap holds the weight above it.
fn column_at_rest(radii: &[f64], time: &str) -> Scene {
    let mass = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * 2560.0;
    let mut text = format!(
        "gravity = [0.0, -9.81]\n[time]\n{time}\n[[walls]]\npoint = [0.0, 0.0]\n\
         normal = [0.0, 1.0]\n"
    );
    let (mut y, mut below) = (0.0, 0.0);
    for (k, &r) in radii.iter().enumerate() {
        let above: f64 = radii[k..].iter().map(|&r| mass(r)).sum();
        y += below + r - above * 9.81 / 200.0;
        below = r;
        text.push_str(&format!("[[particles]]\nx = 0.05\ny = {y:?}\nr = {r}\n"));
    }
    Scene::from_toml_str(&text).unwrap()
}

/// States at rest run to `t_end` (issue 34, item 3): columns placed at their equilibrium, whose
/// positions never change while round-off velocities of 1e-18 m/s book gravity work that the
/// positions and springs cannot hold. The guard's fixed 64 eps stopped the 9-6-5 mm column as
/// "energy_growth" at 0.435 s, the 8+5 mm stack at 7.1 s (5.3 s with the thesis scheme); its
/// rounding allowance now grows with the steps (the dashpot-pumped run above still trips).
#[test]
fn states_at_rest_run_to_t_end() {
    for (radii, time) in [
        (
            &[0.009, 0.006, 0.005][..],
            "dt = 1e-4\nt_end = 10.0\noutput_every = 1.0\nscheme = \"second_order\"",
        ),
        (
            &[0.008, 0.005][..],
            "dt = 1e-4\nt_end = 10.0\noutput_every = 1.0\nscheme = \"second_order\"",
        ),
        (
            &[0.008, 0.005][..],
            "dt = 1e-5\nt_end = 10.0\noutput_every = 1.0\nscheme = \"second_order\"",
        ),
        (
            &[0.008, 0.005][..],
            "dt = 1e-5\nt_end = 10.0\noutput_every = 1.0",
        ),
    ] {
        let scene = column_at_rest(radii, time);
        let outcome = run(&scene, |_| Ok::<_, Infallible>(())).unwrap();
        assert!(outcome.stable(), "{radii:?} {time}: {:?}", outcome.failure);
    }
}
