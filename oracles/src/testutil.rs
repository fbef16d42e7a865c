//! Test-only helpers: 8th-order central differences with a derived error
//! bound, a bisection root finder, and the damping-ratio strategy.

use proptest::prelude::*;

/// 8th-order central weights for `f'` at offsets `1..=4` (antisymmetric).
const D1: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
/// 8th-order central weights for `f''` at offsets `1..=4` (symmetric).
const D2: [f64; 4] = [8.0 / 5.0, -1.0 / 5.0, 8.0 / 315.0, -1.0 / 560.0];
/// Centre weight for `f''`.
const D2_CENTRE: f64 = -205.0 / 72.0;

/// Finite-difference derivatives and their error bounds.
pub struct Derivatives {
    pub d1: f64,
    pub d2: f64,
    pub tol1: f64,
    pub tol2: f64,
}

/// 9-point central differences of `f` at `t` with step `h`.
///
/// Error bound: truncation of the order-2N central formulas (N = 4) is
/// `(N!)^2/(2N+1)! h^8 |f^(9)| = h^8 |f^(9)|/630` for `f'` and
/// `2 (N!)^2/(2N+2)! h^8 |f^(10)| = h^8 |f^(10)|/3150` for `f''`, with
/// `|f^(k)| <= lambda^k m` on the stencil; evaluation noise `noise` in each
/// sample is amplified by the weight sums `2.0834/h` and `6.5016/h^2`.
pub fn central(
    f: impl Fn(f64) -> f64,
    t: f64,
    h: f64,
    lambda: f64,
    m: f64,
    noise: f64,
) -> Derivatives {
    let mut d1 = 0.0;
    let mut d2 = D2_CENTRE * f(t);
    for (j, (w1, w2)) in D1.iter().zip(D2.iter()).enumerate() {
        let s = h * (j + 1) as f64;
        let (fp, fm) = (f(t + s), f(t - s));
        d1 += w1 * (fp - fm);
        d2 += w2 * (fp + fm);
    }
    let lh8 = (lambda * h).powi(8);
    Derivatives {
        d1: d1 / h,
        d2: d2 / (h * h),
        tol1: lh8 * lambda * m / 630.0 + 2.0834 * noise / h,
        tol2: lh8 * lambda * lambda * m / 3150.0 + 6.5016 * noise / (h * h),
    }
}

/// Root of `f` in `[lo, hi]` with `f(lo) > 0 >= f(hi)`, by bisection until
/// the bracket stops shrinking (width a few ulps of the root).
pub fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    assert!(f(lo) > 0.0 && f(hi) <= 0.0, "not a bracket");
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return mid;
        }
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

/// Damping ratios in `[0, 5]`, with extra weight on `0`, exactly `1`, and
/// values within `1e-8` of `1`.
pub fn zeta_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => 0.0f64..5.0,
        2 => (-1e-8f64..1e-8).prop_map(|d| 1.0 + d),
        1 => Just(1.0),
        1 => Just(0.0),
    ]
}

#[test]
fn central_differences_meet_their_bound_on_sine() {
    // f = sin(lambda t): |f^(k)| <= lambda^k, m = 1, noise one ulp-ish.
    let lambda = 3.0;
    let h = 0.1 / lambda;
    let noise = 2.0 * f64::EPSILON;
    let d = central(|s| (lambda * s).sin(), 0.7, h, lambda, 1.0, noise);
    assert!((d.d1 - lambda * (lambda * 0.7).cos()).abs() <= d.tol1);
    assert!((d.d2 + lambda * lambda * (lambda * 0.7).sin()).abs() <= d.tol2);
}
