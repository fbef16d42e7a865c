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
//! Not every failure is the time step's: [`advice`] names the two causes a smaller dt does not
//! cure, and gives no dt with them.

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
/// - otherwise the suggested dt of `prediction`, the scene's [`super::predict_scene`] at t = 0.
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
    Advice {
        suggested_dt: Some(prediction.suggested_dt()),
        cause: None,
    }
}
