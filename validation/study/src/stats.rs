//! Statistics of lists of numbers the study's pages quote: least-squares lines, the range,
//! mean and sample standard deviation, and Spearman's rank correlation.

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

/// Ranks of `v` from 1, ties given the mean of the ranks they share.
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut rank = vec![0.0; v.len()];
    let mut k = 0;
    while k < order.len() {
        let tied = order[k..]
            .iter()
            .take_while(|&&i| v[i] == v[order[k]])
            .count();
        let shared = k as f64 + (tied as f64 + 1.0) / 2.0;
        for &i in &order[k..k + tied] {
            rank[i] = shared;
        }
        k += tied;
    }
    rank
}

/// Spearman's rank correlation of the pairs: Pearson's correlation of their ranks (ties
/// averaged), in [-1, 1]; `None` for fewer than two pairs or a constant coordinate.
pub fn rank_correlation(points: &[(f64, f64)]) -> Option<f64> {
    let x = ranks(&points.iter().map(|p| p.0).collect::<Vec<_>>());
    let y = ranks(&points.iter().map(|p| p.1).collect::<Vec<_>>());
    let (mx, _) = mean_sd(&x);
    let (my, _) = mean_sd(&y);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    (points.len() > 1 && sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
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

    /// Spearman's rho by its textbook formula `1 - 6 sum d^2 / (n (n^2 - 1))` (distinct
    /// ranks): x ranks 1..5, y ranks 2 1 4 3 5, sum d^2 = 4, rho = 1 - 24/120 = 0.8; any
    /// monotone map of a coordinate leaves it unchanged, and a reversed order gives -1.
    #[test]
    fn rank_correlation_is_spearmans_rho() {
        let pts = [
            (1.0, 20.0),
            (2.0, 10.0),
            (3.0, 40.0),
            (4.0, 30.0),
            (5.0, 50.0),
        ];
        assert!((rank_correlation(&pts).unwrap() - 0.8).abs() < 1e-12);
        let mapped: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x.exp(), y.ln())).collect();
        assert!((rank_correlation(&mapped).unwrap() - 0.8).abs() < 1e-12);
        let reversed: Vec<(f64, f64)> = pts.iter().map(|&(x, _)| (x, -x)).collect();
        assert!((rank_correlation(&reversed).unwrap() + 1.0).abs() < 1e-12);
        // Ties share their mean rank: y ranks 1.5 1.5 3 against x ranks 1 2 3.
        let tied = [(1.0, 5.0), (2.0, 5.0), (3.0, 9.0)];
        assert!((rank_correlation(&tied).unwrap() - 0.75f64.sqrt()).abs() < 1e-12);
        assert_eq!(rank_correlation(&[(1.0, 1.0), (2.0, 1.0)]), None);
    }
}
