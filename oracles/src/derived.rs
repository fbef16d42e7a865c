//! Derived scalar quantities of the linear spring–dashpot contact.
//!
//! Every function here is one line of algebra; the equations are stated in
//! the item docs. Symbols: stiffness `k` (N/m), mass `m` (kg; for a two-body
//! contact pass the reduced mass `mu`), dashpot constant `c = beta k` (N s/m).

/// Natural (undamped) circular frequency `omega = sqrt(k / m)` (rad/s).
///
/// Source: thesis section 5.1.1, `omega = sqrt(K_n / m)`; for two disks
/// section 5.1.2 prints `omega = sqrt(2 K_n / m)`, which is this function
/// with the reduced mass `mu = m / 2` of two equal disks.
pub fn natural_frequency(k: f64, m: f64) -> f64 {
    (k / m).sqrt()
}

/// Reduced mass `mu = m1 m2 / (m1 + m2)` of a two-body contact (kg).
///
/// Derived here: subtracting the two equations of motion
/// `m1 x1'' = -F`, `m2 x2'' = +F` gives `mu (x1 - x2)'' = -F`.
pub fn reduced_mass(m1: f64, m2: f64) -> f64 {
    m1 * m2 / (m1 + m2)
}

/// Critical dashpot constant `c_c = 2 sqrt(k m)` (N s/m).
///
/// Source: thesis section 5.1.1.
pub fn critical_damping(k: f64, m: f64) -> f64 {
    2.0 * (k * m).sqrt()
}

/// Damping ratio `zeta = c / c_c = c / (2 sqrt(k m))` (dimensionless).
///
/// Source: thesis section 5.1.1, `zeta = beta K_n / c_c` with `c = beta K_n`.
pub fn damping_ratio(c: f64, k: f64, m: f64) -> f64 {
    c / critical_damping(k, m)
}

/// Critical contact-damping constant `beta_c = c_c / k = 2 sqrt(m / k)` (s).
///
/// Derived here from `beta_c k = c_c`. For a particle on a wall pass its
/// mass; for a two-disk contact pass the reduced mass, giving `2 sqrt(mu/k)`.
pub fn critical_beta(k: f64, m: f64) -> f64 {
    2.0 * (m / k).sqrt()
}

/// Signed squared damped frequency `q = omega_d^2 = omega^2 (1 - zeta^2)`.
///
/// Positive when under-damped, zero when critically damped, negative when
/// over-damped. Written as `omega^2 (1 - zeta)(1 + zeta)` so that `1 - zeta`
/// is exact (Sterbenz) for `zeta` in `[1/2, 2]` and `q` keeps full relative
/// accuracy near `zeta = 1`. Derived here from the characteristic roots
/// `-zeta omega ± sqrt(-q)` of `x'' + 2 zeta omega x' + omega^2 x = 0`.
pub fn damped_frequency_squared(omega: f64, zeta: f64) -> f64 {
    omega * omega * (1.0 - zeta) * (1.0 + zeta)
}

/// Damped circular frequency `omega_d = omega sqrt(1 - zeta^2)`, `None`
/// unless under-damped (`zeta < 1`). Source: thesis section 5.1.1.
pub fn damped_frequency(omega: f64, zeta: f64) -> Option<f64> {
    let q = damped_frequency_squared(omega, zeta);
    (q > 0.0).then(|| q.sqrt())
}

/// Stability limit of the undamped central-difference (leapfrog) scheme:
/// `dt < 2 / omega`.
///
/// Derived here: with no damping the one-step matrix has determinant 1 and
/// trace `2 - (omega dt)^2`; its eigenvalues stay on the unit circle iff
/// `|2 - (omega dt)^2| < 2`. Thesis section 3.3 quotes it as `2 sqrt(m/k)`.
/// See [`crate::discrete::LinearRecurrence::max_stable_dt`] for the limit
/// with a lagged dashpot and global damping.
pub fn central_difference_dt_limit(omega: f64) -> f64 {
    2.0 / omega
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn two_equal_disks_match_thesis_frequency_and_damping_ratio() {
        // Thesis 5.1.2: omega = sqrt(2 k / m), zeta = beta k / sqrt(2 k m).
        let (m, k, beta) = (0.3, 200.0, 0.01);
        let mu = reduced_mass(m, m);
        assert_relative_eq!(
            natural_frequency(k, mu),
            (2.0 * k / m).sqrt(),
            max_relative = 4e-16
        );
        assert_relative_eq!(
            damping_ratio(beta * k, k, mu),
            beta * k / (2.0 * k * m).sqrt(),
            max_relative = 4e-16
        );
        // beta_c makes zeta exactly 1.
        assert_relative_eq!(
            damping_ratio(critical_beta(k, mu) * k, k, mu),
            1.0,
            max_relative = 4e-16
        );
    }

    #[test]
    fn damped_frequency_exists_only_below_critical() {
        assert_eq!(damped_frequency(3.0, 1.0), None);
        assert_eq!(damped_frequency(3.0, 1.5), None);
        assert_relative_eq!(
            damped_frequency(3.0, 0.6).unwrap(),
            2.4,
            max_relative = 4e-16
        );
        // Relative accuracy of q near zeta = 1: 1 - zeta is exact there, so
        // with zeta = 1 - 2^-40 the only rounding is in the two products.
        let d = (-40.0f64).exp2();
        let q = damped_frequency_squared(1.0, 1.0 - d);
        assert_relative_eq!(q, d * (2.0 - d), max_relative = 4e-16);
    }
}
