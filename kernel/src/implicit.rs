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

/// Relative residual `|r| <= TOLERANCE |b|` at which conjugate gradients stop.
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
    diag: Vec<[f64; 3]>,
    r: Vec<[f64; 3]>,
    z: Vec<[f64; 3]>,
    p: Vec<[f64; 3]>,
    ap: Vec<[f64; 3]>,
}

/// `out += C q` over the active dashpots (`c_n` for unclamped, `c_t` for sticking contacts).
fn add_damping(contacts: &[DampedContact], cn: f64, ct: f64, q: &[[f64; 3]], out: &mut [[f64; 3]]) {
    for c in contacts {
        let cn = if c.forces.clamped { 0.0 } else { cn * c.weight };
        let ct = if c.forces.sliding { 0.0 } else { ct * c.weight };
        if cn == 0.0 && ct == 0.0 {
            continue;
        }
        let i = c.i as usize;
        let qi = q[i];
        let qj = if c.j == WALL {
            [0.0; 3]
        } else {
            q[c.j as usize]
        };
        let dvx = qj[0] - qi[0];
        let dvy = qj[1] - qi[1];
        let dvn = dvx * c.n.x + dvy * c.n.y;
        let dvt = dvx * c.t.x + dvy * c.t.y + qi[2] * c.ri + qj[2] * c.rj;
        // Dashpot force on i is D = cn dvn n + ct dvt t, torque -ct dvt r_i; C q is minus that.
        let (dn, dt) = (cn * dvn, ct * dvt);
        let fx = dn * c.n.x + dt * c.t.x;
        let fy = dn * c.n.y + dt * c.t.y;
        out[i][0] -= fx;
        out[i][1] -= fy;
        out[i][2] += dt * c.ri;
        if c.j != WALL {
            let j = c.j as usize;
            out[j][0] += fx;
            out[j][1] += fy;
            out[j][2] += dt * c.rj;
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
    contacts: &'a [DampedContact],
    mass: &'a [f64],
    inertia: &'a [f64],
    scale: f64,
    half_h: f64,
    cn: f64,
    ct: f64,
}

impl Operator<'_> {
    fn apply(&self, q: &[[f64; 3]], out: &mut [[f64; 3]]) {
        out.fill([0.0; 3]);
        add_damping(self.contacts, self.cn, self.ct, q, out);
        for (k, o) in out.iter_mut().enumerate() {
            let m = self.mass[k] * self.scale;
            let i = self.inertia[k] * self.scale;
            *o = [
                m * q[k][0] + self.half_h * o[0],
                m * q[k][1] + self.half_h * o[1],
                i * q[k][2] + self.half_h * o[2],
            ];
        }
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
        for c in self.contacts {
            let cn = if c.forces.clamped {
                0.0
            } else {
                self.cn * c.weight
            } * self.half_h;
            let ct = if c.forces.sliding {
                0.0
            } else {
                self.ct * c.weight
            } * self.half_h;
            let d = [
                cn * c.n.x * c.n.x + ct * c.t.x * c.t.x,
                cn * c.n.y * c.n.y + ct * c.t.y * c.t.y,
            ];
            let i = c.i as usize;
            diag[i][0] += d[0];
            diag[i][1] += d[1];
            diag[i][2] += ct * c.ri * c.ri;
            if c.j != WALL {
                let j = c.j as usize;
                diag[j][0] += d[0];
                diag[j][1] += d[1];
                diag[j][2] += ct * c.rj * c.rj;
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
    /// `omega_out`. Returns the number of conjugate-gradient iterations.
    pub fn solve(&mut self, s: &Solve, vel_out: &mut [Vec2], omega_out: &mut [f64]) -> usize {
        let n = s.mass.len();
        let op = Operator {
            contacts: &self.contacts,
            mass: s.mass,
            inertia: s.inertia,
            scale: 1.0 + 0.5 * s.alpha * s.h,
            half_h: 0.5 * s.h,
            cn: s.cn,
            ct: s.ct,
        };
        let keep = 1.0 - 0.5 * s.alpha * s.h;
        // b = M (1 - alpha h/2) q- - h/2 C q- + h F.
        let q0: Vec<[f64; 3]> = (0..n)
            .map(|k| [s.vel[k].x, s.vel[k].y, s.omega[k]])
            .collect();
        let mut b = vec![[0.0; 3]; n];
        add_damping(&self.contacts, s.cn, s.ct, &q0, &mut b);
        for k in 0..n {
            let (m, i) = (s.mass[k], s.inertia[k]);
            b[k] = [
                m * keep * q0[k][0] - 0.5 * s.h * b[k][0] + s.h * s.force[k].x,
                m * keep * q0[k][1] - 0.5 * s.h * b[k][1] + s.h * s.force[k].y,
                i * keep * q0[k][2] - 0.5 * s.h * b[k][2] + s.h * s.torque[k],
            ];
        }
        op.diagonal(&mut self.diag);
        // Start from the undamped-contact update (exact when no dashpot is active).
        let mut x: Vec<[f64; 3]> = (0..n)
            .map(|k| [0, 1, 2].map(|c| b[k][c] / self.diag[k][c]))
            .collect();
        self.ap.resize(n, [0.0; 3]);
        op.apply(&x, &mut self.ap);
        self.r.clear();
        self.r
            .extend((0..n).map(|k| [0, 1, 2].map(|c| b[k][c] - self.ap[k][c])));
        self.z.clear();
        self.z
            .extend((0..n).map(|k| [0, 1, 2].map(|c| self.r[k][c] / self.diag[k][c])));
        self.p.clone_from(&self.z);
        let target = TOLERANCE * dot(&b, &b).sqrt();
        let mut rz = dot(&self.r, &self.z);
        let mut iterations = 0;
        while dot(&self.r, &self.r).sqrt() > target && iterations < 10 * (3 * n + 1) {
            op.apply(&self.p, &mut self.ap);
            let step = rz / dot(&self.p, &self.ap);
            for (k, xk) in x.iter_mut().enumerate() {
                for (c, xkc) in xk.iter_mut().enumerate() {
                    *xkc += step * self.p[k][c];
                    self.r[k][c] -= step * self.ap[k][c];
                    self.z[k][c] = self.r[k][c] / self.diag[k][c];
                }
            }
            let rz_next = dot(&self.r, &self.z);
            let ratio = rz_next / rz;
            rz = rz_next;
            for (pk, zk) in self.p.iter_mut().zip(&self.z) {
                for (pkc, zkc) in pk.iter_mut().zip(zk) {
                    *pkc = zkc + ratio * *pkc;
                }
            }
            iterations += 1;
        }
        for ((v, w), q) in vel_out.iter_mut().zip(omega_out.iter_mut()).zip(&x) {
            *v = Vec2::new(q[0], q[1]);
            *w = q[2];
        }
        iterations
    }
}
