//! 2x2 matrices: product, action on a vector, binary exponentiation.

/// A 2x2 matrix, row-major: `m[row][col]`.
pub type Mat2 = [[f64; 2]; 2];

/// The identity matrix.
pub const IDENTITY: Mat2 = [[1.0, 0.0], [0.0, 1.0]];

/// Matrix product `a b`.
pub fn mul(a: &Mat2, b: &Mat2) -> Mat2 {
    let e = |i: usize, j: usize| a[i][0] * b[0][j] + a[i][1] * b[1][j];
    [[e(0, 0), e(0, 1)], [e(1, 0), e(1, 1)]]
}

/// Matrix–vector product `a v`.
pub fn apply(a: &Mat2, v: [f64; 2]) -> [f64; 2] {
    [
        a[0][0] * v[0] + a[0][1] * v[1],
        a[1][0] * v[0] + a[1][1] * v[1],
    ]
}

/// `a^p` by binary exponentiation (repeated squaring): at most
/// `2 floor(log2 p) + 1` products.
pub fn power(a: &Mat2, mut p: u64) -> Mat2 {
    let (mut result, mut base) = (IDENTITY, *a);
    while p > 0 {
        if p & 1 == 1 {
            result = mul(&result, &base);
        }
        p >>= 1;
        if p > 0 {
            base = mul(&base, &base);
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_matches_repeated_multiplication_on_integers() {
        // Integer entries: every product is exact, so the two must agree exactly.
        let a: Mat2 = [[1.0, 1.0], [1.0, 0.0]];
        let mut slow = IDENTITY;
        for p in 0..40u64 {
            assert_eq!(power(&a, p), slow, "p = {p}");
            slow = mul(&slow, &a);
        }
        assert_eq!(apply(&a, [2.0, 3.0]), [5.0, 2.0]);
    }
}
