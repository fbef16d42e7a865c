//! Exact solution of the kernel's discrete central-difference cycle
//! (thesis section 3.7) for the linear one-degree-of-freedom contact.
//!
//! The kernel computes, for `n = 0, 1, 2, ...`, with `x_n` the overlap and
//! `u_n = v_{n-1/2}` the half-step velocity before step `n`:
//!
//! * `a_n = -omega^2 x_n - gamma u_n + phi` (`omega^2 = k/m`, `gamma = c/m`,
//!   `phi = f/m`; the dashpot reads the lagged `u_n`),
//! * `v_{n+1/2} = ((1 - alpha dt/2) u_n + dt a_n) / (1 + alpha dt/2)` (global
//!   damping `alpha` on the mean of the two half-step velocities, thesis 3.7),
//! * `x_{n+1} = x_n + dt v_{n+1/2}`, `u_{n+1} = v_{n+1/2}`.
//!
//! Derived here: this is the affine map `s_{n+1} = A s_n + b`, `s = (x, u)`,
//! with `D = 1 + alpha dt/2`, `P = 1 - alpha dt/2`,
//!
//! `A = [[1 - omega^2 dt^2/D, dt (P - gamma dt)/D], [-omega^2 dt/D, (P - gamma dt)/D]]`,
//! `b = (dt^2 phi/D, dt phi/D)`,
//!
//! whose fixed point is `s* = (phi/omega^2, 0) = (f/k, 0)`, so
//! `s_n = s* + A^{n-n0} (s_{n0} - s*)` exactly. The wall (thesis 5.1.1) is
//! `m` the particle mass, `f = m g`, `x_0 = 0`, `u_0 = 0`; the collision
//! (5.1.2) is `m = mu`, `f = 0`, and at `n = 0` the disks only touch, so
//! `s_1 = (v0 dt, v0)` ([`Start::Thesis`]).

mod eigen;
mod mat2;
mod recurrence;

pub use eigen::Eigenvalues;
pub use mat2::Mat2;
pub use recurrence::{LinearRecurrence, State};

/// How the first step from touching (`x(0) = 0`, velocity `v(0)`) is taken;
/// both give the state at `n = 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// The thesis's convention: `u_0 := v(0)` and a full first step. At
    /// `n = 0` the bodies only touch, so no contact force acts:
    /// `u_1 = ((1 - alpha dt/2) v(0) + dt phi)/(1 + alpha dt/2)`, `x_1 = dt u_1`.
    /// Because `v(0)` is really `v(0)`, not `v(-dt/2)`, this start shifts
    /// the discrete phase by half a step: even undamped it is only first
    /// order accurate in `dt` (derived and checked in the tests).
    Thesis,
    /// Half-step start: `v_{1/2} = v(0) + (dt/2) a_0` with the continuous
    /// acceleration at touch `a_0 = phi - (gamma + alpha) v(0)` (dashpot and
    /// global damping at `v(0)`), `x_1 = dt v_{1/2}`.
    HalfStep,
}

/// Synchronous velocity `v_n = (v_{n-1/2} + v_{n+1/2})/2` (thesis 3.7, the
/// velocity the global damping acts on).
pub fn synchronous_velocity(before: f64, after: f64) -> f64 {
    0.5 * (before + after)
}

impl LinearRecurrence {
    /// `A^p` by binary exponentiation.
    pub fn matrix_power(&self, p: u64) -> Mat2 {
        mat2::power(&self.matrix(), p)
    }

    /// `s* + power (s0 - s*)`.
    fn propagate(&self, s0: State, power: &Mat2) -> State {
        let star = self.fixed_point();
        let [ex, eu] = mat2::apply(power, [s0.x - star.x, s0.u - star.u]);
        State {
            x: star.x + ex,
            u: star.u + eu,
        }
    }

    /// State at step `n >= n0` from the state `s0` at `n0`, with `A^{n-n0}`
    /// by repeated squaring (module doc).
    pub fn state_at(&self, n0: u64, s0: State, n: u64) -> State {
        assert!(n >= n0, "state_at: n < n0");
        self.propagate(s0, &self.matrix_power(n - n0))
    }

    /// As [`Self::state_at`], with `A^{n-n0}` from its eigenvalues
    /// ([`Self::matrix_power_eigen`]).
    pub fn state_at_eigen(&self, n0: u64, s0: State, n: u64) -> State {
        assert!(n >= n0, "state_at_eigen: n < n0");
        self.propagate(s0, &self.matrix_power_eigen(n - n0))
    }

    /// State at `n = 1` after starting from touch (`x(0) = 0`) with velocity `v0`.
    pub fn start(&self, convention: Start, v0: f64) -> State {
        let dt = self.dt;
        let u1 = match convention {
            Start::Thesis => ((1.0 - 0.5 * self.alpha * dt) * v0 + dt * self.f_over_m) / self.d(),
            Start::HalfStep => {
                let a0 = self.f_over_m - (self.c_over_m + self.alpha) * v0;
                v0 + 0.5 * dt * a0
            }
        };
        State { x: dt * u1, u: u1 }
    }
}

#[cfg(test)]
mod tests;
