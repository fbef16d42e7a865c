//! Derived quantities of a set of finished runs: percent changes against the unreinforced run,
//! the drag-increase effects, and least-squares fits of Delta-S against the slope.

use super::pattern::Pattern;
use super::spec::RunResult;

/// The unreinforced run matching `r` (same set, packing, H, step and perturbation).
pub fn baseline<'a>(all: &'a [RunResult], r: &RunResult) -> Option<&'a RunResult> {
    all.iter().find(|b| {
        b.spec.pattern == Pattern::None
            && b.spec.set == r.spec.set
            && b.spec.packing == r.spec.packing
            && b.spec.h == r.spec.h
            && b.spec.dt == r.spec.dt
            && b.spec.perturbation == r.spec.perturbation
    })
}

/// `100 (a - b) / b`.
pub fn percent(a: f64, b: f64) -> f64 {
    100.0 * (a - b) / b
}

/// Percent change of the time-averaged Delta-S of `r` against its unreinforced run.
pub fn change_vs_unreinforced(all: &[RunResult], r: &RunResult) -> Option<f64> {
    baseline(all, r).map(|b| percent(r.ds_time_avg, b.ds_time_avg))
}

/// The run of the same set, packing and pattern at drag `h`.
pub fn at_drag<'a>(all: &'a [RunResult], r: &RunResult, h: f64) -> Option<&'a RunResult> {
    all.iter().find(|b| {
        b.spec.set == r.spec.set
            && b.spec.packing == r.spec.packing
            && b.spec.pattern == r.spec.pattern
            && b.spec.h == h
            && b.spec.dt == r.spec.dt
            && b.spec.perturbation == r.spec.perturbation
    })
}

/// Least-squares line `y = a x + b` (`None` for fewer than two distinct x).
pub fn fit(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| (sxy / sxx, my - sxy / sxx * mx))
}

/// Least-squares line through the origin `y = a x`.
pub fn fit_origin(points: &[(f64, f64)]) -> Option<f64> {
    let sxx: f64 = points.iter().map(|p| p.0 * p.0).sum();
    let sxy: f64 = points.iter().map(|p| p.0 * p.1).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Smallest and largest of a list (`None` if empty).
pub fn range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values.into_iter().fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Mean and sample standard deviation.
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let s = if v.len() > 1 {
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (m, s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_and_ranges() {
        let (a, b) = fit(&[(1.0, 3.0), (2.0, 5.0), (3.0, 7.0)]).unwrap();
        assert!((a - 2.0).abs() < 1e-12 && (b - 1.0).abs() < 1e-12);
        assert!((fit_origin(&[(1.0, 2.0), (2.0, 4.0)]).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(range([3.0, -1.0, 2.0]), Some((-1.0, 3.0)));
        let (m, s) = mean_sd(&[1.0, 3.0]);
        assert!((m - 2.0).abs() < 1e-15 && (s - 2f64.sqrt()).abs() < 1e-15);
    }
}
