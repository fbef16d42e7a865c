//! The packing-mode oracle at the operating point (issue 12, item 4(a)): a settled Table 4-1
//! packing kicked about its equilibrium moves as its linearised cycle
//! (`dem_verify::stability::linearised`, geometric terms included) to the kick's own
//! nonlinearity, and the study's scheme converges to the exact flow at second order where the
//! step resolves the excited modes.

use dem_kernel::{Damping, SchemeOptions};
use dem_oracles::amplification::DashpotMethod;
use dem_verify::cases::modes::{Kick, PackingModes, PEAK};
use dem_verify::report::modes::{measure, SIZE};
use dem_verify::stability::linearised::spectral_radius;

/// The kick's nonlinearity relative to the motion: the peak displacement over the shortest
/// centre distance (10 mm, two of the smallest disks).
const NONLINEARITY: f64 = PEAK / 0.01;

fn packing(friction: bool, kick: Kick) -> PackingModes {
    PackingModes::table_4_1(SIZE.0, SIZE.1, friction, kick)
}

/// `(deviation from the step, error against the exact flow, error against the flow without
/// geometric terms)` of a run that must finish.
fn finished(
    m: &PackingModes,
    options: SchemeOptions,
    method: DashpotMethod,
    dt: f64,
) -> (f64, f64, f64) {
    measure(m, options, method, dt)
        .run
        .expect("a stable step finishes")
}

#[test]
fn the_kernel_is_its_linearised_step_and_second_order_on_resolved_modes() {
    for friction in [false, true] {
        let m = packing(friction, Kick::Lowest);
        let l_stable = SchemeOptions::second_order();
        let (dev, coarse, without) = finished(&m, l_stable, DashpotMethod::LStable, 1e-4);
        let (dev_fine, fine, _) = finished(&m, l_stable, DashpotMethod::LStable, 5e-5);
        assert!(
            dev <= NONLINEARITY && dev_fine <= NONLINEARITY,
            "{friction}: {dev} {dev_fine}"
        );
        let order = (coarse / fine).log2();
        assert!(
            (order - 2.0).abs() <= 0.25,
            "{friction}: order {order} ({coarse} {fine})"
        );
        // The stability page's material stiffness alone is a different motion.
        assert!(
            without >= 100.0 * coarse,
            "{friction}: {without} vs {coarse}"
        );
        let (dev_thesis, _, _) = finished(&m, SchemeOptions::thesis(), DashpotMethod::Lagged, 1e-5);
        assert!(
            dev_thesis <= NONLINEARITY,
            "{friction}: thesis {dev_thesis}"
        );
    }
}

#[test]
fn on_unresolved_modes_the_l_stable_step_beats_the_trapezoidal_one_and_the_thesis_step_grows() {
    let m = packing(true, Kick::Random);
    let dt = 1e-4;
    let (_, l_stable, _) = finished(
        &m,
        SchemeOptions::second_order(),
        DashpotMethod::LStable,
        dt,
    );
    let trapezoidal = SchemeOptions {
        damping: Damping::Trapezoidal,
        ..SchemeOptions::second_order()
    };
    let (_, trap, _) = finished(&m, trapezoidal, DashpotMethod::Trapezoidal, dt);
    assert!(l_stable < trap, "{l_stable} vs {trap}");
    for method in [DashpotMethod::LStable, DashpotMethod::Trapezoidal] {
        let r = spectral_radius(&m.linear.step(method, dt));
        assert!(r <= 1.0 + 1e-12, "{method:?}: {r}");
    }
    assert!(spectral_radius(&m.linear.step(DashpotMethod::Lagged, dt)) > 2.0);
}
