//! A rule-of-thumb stable time step, reported with a failed run as `suggested_dt`. It is not
//! the predicted limit of `dem check`; it is a quick estimate to retry with.
//!
//! The lightest particle `m_min` on one linear contact of stiffness `k_n` is an oscillator of
//! angular frequency `w = sqrt(k_n / m_min)`; the undamped central difference is stable for
//! `dT < 2 / w = 2 sqrt(m_min / k_n)`. A dashpot of damping ratio
//! `zeta = beta k_n / (2 sqrt(k_n m_min))` lowers the limit to `2/w (sqrt(1 + zeta^2) - zeta)`.
//! A particle pressed by contacts on several sides sees a stiffer effective spring, hence the
//! safety factor 0.5:
//!
//! `suggested_dt = 0.5 * 2 sqrt(m_min / k_n) * (sqrt(1 + zeta^2) - zeta)`,
//!
//! evaluated as `... / (sqrt(1 + zeta^2) + zeta)`, the same number without cancellation.

/// The rule-of-thumb stable time step for the lightest mass `m_min` (kg), normal stiffness `kn`
/// (N/m) and contact damping `beta` (s). See the module documentation.
pub(super) fn suggested_dt(m_min: f64, kn: f64, beta: f64) -> f64 {
    let zeta = beta * kn / (2.0 * (kn * m_min).sqrt());
    let undamped = 2.0 * (m_min / kn).sqrt();
    0.5 * undamped / (1.0f64.hypot(zeta) + zeta)
}
