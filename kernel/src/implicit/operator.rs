//! The dashpot operator of one solve: the active dashpots as compact links, and the matrix
//! `A = M (1 + a alpha h) + a h C` of a stage applied to a vector, matrix-free over them.

use crate::math::Vec2;

use super::contact::{DampedContact, WALL};

/// One active dashpot of a solve, with its coefficients already weighted and scaled by the
/// stage's `a h`: the compact form the conjugate-gradient loop reads (56 bytes, a third of a
/// [`DampedContact`]: the tangent is formed from the normal, and no status branches).
#[derive(Clone, Copy, Debug)]
pub(super) struct Link {
    pub i: u32,
    pub j: u32,
    pub n: Vec2,
    pub ri: f64,
    pub rj: f64,
    /// `a h c_n` (0 while clamped), `a` the stage's implicit weight.
    pub cn: f64,
    /// `a h c_t` (0 while sliding).
    pub ct: f64,
}

impl Link {
    /// The link of `c` with its statuses, its coefficients times `scale`, or `None` when
    /// neither dashpot acts.
    pub fn of(c: &DampedContact, scale: f64, cn: f64, ct: f64) -> Option<Self> {
        let cn = if c.forces.clamped { 0.0 } else { cn * c.weight } * scale;
        let ct = if c.forces.sliding { 0.0 } else { ct * c.weight } * scale;
        (cn != 0.0 || ct != 0.0).then_some(Link {
            i: c.i,
            j: c.j,
            n: c.n,
            ri: c.ri,
            rj: c.rj,
            cn,
            ct,
        })
    }
}

/// `out += a h C q` over the links (scaled by `a h`); returns `q . a h C q`, the sum over the
/// links of `c_n dV_n^2 + c_t dV_t^2` (`C = sum_c B_c^T diag(c_n, c_t) B_c`, `B_c q` the
/// contact's relative velocity), formed on the way.
///
/// The dashpot force on i is `D = c_n dV_n n + c_t dV_t t` with torque `-c_t dV_t r_i`
/// (thesis 3.5, relative velocity of j with respect to i,
/// [`crate::contact::RelativeVelocity::between`] written out with `t = (n_y, -n_x)`,
/// [`crate::math::tangent_of`]); `C q` is minus that force on i and plus it on j.
///
/// The links come as the contact passes make them, the pairs (sorted by i) before the walls:
/// the two runs are summed by their own loops, neither testing for a wall. Along the pairs a
/// disk's own links follow one another, so its sum is carried in registers along them and
/// stored once (no link of the run has `j == i`), instead of each link loading the sum the one
/// before had just stored, which held the loop at the store's latency.
pub(super) fn add_damping(links: &[Link], q: &[[f64; 3]], out: &mut [[f64; 3]]) -> f64 {
    let pairs = links.partition_point(|l| l.j != WALL);
    debug_assert!(
        links[pairs..].iter().all(|l| l.j == WALL),
        "pairs before walls"
    );
    add_pair_damping(&links[..pairs], q, out) + add_wall_damping(&links[pairs..], q, out)
}

/// The relative velocity `(dV_n, dV_t)` at a link of disk `i` with the body moving with
/// `(vj, wj)`, and the dashpot forces `(c_n dV_n, c_t dV_t)` (module doc of [`add_damping`]).
#[inline(always)]
fn link_forces(l: &Link, qi: [f64; 3], (vj, wj): (Vec2, f64)) -> ([f64; 2], [f64; 2]) {
    let t = crate::math::tangent_of(l.n);
    let dv = vj - Vec2::new(qi[0], qi[1]);
    let normal = dv.dot(&l.n);
    let tangential = dv.dot(&t) + qi[2] * l.ri + wj * l.rj;
    ([normal, tangential], [l.cn * normal, l.ct * tangential])
}

fn add_pair_damping(links: &[Link], q: &[[f64; 3]], out: &mut [[f64; 3]]) -> f64 {
    let Some(first) = links.first() else {
        return 0.0;
    };
    let mut at = first.i as usize;
    let mut sum = out[at];
    let mut dissipation = 0.0;
    for l in links {
        let i = l.i as usize;
        if i != at {
            out[at] = sum;
            (at, sum) = (i, out[i]);
        }
        let j = l.j as usize;
        debug_assert_ne!(j, i);
        let qj = q[j];
        let ([normal, tangential], [dn, dt]) =
            link_forces(l, q[i], (Vec2::new(qj[0], qj[1]), qj[2]));
        dissipation += dn * normal + dt * tangential;
        let t = crate::math::tangent_of(l.n);
        let fx = dn * l.n.x + dt * t.x;
        let fy = dn * l.n.y + dt * t.y;
        sum[0] -= fx;
        sum[1] -= fy;
        sum[2] += dt * l.ri;
        out[j][0] += fx;
        out[j][1] += fy;
        out[j][2] += dt * l.rj;
    }
    out[at] = sum;
    dissipation
}

fn add_wall_damping(links: &[Link], q: &[[f64; 3]], out: &mut [[f64; 3]]) -> f64 {
    let mut dissipation = 0.0;
    for l in links {
        let i = l.i as usize;
        let ([normal, tangential], [dn, dt]) = link_forces(l, q[i], (Vec2::zeros(), 0.0));
        dissipation += dn * normal + dt * tangential;
        let t = crate::math::tangent_of(l.n);
        let o = &mut out[i];
        o[0] -= dn * l.n.x + dt * t.x;
        o[1] -= dn * l.n.y + dt * t.y;
        o[2] += dt * l.ri;
    }
    dissipation
}

/// The operator `A = M s + a h C` of a stage (`s = 1 + a alpha h`).
pub(super) struct Operator<'a> {
    pub links: &'a [Link],
    /// `(m, m, I)` per disk.
    pub mass: &'a [[f64; 3]],
    /// `s`.
    pub scale: f64,
}

impl Operator<'_> {
    /// `out = A q`; returns `q . A q` (the mass part summed as it is written, the damping
    /// part by [`add_damping`]).
    pub fn apply(&self, q: &[[f64; 3]], out: &mut [[f64; 3]]) -> f64 {
        let mut inertial = 0.0;
        for ((o, q), m) in out.iter_mut().zip(q).zip(self.mass) {
            for c in 0..3 {
                o[c] = self.scale * m[c] * q[c];
                inertial += q[c] * o[c];
            }
        }
        inertial + add_damping(self.links, q, out)
    }

    /// The reciprocal of A's diagonal, for the Jacobi preconditioner.
    pub fn inverse_diagonal(&self, diag: &mut Vec<[f64; 3]>) {
        diag.resize(self.mass.len(), [0.0; 3]);
        for (d, m) in diag
            .as_flattened_mut()
            .iter_mut()
            .zip(self.mass.as_flattened())
        {
            *d = self.scale * m;
        }
        for l in self.links {
            let t = crate::math::tangent_of(l.n);
            let d = [
                l.cn * l.n.x * l.n.x + l.ct * t.x * t.x,
                l.cn * l.n.y * l.n.y + l.ct * t.y * t.y,
            ];
            let i = l.i as usize;
            diag[i][0] += d[0];
            diag[i][1] += d[1];
            diag[i][2] += l.ct * l.ri * l.ri;
            if l.j != WALL {
                let j = l.j as usize;
                diag[j][0] += d[0];
                diag[j][1] += d[1];
                diag[j][2] += l.ct * l.rj * l.rj;
            }
        }
        for d in diag.as_flattened_mut() {
            *d = 1.0 / *d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::contact::relative_velocity;
    use super::*;
    use proptest::prelude::*;

    /// A link between `i` and `j` (or a wall) at the angle `a`, with both dashpots.
    fn link((i, j, a, c): (u32, Option<u32>, f64, f64)) -> Link {
        let n = Vec2::new(a.cos(), a.sin());
        Link {
            i,
            j: j.unwrap_or(WALL),
            n,
            ri: 0.005 + 0.001 * f64::from(i % 5),
            rj: j.map_or(0.0, |j| 0.005 + 0.001 * f64::from(j % 5)),
            cn: c,
            ct: 0.3 * c,
        }
    }

    proptest! {
        /// [`add_damping`] with a disk's sum carried along its run of links gives, to the bit,
        /// what adding every link into memory in turn gives, each link's force formed by the
        /// kernel's one relative-velocity formula ([`relative_velocity`]): over links in the
        /// order the passes make them (pairs sorted by (i, j), then each wall's disks) and in
        /// any other.
        #[test]
        fn carried_sums_give_the_bits_of_link_by_link_sums(
            pairs in prop::collection::vec((0..12u32, 1..12u32, -3.2..3.2f64, 0.01..5.0f64), 0..60),
            walls in prop::collection::vec((0..12u32, -3.2..3.2f64, 0.01..5.0f64), 0..12),
            sorted in any::<bool>(),
            q in prop::collection::vec(prop::array::uniform3(-2.0..2.0f64), 13),
            start in prop::collection::vec(prop::array::uniform3(-1.0..1.0f64), 13),
        ) {
            let mut links: Vec<Link> = pairs
                .into_iter()
                .map(|(i, d, a, c)| link((i, Some(i + d), a, c)))
                .collect();
            if sorted {
                links.sort_by_key(|l| (l.i, l.j));
            }
            links.extend(walls.into_iter().map(|(i, a, c)| link((i, None, a, c))));
            let n = 24;
            let q: Vec<[f64; 3]> = q.iter().cycle().take(n).copied().collect();
            let mut carried: Vec<[f64; 3]> = start.iter().cycle().take(n).copied().collect();
            let mut one_by_one = carried.clone();
            add_damping(&links, &q, &mut carried);
            for l in &links {
                let t = crate::math::tangent_of(l.n);
                let (i, dv) = (l.i as usize, relative_velocity(&q, l.i, l.j, l.ri, l.rj, (l.n, t)));
                let (dn, dt) = (l.cn * dv.normal, l.ct * dv.tangential);
                let (fx, fy) = (dn * l.n.x + dt * t.x, dn * l.n.y + dt * t.y);
                one_by_one[i][0] -= fx;
                one_by_one[i][1] -= fy;
                one_by_one[i][2] += dt * l.ri;
                if l.j != WALL {
                    let j = l.j as usize;
                    one_by_one[j][0] += fx;
                    one_by_one[j][1] += fy;
                    one_by_one[j][2] += dt * l.rj;
                }
            }
            let bits = |v: &[[f64; 3]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            prop_assert_eq!(bits(&carried), bits(&one_by_one));
        }
    }
}
