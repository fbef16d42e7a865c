//! The linearised contact network of a scene or packing: mass `M`, stiffness `K` and, through
//! Rayleigh form, damping `C = alpha M + beta K`, and the frequencies of its modes.
//!
//! Degrees of freedom: `(x, y, theta)` of every disk that touches something; walls are fixed.
//! With `q` the vector of generalised displacements, a contact between disks i and j with unit
//! normal `n` (from i to j) and tangent `t = (n_y, -n_x)` has, to first order,
//!
//! * normal gap change `g_n = a . q`, `a = (-n at x_i, +n at x_j)`
//!   (kernel: `dV_n = (V_j - V_i).n`),
//! * tangential slip `g_t = b . q`, `b = (-t at x_i, r_i at theta_i, +t at x_j, r_j at theta_j)`
//!   (kernel: `dV_t = (V_j - V_i).t + omega_i r_i + omega_j r_j`).
//!
//! The kernel's forces are `F_n n + F_t t` on i with `F_n = K_n g_n`, `F_t = K_t g_t`, minus the
//! same on j, and torques `-F_t r_i`, `-F_t r_j`: that is the generalised force
//! `Q = -(K_n a a^T + K_t b b^T) q`, so `K = sum_c K_n a a^T + K_t b b^T` (symmetric, positive
//! semi-definite). A wall is a body of infinite mass at rest: only the i entries. The dashpots
//! are `beta K_n` and `beta K_t` on the same `g_n`, `g_t`, hence `beta K`; global damping is
//! `alpha m` on translation and `alpha I` on rotation, hence `alpha M`: the damping is exactly of
//! Rayleigh form. `M = diag(m, m, I)` has the diagonal Cholesky factor `M^{1/2}`, so the
//! generalised problem `K phi = omega^2 M phi` is the symmetric standard problem
//! `A psi = omega^2 psi`, `A = M^{-1/2} K M^{-1/2}`, `phi = M^{-1/2} psi`.
//!
//! Not in `K` (so where the prediction is approximate): the geometric terms of preloaded
//! contacts (derived in [`dem_verify::stability::linearised`]; of order `|F_n|/(K d)`: they move the highest
//! frequency of a Table 4-1 packing by 0.1 %, but its lowest by 12-18 %, because K_t = 20 N/m
//! is soft; `reports/validation.md`, "Packing modes"), the no-tension clamp and Coulomb sliding
//! (a sliding contact has no tangential stiffness: `K` is the sticking, stiffest case), and
//! contacts that open or close.
//!
//! Cost: dense `A` of `3 n_c` rows (`n_c` disks in contact) and faer's
//! `self_adjoint_eigenvalues`/`self_adjoint_eigen`, `O((3 n_c)^3)`: used up to
//! [`MAX_DENSE_DOF`] degrees of freedom (a fraction of a second). Larger networks get the
//! Gershgorin bound `omega_max^2 <= max_p sum_q |A_pq|`, an upper bound, so the limit derived from
//! it is a lower bound on the true one.

use dem_kernel::math::tangent_of;
use dem_kernel::{Particles, Vec2, Wall};
use faer::{Mat, Side};

/// Largest number of degrees of freedom solved densely (320 disks).
pub const MAX_DENSE_DOF: usize = 960;

/// One linearised contact: disk `i` against disk `j`, or against a wall when `j` is `None`;
/// `n` is the unit normal from i to j (into the wall).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// The first disk.
    pub i: usize,
    /// The second disk, `None` for a wall.
    pub j: Option<usize>,
    /// Unit normal from i to j.
    pub n: Vec2,
}

/// The contact network: which disks touch, their inertia (borrowed from the particles, not
/// copied: a packing of 10^6 disks would hold 24 MB more) and the spring constants.
#[derive(Clone, Debug, PartialEq)]
pub struct Network<'a> {
    mass: &'a [f64],
    inertia: &'a [f64],
    radius: &'a [f64],
    links: Vec<Link>,
    kn: f64,
    kt: f64,
}

/// How [`Spectrum::omega_max`] was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Every eigenvalue of the dense `A`.
    Dense,
    /// The Gershgorin upper bound (networks above [`MAX_DENSE_DOF`]).
    Gershgorin,
}

/// The frequencies of a network.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// Degrees of freedom of the problem (3 per disk in contact).
    pub dof: usize,
    /// Every mode's `omega` in increasing order (dense only), rad/s.
    pub omegas: Vec<f64>,
    /// The largest `omega` (or its upper bound), rad/s; 0 with no contact.
    pub omega_max: f64,
    /// How it was obtained.
    pub method: Method,
    /// The contact storing the largest share of the top mode's strain energy (dense), or a
    /// contact of the disk whose Gershgorin row binds.
    pub binding: Option<Link>,
}

/// The modes of a network ([`Network::modes`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    /// `omega_k` in increasing order, rad/s.
    pub omegas: Vec<f64>,
    /// `phi_k`, `M`-orthonormal, over the degrees of freedom of [`Self::slot`].
    pub shapes: Vec<Vec<f64>>,
    /// `slot[i]`: the first degree of freedom of disk i, `usize::MAX` for a disk without
    /// contact.
    pub slot: Vec<usize>,
}

impl<'a> Network<'a> {
    /// A network of `particles` with the given links. `kt` is the tangential stiffness, to be
    /// passed as 0 when the tangential law is inactive (frictionless contacts).
    pub fn new(particles: &'a Particles, links: Vec<Link>, kn: f64, kt: f64) -> Self {
        Network {
            mass: &particles.mass,
            inertia: &particles.inertia,
            radius: &particles.radius,
            links,
            kn,
            kt,
        }
    }

    /// The network of the current positions: each `(i, j)` pair and `(wall, i)` contact with
    /// its normal recomputed from the centres.
    pub fn from_contacts(
        particles: &'a Particles,
        walls: &[Wall],
        pairs: impl IntoIterator<Item = (usize, usize)>,
        wall_contacts: impl IntoIterator<Item = (usize, usize)>,
        kn: f64,
        kt: f64,
    ) -> Self {
        let mut links: Vec<Link> = pairs
            .into_iter()
            .filter_map(|(i, j)| {
                let d = particles.pos[j] - particles.pos[i];
                let len = d.norm();
                (len > 0.0).then(|| Link {
                    i,
                    j: Some(j),
                    n: d / len,
                })
            })
            .collect();
        links.extend(wall_contacts.into_iter().map(|(w, i)| Link {
            i,
            j: None,
            n: -walls[w].normal,
        }));
        Self::new(particles, links, kn, kt)
    }

    /// The contacts.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The scaled constraint rows `M^{-1/2} a` and `M^{-1/2} b` of a link as (dof, value)
    /// entries, with `slot[i]` the first dof of disk i.
    fn rows(&self, link: &Link, slot: &[usize]) -> [Vec<(usize, f64)>; 2] {
        let t = tangent_of(link.n);
        let mut a = Vec::with_capacity(4);
        let mut b = Vec::with_capacity(6);
        let mut body = |k: usize, sign: f64| {
            let (sm, si) = (self.mass[k].sqrt(), self.inertia[k].sqrt());
            let s = slot[k];
            a.push((s, sign * link.n.x / sm));
            a.push((s + 1, sign * link.n.y / sm));
            b.push((s, sign * t.x / sm));
            b.push((s + 1, sign * t.y / sm));
            b.push((s + 2, self.radius[k] / si));
        };
        body(link.i, -1.0);
        if let Some(j) = link.j {
            body(j, 1.0);
        }
        [a, b]
    }

    /// `slot[i]` = first dof of disk i, for the disks in contact; and the dof count.
    pub fn slots(&self) -> (Vec<usize>, usize) {
        let mut slot = vec![usize::MAX; self.mass.len()];
        let mut next = 0;
        for l in &self.links {
            for k in std::iter::once(l.i).chain(l.j) {
                if slot[k] == usize::MAX {
                    slot[k] = next;
                    next += 3;
                }
            }
        }
        (slot, next)
    }

    /// The symmetric `A = M^{-1/2} K M^{-1/2}` (dense).
    pub fn scaled_stiffness(&self) -> Mat<f64> {
        let (slot, dof) = self.slots();
        let mut a = Mat::<f64>::zeros(dof, dof);
        for link in &self.links {
            for (k, row) in [self.kn, self.kt].into_iter().zip(self.rows(link, &slot)) {
                if k == 0.0 {
                    continue;
                }
                for &(p, u) in &row {
                    for &(q, v) in &row {
                        a[(p, q)] += k * u * v;
                    }
                }
            }
        }
        a
    }

    /// The spectrum: dense up to [`MAX_DENSE_DOF`], otherwise the Gershgorin bound.
    pub fn spectrum(&self) -> Spectrum {
        let (slot, dof) = self.slots();
        if dof == 0 {
            return Spectrum {
                dof,
                omegas: Vec::new(),
                omega_max: 0.0,
                method: Method::Dense,
                binding: None,
            };
        }
        if dof > MAX_DENSE_DOF {
            return self.gershgorin(&slot, dof);
        }
        let a = self.scaled_stiffness();
        // Stiffnesses near f64::MAX overflow A; the iteration may then not converge: fall back
        // to the bound (infinite, so a zero limit).
        let finite = (0..dof).all(|p| (0..dof).all(|q| a[(p, q)].is_finite()));
        let Some(eig) = finite
            .then(|| a.self_adjoint_eigen(Side::Lower).ok())
            .flatten()
        else {
            return self.gershgorin(&slot, dof);
        };
        let lambda = eig.S().column_vector();
        let omegas: Vec<f64> = (0..dof).map(|k| lambda[k].max(0.0).sqrt()).collect();
        let top = eig.U().col(dof - 1);
        // Strain energy of each link in the top mode: K_n (a~ . psi)^2 + K_t (b~ . psi)^2.
        let energy = |link: &Link| {
            let [ra, rb] = self.rows(link, &slot);
            let dot = |r: &[(usize, f64)]| r.iter().map(|&(p, v)| v * top[p]).sum::<f64>();
            self.kn * dot(&ra).powi(2) + self.kt * dot(&rb).powi(2)
        };
        let binding = self
            .links
            .iter()
            .copied()
            .map(|l| (energy(&l), l))
            .max_by(|x, y| x.0.total_cmp(&y.0))
            .map(|(_, l)| l);
        Spectrum {
            dof,
            omega_max: omegas[dof - 1],
            omegas,
            method: Method::Dense,
            binding,
        }
    }

    /// Every mode of the network (dense; `None` above [`MAX_DENSE_DOF`] or when the eigen
    /// solver fails): `K phi = omega^2 M phi` with `phi = M^{-1/2} psi` from the symmetric
    /// problem (module doc), so the shapes are `M`-orthonormal, `phi_k^T M phi_l = delta_kl`.
    /// A mode's generalised displacement of disk i is `shape[slot[i]..slot[i] + 3]`,
    /// `(x, y, theta)`.
    pub fn modes(&self) -> Option<Modes> {
        let (slot, dof) = self.slots();
        if dof == 0 || dof > MAX_DENSE_DOF {
            return None;
        }
        let eig = self
            .scaled_stiffness()
            .self_adjoint_eigen(Side::Lower)
            .ok()?;
        let lambda = eig.S().column_vector();
        let u = eig.U();
        let mut scale = vec![0.0; dof];
        for (k, &s) in slot.iter().enumerate() {
            if s != usize::MAX {
                scale[s] = 1.0 / self.mass[k].sqrt();
                scale[s + 1] = scale[s];
                scale[s + 2] = 1.0 / self.inertia[k].sqrt();
            }
        }
        Some(Modes {
            omegas: (0..dof).map(|k| lambda[k].max(0.0).sqrt()).collect(),
            shapes: (0..dof)
                .map(|k| (0..dof).map(|p| u[(p, k)] * scale[p]).collect())
                .collect(),
            slot,
        })
    }

    /// `omega_max^2 <= max_p sum_q |A_pq|` without forming `A`.
    fn gershgorin(&self, slot: &[usize], dof: usize) -> Spectrum {
        let mut row_sum = vec![0.0; dof];
        for link in &self.links {
            for (k, row) in [self.kn, self.kt].into_iter().zip(self.rows(link, slot)) {
                let total: f64 = row.iter().map(|e| e.1.abs()).sum();
                for &(p, u) in &row {
                    row_sum[p] += k * u.abs() * total;
                }
            }
        }
        let (p, bound) = row_sum
            .iter()
            .copied()
            .enumerate()
            .map(|(p, b)| (p, if b.is_nan() { f64::INFINITY } else { b }))
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .expect("dof > 0");
        let body = slot.iter().position(|&s| s == p - p % 3);
        let binding = self
            .links
            .iter()
            .copied()
            .find(|l| Some(l.i) == body || l.j == body);
        Spectrum {
            dof,
            omegas: Vec::new(),
            omega_max: bound.sqrt(),
            method: Method::Gershgorin,
            binding,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_kernel::MassModel;
    use dem_oracles::derived::{natural_frequency, reduced_mass};

    fn disks(radii: &[f64]) -> Particles {
        let mut p = Particles::new();
        for (k, &r) in radii.iter().enumerate() {
            p.push(
                Vec2::new(k as f64, 0.0),
                Vec2::zeros(),
                0.0,
                r,
                2560.0,
                MassModel::Sphere,
            );
        }
        p
    }

    /// One frictionless pair: a single non-zero mode, the relative motion with the reduced mass.
    #[test]
    fn a_frictionless_pair_has_the_reduced_mass_frequency() {
        let p = disks(&[0.0075, 0.005]);
        let net = Network::new(
            &p,
            vec![Link {
                i: 0,
                j: Some(1),
                n: Vec2::new(0.6, 0.8),
            }],
            200.0,
            0.0,
        );
        let s = net.spectrum();
        let expected = natural_frequency(200.0, reduced_mass(p.mass[0], p.mass[1]));
        assert_eq!(s.dof, 6);
        assert!((s.omega_max - expected).abs() <= 1e-12 * expected);
        assert!(s.omegas[..5].iter().all(|&w| w <= 1e-5 * expected));
    }

    /// A disk on a wall with a sticking tangential spring: the tangential mode couples x and
    /// theta, `omega_t^2 = K_t (1/m + r^2/I)` = `3.5 K_t/m` for the sphere model.
    #[test]
    fn a_wall_contact_has_normal_and_rolling_modes() {
        let p = disks(&[0.0075]);
        let link = Link {
            i: 0,
            j: None,
            n: Vec2::new(0.0, -1.0),
        };
        let s = Network::new(&p, vec![link], 200.0, 20.0).spectrum();
        let m = p.mass[0];
        let mut expected = [0.0, (3.5 * 20.0 / m).sqrt(), (200.0 / m).sqrt()];
        expected.sort_by(f64::total_cmp);
        // Eigenvalues to 64 ulps of the largest (the zero mode's omega is the square root of
        // a round-off-sized eigenvalue).
        let top = expected[2] * expected[2];
        for (w, e) in s.omegas.iter().zip(expected) {
            assert!(
                (w * w - e * e).abs() <= 64.0 * f64::EPSILON * top,
                "{w} vs {e}"
            );
        }
        assert_eq!(s.binding, Some(link));
    }

    /// The Gershgorin bound is above the dense top frequency.
    #[test]
    fn gershgorin_bounds_the_dense_spectrum() {
        let p = disks(&[0.005, 0.007, 0.01]);
        let links = vec![
            Link {
                i: 0,
                j: Some(1),
                n: Vec2::new(1.0, 0.0),
            },
            Link {
                i: 1,
                j: Some(2),
                n: Vec2::new(0.8, 0.6),
            },
            Link {
                i: 0,
                j: None,
                n: Vec2::new(0.0, -1.0),
            },
        ];
        let net = Network::new(&p, links, 200.0, 20.0);
        let (slot, dof) = net.slots();
        let bound = net.gershgorin(&slot, dof).omega_max;
        let dense = net.spectrum().omega_max;
        assert!(bound >= dense && bound <= 3.0 * dense, "{bound} vs {dense}");
    }
}
