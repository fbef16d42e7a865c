//! The map of one cycle of the kernel (the module doc of [`super`]): its state, its
//! coefficients, one step, and the affine map `s_{n+1} = A s_n + b` with its fixed point.

use super::mat2::Mat2;

/// State of the cycle at step `n`: overlap `x_n` and half-step velocity
/// `u_n = v_{n-1/2}`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Overlap `x_n` (m).
    pub x: f64,
    /// Half-step velocity `u_n = v_{n-1/2}` (m/s).
    pub u: f64,
}

/// The linear recurrence of the kernel's cycle (module doc), SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearRecurrence {
    /// `omega^2 = k/m` (1/s^2).
    pub omega2: f64,
    /// `gamma = c/m` (1/s), the dashpot per unit mass.
    pub c_over_m: f64,
    /// Global damping `alpha` (1/s), thesis 3.6–3.7.
    pub alpha: f64,
    /// `phi = f/m` (m/s^2), the constant force per unit mass.
    pub f_over_m: f64,
    /// Time step `dt` (s).
    pub dt: f64,
}

impl LinearRecurrence {
    /// `D = 1 + alpha dt/2`.
    pub(super) fn d(&self) -> f64 {
        1.0 + 0.5 * self.alpha * self.dt
    }

    /// `P - gamma dt = 1 - alpha dt/2 - gamma dt`.
    pub(super) fn p_minus_gamma_dt(&self) -> f64 {
        1.0 - 0.5 * self.alpha * self.dt - self.c_over_m * self.dt
    }

    /// One cycle exactly as the kernel performs it (module doc).
    pub fn step(&self, s: State) -> State {
        let a = -self.omega2 * s.x - self.c_over_m * s.u + self.f_over_m;
        let v = ((1.0 - 0.5 * self.alpha * self.dt) * s.u + self.dt * a) / self.d();
        State {
            x: s.x + self.dt * v,
            u: v,
        }
    }

    /// The one-step matrix `A` (module doc).
    pub fn matrix(&self) -> Mat2 {
        let (dt, d, pg) = (self.dt, self.d(), self.p_minus_gamma_dt());
        [
            [1.0 - self.omega2 * dt * dt / d, dt * pg / d],
            [-self.omega2 * dt / d, pg / d],
        ]
    }

    /// The offset `b = (dt^2 phi/D, dt phi/D)` (module doc).
    pub fn offset(&self) -> State {
        let v = self.dt * self.f_over_m / self.d();
        State {
            x: self.dt * v,
            u: v,
        }
    }

    /// Fixed point `s* = (phi/omega^2, 0) = (f/k, 0)`: with `u = 0` the
    /// acceleration `-omega^2 x + phi` must vanish (derived here).
    pub fn fixed_point(&self) -> State {
        State {
            x: self.f_over_m / self.omega2,
            u: 0.0,
        }
    }
}
