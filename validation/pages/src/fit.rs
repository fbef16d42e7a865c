//! Observed order of accuracy: the least-squares slope of log(error) against log(dt).

/// A straight-line fit `log(error) = order log(dt) + c` over a stated range of dt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrderFit {
    /// The fitted slope: the observed order of accuracy.
    pub order: f64,
    /// Smallest dt in the fit, s.
    pub dt_min: f64,
    /// Largest dt in the fit, s.
    pub dt_max: f64,
    /// Number of points in the fit.
    pub points: usize,
}

/// Least-squares slope of `ln(err)` against `ln(dt)` over the points with a positive, finite
/// error. Returns `None` with fewer than two such points or a single distinct dt.
pub fn observed_order(dt: &[f64], err: &[f64]) -> Option<OrderFit> {
    let pts: Vec<(f64, f64)> = dt
        .iter()
        .zip(err)
        .filter(|(h, e)| **h > 0.0 && **e > 0.0 && e.is_finite())
        .map(|(h, e)| (h.ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx == 0.0 {
        return None;
    }
    let used = dt
        .iter()
        .zip(err)
        .filter(|(h, e)| **h > 0.0 && **e > 0.0 && e.is_finite());
    let (lo, hi) = used.fold((f64::INFINITY, 0.0f64), |(lo, hi), (h, _)| {
        (lo.min(*h), hi.max(*h))
    });
    Some(OrderFit {
        order: sxy / sxx,
        dt_min: lo,
        dt_max: hi,
        points: pts.len(),
    })
}

/// `max_n |a_n - b_n|`.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// `max_n |a_n|`.
pub fn max_abs(a: &[f64]) -> f64 {
    a.iter().map(|x| x.abs()).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_the_exponent_of_a_power_law() {
        let dt = [1e-3, 5e-4, 2.5e-4, 1.25e-4];
        let err: Vec<f64> = dt.iter().map(|h: &f64| 3.0 * h.powf(1.7)).collect();
        let fit = observed_order(&dt, &err).unwrap();
        assert!((fit.order - 1.7).abs() < 1e-12, "{fit:?}");
        assert_eq!((fit.dt_min, fit.dt_max, fit.points), (1.25e-4, 1e-3, 4));
    }

    #[test]
    fn ignores_zero_errors_and_needs_two_points() {
        assert!(observed_order(&[1e-3, 1e-4], &[0.0, 1e-5]).is_none());
        assert!(observed_order(&[1e-3, 1e-3], &[1e-2, 1e-3]).is_none());
    }
}
