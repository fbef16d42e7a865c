//! Second order through a contact's onset in stick (issue 34, item 1): an oblique impact of a
//! 5 mm disk on a floor (normal speed 0.1 m/s, tangential 0.5 m/s, Table 4-1's K_t and
//! friction, beta = 1e-3 s, no gravity or global damping) sticks for about 2.6 ms, then
//! slides. The step's onset phase (where in a step the disk touches) is set by the initial
//! gap; across phases and steps, the second-order scheme's error in `v_x` at 10 ms must fall
//! by at least 60x per decade of dt, as its order says (the tangential spring starting from
//! the estimated moment of touch, as the normal one), where a spring started a whole step
//! back made it fall 10x.

use dem_kernel::{
    DissipativeCoulomb, Material, Particles, SchemeOptions, Setup, Simulation, Vec2, Wall,
};

const RADIUS: f64 = 0.005;
const T_END: f64 = 0.01;

/// `v_x` at `T_END` (time-synchronous) of the impact whose disk touches the floor at `touch`.
fn v_x(touch: f64, dt: f64) -> f64 {
    let material = Material {
        beta: 1e-3,
        alpha: 0.0,
        ..Material::table_4_1()
    };
    let (v_t, v_n) = (0.5, 0.1);
    let mut particles = Particles::new();
    particles.push(
        Vec2::new(0.0, RADIUS + v_n * touch),
        Vec2::new(v_t, -v_n),
        0.0,
        RADIUS,
        material.density,
        material.mass_model,
    );
    let setup = Setup {
        particles,
        walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).expect("a floor")],
        material,
        gravity: Vec2::zeros(),
        dt,
        options: SchemeOptions::second_order(),
    };
    let mut sim = Simulation::builder(setup).law(DissipativeCoulomb).build();
    for _ in 0..dem_kernel::steps_in(T_END, dt) {
        sim.step().expect("stable");
    }
    let before = sim.particles().vel[0].x;
    sim.step().expect("stable");
    0.5 * (before + sim.particles().vel[0].x)
}

/// The least-squares slope of `log e` against `log dt`.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (x, y): (Vec<f64>, Vec<f64>) = points.iter().map(|&(d, e)| (d.ln(), e.ln())).unzip();
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = x.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

/// Over touch times whose phases at dt = 1e-4 s spread over the step, the largest error at
/// each step of a ladder over two decades falls with a fitted order of at least
/// `log10 60 = 1.78` (60x per decade; each single phase's error has a phase-dependent
/// constant, which the largest over phases evens out).
#[test]
fn the_error_through_a_sticking_onset_falls_at_second_order() {
    let touches = [0.13e-4, 0.3719e-4, 0.61e-4, 0.887e-4];
    let references: Vec<f64> = touches.iter().map(|&t| v_x(t, 1e-7)).collect();
    let ladder = [1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6, 1e-6];
    let worst: Vec<(f64, f64)> = ladder
        .iter()
        .map(|&dt| {
            let e = touches
                .iter()
                .zip(&references)
                .map(|(&t, r)| (v_x(t, dt) - r).abs())
                .fold(0.0, f64::max);
            (dt, e)
        })
        .collect();
    let order = slope(&worst);
    assert!(order >= 60f64.log10(), "order {order}: {worst:?}");
}
