//! The time step suggested with a failed run (`summary.json`'s `suggested_dt`): the predicted
//! stable limit of the scene ([`crate::stability::predict_scene`]: the top mode of the contact
//! network present at t = 0, or a single contact of the lightest disks) times the safety factor
//! [`crate::stability::SAFETY_FACTOR`] = 1/2, and at most half the global-damping accuracy
//! limit `2/alpha`.
//!
//! It replaces the rule of thumb `0.5 * 2 sqrt(m_min / k_n) / (sqrt(1 + zeta^2) + zeta)` (that
//! is, `... * (sqrt(1 + zeta^2) - zeta)` without its cancellation) for the lightest disk on one
//! contact, which ignores the stiffer network of a packing (a disk pressed from several sides:
//! `omega^2` up to about 4x) and rotation.

use super::Scene;

/// The suggested time step for `scene`, s (module doc).
pub(super) fn suggested_dt(scene: &Scene) -> f64 {
    crate::stability::predict_scene(scene).suggested_dt()
}
