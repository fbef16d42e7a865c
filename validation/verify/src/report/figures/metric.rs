//! The two error measures of the figures.
//!
//! The thesis's percent error `(exact - simulation) / exact x 100` (5.1.1) divides by the exact
//! value itself. The wall overlap starts at zero and an under-damped one swings back near zero
//! every period; disk 1's velocity goes to zero after an undamped collision. There the measure is
//! 0/0 or blows up, whatever the accuracy. The well-posed alternative divides by a fixed scale of
//! the problem: the static deflection `m g / k` for the wall, `v0` for the collision.

/// The thesis's percent error, `(exact - sim) / exact x 100`; infinite or NaN where `exact = 0`.
pub fn thesis_percent(exact: f64, sim: f64) -> f64 {
    (exact - sim) / exact * 100.0
}

/// The well-posed percent error `|sim - exact| / scale x 100`.
pub fn scaled_percent(exact: f64, sim: f64, scale: f64) -> f64 {
    (sim - exact).abs() / scale * 100.0
}

/// Largest absolute value of the finite entries (0 if none), and whether any was not finite.
pub fn finite_max(values: impl IntoIterator<Item = f64>) -> (f64, bool) {
    values.into_iter().fold((0.0, false), |(m, bad), v| {
        if v.is_finite() {
            (m.max(v.abs()), bad)
        } else {
            (m, true)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_measure_is_ill_posed_at_zero() {
        assert_eq!(thesis_percent(2.0, 1.0), 50.0);
        assert!(!thesis_percent(0.0, 1e-9).is_finite());
        assert_eq!(scaled_percent(0.0, 1e-3, 0.1), 1.0);
        assert_eq!(finite_max([1.0, f64::INFINITY, -3.0]), (3.0, true));
    }
}
