//! Implicit dashpots: the contact dashpots and the global damping are solved over the contact
//! graph each step, which removes both the thesis scheme's half-step lag (first order) and the
//! dashpot's bound on the time step.
//!
//! With generalised velocities q = (v, omega) per disk, the dashpots of the active contacts
//! give a force `-C q` with C symmetric positive semi-definite (a contact with relative velocity
//! `dV_n`, `dV_t` dissipates `c_n dV_n^2 + c_t dV_t^2 >= 0`); with the global damping the
//! damping matrix is `K = C + alpha M`. Over a velocity step h the springs, gravity and external
//! forces F are held at the step's midpoint (the leapfrog), so the velocity obeys the linear
//! system `M q' = F - K q`. Two one-step methods for it are offered ([`Damping`]):
//!
//! - **Trapezoidal** (`Damping::Trapezoidal`): `M (q+ - q-) = h (F - K qbar)`,
//!   `qbar = (q- + q+)/2`, i.e. `(M + h/2 K) q+ = (M - h/2 K) q- + h F`. Second order and
//!   A-stable, but per mode of `z = h lambda` (`lambda` an eigenvalue of `M^-1 K`) its factor
//!   `(1 - z/2)/(1 + z/2)` tends to -1: a strongly damped relative velocity flips sign every
//!   step instead of dying out (a head-on collision at beta = 10 s restitutes 0.74 at
//!   dt = 1e-5 s where the exact value is ~1e-7).
//! - **L-stable** (`Damping::LStable`, the second-order scheme's default): a three-stage,
//!   stiffly accurate SDIRK method with the repeated diagonal `gamma = (3 + sqrt 3)/6`,
//!
//!   `(M + gamma h K) Y_i = M q- + h sum_{j<i} a_ij (F - K Y_j) + gamma h F`, `q+ = Y3`,
//!
//!   `a_21 = -gamma`, `a_31 = (1 - sqrt 3)/2`, `a_32 = 1/sqrt 3` (so `a_3j` and `gamma` sum
//!   to 1), and `M (q+ - q-) = h (F - K qeff)` with `qeff = a_31 Y1 + a_32 Y2 + gamma Y3`,
//!   the velocity the dashpots and the global damping act at over the step. Every stage
//!   solves with the same symmetric positive definite matrix. Per mode of `z = h lambda >= 0`
//!   (`lambda >= 0` an eigenvalue of `M^-1 K`, real because K is symmetric and M positive)
//!   the velocity factor is
//!
//!   `R(z) = (1 + (3 gamma - 1) z)/(1 + gamma z)^3 = 1 - z + z^2/2 + 0.192 z^3 + ...`
//!
//!   (second order against `e^-z = 1 - z + z^2/2 - z^3/6 + ...`), with `0 < R(z) <= 1` for
//!   every `z >= 0` and `R -> 0` as `z -> infinity` (L-stable), so a strongly damped
//!   relative velocity decays monotonically, as the exact one does. Why this method:
//!   * a factor that turns negative lets a no-tension contact go: the relative velocity
//!     overshoots to separating within the step and the clamp releases it. The two-stage
//!     L-stable SDIRK of TR-BDF2's stability function (`gamma = 1 - 1/sqrt 2`) dips to
//!     `R = -0.21`: head-on at beta = 10 s, dt = 1e-5 s (z = 8.8) it restitutes 0.19 where
//!     the exact value is ~1e-7;
//!   * of the stiffly accurate SDIRK methods of second order with one repeated diagonal, the
//!     two-stage ones are L-stable for `gamma = 1 -+ 1/sqrt 2` only, and only the larger keeps
//!     `R >= 0`, with the error constant 1.37 (the trapezoidal rule's is 1/12). With three
//!     stages, `R = (1 + (3 gamma - 1) z + (3 gamma^2 - 3 gamma + 1/2) z^2)/(1 + gamma z)^3`;
//!     `R >= 0` needs `gamma >= (3 + sqrt 3)/6`, where the `z^2` coefficient vanishes and the
//!     error constant `|1/6 - 3 gamma/2 + 3 gamma^2 - gamma^3|` = 0.359 is smallest. Its
//!     matrix is stiffer than the trapezoidal rule's by `gamma/(1/2)` = 1.58 (the two-stage
//!     method's by 3.41), so three solves cost about what the two-stage method's two did.
//!
//!   With F held constant over the step the stage times play no part: the step is exactly
//!   `q+ = q* + R(h M^-1 K) (q- - q*)` about the terminal velocity `K q* = F`.
//!
//! Each solve is conjugate gradients with a Jacobi preconditioner, matrix-free over the contact
//! list (deterministic: fixed order, fixed tolerance).
//!
//! The no-tension clamp and the Coulomb limit depend on the dashpot force and so on the
//! solution: the statuses (clamped, sliding) are first predicted with the lagged velocity, then
//! corrected from the dashpots at `qeff` (`qbar` for the trapezoidal rule) and the system
//! re-solved until they no longer change (an active-set iteration, at most
//! [`MAX_STATUS_ROUNDS`] rounds).

use crate::contact::{ContactForces, Motion, RelativeVelocity};
use crate::math::Vec2;
use crate::Damping;

/// The SDIRK diagonal `gamma = (3 + sqrt 3)/6` of [`Damping::LStable`] (module doc): the
/// smallest for which the three-stage second-order L-stable factor never turns negative.
pub const GAMMA: f64 = 0.5 + SQRT_3 / 6.0;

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
    /// Relative velocity (normal, tangential) of j with respect to i for generalised
    /// velocities `q` (as [`ImplicitDamping::effective`] holds them).
    #[inline(always)]
    pub fn relative(&self, q: &[[f64; 3]]) -> (f64, f64) {
        let dv = relative_velocity(q, self.i, self.j, self.ri, self.rj, (self.n, self.t));
        (dv.normal, dv.tangential)
    }
}

/// [`RelativeVelocity::between`] bodies `i` and `j` (or [`WALL`]) of radii `ri`, `rj` at the
/// generalised velocities `q` (`(v_x, v_y, omega)` per disk).
#[inline(always)]
fn relative_velocity(
    q: &[[f64; 3]],
    i: u32,
    j: u32,
    ri: f64,
    rj: f64,
    frame: (Vec2, Vec2),
) -> RelativeVelocity {
    let motion = |k: u32, r: f64| {
        let q = q[k as usize];
        Motion {
            vel: Vec2::new(q[0], q[1]),
            omega: q[2],
            r,
        }
    };
    let j = if j == WALL {
        Motion::AT_REST
    } else {
        motion(j, rj)
    };
    RelativeVelocity::between(motion(i, ri), j, frame, true)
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

/// One active dashpot of a solve, with its coefficients already weighted and scaled by the stage's `a h`:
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
    /// `a h c_n` (0 while clamped), `a` the stage's implicit weight.
    cn: f64,
    /// `a h c_t` (0 while sliding).
    ct: f64,
}

impl Link {
    /// The link of `c` with its statuses, its coefficients times `scale`, or `None` when
    /// neither dashpot acts.
    fn of(c: &DampedContact, scale: f64, cn: f64, ct: f64) -> Option<Self> {
        let cn = if c.forces.clamped { 0.0 } else { cn * c.weight } * scale;
        let ct = if c.forces.sliding { 0.0 } else { ct * c.weight } * scale;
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

/// `out += a h C q` over the links (scaled by `a h`).
///
/// The dashpot force on i is `D = c_n dV_n n + c_t dV_t t` with torque `-c_t dV_t r_i`
/// (thesis 3.5, relative velocity of j with respect to i); `C q` is minus that force on i and
/// plus it on j.
///
/// The links come sorted by i, so a disk's own links follow one another: its sum is carried in
/// registers along them and stored once (the same additions in the same order, so the same
/// bits; no link of the run has `j == i`), instead of each link loading the sum the one before
/// had just stored, which held the loop at the store's latency.
fn add_damping(links: &[Link], q: &[[f64; 3]], out: &mut [[f64; 3]]) {
    let Some(first) = links.first() else {
        return;
    };
    let mut at = first.i as usize;
    let mut sum = out[at];
    for l in links {
        let i = l.i as usize;
        if i != at {
            out[at] = sum;
            (at, sum) = (i, out[i]);
        }
        let dv = relative_velocity(q, l.i, l.j, l.ri, l.rj, (l.n, l.t));
        let dn = l.cn * dv.normal;
        let dt = l.ct * dv.tangential;
        let fx = dn * l.n.x + dt * l.t.x;
        let fy = dn * l.n.y + dt * l.t.y;
        sum[0] -= fx;
        sum[1] -= fy;
        sum[2] += dt * l.ri;
        if l.j != WALL {
            let j = l.j as usize;
            debug_assert_ne!(j, i);
            out[j][0] += fx;
            out[j][1] += fy;
            out[j][2] += dt * l.rj;
        }
    }
    out[at] = sum;
}

fn dot(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| x[0] * y[0] + x[1] * y[1] + x[2] * y[2])
        .sum()
}

/// The operator `A = M (1 + a alpha h) + a h C` of a stage.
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

/// The data of one step's velocity solve.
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

/// One linear solve of a method (module doc): `(M + a h K) y = M q- + s h F - h K e`, with
/// `e` a combination of the earlier stages' solutions (`q-/2` for the trapezoidal rule).
#[derive(Clone, Copy, Debug)]
struct Stage {
    /// `a`: the implicit weight.
    implicit: f64,
    /// `s`: the share of the step's forces.
    force: f64,
}

/// `sqrt(3)`, to the last bit (checked in the tests).
const SQRT_3: f64 = 1.732_050_807_568_877_2;

/// The L-stable method's lower Butcher coefficients `a_ij`, `j < i` (module doc):
/// `a_21 = -gamma`, `a_31 = (1 - sqrt 3)/2`, `a_32 = 1/sqrt 3`.
const SDIRK_LOWER: [[f64; 2]; 3] = [
    [0.0, 0.0],
    [-GAMMA, 0.0],
    [0.5 * (1.0 - SQRT_3), 1.0 / SQRT_3],
];

/// The conjugate-gradient vectors of one solve.
#[derive(Clone, Debug, Default)]
struct Workspace {
    b: Vec<[f64; 3]>,
    /// Reciprocal of A's diagonal (the Jacobi preconditioner).
    diag: Vec<[f64; 3]>,
    r: Vec<[f64; 3]>,
    p: Vec<[f64; 3]>,
    ap: Vec<[f64; 3]>,
}

/// The implicit solve's state, reused between steps.
#[derive(Clone, Debug, Default)]
pub struct ImplicitDamping {
    /// The contacts of the current step.
    pub contacts: Vec<DampedContact>,
    links: Vec<Link>,
    q0: Vec<[f64; 3]>,
    /// The stages' solutions `Y_i` ([`Damping::LStable`]; the last is `q+`), or `q+` alone.
    stages: [Vec<[f64; 3]>; 3],
    /// The earlier stages' combination `e` of the current stage.
    explicit: Vec<[f64; 3]>,
    /// The velocity the damping acted at: `qeff` or `qbar` (module doc).
    effective: Vec<[f64; 3]>,
    work: Workspace,
}

/// `out = sum_j w_j y_j` over the given vectors.
fn combine(out: &mut Vec<[f64; 3]>, terms: &[(f64, &[[f64; 3]])]) {
    let n = terms[0].1.len();
    out.clear();
    out.extend(
        (0..n).map(|k| [0, 1, 2].map(|c| terms.iter().map(|(w, y)| w * y[k][c]).sum::<f64>())),
    );
}

impl ImplicitDamping {
    /// Bytes its contacts and work vectors hold on the heap.
    pub(crate) fn heap_bytes(&self) -> crate::memory::Bytes {
        use crate::memory::of;
        let w = &self.work;
        of(&self.contacts)
            + of(&self.links)
            + [
                &self.q0,
                &self.explicit,
                &self.effective,
                &w.b,
                &w.diag,
                &w.r,
                &w.p,
                &w.ap,
            ]
            .into_iter()
            .chain(&self.stages)
            .map(of)
            .sum::<crate::memory::Bytes>()
    }

    /// Solves for `q+` with the contacts' current statuses by the method `damping`
    /// ([`Damping::Trapezoidal`] or [`Damping::LStable`]); the solution is then in
    /// [`Self::next`] and the velocity the damping acted at in [`Self::effective`]. Returns the
    /// number of conjugate-gradient iterations. With `again`, the statuses of a few contacts
    /// changed since the last solve of the same step, whose solutions are then the starting
    /// guesses.
    pub fn solve(&mut self, s: &Solve, damping: Damping, again: bool) -> usize {
        let n = s.mass.len();
        self.q0.clear();
        self.q0
            .extend((0..n).map(|k| [s.vel[k].x, s.vel[k].y, s.omega[k]]));
        let mut iterations = 0;
        if damping == Damping::LStable {
            self.links_for(s, GAMMA);
            for (i, lower) in SDIRK_LOWER.into_iter().enumerate() {
                let (done, rest) = self.stages.split_at_mut(i);
                let stage = Stage {
                    implicit: GAMMA,
                    force: GAMMA + lower.iter().take(i).sum::<f64>(),
                };
                // e = sum_{j<i} a_ij Y_j (none for the first stage).
                let explicit = match done {
                    [] => None,
                    [y1] => {
                        combine(&mut self.explicit, &[(lower[0], y1)]);
                        Some(self.explicit.as_slice())
                    }
                    [y1, y2, ..] => {
                        combine(&mut self.explicit, &[(lower[0], y1), (lower[1], y2)]);
                        Some(self.explicit.as_slice())
                    }
                };
                let start = done.last().map_or(self.q0.as_slice(), |y| y.as_slice());
                iterations += solve_stage(
                    &mut self.work,
                    &self.links,
                    s,
                    stage,
                    &self.q0,
                    explicit,
                    start,
                    again,
                    &mut rest[0],
                );
            }
            // qeff = sum_j b_j Y_j with b the last row (stiffly accurate).
            let [y1, y2, y3] = &self.stages;
            let b = SDIRK_LOWER[2];
            combine(&mut self.effective, &[(b[0], y1), (b[1], y2), (GAMMA, y3)]);
        } else {
            self.links_for(s, 0.5);
            combine(&mut self.explicit, &[(0.5, &self.q0)]);
            let stage = Stage {
                implicit: 0.5,
                force: 1.0,
            };
            let [.., next] = &mut self.stages;
            iterations += solve_stage(
                &mut self.work,
                &self.links,
                s,
                stage,
                &self.q0,
                Some(&self.explicit),
                &self.q0,
                again,
                next,
            );
            combine(&mut self.effective, &[(0.5, &self.q0), (0.5, next)]);
        }
        iterations
    }

    /// The solution `q+` of the last [`Self::solve`], `(v_x, v_y, omega)` per disk.
    pub fn next(&self) -> &[[f64; 3]] {
        &self.stages[2]
    }

    /// The velocity the dashpots and the global damping acted at in the last solve (module
    /// doc), `(v_x, v_y, omega)` per disk: `M (q+ - q-) = h (F - K effective)`.
    pub fn effective(&self) -> &[[f64; 3]] {
        &self.effective
    }

    /// The contacts (to correct their statuses) and [`Self::effective`].
    pub fn contacts_and_effective(&mut self) -> (&mut [DampedContact], &[[f64; 3]]) {
        (&mut self.contacts, &self.effective)
    }

    /// The links of the active dashpots, scaled by `a h`.
    fn links_for(&mut self, s: &Solve, a: f64) {
        let scale = a * s.h;
        self.links.clear();
        self.links.extend(
            self.contacts
                .iter()
                .filter_map(|c| Link::of(c, scale, s.cn, s.ct)),
        );
    }
}

/// One stage (see [`Stage`]), `explicit` its `e` (none: 0): `x` holds the solution on return,
/// and on entry the starting guess when `warm` (and of the right length); otherwise the solve
/// starts from `start` (the previous stage's solution, or `q-`) plus the Jacobi estimate of the
/// increment. `links` are scaled by `stage.implicit h`.
#[allow(clippy::too_many_arguments)]
fn solve_stage(
    ws: &mut Workspace,
    links: &[Link],
    s: &Solve,
    stage: Stage,
    q0: &[[f64; 3]],
    explicit: Option<&[[f64; 3]]>,
    start: &[[f64; 3]],
    warm: bool,
    x: &mut Vec<[f64; 3]>,
) -> usize {
    let n = q0.len();
    let op = Operator {
        links,
        mass: s.mass,
        inertia: s.inertia,
        scale: 1.0 + stage.implicit * s.alpha * s.h,
    };
    // b = M q- + s h F - h alpha M e - h C e, the last term as (1/a) times the links.
    let global = s.alpha * s.h;
    let ratio = 1.0 / stage.implicit;
    let impulse = stage.force * s.h;
    ws.b.clear();
    ws.b.resize(n, [0.0; 3]);
    if let Some(e) = explicit {
        add_damping(links, e, &mut ws.b);
        for (k, bk) in ws.b.iter_mut().enumerate() {
            let (m, i) = (s.mass[k], s.inertia[k]);
            let (q, e) = (q0[k], e[k]);
            *bk = [
                m * (q[0] - global * e[0]) - ratio * bk[0] + impulse * s.force[k].x,
                m * (q[1] - global * e[1]) - ratio * bk[1] + impulse * s.force[k].y,
                i * (q[2] - global * e[2]) - ratio * bk[2] + impulse * s.torque[k],
            ];
        }
    } else {
        for (k, bk) in ws.b.iter_mut().enumerate() {
            let (m, i, q) = (s.mass[k], s.inertia[k], q0[k]);
            *bk = [
                m * q[0] + impulse * s.force[k].x,
                m * q[1] + impulse * s.force[k].y,
                i * q[2] + impulse * s.torque[k],
            ];
        }
    }
    op.diagonal(&mut ws.diag);
    // The preconditioner as reciprocals: the loop below multiplies instead of dividing.
    for d in &mut ws.diag {
        *d = d.map(|v| 1.0 / v);
    }
    // The stage's increment from its start: A (y - start) = b - A start, whose right side
    // holds only the stage's forces (the stopping rule's scale). A cold start adds its Jacobi
    // estimate to the start: a fifth fewer iterations on packing (j) than from D^-1 b.
    ws.ap.resize(n, [0.0; 3]);
    op.apply(start, &mut ws.ap);
    let increment =
        ws.b.iter()
            .zip(&ws.ap)
            .map(|(b, a)| (0..3).map(|c| (b[c] - a[c]).powi(2)).sum::<f64>())
            .sum::<f64>();
    if !(warm && x.len() == n) {
        x.clear();
        x.extend(
            (0..n).map(|k| {
                [0, 1, 2].map(|c| start[k][c] + (ws.b[k][c] - ws.ap[k][c]) * ws.diag[k][c])
            }),
        );
    }
    op.apply(x, &mut ws.ap);
    ws.r.clear();
    ws.r.extend((0..n).map(|k| [0, 1, 2].map(|c| ws.b[k][c] - ws.ap[k][c])));
    ws.p.clear();
    ws.p.extend((0..n).map(|k| [0, 1, 2].map(|c| ws.r[k][c] * ws.diag[k][c])));
    let target = (INCREMENT_TOLERANCE * INCREMENT_TOLERANCE * increment)
        .max(TOLERANCE * TOLERANCE * dot(&ws.b, &ws.b));
    let mut rz = dot(&ws.r, &ws.p);
    let mut rr = dot(&ws.r, &ws.r);
    let mut iterations = 0;
    while rr > target && iterations < 10 * (3 * n + 1) {
        let step = rz / op.apply(&ws.p, &mut ws.ap);
        // One pass: x += step p, r -= step A p, and the new r.z and r.r (z = D^-1 r is
        // formed on the fly and folded into p below).
        let (mut rz_next, mut rr_next) = (0.0, 0.0);
        // Zipped slices, not indexing: the loop then keeps its pointers in registers and
        // drops the bounds checks (the solve's own time about halved: 36 % of a step before,
        // 24 % after, a 1.5 s run 5.2 -> 4.1 s).
        for (((x, r), p), (ap, d)) in x
            .iter_mut()
            .zip(ws.r.iter_mut())
            .zip(&ws.p)
            .zip(ws.ap.iter().zip(&ws.diag))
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
        for ((p, r), d) in ws.p.iter_mut().zip(&ws.r).zip(&ws.diag) {
            for c in 0..3 {
                p[c] = r[c] * d[c] + ratio * p[c];
            }
        }
        iterations += 1;
    }
    iterations
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tableau's constants: `sqrt 3` correctly rounded (IEEE sqrt is), `gamma = (3 + sqrt 3)/6`, and the last row
    /// sums to 1 with `gamma` (stiffly accurate, consistent).
    #[test]
    fn tableau_constants() {
        assert_eq!(SQRT_3, 3f64.sqrt());
        assert!((GAMMA - (3.0 + 3f64.sqrt()) / 6.0).abs() <= f64::EPSILON);
        let [a31, a32] = SDIRK_LOWER[2];
        assert!((a31 + a32 + GAMMA - 1.0).abs() <= 2.0 * f64::EPSILON);
        assert_eq!(SDIRK_LOWER[1][0], -GAMMA);
    }

    use proptest::prelude::*;

    /// A link between `i` and `j` (or a wall) at the angle `a`, with both dashpots.
    fn link((i, j, a, c): (u32, Option<u32>, f64, f64)) -> Link {
        let n = Vec2::new(a.cos(), a.sin());
        Link {
            i,
            j: j.unwrap_or(WALL),
            n,
            t: crate::math::tangent_of(n),
            ri: 0.005 + 0.001 * f64::from(i % 5),
            rj: j.map_or(0.0, |j| 0.005 + 0.001 * f64::from(j % 5)),
            cn: c,
            ct: 0.3 * c,
        }
    }

    proptest! {
        /// [`add_damping`] with a disk's sum carried along its run of links gives, to the bit,
        /// what adding every link into memory in turn gives: over links in the order the
        /// passes make them (pairs sorted by (i, j), then each wall's disks) and in any other.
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
                let (i, dv) = (l.i as usize, relative_velocity(&q, l.i, l.j, l.ri, l.rj, (l.n, l.t)));
                let (dn, dt) = (l.cn * dv.normal, l.ct * dv.tangential);
                let (fx, fy) = (dn * l.n.x + dt * l.t.x, dn * l.n.y + dt * l.t.y);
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
