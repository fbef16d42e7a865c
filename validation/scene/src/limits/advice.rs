//! The time step suggested with a failed run (`summary.json`'s `suggested_dt`): the predicted
//! stable limit of the scene ([`super::predict_scene`]: the top mode of the contact network
//! present at t = 0, or a single contact of the lightest disks) times the safety factor
//! [`super::SAFETY_FACTOR`] = 1/2, and at most half the global-damping accuracy limit
//! `2/alpha` ([`super::Prediction::suggested_dt`]).
//!
//! It replaces the rule of thumb `0.5 * 2 sqrt(m_min / k_n) / (sqrt(1 + zeta^2) + zeta)` (that
//! is, `... * (sqrt(1 + zeta^2) - zeta)` without its cancellation) for the lightest disk on one
//! contact, which ignores the stiffer network of a packing (a disk pressed from several sides:
//! `omega^2` up to about 4x) and rotation.
//!
//! Not every failure is the time step's: [`advice`] names the causes a smaller dt does not
//! cure, and gives no dt with them; nor does it suggest a dt at or above the one that failed.

use dem_kernel::guard::MAX_OVERLAP_FRACTION;
use dem_kernel::Failure;

use super::Prediction;
use crate::scene::{Scene, SlidingSplit};

/// What to do about a failed run.
#[derive(Clone, Debug, PartialEq)]
pub struct Advice {
    /// The time step to retry with, or `None` when the cause is not the time step.
    pub suggested_dt: Option<f64>,
    /// The cause, when it is known not to be the time step.
    pub cause: Option<String>,
}

/// The advice for `failure` of a run of `scene` (module doc):
/// - a contact deeper than the radius on a particle whose own weight alone compresses one
///   normal spring that far (`m |g| / k_n >= r`, the static overlap on a floor) is physics, not
///   the step: K_n is too soft for the mass;
/// - energy growth under `sliding = "spring"`: the Cundall-Strack split creates stored energy
///   when a dominant dashpot carries a contact over the limit, and a smaller dt fails sooner
///   (measured on the stability page), so the split, not the step, is the cause;
/// - a contact deeper than the radius where the scene's fastest impact ([`super::Prediction`]'s
///   `fastest_impact`) on the failed particle's spring-dashpot goes that deep at any dt
///   ([`impact_depth`]): physics, not the step;
/// - otherwise the suggested dt of `prediction`, the scene's [`super::predict_scene`] at t = 0,
///   unless it is not below the dt that failed: the prediction does not cover this failure,
///   and no dt is suggested.
///
/// Of the scene it reads only what a run leaves as it was: the material, gravity, the
/// sliding split and the failed particle's radius and mass (so a scene whose particles a run
/// has taken and given back, [`crate::run::run_taking_state`], gives the same advice).
pub fn advice(scene: &Scene, prediction: &Prediction, failure: &Failure) -> Advice {
    let setup = scene.setup();
    let p = &setup.particles;
    let i = failure.particle;
    if failure.reason == "overlap" && i < p.len() {
        let static_overlap = p.mass[i] * setup.gravity.norm() / setup.material.kn;
        if static_overlap >= MAX_OVERLAP_FRACTION * p.radius[i] {
            return Advice {
                suggested_dt: None,
                cause: Some(format!(
                    "particles[{i}]'s own weight compresses a contact spring by m g / k_n = {} \
                     m at rest, more than its radius {} m: material.kn = {} N/m is too soft \
                     for its mass {} kg (a physical overlap, not a time-step problem: raise \
                     kn, or check mass_model and thickness)",
                    dem_pages::markdown::sig(static_overlap, 3),
                    p.radius[i],
                    setup.material.kn,
                    dem_pages::markdown::sig(p.mass[i], 3)
                )),
            };
        }
    }
    if failure.reason == "overlap" && i < p.len() {
        let m = &setup.material;
        let depth = impact_depth(prediction.fastest_impact, p.mass[i], m.kn, m.beta * m.kn);
        if depth >= MAX_OVERLAP_FRACTION * p.radius[i] {
            return Advice {
                suggested_dt: None,
                cause: Some(format!(
                    "a disk arriving at {} m/s (the fastest impact the scene's speeds and drop \
                     heights give) presses a spring-dashpot of material.kn = {} N/m and beta = \
                     {} s on particles[{i}] (mass {} kg) {} m deep before it stops, beyond its \
                     radius {} m: a physical overlap at any dt, not a time-step problem (raise \
                     kn or beta, or drop the disks from lower)",
                    dem_pages::markdown::sig(prediction.fastest_impact, 3),
                    m.kn,
                    m.beta,
                    dem_pages::markdown::sig(p.mass[i], 3),
                    dem_pages::markdown::sig(depth, 3),
                    p.radius[i]
                )),
            };
        }
    }
    if failure.reason == "energy_growth" && scene.sliding() == SlidingSplit::Spring {
        return Advice {
            suggested_dt: None,
            cause: Some(
                "the energy grew under material.sliding = \"spring\": that split gives the \
                 Coulomb limit to the spring, which a dominant dashpot loads up at a slide, \
                 creating stored energy; a smaller dt fails sooner, not later. Use sliding = \
                 \"dissipative\" (the default), which cannot create energy"
                    .to_string(),
            ),
        };
    }
    let suggested = prediction.suggested_dt();
    if suggested >= scene.dt() {
        return Advice {
            suggested_dt: None,
            cause: Some(format!(
                "it failed at time.dt = {} s, within the predicted limit (suggested dt = {} s): \
                 the prediction is for the contacts present at t = 0, and what failed here \
                 (contacts that opened and closed, impacts, contacts made later) is not in it; \
                 a smaller dt may or may not help",
                scene.dt(),
                dem_pages::markdown::sig(suggested, 3)
            )),
        };
    }
    Advice {
        suggested_dt: Some(suggested),
        cause: None,
    }
}

/// The largest overlap of a disk of mass `m` arriving at speed `v` on a no-tension linear
/// spring-dashpot `m x'' + c x' + k x = 0`, `x(0) = 0`, `x'(0) = v`, m: with
/// `omega = sqrt(k/m)` and `zeta = c / (2 sqrt(k m))`, the first zero of `x'`:
/// - `zeta < 1`: `x = (v/w_d) e^{-zeta omega t} sin(w_d t)`, `w_d = omega sqrt(1 - zeta^2)`,
///   at `t* = atan(w_d / (zeta omega)) / w_d`;
/// - `zeta = 1`: `x = v t e^{-omega t}`, at `t* = 1/omega`;
/// - `zeta > 1`: `x = v (e^{s1 t} - e^{s2 t}) / (s1 - s2)`,
///   `s1,2 = -omega (zeta -+ sqrt(zeta^2 - 1))`, at `t* = ln(s2/s1) / (s1 - s2)`.
///
/// The wall impact (the other body immovable); between two disks the reduced mass is smaller
/// and so is the overlap.
pub fn impact_depth(v: f64, m: f64, k: f64, c: f64) -> f64 {
    let omega = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    if zeta < 1.0 {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let t = (wd / (zeta * omega)).atan() / wd;
        v / wd * (-zeta * omega * t).exp() * (wd * t).sin()
    } else if zeta == 1.0 {
        v / omega * (-1.0f64).exp()
    } else {
        let root = (zeta * zeta - 1.0).sqrt();
        // The slow root without cancellation: s1 = -omega / (zeta + root).
        let (s1, s2) = (-omega / (zeta + root), -omega * (zeta + root));
        let t = (s2 / s1).ln() / (s1 - s2);
        v * ((s1 * t).exp() - (s2 * t).exp()) / (s1 - s2)
    }
}

#[cfg(test)]
mod tests {
    use super::{advice, impact_depth};
    use crate::limits::predict_scene;
    use crate::scene::Scene;
    use dem_kernel::Failure;

    /// A failure at a dt within the prediction gets no dt to retry with (a larger one was
    /// suggested), and a failure beyond it gets the suggestion, below the dt that failed.
    #[test]
    fn no_dt_at_or_above_the_one_that_failed_is_suggested() {
        let scene = |dt: &str| {
            Scene::from_toml_str(&format!(
                "[material]\nbeta = 0.0\n[time]\ndt = {dt}\nt_end = 0.01\n[[walls]]\n\
                 point = [0.0, 0.0]\nnormal = [0.0, 1.0]\n[[particles]]\nx = 0.0\ny = 0.0074\n\
                 r = 0.0075\n"
            ))
            .unwrap()
        };
        let failure = Failure {
            reason: "too_fast",
            particle: 0,
            t: 0.005,
            quantity: "displacement per step",
        };
        let within = scene("1e-5");
        let prediction = predict_scene(&within);
        assert!(prediction.suggested_dt() > 1e-5);
        let a = advice(&within, &prediction, &failure);
        assert_eq!(a.suggested_dt, None);
        assert!(a.cause.unwrap().contains("within the predicted limit"));
        let beyond = scene("0.01");
        let prediction = predict_scene(&beyond);
        let a = advice(&beyond, &prediction, &failure);
        assert_eq!(a.suggested_dt, Some(prediction.suggested_dt()));
        assert!(prediction.suggested_dt() < 0.01);
    }

    /// The closed form against the equation of motion itself, integrated by RK4 with 10^5
    /// steps per unit of the contact's time scale, under-, critically and over-damped.
    #[test]
    fn the_impact_depth_is_the_largest_overlap_of_the_equation_of_motion() {
        let (m, k, v): (f64, f64, f64) = (1.34e-3, 200.0, 4.0);
        for zeta in [0.0, 0.3, 1.0, 3.0, 40.0] {
            let c = zeta * 2.0 * (k * m).sqrt();
            let a = |x: f64, u: f64| -(c * u + k * x) / m;
            let scale = (m / k).sqrt() * (1.0 + zeta);
            let h = scale / 1e5;
            let (mut x, mut u, mut deepest) = (0.0f64, v, 0.0f64);
            while u > 0.0 {
                let (k1x, k1u) = (u, a(x, u));
                let (k2x, k2u) = (u + h / 2.0 * k1u, a(x + h / 2.0 * k1x, u + h / 2.0 * k1u));
                let (k3x, k3u) = (u + h / 2.0 * k2u, a(x + h / 2.0 * k2x, u + h / 2.0 * k2u));
                let (k4x, k4u) = (u + h * k3u, a(x + h * k3x, u + h * k3u));
                x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
                u += h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
                deepest = deepest.max(x);
            }
            let exact = impact_depth(v, m, k, c);
            assert!(
                (exact - deepest).abs() <= 1e-4 * deepest,
                "zeta {zeta}: {exact} against {deepest}"
            );
        }
        // Undamped: v / omega.
        assert!((impact_depth(v, m, k, 0.0) - v * (m / k).sqrt()).abs() < 1e-15);
    }
}
