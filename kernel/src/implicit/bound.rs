//! A bound on the damping's stiffness over a step, `z = h lambda_max(M^-1 K)`, from the
//! contacts alone: what decides whether the step needs a solve ([`super::RESOLVED`]).
//!
//! With `S = M^-1/2 C M^-1/2 = sum_c w_c (c_n b_n b_n^T + c_t b_t b_t^T)`, `b = M^-1/2 B^T` the
//! contact's relative-velocity rows scaled by the masses, every unit vector `x` gives
//! `x^T S x <= sum_c lambda_c |x_c|^2` (Cauchy–Schwarz on each contact's two disks), with
//! `lambda_c = w_c (c_n |b_n|^2 + c_t |b_t|^2)`, `|b_n|^2 = 1/m_i + 1/m_j` and
//! `|b_t|^2 = 1/m_i + 1/m_j + r_i^2/I_i + r_j^2/I_j` (the j terms absent for a wall). Summed by
//! disk, `lambda_max(M^-1 C) <= max_k sum_{c at k} lambda_c`; the global damping adds alpha.

use super::contact::{DampedContact, WALL};

/// The bound `h (max_k sum_{c at k} lambda_c + alpha)` (module doc) over `contacts` with both
/// dashpots active, `inverse_mass` holding `(1/m, 1/m, 1/I)` per disk and `scratch` the
/// per-disk sums.
pub(super) fn damping_bound(
    contacts: &[DampedContact],
    inverse_mass: &[[f64; 3]],
    (cn, ct): (f64, f64),
    (h, alpha): (f64, f64),
    scratch: &mut Vec<f64>,
) -> f64 {
    scratch.clear();
    scratch.resize(inverse_mass.len(), 0.0);
    for c in contacts {
        let i = c.i as usize;
        let w = &inverse_mass[i];
        let (mut translation, mut rotation) = (w[0], c.ri * c.ri * w[2]);
        if c.j != WALL {
            let w = &inverse_mass[c.j as usize];
            translation += w[0];
            rotation += c.rj * c.rj * w[2];
        }
        let lambda = c.weight * (cn * translation + ct * (translation + rotation));
        scratch[i] += lambda;
        if c.j != WALL {
            scratch[c.j as usize] += lambda;
        }
    }
    h * (scratch.iter().copied().fold(0.0, f64::max) + alpha)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactForces;
    use crate::math::{tangent_of, Vec2};
    use nalgebra::{DMatrix, SymmetricEigen};

    fn contact(i: u32, j: u32, angle: f64, r: (f64, f64), weight: f64) -> DampedContact {
        let n = Vec2::new(angle.cos(), angle.sin());
        DampedContact {
            i,
            j,
            n,
            t: tangent_of(n),
            overlap: 1e-4,
            ri: r.0,
            rj: r.1,
            f_n: -0.01,
            f_t: 0.0,
            slot: 0,
            weight,
            forces: ContactForces::default(),
        }
    }

    /// Against the largest eigenvalue of `h M^-1 K` formed densely: a ring of five disks of
    /// mixed sizes, two of them on a wall, one contact with an onset weight. The bound holds
    /// and is within a factor 4 of the truth (it is not vacuous).
    #[test]
    fn the_bound_holds_and_is_tight_within_a_factor_four() {
        let radii = [0.005, 0.007, 0.01, 0.006, 0.008];
        let mass: Vec<f64> = radii
            .iter()
            .map(|r| 2560.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
            .collect();
        let inertia: Vec<f64> = mass
            .iter()
            .zip(radii)
            .map(|(m, r)| 0.4 * m * r * r)
            .collect();
        let mut contacts: Vec<DampedContact> = (0..5u32)
            .map(|k| {
                let l = (k + 1) % 5;
                let w = if k == 2 { 1.4 } else { 1.0 };
                contact(
                    k.min(l),
                    k.max(l),
                    0.9 * f64::from(k),
                    (radii[k.min(l) as usize], radii[k.max(l) as usize]),
                    w,
                )
            })
            .collect();
        contacts.push(contact(1, WALL, -1.2, (radii[1], 0.0), 1.0));
        contacts.push(contact(3, WALL, -1.9, (radii[3], 0.0), 1.0));
        let (cn, ct, h, alpha) = (30.0, 3.0, 1e-4, 3.0);
        let mut scratch = Vec::new();
        let inverse_mass: Vec<[f64; 3]> = mass
            .iter()
            .zip(&inertia)
            .map(|(m, i)| [1.0 / m, 1.0 / m, 1.0 / i])
            .collect();
        let bound = damping_bound(&contacts, &inverse_mass, (cn, ct), (h, alpha), &mut scratch);
        // The dense S = M^-1/2 (C + alpha M) M^-1/2.
        let mut s = DMatrix::<f64>::zeros(15, 15);
        let scale = |k: usize, d: usize| if d == 2 { inertia[k] } else { mass[k] }.sqrt();
        for c in &contacts {
            let mut rows = [(cn, vec![0.0; 15]), (ct, vec![0.0; 15])];
            let (i, j) = (c.i as usize, c.j);
            rows[0].1[3 * i] = -c.n.x;
            rows[0].1[3 * i + 1] = -c.n.y;
            rows[1].1[3 * i] = -c.t.x;
            rows[1].1[3 * i + 1] = -c.t.y;
            rows[1].1[3 * i + 2] = c.ri;
            if j != WALL {
                let j = j as usize;
                rows[0].1[3 * j] = c.n.x;
                rows[0].1[3 * j + 1] = c.n.y;
                rows[1].1[3 * j] = c.t.x;
                rows[1].1[3 * j + 1] = c.t.y;
                rows[1].1[3 * j + 2] = c.rj;
            }
            for (coefficient, row) in &rows {
                for a in 0..15 {
                    for b in 0..15 {
                        s[(a, b)] += c.weight * coefficient * row[a] * row[b]
                            / (scale(a / 3, a % 3) * scale(b / 3, b % 3));
                    }
                }
            }
        }
        for a in 0..15 {
            s[(a, a)] += alpha;
        }
        let largest = SymmetricEigen::new(s).eigenvalues.max() * h;
        assert!(bound >= largest, "{bound} < {largest}");
        assert!(bound <= 4.0 * largest, "{bound} vs {largest}");
    }
}
