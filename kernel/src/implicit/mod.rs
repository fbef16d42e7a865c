//! Implicit dashpots: the contact dashpots and the global damping are solved over the contact
//! graph each step, which removes both the thesis scheme's half-step lag (first order) and the
//! dashpot's bound on the time step.
//!
//! With generalised velocities q = (v, omega) per disk, the dashpots of the active contacts
//! give a force `-C q` with C symmetric positive semi-definite (a contact with relative velocity
//! `dV_n`, `dV_t` dissipates `c_n dV_n^2 + c_t dV_t^2 >= 0`); with the global damping the
//! damping matrix is `K = C + alpha M`. Over a velocity step h the springs, gravity and external
//! forces F are held at the step's midpoint (the leapfrog), so the velocity obeys the linear
//! system `M q' = F - K q`. Every method below finds the velocity `qeff` the damping acts at
//! over the step, and the step is then the impulse balance
//!
//! `M (q+ - q-) = h (F - K qeff)`,
//!
//! with each contact's forces those of its law at `qeff` (springs, dashpots at the relative
//! velocity of `qeff`, the no-tension clamp, the Coulomb limit): momentum is conserved to
//! round-off and the energy books close whatever the accuracy of the solve, which only decides
//! where the dashpots acted. The methods ([`Damping`]):
//!
//! - **Trapezoidal** (`Damping::Trapezoidal`): `qeff = (q- + q+)/2`, i.e. `(M + h/2 K) q+ =
//!   (M - h/2 K) q- + h F`. Second order and A-stable, but per mode of `z = h lambda`
//!   (`lambda` an eigenvalue of `M^-1 K`) its factor `(1 - z/2)/(1 + z/2)` tends to -1: a
//!   strongly damped relative velocity flips sign every step instead of dying out (a head-on
//!   collision at beta = 10 s restitutes 0.74 at dt = 1e-5 s where the exact value is ~1e-7).
//! - **L-stable** (`Damping::LStable`, the second-order scheme's default): a three-stage,
//!   stiffly accurate SDIRK method with the repeated diagonal `gamma = (3 + sqrt 3)/6`,
//!
//!   `(M + gamma h K) Y_i = M q- + h sum_{j<i} a_ij (F - K Y_j) + gamma h F`, `q+ = Y3`,
//!
//!   `a_21 = -gamma`, `a_31 = (1 - sqrt 3)/2`, `a_32 = 1/sqrt 3` (so `a_3j` and `gamma` sum
//!   to 1), and `qeff = a_31 Y1 + a_32 Y2 + gamma Y3`. Every stage solves with the same
//!   symmetric positive definite matrix. Per mode of `z = h lambda >= 0` the velocity factor is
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
//!   **Where the damping is resolved the L-stable step solves nothing.** When the bound `z`
//!   on `h lambda_max(M^-1 K)` ([`bound`]) is at most [`RESOLVED`], the step is the explicit
//!   midpoint rule on the same system: `qeff = q- + h/2 M^-1 (F - K q-)` (the contacts'
//!   forces at `q-`, the lagged velocity the thesis scheme uses), then the impulse balance
//!   above at `qeff`. Its factor `R(z) = 1 - z + z^2/2` is second order with the error
//!   constant 1/6 (below the SDIRK's 0.359), positive for every z and within 0.02 of `e^-z`
//!   up to `z = 1/2`, where it is as close as the SDIRK factor; the contacts' statuses are
//!   those of their law at `qeff`, so no status needs correcting. It costs two passes over
//!   the contacts instead of the solves.
//!
//! **The solves.** A system of fewer than [`DIRECT_BELOW`] disks is solved directly
//! ([`direct`]: the stage matrix formed densely and factored once per round), every stage to
//! round-off. A larger one by conjugate gradients with a Jacobi preconditioner, matrix-free
//! over the contact list ([`cg`], deterministic: fixed order). They stop when the residual's
//! `M^-1` norm, a bound on the solution's error in the kinetic-energy norm, is below a share
//! [`ETA`] of the step's error estimate, the third difference of the half-step velocities
//! ([`warm`]), the smallest of the last [`warm::RECENT`] steps' (a transient's estimate lags
//! it by the three steps of the difference's stencil, and would loosen the solves just where
//! their errors enter the slow motion that carries them on): the solver's error stays a fraction
//! of the scheme's own at every dt; and at most [`CHANGE_SHARE`] of the last step's velocity
//! change, since where the step does not resolve the motion its third difference is as large
//! as the change and estimates nothing. They start from the last step's stage solutions moved with
//! the velocity, an `O(h^3)` distance from their solutions. Until three velocities are known
//! (the first steps) a solve starts cold and stops at [`COLD_TOLERANCE`] of its increment.
//! Below both, a floor of [`FLOOR`] times the size of the step's terms (the velocities, and the
//! impulse of the largest individual forces, not of their sum) keeps a state at rest, whose
//! forces cancel to round-off, from iterating on round-off.
//!
//! **Statuses.** The no-tension clamp and the Coulomb limit depend on the dashpot force and so
//! on the solution: the statuses (clamped, sliding) are first predicted, at the lagged velocity
//! in the contact pass, then at this step's `qeff` extrapolated from the last one's where the
//! history gives it (an `O(h^3)` guess: [`SolverHistory::predict_effective`]). After a solve
//! each contact's law is evaluated at `qeff`; where the forces it gives differ from those the
//! solve assumed (the impulse of the differences in the `M^-1` norm) by more than the step's
//! error estimate (the tolerance over [`ETA`]; the floor's, a direct solve's), the statuses are
//! corrected to the law's and the step solved again from the last round's solutions, at most
//! [`MAX_STATUS_ROUNDS`] rounds. The forces applied are the law's at the last `qeff` in every
//! case.

mod bound;
mod cg;
mod contact;
mod direct;
mod operator;
mod stages;
mod warm;

pub use contact::{onset_weight, DampedContact, WALL};
pub use stages::GAMMA;
pub use warm::{SolverHistory, ETA};

use crate::particles::Particles;
use crate::Damping;

use stages::{Stages, Start, StepSystem, Tolerance};

/// At most this many solves per step while the contacts' statuses need correcting.
pub const MAX_STATUS_ROUNDS: usize = 4;

/// The largest damping bound `z` (module doc, [`bound`]) at which the L-stable step takes the
/// explicit midpoint rule instead of its solves.
pub const RESOLVED: f64 = 0.5;

/// Until the solver's history is known, a solve stops at this share of its increment
/// `|b - A start|` (the residual of "nothing changes"): the scheme's global error relative to
/// the motion is of order `(omega dT)^2`, 9e-8 at the smallest step of the convergence sweeps
/// (omega dT = 3e-4), so 1e-9 stays an order below it.
pub const COLD_TOLERANCE: f64 = 1e-9;

/// A system of fewer disks is solved directly ([`direct`]): the stage matrix formed densely
/// and factored, every stage to round-off, and the statuses re-solved until they stand; the
/// explicit midpoint rule, the starting guesses and the tolerance are for larger systems,
/// where the conjugate gradients would cost more than they save.
pub const DIRECT_BELOW: usize = 8;

/// The floor of every stopping rule, as a share of the size of the step's terms (module doc).
pub const FLOOR: f64 = 1e-13;

/// A warm solve also stops no later than at this share of the last step's velocity change
/// `|q+ - q-|_M` (module doc): the third difference estimates the step's error only where the
/// step resolves the motion; where it does not (a stiff undamped spring net, an impact at
/// `z >> 1`) it is as large as the change itself, and a tenth of it let solver errors feed
/// slow undamped modes. Measured on the five net-pattern runs of the slope study that stopped
/// with a disk pushed through another under `ETA` alone: all five finish at 0.1 and at 0.03,
/// four of them stop at 0.3; 0.03 keeps a factor 3 from the last share that held, for about
/// 5 % more iterations than 0.1 (`tests/solver_tolerance.rs` keeps one of the five).
pub const CHANGE_SHARE: f64 = 0.03;

/// Counts of what the implicit steps did, since the simulation was built.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolverStats {
    /// Steps taken by an implicit method.
    pub steps: u64,
    /// Of them, steps of the explicit midpoint rule (no solve).
    pub midpoint_steps: u64,
    /// Solves (status rounds) over all steps.
    pub rounds: u64,
    /// Conjugate-gradient iterations over all solves and stages.
    pub iterations: u64,
}

/// The implicit step's state, reused between steps.
#[derive(Clone, Debug, Default)]
pub struct ImplicitDamping {
    /// What the steps did so far.
    pub stats: SolverStats,
    /// The contacts of the current step.
    pub contacts: Vec<DampedContact>,
    stages: Stages,
    history: SolverHistory,
    /// The velocity the damping acted at over the step: `qeff` (or `qbar`).
    pub(crate) effective: Vec<[f64; 3]>,
    /// Whether the current step solved (its stage solutions become the history's).
    solved: bool,
    /// `q-` of the current step.
    pub(crate) q0: Vec<[f64; 3]>,
    /// `(m, m, I)` per disk, and its reciprocal.
    pub(crate) mass: Vec<[f64; 3]>,
    pub(crate) inverse_mass: Vec<[f64; 3]>,
    /// The non-dashpot forces and torques of the current round (scratch between rounds).
    pub(crate) force: Vec<[f64; 3]>,
    /// Per-disk sums of the damping bound.
    pub(crate) scratch: Vec<f64>,
}

/// What a step's solve reads besides the contacts.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SolveInput<'a> {
    /// The particles at the step's start (masses, inertias).
    pub particles: &'a Particles,
    /// Global damping alpha, 1/s.
    pub alpha: f64,
    /// The velocity step h, s.
    pub h: f64,
    /// Normal dashpot coefficient.
    pub cn: f64,
    /// Tangential dashpot coefficient (0 without a tangential law).
    pub ct: f64,
}

impl ImplicitDamping {
    /// Bytes its contacts and work vectors hold on the heap.
    pub(crate) fn heap_bytes(&self) -> crate::memory::Bytes {
        use crate::memory::of;
        of(&self.contacts)
            + self.stages.heap_bytes()
            + self.history.heap_bytes()
            + [
                &self.q0,
                &self.mass,
                &self.inverse_mass,
                &self.force,
                &self.effective,
            ]
            .into_iter()
            .map(of)
            .sum::<crate::memory::Bytes>()
            + of(&self.scratch)
    }

    /// Starts a step from the particles' velocities `q-` (forgetting a history that does not
    /// fit them).
    pub(crate) fn begin(&mut self, p: &Particles) {
        let n = p.len();
        self.q0.clear();
        self.q0
            .extend(p.vel.iter().zip(&p.omega).map(|(v, w)| [v.x, v.y, *w]));
        if self.mass.len() != n {
            self.mass = (0..n)
                .map(|k| [p.mass[k], p.mass[k], p.inertia[k]])
                .collect();
            self.inverse_mass = self.mass.iter().map(|m| m.map(|v| 1.0 / v)).collect();
        }
        if !self.history.fits(n) {
            self.history.clear();
        }
        self.stages.direct = n < DIRECT_BELOW;
        self.solved = false;
    }

    /// Whether the step's system is solved directly ([`DIRECT_BELOW`]).
    pub(crate) fn direct(&self) -> bool {
        self.stages.direct
    }

    /// The bound `z` on the damping's stiffness over the step ([`bound`]).
    pub(crate) fn damping_bound(&mut self, s: &SolveInput) -> f64 {
        bound::damping_bound(
            &self.contacts,
            &self.inverse_mass,
            (s.cn, s.ct),
            (s.h, s.alpha),
            &mut self.scratch,
        )
    }

    /// The stopping tolerance of the step's solves in the `M^-1` norm of the residual (module
    /// doc), `floor` the floor for its terms.
    pub(crate) fn tolerance(&self, floor: f64) -> f64 {
        if self.stages.direct {
            return floor;
        }
        match self.history.smallest_recent_error() {
            Some(e) if self.history.earlier.len() == 2 => {
                let change = self.history.increment.unwrap_or(f64::INFINITY);
                (ETA * e).min(CHANGE_SHARE * change).max(floor)
            }
            _ => floor,
        }
    }

    /// Solves the step with the contacts' current statuses (round `round` of the step) by
    /// `damping` to the absolute `tolerance`; the velocity the damping acted at is then
    /// [`Self::effective`]. Returns the conjugate-gradient iterations.
    pub(crate) fn solve(
        &mut self,
        s: &SolveInput,
        damping: Damping,
        round: usize,
        tolerance: f64,
    ) -> usize {
        let warm = self.history.error.is_some() && self.history.earlier.len() == 2;
        let start = if round > 0 {
            Start::LastRound
        } else if warm && self.history.stages.len() == 3 {
            Start::History
        } else {
            Start::Cold
        };
        let tolerance = Tolerance {
            relative: if warm { 0.0 } else { COLD_TOLERANCE },
            absolute: tolerance,
        };
        let system = StepSystem {
            mass: &self.mass,
            inverse_mass: &self.inverse_mass,
            q0: &self.q0,
            force: &self.force,
            alpha: s.alpha,
            h: s.h,
            cn: s.cn,
            ct: s.ct,
        };
        self.solved = true;
        self.stats.rounds += 1;
        let iterations = self.stages.solve(
            &system,
            &self.contacts,
            damping,
            (tolerance, start),
            &self.history,
            &mut self.effective,
        );
        self.stats.iterations += iterations as u64;
        iterations
    }

    /// The velocity the damping acted at over the step (module doc), `(v_x, v_y, omega)` per
    /// disk: `M (q+ - q-) = h (F - K effective)`.
    pub fn effective(&self) -> &[[f64; 3]] {
        &self.effective
    }

    /// Ends the step at the velocities `q_plus`: the history records its error estimate and
    /// velocity, and keeps the stage solutions if the step solved.
    pub(crate) fn end_step(&mut self, q_plus: &[[f64; 3]]) {
        self.stats.steps += 1;
        self.stats.midpoint_steps += u64::from(!self.solved);
        if self.stages.direct {
            return;
        }
        self.history
            .end_step(&self.q0, (q_plus, &self.effective), &self.mass);
        if self.solved {
            self.history.stages.resize_with(3, Vec::new);
            for (kept, y) in self.history.stages.iter_mut().zip(&mut self.stages.y) {
                std::mem::swap(kept, y);
            }
        } else {
            self.history.stages.clear();
        }
    }

    /// This step's `qeff` predicted from the history ([`SolverHistory::predict_effective`])
    /// into `out`; `false` without the history it needs.
    pub(crate) fn predict_effective(&self, out: &mut Vec<[f64; 3]>) -> bool {
        self.history.predict_effective(&self.q0, out)
    }

    /// The solver's state between steps, as data ([`SolverHistory`]).
    pub fn history(&self) -> &SolverHistory {
        &self.history
    }

    /// Resumes from a saved solver state (a checkpoint's); one that does not fit the
    /// simulation is dropped at the next step.
    pub fn load_history(&mut self, history: SolverHistory) {
        self.history = history;
    }
}
