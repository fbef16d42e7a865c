//! The direct solve of a small system (fewer than [`super::DIRECT_BELOW`] disks): the stage
//! matrix `A = M s + a h C` formed densely from the links and factored once per round by
//! Cholesky (nalgebra), so every stage is solved to round-off. A scene of a few disks (a disk
//! on a wall, a collision, a short column) then pays neither the iterations nor the
//! tolerance of the conjugate gradients, and its steps are the method's to the last digits.

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use super::contact::WALL;
use super::operator::Link;

/// The dense factor and its right-hand side, reused between solves (no allocation once sized).
#[derive(Clone, Debug)]
pub(super) struct Dense {
    /// `A`, then its Cholesky factor.
    factor: Option<Cholesky<f64, Dyn>>,
    matrix: DMatrix<f64>,
    rhs: DVector<f64>,
}

impl Default for Dense {
    fn default() -> Self {
        Dense {
            factor: None,
            matrix: DMatrix::zeros(0, 0),
            rhs: DVector::zeros(0),
        }
    }
}

impl Dense {
    /// Bytes its storage holds.
    pub fn heap_bytes(&self) -> crate::memory::Bytes {
        let n = self.matrix.len() + self.rhs.len();
        let size = n * std::mem::size_of::<f64>();
        crate::memory::Bytes {
            used: size,
            reserved: size,
        }
    }

    /// Forms `A = M s + C_links` (`mass` holding `(m, m, I)` per disk, the links scaled
    /// already) and factors it. The dashpot rows of a contact are `B_n = (-n, 0 | n, 0)` and
    /// `B_t = (-t, r_i | t, r_j)` over `(v, omega)` of i and j ([`super::operator`]), and it
    /// adds `c_n B_n^T B_n + c_t B_t^T B_t`.
    pub fn factor(&mut self, links: &[Link], mass: &[[f64; 3]], scale: f64) {
        let size = 3 * mass.len();
        let mut a = match self.factor.take() {
            Some(f) => f.unpack(),
            None => std::mem::replace(&mut self.matrix, DMatrix::zeros(0, 0)),
        };
        if a.nrows() != size {
            a = DMatrix::zeros(size, size);
        } else {
            a.fill(0.0);
        }
        for (k, m) in mass.iter().enumerate() {
            for c in 0..3 {
                a[(3 * k + c, 3 * k + c)] = scale * m[c];
            }
        }
        for l in links {
            let t = crate::math::tangent_of(l.n);
            let (i, j) = (3 * l.i as usize, l.j);
            let mut rows = [[0.0; 6]; 2];
            rows[0][..3].copy_from_slice(&[-l.n.x, -l.n.y, 0.0]);
            rows[1][..3].copy_from_slice(&[-t.x, -t.y, l.ri]);
            let mut at = [i, i + 1, i + 2, usize::MAX, usize::MAX, usize::MAX];
            if j != WALL {
                let j = 3 * j as usize;
                rows[0][3..].copy_from_slice(&[l.n.x, l.n.y, 0.0]);
                rows[1][3..].copy_from_slice(&[t.x, t.y, l.rj]);
                at[3..].copy_from_slice(&[j, j + 1, j + 2]);
            }
            for (coefficient, row) in [(l.cn, &rows[0]), (l.ct, &rows[1])] {
                for (p, &ap) in at.iter().enumerate().filter(|(_, &a)| a != usize::MAX) {
                    for (q, &aq) in at.iter().enumerate().filter(|(_, &a)| a != usize::MAX) {
                        a[(ap, aq)] += coefficient * row[p] * row[q];
                    }
                }
            }
        }
        self.factor = Cholesky::new(a);
        assert!(
            self.factor.is_some(),
            "M s + a h C is symmetric positive definite (M > 0, C >= 0)"
        );
        self.rhs = DVector::zeros(size);
    }

    /// Solves `A y = b` with the last factor.
    pub fn solve(&mut self, b: &[[f64; 3]], y: &mut Vec<[f64; 3]>) {
        for (rhs, b) in self.rhs.as_mut_slice().chunks_exact_mut(3).zip(b) {
            rhs.copy_from_slice(b);
        }
        self.factor
            .as_ref()
            .expect("factored before solving")
            .solve_mut(&mut self.rhs);
        y.clear();
        y.extend(
            self.rhs
                .as_slice()
                .chunks_exact(3)
                .map(|r| [r[0], r[1], r[2]]),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::super::operator::Operator;
    use super::*;
    use crate::math::Vec2;

    /// The dense matrix is the operator's: `A y` by the matrix-free operator returns the
    /// right-hand side the dense solve was given, to round-off, on a chain of three disks
    /// with a wall contact.
    #[test]
    fn the_dense_solve_inverts_the_matrix_free_operator() {
        let mass = vec![
            [1e-3, 1e-3, 4e-8],
            [2e-3, 2e-3, 9e-8],
            [1.5e-3, 1.5e-3, 6e-8],
        ];
        let links: Vec<Link> = [(0u32, 1u32, 0.3), (1, 2, 1.9), (2, WALL, -1.4)]
            .into_iter()
            .map(|(i, j, a)| Link {
                i,
                j,
                n: Vec2::new(f64::cos(a), f64::sin(a)),
                ri: 0.005 + 0.001 * f64::from(i),
                rj: if j == WALL { 0.0 } else { 0.006 },
                cn: 0.02,
                ct: 0.003,
            })
            .collect();
        let scale = 1.0003;
        let mut dense = Dense::default();
        dense.factor(&links, &mass, scale);
        let b = vec![[1e-4, -2e-4, 3e-9], [0.0, 5e-5, -1e-9], [-3e-5, 1e-5, 2e-9]];
        let mut y = Vec::new();
        dense.solve(&b, &mut y);
        let op = Operator {
            links: &links,
            mass: &mass,
            scale,
        };
        let mut ay = vec![[0.0; 3]; 3];
        op.apply(&y, &mut ay);
        for (a, b) in ay.iter().zip(&b) {
            for c in 0..3 {
                assert!((a[c] - b[c]).abs() <= 1e-12 * 2e-4, "{a:?} vs {b:?}");
            }
        }
    }
}
