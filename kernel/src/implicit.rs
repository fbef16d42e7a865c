//! Implicit centred damping: the contact dashpots act at the mean velocity of the step, like
//! the thesis's global damping, which removes both the half-step lag (first order) and the
//! dashpot's bound on the stable time step.
//!
//! With generalised velocities q = (v, omega) per disk, the dashpots of the active contacts
//! give a force `-C q` with C symmetric positive semi-definite (a contact with relative velocity
//! `dV_n`, `dV_t` dissipates `c_n dV_n^2 + c_t dV_t^2 >= 0`). The centred update over a velocity
//! step h,
//!
//! `M (q+ - q-) = h (F - alpha M qbar - C qbar)`, `qbar = (q- + q+)/2`,
//!
//! is the linear system `(M (1 + alpha h/2) + h/2 C) q+ = M (1 - alpha h/2) q- - h/2 C q- + h F`,
//! symmetric positive definite, solved here by conjugate gradients with a Jacobi
//! preconditioner, matrix-free over the contact list (deterministic: fixed order, fixed
//! tolerance). F holds the springs, gravity and external forces.
//!
//! The no-tension clamp and the Coulomb limit depend on the dashpot force and so on q+: the
//! statuses (clamped, sliding) are first predicted with the lagged velocity, then corrected from
//! the solution and the system re-solved until they no longer change (an active-set iteration,
//! at most [`MAX_STATUS_ROUNDS`] rounds).

use crate::contact::ContactForces;
use crate::math::Vec2;

/// Marks a wall as body j of a contact.
pub const WALL: u32 = u32::MAX;

/// At most this many solves per step while contact statuses change.
pub const MAX_STATUS_ROUNDS: usize = 4;

/// Conjugate gradients stop at `|r| <= max(INCREMENT_TOLERANCE |b - A q-|, TOLERANCE |b|)`.
///
/// `b - A q-` is the residual of "nothing changes", i.e. the step's impulse, so the solve's
/// error is about this fraction of the step's velocity change. The scheme's own error is
/// larger at every step we use: its global error relative to the motion is of order
/// `(omega dT)^2`, 9e-8 at the smallest step of the convergence sweeps (omega dT = 3e-4), so
/// 1e-9 stays an order below it. Measuring against `|b|` alone, which holds the momentum,
/// solved moving packings' increments to 1e-11 or better for nothing: on packing (j) at
/// dT = 1e-4 s the increment rule takes 17 iterations per solve instead of 19.
pub const INCREMENT_TOLERANCE: f64 = 1e-9;

/// The floor of the stopping rule relative to `|b|` (see [`INCREMENT_TOLERANCE`]), for steps
/// whose impulse vanishes (a packing at rest).
pub const TOLERANCE: f64 = 1e-13;

/// A contact whose dashpots are solved implicitly, with what its limits need.
#[derive(Clone, Copy, Debug)]
pub struct DampedContact {
    /// Body i.
    pub i: u32,
    /// Body j, or [`WALL`].
    pub j: u32,
    /// Contact normal, from i to j.
    pub n: Vec2,
    /// Contact tangent.
    pub t: Vec2,
    /// Overlap, m.
    pub overlap: f64,
    /// Radius of i.
    pub ri: f64,
    /// Radius of j (0 for a wall).
    pub rj: f64,
    /// Trial normal spring (history plus increment).
    pub f_n: f64,
    /// Trial tangential spring.
    pub f_t: f64,
    /// Position of the contact's history in the store's list for the next step.
    pub slot: usize,
    /// Share of the step over which the dashpots act: 1, except on the step a contact starts
    /// with [`crate::Onset::Overlap`], where it is `1/2 + overlap / (|dV_n| dT)` (see
    /// [`onset_weight`]).
    pub weight: f64,
    /// The applied forces and statuses of the current round.
    pub forces: ContactForces,
}

impl DampedContact {
    /// Relative velocity (normal, tangential) of j with respect to i for velocities `v`, `w`.
    #[inline(always)]
    pub fn relative(&self, v: &[Vec2], w: &[f64]) -> (f64, f64) {
        let i = self.i as usize;
        let (vj, wj) = if self.j == WALL {
            (Vec2::zeros(), 0.0)
        } else {
            (v[self.j as usize], w[self.j as usize])
        };
        let dv = vj - v[i];
        (
            dv.dot(&self.n),
            dv.dot(&self.t) + w[i] * self.ri + wj * self.rj,
        )
    }
}

/// The dashpot weight of a contact first detected with `overlap` while closing at `dv_n < 0`.
///
/// The leapfrog impulse of step n covers `[t_n - dT/2, t_n + dT/2]`. A contact that started at
/// `t_c = t_n - overlap / |dV_n|` (linear estimate) had its dashpot acting from `t_c`, so the
/// dashpot impulse of this step should span `t_n + dT/2 - t_c`, i.e. a fraction
/// `1/2 + overlap / (|dV_n| dT)` of the step, in [1/2, 3/2]. Without it the jump of the dashpot
/// force at the onset costs an O(c dV dT) impulse error: first order in dT.
pub fn onset_weight(overlap: f64, dv_n: f64, dt: f64) -> f64 {
    if dv_n >= 0.0 || dt == 0.0 {
        return 1.0;
    }
    (0.5 + overlap / (-dv_n * dt)).clamp(0.5, 1.5)
}

/// Conjugate-gradient workspace, reused between steps.
#[derive(Clone, Debug, Default)]
pub struct ImplicitDamping {
    /// The contacts of the current step.
    pub contacts: Vec<DampedContact>,
    links: Vec<Link>,
    q0: Vec<[f64; 3]>,
    b: Vec<[f64; 3]>,
    x: Vec<[f64; 3]>,
    /// Reciprocal of A's diagonal (the Jacobi preconditioner).
    diag: Vec<[f64; 3]>,
    r: Vec<[f64; 3]>,
    p: Vec<[f64; 3]>,
    ap: Vec<[f64; 3]>,
}

/// One active dashpot of a solve, with its coefficients already weighted and scaled by h/2:
/// the compact form the conjugate-gradient loop reads (72 bytes, half a [`DampedContact`], and
/// no status branches). With the fused passes, the start and the stopping rule below it took a
/// 3 s packing (j) run at dT = 1e-4 s from 13-15 s to 9 s wall (same background load).
#[derive(Clone, Copy, Debug)]
struct Link {
    i: u32,
    j: u32,
    n: Vec2,
    t: Vec2,
    ri: f64,
    rj: f64,
    /// `h/2 c_n` (0 while clamped).
    cn: f64,
    /// `h/2 c_t` (0 while sliding).
    ct: f64,
}

impl Link {
    /// The link of `c` with its statuses, or `None` when neither dashpot acts.
    fn of(c: &DampedContact, half_h: f64, cn: f64, ct: f64) -> Option<Self> {
        let cn = if c.forces.clamped { 0.0 } else { cn * c.weight } * half_h;
        let ct = if c.forces.sliding { 0.0 } else { ct * c.weight } * half_h;
        (cn != 0.0 || ct != 0.0).then_some(Link {
            i: c.i,
            j: c.j,
            n: c.n,
            t: c.t,
            ri: c.ri,
            rj: c.rj,
            cn,
            ct,
        })
    }
}

/// `out += (h/2) C q` over the links.
///
/// The dashpot force on i is `D = c_n dV_n n + c_t dV_t t` with torque `-c_t dV_t r_i`
/// (thesis 3.5, relative velocity of j with respect to i); `C q` is minus that force on i and
/// plus it on j.
fn add_damping(links: &[Link], q: &[[f64; 3]], out: &mut [[f64; 3]]) {
    for l in links {
        let i = l.i as usize;
        let qi = q[i];
        let qj = if l.j == WALL {
            [0.0; 3]
        } else {
            q[l.j as usize]
        };
        let dvx = qj[0] - qi[0];
        let dvy = qj[1] - qi[1];
        let dn = l.cn * (dvx * l.n.x + dvy * l.n.y);
        let dt = l.ct * (dvx * l.t.x + dvy * l.t.y + qi[2] * l.ri + qj[2] * l.rj);
        let fx = dn * l.n.x + dt * l.t.x;
        let fy = dn * l.n.y + dt * l.t.y;
        out[i][0] -= fx;
        out[i][1] -= fy;
        out[i][2] += dt * l.ri;
        if l.j != WALL {
            let j = l.j as usize;
            out[j][0] += fx;
            out[j][1] += fy;
            out[j][2] += dt * l.rj;
        }
    }
}

fn dot(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| x[0] * y[0] + x[1] * y[1] + x[2] * y[2])
        .sum()
}

/// The operator `A = M' + h/2 C` of the module doc, `M' = M (1 + alpha h/2)`.
struct Operator<'a> {
    links: &'a [Link],
    mass: &'a [f64],
    inertia: &'a [f64],
    scale: f64,
}

impl Operator<'_> {
    /// `out = A q`; returns `q . A q`.
    fn apply(&self, q: &[[f64; 3]], out: &mut [[f64; 3]]) -> f64 {
        out.fill([0.0; 3]);
        add_damping(self.links, q, out);
        let mut q_aq = 0.0;
        for (k, o) in out.iter_mut().enumerate() {
            let m = self.mass[k] * self.scale;
            let i = self.inertia[k] * self.scale;
            *o = [m * q[k][0] + o[0], m * q[k][1] + o[1], i * q[k][2] + o[2]];
            q_aq += q[k][0] * o[0] + q[k][1] * o[1] + q[k][2] * o[2];
        }
        q_aq
    }

    /// Diagonal of A, for the Jacobi preconditioner.
    fn diagonal(&self, diag: &mut Vec<[f64; 3]>) {
        diag.clear();
        diag.extend(
            self.mass
                .iter()
                .zip(self.inertia)
                .map(|(m, i)| [m * self.scale, m * self.scale, i * self.scale]),
        );
        for l in self.links {
            let d = [
                l.cn * l.n.x * l.n.x + l.ct * l.t.x * l.t.x,
                l.cn * l.n.y * l.n.y + l.ct * l.t.y * l.t.y,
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
    }
}

/// The data of one centred solve.
pub struct Solve<'a> {
    /// Masses.
    pub mass: &'a [f64],
    /// Moments of inertia.
    pub inertia: &'a [f64],
    /// Velocities before the step, `q-`.
    pub vel: &'a [Vec2],
    /// Angular velocities before the step.
    pub omega: &'a [f64],
    /// Non-dashpot forces F (springs, gravity, external).
    pub force: &'a [Vec2],
    /// Non-dashpot torques.
    pub torque: &'a [f64],
    /// Global damping alpha.
    pub alpha: f64,
    /// Velocity step h.
    pub h: f64,
    /// Normal dashpot coefficient.
    pub cn: f64,
    /// Tangential dashpot coefficient.
    pub ct: f64,
}

impl ImplicitDamping {
    /// Solves for `q+` with the contacts' current statuses; writes it into `vel_out`,
    /// `omega_out`. Returns the number of conjugate-gradient iterations. With `again`, the
    /// statuses of a few contacts changed since the last solve of the same step, whose
    /// solution is then the starting guess.
    pub fn solve(
        &mut self,
        s: &Solve,
        again: bool,
        vel_out: &mut [Vec2],
        omega_out: &mut [f64],
    ) -> usize {
        let n = s.mass.len();
        let half_h = 0.5 * s.h;
        self.links.clear();
        self.links.extend(
            self.contacts
                .iter()
                .filter_map(|c| Link::of(c, half_h, s.cn, s.ct)),
        );
        let op = Operator {
            links: &self.links,
            mass: s.mass,
            inertia: s.inertia,
            scale: 1.0 + 0.5 * s.alpha * s.h,
        };
        let keep = 1.0 - 0.5 * s.alpha * s.h;
        // b = M (1 - alpha h/2) q- - h/2 C q- + h F.
        self.q0.clear();
        self.q0
            .extend((0..n).map(|k| [s.vel[k].x, s.vel[k].y, s.omega[k]]));
        let q0 = &self.q0;
        self.b.clear();
        self.b.resize(n, [0.0; 3]);
        add_damping(&self.links, q0, &mut self.b);
        for (k, bk) in self.b.iter_mut().enumerate() {
            let (m, i) = (s.mass[k], s.inertia[k]);
            *bk = [
                m * keep * q0[k][0] - bk[0] + s.h * s.force[k].x,
                m * keep * q0[k][1] - bk[1] + s.h * s.force[k].y,
                i * keep * q0[k][2] - bk[2] + s.h * s.torque[k],
            ];
        }
        op.diagonal(&mut self.diag);
        // The preconditioner as reciprocals: the loop below multiplies instead of dividing.
        for d in &mut self.diag {
            *d = d.map(|v| 1.0 / v);
        }
        // Start from q- plus the Jacobi estimate of the increment (A (q+ - q-) = b - A q-,
        // whose right side holds only the step's forces): a fifth fewer iterations on
        // packing (j) than starting from D^-1 b. A re-solve after status changes starts from
        // the last solution instead.
        self.ap.resize(n, [0.0; 3]);
        op.apply(q0, &mut self.ap);
        let impulse = self
            .b
            .iter()
            .zip(&self.ap)
            .map(|(b, a)| (0..3).map(|c| (b[c] - a[c]).powi(2)).sum::<f64>())
            .sum::<f64>();
        if !(again && self.x.len() == n) {
            self.x.clear();
            self.x.extend((0..n).map(|k| {
                [0, 1, 2].map(|c| q0[k][c] + (self.b[k][c] - self.ap[k][c]) * self.diag[k][c])
            }));
        }
        op.apply(&self.x, &mut self.ap);
        self.r.clear();
        self.r
            .extend((0..n).map(|k| [0, 1, 2].map(|c| self.b[k][c] - self.ap[k][c])));
        self.p.clear();
        self.p
            .extend((0..n).map(|k| [0, 1, 2].map(|c| self.r[k][c] * self.diag[k][c])));
        let target = (INCREMENT_TOLERANCE * INCREMENT_TOLERANCE * impulse)
            .max(TOLERANCE * TOLERANCE * dot(&self.b, &self.b));
        let mut rz = dot(&self.r, &self.p);
        let mut rr = dot(&self.r, &self.r);
        let mut iterations = 0;
        while rr > target && iterations < 10 * (3 * n + 1) {
            let step = rz / op.apply(&self.p, &mut self.ap);
            // One pass: x += step p, r -= step A p, and the new r.z and r.r (z = D^-1 r is
            // formed on the fly and folded into p below).
            let (mut rz_next, mut rr_next) = (0.0, 0.0);
            // Zipped slices, not indexing through `self`: the loop then keeps its pointers in
            // registers and drops the bounds checks (the solve's own time about halved: 36 % of a step
            // before, 24 % after, a 1.5 s run 5.2 -> 4.1 s).
            for (((x, r), p), (ap, d)) in self
                .x
                .iter_mut()
                .zip(self.r.iter_mut())
                .zip(&self.p)
                .zip(self.ap.iter().zip(&self.diag))
            {
                for c in 0..3 {
                    x[c] += step * p[c];
                    r[c] -= step * ap[c];
                    rz_next += r[c] * r[c] * d[c];
                    rr_next += r[c] * r[c];
                }
            }
            let ratio = rz_next / rz;
            (rz, rr) = (rz_next, rr_next);
            for ((p, r), d) in self.p.iter_mut().zip(&self.r).zip(&self.diag) {
                for c in 0..3 {
                    p[c] = r[c] * d[c] + ratio * p[c];
                }
            }
            iterations += 1;
        }
        for ((v, w), q) in vel_out.iter_mut().zip(omega_out.iter_mut()).zip(&self.x) {
            *v = Vec2::new(q[0], q[1]);
            *w = q[2];
        }
        iterations
    }
}
