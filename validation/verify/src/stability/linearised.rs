//! The kernel's cycle linearised about a settled packing, densely: `M x'' = -K x - C x'` with
//! the geometric terms that the kernel's contact law adds to [`dem_scene::limits::network`]'s `K`, its
//! exact flow, and the one-step map of each dashpot method (issue 12, item 4(a)).
//!
//! Degrees of freedom as in [`dem_scene::limits::network`]: `(x, y, theta)` per disk in contact.
//!
//! **Material part.** `K_m = sum_c K_n a a^T + K_t b b^T` ([`dem_scene::limits::network`]); the dashpots
//! act on the same gaps, so `C = alpha M + beta K_m`.
//!
//! **Geometric part** (derived here; a contact between disks i and j with distance `L`, stored
//! normal spring `f_n < 0` in compression, normal `n` and tangent `t = (n_y, -n_x)`). A
//! relative displacement `dd = dx_j - dx_i` turns the normal by `dphi = -(t . dd)/L`
//! (`dn = -t dphi`, `dt = n dphi`). A wall's normal does not turn: no geometric part.
//! - With a tangential law and the thesis's history update (3.5, `HistoryUpdate::Project`) the
//!   stored spring vector `F = f_n n + f_t t` is carried unchanged in space, so the forces have
//!   no geometric part; but the torque on i is `-r_i (F . t_new)`, and `F . dt = f_n dphi`:
//!   `dtau_i = -r_i f_n dphi = (r_i f_n / L) t . dd`, the same with `r_j` on j. This term is not
//!   symmetric (the preload's moment follows the normal, the force does not).
//! - Without a tangential law the stored force is the normal part only, re-applied along the
//!   new normal: the force on i `f_n n` changes by `f_n dn = (f_n / L) t (t . dd)`, the force
//!   of a central potential: symmetric, `K_g = -(f_n / L) t t^T` on `dd` (negative in
//!   compression: the preload softens the transverse motion).
//!
//! Their size against the springs is `|f_n| / (K_t L)` and `|f_n| / (K_n L)`: with Table 4-1's
//! soft K_t = 20 N/m and a 0.1 N preload on a 17 mm contact, about 0.3, which is why the
//! material `K` alone misses the low (rotational) modes of a frictional packing by tens of
//! percent while it predicts the top (normal) ones to about 1 %.
//!
//! **Exact flow.** With `s = (x, v)` and `A = [[0, I], [-M^-1 K, -M^-1 C]]`, `s(t) = e^{A t}
//! s(0)`, by scaling and squaring of the Taylor series.
//!
//! **One step of a method** (the kernel's cycle, thesis 3.7, on `(x_n, u_n = V^{n-1/2})`): the
//! springs at `x_n` give `F = -K x_n`, the velocity step is `u_{n+1} = R(X) u_n +
//! Phi(X) h M^-1 F` with `X = h M^-1 C_d` and the method's `R`, `Phi` of
//! [`dem_oracles::amplification`] taken as matrix functions, then `x_{n+1} = x_n + h u_{n+1}`.
//! For the implicit methods `C_d = C`; the thesis scheme's lagged dashpots are explicit and its
//! global damping is centred, `(1 + alpha h/2) u_{n+1} = (1 - alpha h/2) u_n + h M^-1 (F - beta
//! K_m u_n)`.

use super::packing::Packing;
use dem_kernel::math::tangent_of;
use dem_oracles::amplification::{DashpotMethod, SDIRK_GAMMA};
use faer::linalg::solvers::Solve;
use faer::Mat;

/// The dense linear system of a packing.
#[derive(Clone, Debug)]
pub struct Linearised {
    /// `diag(m, m, I)` per degree of freedom.
    pub mass: Vec<f64>,
    /// Material stiffness `K_m`.
    pub material: Mat<f64>,
    /// Geometric stiffness `K_g` (module doc).
    pub geometric: Mat<f64>,
    /// Global damping `alpha`, 1/s.
    pub alpha: f64,
    /// Contact damping `beta`, s.
    pub beta: f64,
    /// `slot[i]`: first degree of freedom of disk i, `usize::MAX` without contact.
    pub slot: Vec<usize>,
}

impl Linearised {
    /// The system of a settled `packing`: its network's material stiffness
    /// ([`dem_scene::limits::network::Network::scaled_stiffness`] unscaled by `M^{1/2}`, so the same degrees of freedom),
    /// the geometric terms of its disk-disk contacts' stored normal springs (the tangential
    /// law's form when the packing's `K_t > 0`), and damping `alpha`, `beta`.
    pub fn of(packing: &Packing, alpha: f64, beta: f64) -> Self {
        let network = packing.network();
        let (slot, dof) = network.slots();
        let p = &packing.setup.particles;
        let mut mass = vec![0.0; dof];
        for (k, &s) in slot.iter().enumerate() {
            if s != usize::MAX {
                mass[s..s + 3].copy_from_slice(&[p.mass[k], p.mass[k], p.inertia[k]]);
            }
        }
        let scaled = network.scaled_stiffness();
        let material = Mat::from_fn(dof, dof, |r, c| scaled[(r, c)] * (mass[r] * mass[c]).sqrt());
        let friction = packing.setup.material.kt > 0.0;
        let mut geometric = Mat::<f64>::zeros(dof, dof);
        for &(i, j, h) in &packing.contacts.pairs {
            let d = p.pos[j] - p.pos[i];
            let (n, length) = (d / d.norm(), d.norm());
            let t = tangent_of(n);
            // t . dd as (dof, coefficient).
            let (si, sj) = (slot[i], slot[j]);
            let tdd = [(si, -t.x), (si + 1, -t.y), (sj, t.x), (sj + 1, t.y)];
            let g = h.f_n / length;
            if friction {
                // Q_theta = (r f_n / L) t . dd, K = -dQ/dq.
                for (body, s) in [(i, si), (j, sj)] {
                    for &(q, v) in &tdd {
                        geometric[(s + 2, q)] -= p.radius[body] * g * v;
                    }
                }
            } else {
                // Q_i = (f_n / L) t (t . dd), Q_j = -Q_i: the rows are those of t . dd.
                for &(r, u) in &tdd {
                    for &(q, v) in &tdd {
                        geometric[(r, q)] += g * u * v;
                    }
                }
            }
        }
        Linearised {
            mass,
            material,
            geometric,
            alpha,
            beta,
            slot,
        }
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.mass.len()
    }

    /// `K_m + K_g`, or `K_m` alone without `geometric`.
    pub fn stiffness(&self, geometric: bool) -> Mat<f64> {
        if geometric {
            &self.material + &self.geometric
        } else {
            self.material.clone()
        }
    }

    /// `C = alpha M + beta K_m`.
    pub fn damping(&self) -> Mat<f64> {
        let n = self.dof();
        Mat::from_fn(n, n, |p, q| {
            self.beta * self.material[(p, q)]
                + if p == q {
                    self.alpha * self.mass[p]
                } else {
                    0.0
                }
        })
    }

    /// `M^-1 B`.
    fn over_mass(&self, b: &Mat<f64>) -> Mat<f64> {
        Mat::from_fn(b.nrows(), b.ncols(), |p, q| b[(p, q)] / self.mass[p])
    }

    /// The state matrix `A` on `s = (x, v)` (module doc).
    pub fn state_matrix(&self, geometric: bool) -> Mat<f64> {
        let n = self.dof();
        let mk = self.over_mass(&self.stiffness(geometric));
        let mc = self.over_mass(&self.damping());
        Mat::from_fn(2 * n, 2 * n, |p, q| match (p < n, q < n) {
            (true, true) => 0.0,
            (true, false) => f64::from(u8::from(q - n == p)),
            (false, true) => -mk[(p - n, q)],
            (false, false) => -mc[(p - n, q - n)],
        })
    }

    /// The exact flow over `tau`, `e^{A tau}`.
    pub fn flow(&self, geometric: bool, tau: f64) -> Mat<f64> {
        expm(&(self.state_matrix(geometric) * faer::Scale(tau)))
    }

    /// The one-step matrix of `method` at step `h` on `(x_n, u_n)` (module doc), with the
    /// geometric terms in the springs.
    pub fn step(&self, method: DashpotMethod, h: f64) -> Mat<f64> {
        let n = self.dof();
        let id = Mat::<f64>::identity(n, n);
        let k = self.stiffness(true);
        let (r, phi) = match method {
            DashpotMethod::Lagged => {
                // (1 + alpha h/2) u+ = (1 - alpha h/2) u - h M^-1 beta K_m u + h M^-1 F.
                let d = 1.0 + 0.5 * self.alpha * h;
                let bk = self.over_mass(&self.material) * faer::Scale(self.beta * h);
                let r = (&id * faer::Scale(1.0 - 0.5 * self.alpha * h) - bk) * faer::Scale(1.0 / d);
                (r, &id * faer::Scale(1.0 / d))
            }
            DashpotMethod::Trapezoidal | DashpotMethod::LStable => {
                let x = self.over_mass(&self.damping()) * faer::Scale(h);
                if method == DashpotMethod::Trapezoidal {
                    let lu = (&id + &x * faer::Scale(0.5)).partial_piv_lu();
                    let r = lu.solve(&id - &x * faer::Scale(0.5));
                    (r, lu.solve(&id))
                } else {
                    let g = SDIRK_GAMMA;
                    let lu = (&id + &x * faer::Scale(g)).partial_piv_lu();
                    let inv3 = lu.solve(lu.solve(lu.solve(&id)));
                    let r = &inv3 * (&id + &x * faer::Scale(3.0 * g - 1.0));
                    let x2 = &x * &x;
                    let phi =
                        &inv3 * (&id + &x * faer::Scale(3.0 * g * g) + x2 * faer::Scale(g * g * g));
                    (r, phi)
                }
            }
        };
        // u+ = R u + UX x with UX = -h Phi M^-1 K; x+ = x + h u+ = (I + h UX) x + h R u.
        let ux = (&phi * self.over_mass(&k)) * faer::Scale(-h);
        Mat::from_fn(2 * n, 2 * n, |p, q| {
            let block = |p: usize| {
                if q < n {
                    ux[(p, q)]
                } else {
                    r[(p, q - n)]
                }
            };
            if p >= n {
                block(p - n)
            } else {
                f64::from(u8::from(q == p)) + h * block(p)
            }
        })
    }

    /// The eigenvalues of `M^-1 K` (`K_m + K_g` with `geometric`): `omega^2` of the undamped
    /// modes, real parts, sorted; the largest imaginary part relative to the largest value
    /// (non-zero where `K_g` is not symmetric).
    pub fn squared_frequencies(&self, geometric: bool) -> (Vec<f64>, f64) {
        let ev = self
            .over_mass(&self.stiffness(geometric))
            .eigenvalues()
            .expect("a small dense eigenproblem converges");
        let mut re: Vec<f64> = ev.iter().map(|z| z.re).collect();
        re.sort_by(f64::total_cmp);
        let top = re
            .last()
            .copied()
            .unwrap_or(0.0)
            .abs()
            .max(f64::MIN_POSITIVE);
        let im = ev.iter().map(|z| z.im.abs()).fold(0.0, f64::max);
        (re, im / top)
    }
}

/// The largest eigenvalue modulus of a one-step matrix: below 1 the linear cycle decays.
pub fn spectral_radius(step: &Mat<f64>) -> f64 {
    step.eigenvalues()
        .expect("a small dense eigenproblem converges")
        .iter()
        .map(|z| z.re.hypot(z.im))
        .fold(0.0, f64::max)
}

/// `e^B` by scaling and squaring of the Taylor series: `B/2^s` of max-norm at most 1/2, 20
/// terms (truncation below 1e-25 relative), then `s` squarings.
pub fn expm(b: &Mat<f64>) -> Mat<f64> {
    let n = b.nrows();
    let norm = (0..n)
        .map(|p| (0..n).map(|q| b[(p, q)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let s = if norm > 0.5 {
        (norm / 0.5).log2().ceil() as i32
    } else {
        0
    };
    let scaled = b * faer::Scale(0.5f64.powi(s));
    let id = Mat::<f64>::identity(n, n);
    let mut sum = id.clone();
    let mut term = id;
    for k in 1..=20 {
        term = (&term * &scaled) * faer::Scale(1.0 / k as f64);
        sum = &sum + &term;
    }
    for _ in 0..s {
        sum = &sum * &sum;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `e^B` of a 2x2 rotation generator is the rotation; of a diagonal, the exponentials.
    #[test]
    fn expm_matches_closed_forms() {
        let w = 7.3;
        let b = Mat::from_fn(2, 2, |p, q| match (p, q) {
            (0, 1) => w,
            (1, 0) => -w,
            _ => 0.0,
        });
        let e = expm(&b);
        assert!((e[(0, 0)] - w.cos()).abs() < 1e-13 && (e[(0, 1)] - w.sin()).abs() < 1e-13);
        let d = Mat::from_fn(
            2,
            2,
            |p, q| if p == q { -40.0 * (p + 1) as f64 } else { 0.0 },
        );
        let e = expm(&d);
        assert!((e[(0, 0)] / (-40f64).exp() - 1.0).abs() < 1e-12);
        assert!((e[(1, 1)] / (-80f64).exp() - 1.0).abs() < 1e-12);
    }
}
