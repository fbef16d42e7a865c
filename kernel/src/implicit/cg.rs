//! Conjugate gradients with a Jacobi preconditioner for one stage's system `A y = b`
//! ([`super::operator::Operator`]), deterministic (fixed order, no threads).
//!
//! The stopping rule measures the residual `r = b - A y` in the norm `|r|_{M^-1} =
//! sqrt(sum_k r_k^2 / m_k)` (the rotation with the moments of inertia): with `A >= M`, the
//! error `e = A^-1 r` of the velocities then obeys `|e|_M <= |e|_A = |r|_{A^-1} <= |r|_{M^-1}`,
//! so a tolerance on it is a bound on the error of the solution in the kinetic-energy norm
//! `|e|_M = sqrt(sum m e^2)`, the norm the step's own error is estimated in
//! ([`super::warm`]).

use super::operator::Operator;

/// The vectors of one solve, reused between solves.
#[derive(Clone, Debug, Default)]
pub(super) struct Workspace {
    /// Reciprocal of A's diagonal (the Jacobi preconditioner).
    pub diag: Vec<[f64; 3]>,
    /// The residual `b - A y`; on return from [`solve`] that of the solution (as updated by
    /// the iteration).
    pub r: Vec<[f64; 3]>,
    p: Vec<[f64; 3]>,
    ap: Vec<[f64; 3]>,
}

impl Workspace {
    /// Bytes its vectors hold.
    pub fn heap_bytes(&self) -> crate::memory::Bytes {
        use crate::memory::of;
        [&self.diag, &self.r, &self.p, &self.ap]
            .into_iter()
            .map(of)
            .sum()
    }
}

/// `sum_k sum_c a_kc^2 w_kc` over two vector fields of `(v_x, v_y, omega)` triples.
pub(super) fn weighted_square(a: &[[f64; 3]], w: &[[f64; 3]]) -> f64 {
    a.as_flattened()
        .iter()
        .zip(w.as_flattened())
        .map(|(a, w)| a * a * w)
        .sum()
}

/// Solves `A y = b` from the guess in `y` until `|r|_{M^-1}^2 <= tolerance_squared`
/// (`inverse_mass` holding `(1/m, 1/m, 1/I)` per disk) or after `10 (3 n + 1)` iterations,
/// the safety net of a tolerance round-off cannot reach; returns the iterations. The
/// preconditioner `ws.diag` must be A's inverse diagonal. The vector passes run over the
/// components as flat slices (zipped, so without bounds checks), which the compiler
/// vectorises where no sum is carried.
pub(super) fn solve(
    op: &Operator,
    b: &[[f64; 3]],
    y: &mut [[f64; 3]],
    inverse_mass: &[[f64; 3]],
    tolerance_squared: f64,
    ws: &mut Workspace,
) -> usize {
    let n = b.len();
    for v in [&mut ws.ap, &mut ws.r, &mut ws.p] {
        v.resize(n, [0.0; 3]);
    }
    op.apply(y, &mut ws.ap);
    let (d, w) = (ws.diag.as_flattened(), inverse_mass.as_flattened());
    let (mut rz, mut rm) = (0.0, 0.0);
    for ((((r, p), b), a), (d, w)) in
        ws.r.as_flattened_mut()
            .iter_mut()
            .zip(ws.p.as_flattened_mut())
            .zip(b.as_flattened())
            .zip(ws.ap.as_flattened())
            .zip(d.iter().zip(w))
    {
        *r = b - a;
        *p = *r * d;
        rz += *r * *p;
        rm += *r * *r * w;
    }
    let mut iterations = 0;
    while rm > tolerance_squared && iterations < 10 * (3 * n + 1) {
        let step = rz / op.apply(&ws.p, &mut ws.ap);
        // One pass: y += step p, r -= step A p, and the new r.z and r.M^-1 r (z = D^-1 r is
        // formed on the fly and folded into p below).
        let (mut rz_next, mut rm_next) = (0.0, 0.0);
        for ((((y, r), p), ap), (d, w)) in y
            .as_flattened_mut()
            .iter_mut()
            .zip(ws.r.as_flattened_mut())
            .zip(ws.p.as_flattened())
            .zip(ws.ap.as_flattened())
            .zip(d.iter().zip(w))
        {
            *y += step * p;
            *r -= step * ap;
            rz_next += *r * *r * d;
            rm_next += *r * *r * w;
        }
        let ratio = rz_next / rz;
        (rz, rm) = (rz_next, rm_next);
        for ((p, r), d) in
            ws.p.as_flattened_mut()
                .iter_mut()
                .zip(ws.r.as_flattened())
                .zip(d)
        {
            *p = r * d + ratio * *p;
        }
        iterations += 1;
    }
    iterations
}

#[cfg(test)]
mod tests {
    use super::super::operator::Link;
    use super::*;
    use crate::math::Vec2;

    /// `a - b`, component by component.
    fn difference(a: &[[f64; 3]], b: &[[f64; 3]]) -> Vec<[f64; 3]> {
        a.iter()
            .zip(b)
            .map(|(a, b)| [0, 1, 2].map(|c| a[c] - b[c]))
            .collect()
    }

    /// A chain of four disks, each pair linked, the last on a wall: the solve stops at the
    /// tolerance asked for, its residual is the true one, and the error of the solution obeys
    /// the module's bound `|e|_M <= |r|_{M^-1}` against a solve to round-off.
    #[test]
    fn the_error_is_bounded_by_the_residual_in_the_inverse_mass_norm() {
        let mass = [1e-3, 2e-3, 1.5e-3, 3e-3];
        let inertia = mass.map(|m| 0.4 * m * 1e-4);
        let mut links = Vec::new();
        for i in 0..3u32 {
            let n = Vec2::new((0.3 * f64::from(i)).cos(), (0.3 * f64::from(i)).sin());
            links.push(Link {
                i,
                j: i + 1,
                n,
                ri: 0.01,
                rj: 0.01,
                cn: 0.05,
                ct: 0.005,
            });
        }
        let floor = Vec2::new(0.0, 1.0);
        links.push(Link {
            i: 3,
            j: super::super::WALL,
            n: -floor,
            ri: 0.01,
            rj: 0.0,
            cn: 0.05,
            ct: 0.005,
        });
        let masses: Vec<[f64; 3]> = (0..4).map(|k| [mass[k], mass[k], inertia[k]]).collect();
        let op = Operator {
            links: &links,
            mass: &masses,
            scale: 1.0,
        };
        let inverse_mass: Vec<[f64; 3]> = masses.iter().map(|m| m.map(|m| 1.0 / m)).collect();
        let b: Vec<[f64; 3]> = (0..4)
            .map(|k| [1e-4 * k as f64, -2e-4, 1e-8 * (k as f64 - 1.5)])
            .collect();
        let mut ws = Workspace::default();
        op.inverse_diagonal(&mut ws.diag);
        let scale = weighted_square(&b, &inverse_mass);
        let mut exact = vec![[0.0; 3]; 4];
        solve(&op, &b, &mut exact, &inverse_mass, 1e-28 * scale, &mut ws);
        let tolerance = 1e-4 * scale.sqrt();
        let mut y = vec![[0.0; 3]; 4];
        let iterations = solve(&op, &b, &mut y, &inverse_mass, tolerance.powi(2), &mut ws);
        // At most one per unknown (12), CG's finite termination, and some.
        assert!(iterations > 0 && iterations <= 12, "{iterations}");
        let mut ay = vec![[0.0; 3]; 4];
        op.apply(&y, &mut ay);
        let true_residual = difference(&b, &ay);
        let residual = weighted_square(&true_residual, &inverse_mass).sqrt();
        assert!(
            residual <= tolerance * (1.0 + 1e-9),
            "{residual} > {tolerance}"
        );
        let error = difference(&y, &exact);
        let error = weighted_square(&error, &masses).sqrt();
        assert!(error > 0.0 && error <= residual, "{error} vs {residual}");
    }
}
