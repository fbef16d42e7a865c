//! A vertical column of disks resting on a floor under gravity: its static equilibrium and its
//! small-oscillation frequencies.
//!
//! Disks `0..n` (radii `r_i`, masses `m_i`) are centred on one vertical line, disk 0 on a
//! horizontal floor, disk `c` on disk `c - 1`. Every contact is a linear normal spring `k`
//! (no tension, frictionless). Contact `c` is the one below disk `c` (contact 0: floor and
//! disk 0). Derived here:
//!
//! - Equilibrium. With the contacts compressed (`F_c > 0`, pushing disk `c` up and disk
//!   `c - 1` down), disk `c` balances `F_c - F_{c+1} = m_c g` (`F_n = 0` above the top disk),
//!   so summing from the top, `F_c = g sum_{i >= c} m_i`: each contact carries the weight of
//!   every disk above it. The springs give `overlap_c = F_c / k`, and the overlap is the
//!   shortfall of the distance from the touching one, `overlap_0 = r_0 - y_0`,
//!   `overlap_c = r_{c-1} + r_c - (y_c - y_{c-1})`, so
//!   `y_0 = r_0 - overlap_0`, `y_c = y_{c-1} + r_{c-1} + r_c - overlap_c`.
//!   All `F_c > 0`, so the no-tension limit never binds, and the contacts are frictionless and
//!   vertical, so nothing moves sideways.
//! - Small oscillations. With `u_i` the displacement of disk `i` up from its equilibrium,
//!   `overlap_c` changes by `u_{c-1} - u_c` (`u_{-1} = 0`, the floor), and
//!   `M u'' = -K u` with `M = diag(m_i)` and the tridiagonal chain stiffness `K = k B^T B`,
//!   `B` the unit lower bidiagonal difference (`(B u)_c = u_c - u_{c-1}`): `K_ii = 2k`
//!   except `K_{n-1,n-1} = k` (the top disk has one contact), `K_{i,i+1} = -k`. Since
//!   `det B = 1`, `det K = k^n`. The frequencies solve `det(K - omega^2 M) = 0`, i.e. they are
//!   the square roots of the eigenvalues of the symmetric tridiagonal
//!   `A = M^{-1/2} K M^{-1/2}` (`A_ii = K_ii / m_i`, `A_{i,i+1} = -k / sqrt(m_i m_{i+1})`),
//!   found one by one by bisection on Sturm counts ([`SymTridiagonal`]).
//! - Damping of the kernel's contact. A dashpot `beta k` on each spring and the global
//!   damping `alpha m` on each disk make the damping matrix `C = beta K + alpha M`,
//!   proportional (Rayleigh) damping, so the undamped modes decouple: mode `j` obeys
//!   `q'' + (beta omega_j^2 + alpha) q' + omega_j^2 q = 0` ([`decay_rate`]).

/// A symmetric tridiagonal matrix: `diag[i]` on the diagonal, `off[i]` at `(i, i + 1)` and
/// `(i + 1, i)`.
#[derive(Clone, Debug, PartialEq)]
pub struct SymTridiagonal {
    /// Diagonal entries, `n` of them.
    pub diag: Vec<f64>,
    /// Off-diagonal entries, `n - 1` of them.
    pub off: Vec<f64>,
}

impl SymTridiagonal {
    /// Order `n`.
    pub fn len(&self) -> usize {
        self.diag.len()
    }

    /// Whether the matrix is empty.
    pub fn is_empty(&self) -> bool {
        self.diag.is_empty()
    }

    /// The number of eigenvalues below `x` (Sturm count). The leading principal minors
    /// `p_i(x)` of `A - x I` obey `p_i = (d_i - x) p_{i-1} - e_{i-1}^2 p_{i-2}`, so the ratios
    /// `q_i = p_i / p_{i-1}` obey `q_0 = d_0 - x`, `q_i = d_i - x - e_{i-1}^2 / q_{i-1}`; by
    /// Sylvester's law of inertia (`A - x I = L D L^T` with `D = diag(q_i)`) the count of
    /// negative `q_i` is the count of eigenvalues below `x`. A pivot that vanishes exactly is
    /// replaced by a tiny negative one, which counts `x` itself as not below (LAPACK's
    /// `dstebz` does the same).
    pub fn count_below(&self, x: f64) -> usize {
        let pivmin = f64::MIN_POSITIVE * self.off.iter().fold(1.0f64, |m, e| m.max(e * e)).max(1.0);
        let mut count = 0;
        let mut q = 1.0;
        for i in 0..self.len() {
            let coupling = if i == 0 {
                0.0
            } else {
                self.off[i - 1] * self.off[i - 1] / q
            };
            q = self.diag[i] - x - coupling;
            if q.abs() < pivmin {
                q = -pivmin;
            }
            if q < 0.0 {
                count += 1;
            }
        }
        count
    }

    /// Gershgorin bounds `(lo, hi)`: every eigenvalue lies in
    /// `[d_i - |e_{i-1}| - |e_i|, d_i + |e_{i-1}| + |e_i|]` for some `i`.
    pub fn gershgorin(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for i in 0..self.len() {
            let left = if i > 0 { self.off[i - 1].abs() } else { 0.0 };
            let right = if i + 1 < self.len() {
                self.off[i].abs()
            } else {
                0.0
            };
            lo = lo.min(self.diag[i] - left - right);
            hi = hi.max(self.diag[i] + left + right);
        }
        (lo, hi)
    }

    /// The `j`-th smallest eigenvalue (`j = 0` the smallest), by bisection on
    /// [`Self::count_below`] inside the Gershgorin bounds until the bracket stops shrinking
    /// (a few ulps of the eigenvalue).
    pub fn eigenvalue(&self, j: usize) -> f64 {
        assert!(
            j < self.len(),
            "eigenvalue {j} of an order-{} matrix",
            self.len()
        );
        let (lo, hi) = self.gershgorin();
        // Widen by a relative ulp-scale margin so that the bounds bracket strictly.
        let pad = 4.0 * f64::EPSILON * lo.abs().max(hi.abs()) + f64::MIN_POSITIVE;
        let (mut lo, mut hi) = (lo - pad, hi + pad);
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return mid;
            }
            if self.count_below(mid) > j {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }

    /// All eigenvalues, ascending.
    pub fn eigenvalues(&self) -> Vec<f64> {
        (0..self.len()).map(|j| self.eigenvalue(j)).collect()
    }
}

/// A column of disks on a floor (module doc), SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Radii `r_i` (m), bottom first.
    pub radii: Vec<f64>,
    /// Masses `m_i` (kg), bottom first.
    pub masses: Vec<f64>,
    /// Normal spring stiffness `k` of every contact (N/m).
    pub kn: f64,
    /// Gravitational acceleration `g` (m/s^2), downward.
    pub gravity: f64,
}

impl Column {
    /// A column of `radii.len() >= 1` disks; `masses` as many, all positive.
    pub fn new(radii: Vec<f64>, masses: Vec<f64>, kn: f64, gravity: f64) -> Self {
        assert!(!radii.is_empty(), "a column has at least one disk");
        assert_eq!(radii.len(), masses.len(), "one mass per disk");
        assert!(masses.iter().all(|&m| m > 0.0) && kn > 0.0);
        Column {
            radii,
            masses,
            kn,
            gravity,
        }
    }

    /// Number of disks (and of contacts).
    pub fn len(&self) -> usize {
        self.radii.len()
    }

    /// Whether the column has no disk (never, by [`Self::new`]).
    pub fn is_empty(&self) -> bool {
        self.radii.is_empty()
    }

    /// The compressive force of each contact, `F_c = g sum_{i >= c} m_i` (N), contact 0 the
    /// floor's (module doc).
    pub fn contact_forces(&self) -> Vec<f64> {
        let mut above = 0.0;
        let mut forces: Vec<f64> = self
            .masses
            .iter()
            .rev()
            .map(|m| {
                above += m;
                self.gravity * above
            })
            .collect();
        forces.reverse();
        forces
    }

    /// The static overlap of each contact, `F_c / k` (m).
    pub fn overlaps(&self) -> Vec<f64> {
        self.contact_forces().iter().map(|f| f / self.kn).collect()
    }

    /// The centre heights above the floor at equilibrium (m):
    /// `y_0 = r_0 - overlap_0`, `y_c = y_{c-1} + r_{c-1} + r_c - overlap_c`.
    pub fn heights(&self) -> Vec<f64> {
        let overlaps = self.overlaps();
        let mut y = Vec::with_capacity(self.len());
        for (c, (r, o)) in self.radii.iter().zip(&overlaps).enumerate() {
            let next = match c {
                0 => r - o,
                _ => y[c - 1] + self.radii[c - 1] + r - o,
            };
            y.push(next);
        }
        y
    }

    /// The centre heights of the column just touching (every overlap zero), m.
    pub fn touching_heights(&self) -> Vec<f64> {
        let mut y = Vec::with_capacity(self.len());
        for (c, r) in self.radii.iter().enumerate() {
            let next = match c {
                0 => *r,
                _ => y[c - 1] + self.radii[c - 1] + r,
            };
            y.push(next);
        }
        y
    }

    /// The chain stiffness `K` (module doc): `2k` on the diagonal, `k` for the top disk,
    /// `-k` beside it.
    pub fn stiffness(&self) -> SymTridiagonal {
        let n = self.len();
        let diag = (0..n)
            .map(|i| if i + 1 < n { 2.0 * self.kn } else { self.kn })
            .collect();
        SymTridiagonal {
            diag,
            off: vec![-self.kn; n - 1],
        }
    }

    /// `A = M^{-1/2} K M^{-1/2}`, whose eigenvalues are the `omega^2` of the chain.
    pub fn scaled_stiffness(&self) -> SymTridiagonal {
        let k = self.stiffness();
        let m = &self.masses;
        SymTridiagonal {
            diag: k.diag.iter().zip(m).map(|(d, m)| d / m).collect(),
            off: k
                .off
                .iter()
                .enumerate()
                .map(|(i, e)| e / (m[i] * m[i + 1]).sqrt())
                .collect(),
        }
    }

    /// The chain's angular frequencies `omega_j` (rad/s), ascending.
    pub fn frequencies(&self) -> Vec<f64> {
        self.scaled_stiffness()
            .eigenvalues()
            .into_iter()
            .map(f64::sqrt)
            .collect()
    }

    /// The lowest frequency `omega_0` (rad/s).
    pub fn lowest_frequency(&self) -> f64 {
        self.scaled_stiffness().eigenvalue(0).sqrt()
    }

    /// The top frequency `omega_{n-1}` (rad/s), the one that bounds an explicit step.
    pub fn top_frequency(&self) -> f64 {
        self.scaled_stiffness().eigenvalue(self.len() - 1).sqrt()
    }

    /// The slowest decay rate of any mode (1/s) under the kernel's damping, contact dashpots
    /// `beta k` and global damping `alpha` (module doc): the least [`decay_rate`] of
    /// `(omega_j, beta omega_j^2 + alpha)` over the modes. Every displacement from equilibrium
    /// decays at least as fast as `e^{-rate t}` once the faster parts have died out.
    pub fn slowest_decay_rate(&self, beta: f64, alpha: f64) -> f64 {
        self.frequencies()
            .into_iter()
            .map(|w| decay_rate(w, beta * w * w + alpha))
            .fold(f64::INFINITY, f64::min)
    }
}

/// The decay rate (1/s) of the slower part of `q'' + gamma q' + omega^2 q = 0`, `gamma >= 0`:
/// the roots are `s = (-gamma +- sqrt(gamma^2 - 4 omega^2))/2`. Over-damped
/// (`gamma >= 2 omega`) the slower one is `-2 omega^2/(gamma + sqrt(gamma^2 - 4 omega^2))`
/// (the product of the roots is `omega^2`; formed without cancellation), under-damped both
/// decay as `e^{-gamma t/2}`.
pub fn decay_rate(omega: f64, gamma: f64) -> f64 {
    let disc = gamma * gamma - 4.0 * omega * omega;
    if disc >= 0.0 {
        2.0 * omega * omega / (gamma + disc.sqrt())
    } else {
        0.5 * gamma
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const RHO: f64 = 2560.0;
    const K: f64 = 200.0;
    const G: f64 = 9.81;

    fn sphere(r: f64) -> f64 {
        4.0 / 3.0 * PI * r * r * r * RHO
    }

    /// Five different disks, Table 4-1 material (the kernel's test column).
    fn column() -> Column {
        let radii = vec![0.005, 0.0075, 0.006, 0.010, 0.0055];
        let masses = radii.iter().map(|&r| sphere(r)).collect();
        Column::new(radii, masses, K, G)
    }

    /// `det(K - lambda M)` by the three-term recurrence of the leading minors of the
    /// unscaled pencil, written from the dense matrix (independent of [`SymTridiagonal`]).
    fn pencil_determinant(c: &Column, lambda: f64) -> f64 {
        let n = c.len();
        let dense = |i: usize, j: usize| -> f64 {
            let k = if i == j {
                if i + 1 < n {
                    2.0 * c.kn
                } else {
                    c.kn
                }
            } else if i.abs_diff(j) == 1 {
                -c.kn
            } else {
                0.0
            };
            k - if i == j { lambda * c.masses[i] } else { 0.0 }
        };
        let (mut p_prev, mut p) = (1.0, dense(0, 0));
        for i in 1..n {
            let next = dense(i, i) * p - dense(i, i - 1) * dense(i - 1, i) * p_prev;
            (p_prev, p) = (p, next);
        }
        p
    }

    /// Every disk balances: the spring force `k overlap` of the contact below minus that of
    /// the contact above (none above the top disk) equals its weight.
    #[test]
    fn every_disk_balances_its_weight() {
        let c = column();
        let o = c.overlaps();
        let f0 = c.kn * o[0];
        for i in 0..c.len() {
            let below = c.kn * o[i];
            let above = if i + 1 < c.len() {
                c.kn * o[i + 1]
            } else {
                0.0
            };
            let weight = c.masses[i] * c.gravity;
            assert!(
                (below - above - weight).abs() <= 8.0 * f64::EPSILON * f0,
                "disk {i}: {below} - {above} vs {weight}"
            );
            assert!(o[i] > 0.0, "contact {i} must be compressed");
        }
        // The floor carries the whole column.
        let total: f64 = c.masses.iter().sum::<f64>() * c.gravity;
        assert!((f0 - total).abs() <= 8.0 * f64::EPSILON * total);
    }

    /// The heights are the geometry of the overlaps: the floor contact is `r_0 - y_0`, each
    /// disk contact `r_{c-1} + r_c - (y_c - y_{c-1})`; and the displacement `d = y - y_touch`
    /// from the touching column solves the static problem `K d = -g m` with the stiffness the
    /// frequencies use (the same equilibrium reached from the other side of the module doc).
    #[test]
    fn heights_are_the_geometry_of_the_overlaps() {
        let c = column();
        let (y, o, touch) = (c.heights(), c.overlaps(), c.touching_heights());
        let scale = 8.0 * f64::EPSILON * y[c.len() - 1];
        assert!((c.radii[0] - y[0] - o[0]).abs() <= scale);
        for i in 1..c.len() {
            let gap = c.radii[i - 1] + c.radii[i] - (y[i] - y[i - 1]);
            assert!(
                (gap - o[i]).abs() <= scale,
                "contact {i}: {gap} vs {}",
                o[i]
            );
        }
        let k = c.stiffness();
        let d: Vec<f64> = y.iter().zip(&touch).map(|(a, b)| a - b).collect();
        for i in 0..c.len() {
            let mut kd = k.diag[i] * d[i];
            if i > 0 {
                kd += k.off[i - 1] * d[i - 1];
            }
            if i + 1 < c.len() {
                kd += k.off[i] * d[i + 1];
            }
            let weight = c.masses[i] * c.gravity;
            // d carries the round-off of heights near the top (scale), times 4k per row.
            assert!(
                (kd + weight).abs() <= 4.0 * c.kn * scale,
                "row {i}: K d = {kd}, -m g = {}",
                -weight
            );
        }
    }

    /// One disk on the floor is the wall problem: `omega = sqrt(k/m)`.
    #[test]
    fn one_disk_is_the_wall_oscillator() {
        let m = sphere(0.0075);
        let c = Column::new(vec![0.0075], vec![m], K, G);
        let w = (K / m).sqrt();
        for got in [c.top_frequency(), c.lowest_frequency(), c.frequencies()[0]] {
            assert!((got - w).abs() <= 4.0 * f64::EPSILON * w, "{got} vs {w}");
        }
    }

    /// Two disks: expanding `det([[2k - l m0, -k], [-k, k - l m1]]) = 0` gives
    /// `m0 m1 l^2 - k (m0 + 2 m1) l + k^2 = 0`, so
    /// `l = k ((m0 + 2 m1) -+ sqrt(m0^2 + 4 m1^2)) / (2 m0 m1)`
    /// (`(m0 + 2 m1)^2 - 4 m0 m1 = m0^2 + 4 m1^2`); the smaller root from the product
    /// `k^2/(m0 m1)` without cancellation.
    #[test]
    fn two_disks_are_the_two_mass_formula() {
        for (r0, r1) in [(0.005, 0.01), (0.0075, 0.0075), (0.01, 0.005)] {
            let (m0, m1) = (sphere(r0), sphere(r1));
            let c = Column::new(vec![r0, r1], vec![m0, m1], K, G);
            let big = K * ((m0 + 2.0 * m1) + (m0 * m0 + 4.0 * m1 * m1).sqrt()) / (2.0 * m0 * m1);
            let small = K * K / (m0 * m1) / big;
            let w = c.frequencies();
            assert!((w[0] - small.sqrt()).abs() <= 8.0 * f64::EPSILON * w[0]);
            assert!((w[1] - big.sqrt()).abs() <= 8.0 * f64::EPSILON * w[1]);
            assert_eq!(c.lowest_frequency(), w[0]);
            assert_eq!(c.top_frequency(), w[1]);
        }
        // Equal masses: l = (3 -+ sqrt 5) k / (2 m).
        let m = sphere(0.0075);
        let c = Column::new(vec![0.0075; 2], vec![m; 2], K, G);
        let w = c.frequencies();
        for (got, l) in w.iter().zip([3.0 - 5f64.sqrt(), 3.0 + 5f64.sqrt()]) {
            let want = (l * K / (2.0 * m)).sqrt();
            assert!((got - want).abs() <= 8.0 * f64::EPSILON * want);
        }
    }

    /// Equal masses: the fixed-free chain of `n` masses, whose modes
    /// `u_i = sin((i + 1) theta)` satisfy the interior rows `(2 - l m/k) u_i = u_{i-1} + u_{i+1}`
    /// with `l = (4k/m) sin^2(theta/2)`, the floor row by `u_{-1} = sin 0 = 0`, and the top row
    /// `(1 - l m/k) u_{n-1} = u_{n-2}` iff `u_n = u_{n-1}`, i.e.
    /// `theta = (2j + 1) pi / (2n + 1)`.
    #[test]
    fn equal_disks_are_the_fixed_free_chain() {
        let m = sphere(0.006);
        for n in 1..=7 {
            let c = Column::new(vec![0.006; n], vec![m; n], K, G);
            let w = c.frequencies();
            for (j, got) in w.iter().enumerate() {
                let theta = (2 * j + 1) as f64 * PI / (2 * n + 1) as f64;
                let want = 2.0 * (K / m).sqrt() * (0.5 * theta).sin();
                assert!(
                    (got - want).abs() <= 16.0 * f64::EPSILON * w[n - 1],
                    "n {n} mode {j}: {got} vs {want}"
                );
            }
        }
    }

    /// The five different disks: each `omega^2` zeroes `det(K - omega^2 M)` (a sign change of
    /// the unscaled pencil's determinant across it), and the eigenvalues sum to
    /// `trace(M^-1 K) = sum K_ii / m_i` and multiply to `det K / det M = k^n / prod m_i`.
    #[test]
    fn five_disks_solve_the_pencil() {
        let c = column();
        let w = c.frequencies();
        let l: Vec<f64> = w.iter().map(|w| w * w).collect();
        for pair in l.windows(2) {
            assert!(pair[0] < pair[1], "distinct and ascending: {l:?}");
        }
        for &li in &l {
            let (below, above) = (
                pencil_determinant(&c, li * (1.0 - 1e-12)),
                pencil_determinant(&c, li * (1.0 + 1e-12)),
            );
            assert!(below * above < 0.0, "no root at {li}: {below}, {above}");
        }
        let k = c.stiffness();
        let trace: f64 = k.diag.iter().zip(&c.masses).map(|(d, m)| d / m).sum();
        assert!((l.iter().sum::<f64>() - trace).abs() <= 1e-13 * trace);
        let log_det: f64 =
            c.len() as f64 * c.kn.ln() - c.masses.iter().map(|m| m.ln()).sum::<f64>();
        let log_prod: f64 = l.iter().map(|l| l.ln()).sum();
        assert!((log_prod - log_det).abs() <= 1e-12 * log_det.abs());
        assert_eq!(c.lowest_frequency(), w[0]);
        assert_eq!(c.top_frequency(), w[c.len() - 1]);
    }

    /// The decay rate is minus the real part of the slower root of `s^2 + gamma s + omega^2`
    /// (checked by substitution, over- and under-damped). Over-damped, with
    /// `x = 4 omega^2/gamma^2 <= 1`, the rate is `(gamma/2)(1 - sqrt(1 - x))`, and
    /// `x/2 <= 1 - sqrt(1 - x) <= x` (`1 - x <= sqrt(1 - x) <= 1 - x/2`), so it lies in
    /// `[omega^2/gamma, 2 omega^2/gamma]`. The column's modes at Table 4-1's damping are all
    /// over-damped (`beta omega_0 >= 2`), and the slowest is no faster than any one mode.
    #[test]
    fn decay_rates_are_the_slow_roots() {
        for (omega, gamma) in [(546.0, 1e4), (546.0, 1092.0), (546.0, 3.0), (10.0, 0.0)] {
            let rate = decay_rate(omega, gamma);
            if gamma >= 2.0 * omega {
                let s = -rate;
                let residual = s * s + gamma * s + omega * omega;
                assert!(residual.abs() <= 1e-12 * omega * omega, "{omega} {gamma}");
                let w2g = omega * omega / gamma;
                assert!(rate >= w2g * (1.0 - 1e-15) && rate <= 2.0 * w2g * (1.0 + 1e-15));
            } else {
                assert_eq!(rate, 0.5 * gamma);
            }
        }
        let c = column();
        let (beta, alpha) = (0.15, 3.0);
        let slowest = c.slowest_decay_rate(beta, alpha);
        assert!(beta * c.lowest_frequency() >= 2.0);
        for w in c.frequencies() {
            let gamma = beta * w * w + alpha;
            assert!(slowest <= decay_rate(w, gamma));
        }
        let floor = c
            .frequencies()
            .iter()
            .map(|w| w * w / (beta * w * w + alpha))
            .fold(f64::INFINITY, f64::min);
        assert!(
            slowest >= floor * (1.0 - 1e-15) && slowest <= 2.0 * floor,
            "{slowest}"
        );
    }

    /// The Sturm count agrees with the eigenvalues it finds, and a zero pivot is handled: the
    /// 2x2 `[[1, 1], [1, 1]]` has eigenvalues 0 and 2, and `x = 1` zeroes the first pivot.
    #[test]
    fn sturm_count_handles_a_zero_pivot() {
        let a = SymTridiagonal {
            diag: vec![1.0, 1.0],
            off: vec![1.0],
        };
        assert_eq!(a.count_below(1.0), 1);
        assert_eq!(a.count_below(-0.5), 0);
        assert_eq!(a.count_below(2.5), 2);
        let l = a.eigenvalues();
        assert!(l[0].abs() <= 4.0 * f64::EPSILON && (l[1] - 2.0).abs() <= 4.0 * f64::EPSILON);
    }
}
