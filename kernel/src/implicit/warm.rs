//! What the implicit solve carries from step to step: the half-step velocities before the
//! current one, the stage solutions of the last solve, and the estimate of the last step's
//! error. From them it takes its starting guesses and its stopping tolerance.
//!
//! **Error estimate.** With `q0 = V^{n-1/2}` and the two velocities before it, `q1`, `q2`,
//! the quadratic through them extrapolates to `g = 3 q0 - 3 q1 + q2`, whose error is the third
//! difference `q+ - g = h^3 q''' + O(h^4)`: the size of the step's own local error (the
//! scheme's leading term is a multiple of `h^3` times third derivatives), measured on the
//! trajectory actually taken, in the kinetic-energy norm `|.|_M`. A solve stopped at a
//! fraction [`ETA`] of it adds less than that fraction to the step's error: the solver's
//! error stays below the scheme's at every dt, so the observed order is the scheme's.
//!
//! **Starting guesses.** A stage's solution `Y_i` approximates the motion over the step at
//! the stage's abscissa `c_i`; from one step to the next it moves as the velocity does,
//! `Y_i(n) - Y_i(n-1) = (1 - c_i) D1 + c_i D2 + O(h^3)` with `D1 = q0 - q1` the last
//! increment and `D2 = g - q0` the next one extrapolated (the linear interpolation of the
//! increments at `c_i`). So the guess starts a solve an `O(h^3)` distance from its solution,
//! about the error estimate itself, and the solve needs only the iterations that reduce it by
//! [`ETA`].

/// The stopping tolerance as a share of the last step's error estimate (module doc).
pub const ETA: f64 = 0.1;

/// The tolerance reads the smallest error estimate of this many last steps (module doc).
pub const RECENT: usize = 4;

/// The solver's state between steps, as data: what a checkpoint saves so that a resumed run
/// takes the steps an uninterrupted one takes, to the bit. Vectors hold `(v_x, v_y, omega)`
/// per disk.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolverHistory {
    /// The half-step velocities before the current one, the latest first: up to two.
    pub earlier: Vec<Vec<[f64; 3]>>,
    /// The stage solutions of the last step, when that step solved (none after a step of the
    /// explicit midpoint rule, or before the first solve).
    pub stages: Vec<Vec<[f64; 3]>>,
    /// The velocity the damping acted at over the last step, `qeff` (empty before the first).
    pub effective: Vec<[f64; 3]>,
    /// The last step's error estimate `|q+ - g|_M` (module doc), once three velocities were
    /// known.
    pub error: Option<f64>,
    /// The error estimates of the steps before the last, the latest first: up to
    /// [`RECENT`] - 1 of them.
    pub recent: Vec<f64>,
    /// The last step's velocity change `|q+ - q-|_M`.
    pub increment: Option<f64>,
}

impl SolverHistory {
    /// Bytes its vectors hold.
    pub fn heap_bytes(&self) -> crate::memory::Bytes {
        self.earlier
            .iter()
            .chain(&self.stages)
            .chain([&self.effective])
            .map(crate::memory::of)
            .sum::<crate::memory::Bytes>()
            + crate::memory::of(&self.earlier)
            + crate::memory::of(&self.stages)
    }

    /// Whether it fits a simulation of `n` disks (every vector of length `n`, at most two
    /// earlier velocities, and no stages or three, each empty (a stage the method does not
    /// have) or of length `n`).
    pub fn fits(&self, n: usize) -> bool {
        self.earlier.len() <= 2
            && (self.stages.is_empty() || self.stages.len() == 3)
            && self.earlier.iter().all(|v| v.len() == n)
            && self.stages.iter().all(|v| v.is_empty() || v.len() == n)
            && (self.effective.is_empty() || self.effective.len() == n)
            && self.recent.len() < RECENT
            && self.recent.iter().all(|e| e.is_finite() && *e >= 0.0)
            && [self.error, self.increment]
                .iter()
                .all(|e| e.is_none_or(|e| e.is_finite() && e >= 0.0))
    }

    /// Forgets everything (a simulation whose state was set from outside).
    pub fn clear(&mut self) {
        self.earlier.clear();
        self.stages.clear();
        self.effective.clear();
        self.error = None;
        self.recent.clear();
        self.increment = None;
    }

    /// The guess for stage `stage` at abscissa `c` from the velocity before the step `q0`,
    /// written to `out`; `false` (and `out` untouched) without the history it needs.
    pub(super) fn guess(
        &self,
        stage: usize,
        c: f64,
        q0: &[[f64; 3]],
        out: &mut Vec<[f64; 3]>,
    ) -> bool {
        let ([q1, q2], Some(y)) = (self.earlier.as_slice(), self.stages.get(stage)) else {
            return false;
        };
        if y.len() != q0.len() {
            return false;
        }
        shifted(y, c, q0, (q1, q2), out);
        true
    }

    /// The smallest error estimate of the last [`RECENT`] steps (`None` before the first).
    pub fn smallest_recent_error(&self) -> Option<f64> {
        self.error
            .map(|e| self.recent.iter().copied().fold(e, f64::min))
    }

    /// The prediction of this step's `qeff` from the last one's, written to `out`:
    /// `qeff(n-1) + D1 + (D1 - D0)/2`, the stage guesses combined with the method's weights
    /// (`sum b_i c_i = 1/2` for every second-order method), an `O(h^3)` distance from the
    /// step's `qeff`; `false` (and `out` untouched) without the history it needs.
    pub(super) fn predict_effective(&self, q0: &[[f64; 3]], out: &mut Vec<[f64; 3]>) -> bool {
        let [q1, q2] = self.earlier.as_slice() else {
            return false;
        };
        if self.effective.len() != q0.len() {
            return false;
        }
        shifted(&self.effective, 0.5, q0, (q1, q2), out);
        true
    }

    /// Ends a step from `q0` to `q_plus` (`mass` the kinetic-energy weights `(m, m, I)`):
    /// records its velocity change, and its error estimate when two earlier velocities are
    /// known, then keeps `q0` as the latest earlier velocity.
    pub(super) fn end_step(
        &mut self,
        q0: &[[f64; 3]],
        (q_plus, effective): (&[[f64; 3]], &[[f64; 3]]),
        mass: &[[f64; 3]],
    ) {
        self.effective.clear();
        self.effective.extend_from_slice(effective);
        let (q0f, qf, mf) = (
            q0.as_flattened(),
            q_plus.as_flattened(),
            mass.as_flattened(),
        );
        let d2: f64 = q0f
            .iter()
            .zip(qf)
            .zip(mf)
            .map(|((q0, q), m)| m * (q - q0) * (q - q0))
            .sum();
        self.increment = Some(d2.sqrt());
        if let [q1, q2] = self.earlier.as_slice() {
            let earlier = q1.as_flattened().iter().zip(q2.as_flattened());
            let e2: f64 = q0f
                .iter()
                .zip(qf)
                .zip(mf)
                .zip(earlier)
                .map(|(((q0, q), m), (q1, q2))| {
                    let miss = q - (3.0 * (q0 - q1) + q2);
                    m * miss * miss
                })
                .sum();
            if let Some(e) = self.error {
                self.recent.insert(0, e);
                self.recent.truncate(RECENT - 1);
            }
            self.error = Some(e2.sqrt());
        }
        let mut latest = if self.earlier.len() == 2 {
            self.earlier.pop().expect("two earlier velocities")
        } else {
            Vec::new()
        };
        latest.clear();
        latest.extend_from_slice(q0);
        self.earlier.insert(0, latest);
    }
}

/// `out = base + D1 + c (D1 - D0)` with `D1 = q0 - q1`, `D0 = q1 - q2`: `base`, a value of the
/// last step at abscissa `c`, moved with the velocity to this step (module doc).
fn shifted(
    base: &[[f64; 3]],
    c: f64,
    q0: &[[f64; 3]],
    (q1, q2): (&[[f64; 3]], &[[f64; 3]]),
    out: &mut Vec<[f64; 3]>,
) {
    out.resize(q0.len(), [0.0; 3]);
    let earlier = q1.as_flattened().iter().zip(q2.as_flattened());
    for (((out, b), q0), (q1, q2)) in out
        .as_flattened_mut()
        .iter_mut()
        .zip(base.as_flattened())
        .zip(q0.as_flattened())
        .zip(earlier)
    {
        let d1 = q0 - q1;
        *out = b + d1 + c * (d1 - (q1 - q2));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a cubic trajectory `q(t) = a + b t + c t^2 + d t^3` the estimate is the third
    /// difference `6 d h^3` exactly (in the M-norm), and the guess for a stage that moves with
    /// the trajectory, `Y(n) = q(t_n + c h)`, misses it by exactly `3 c (1 + c) d h^3` (the
    /// cubic terms of the module's interpolation, expanded by hand): nothing at `c = 0`, the
    /// estimate itself at `c = 1`.
    #[test]
    fn the_estimate_is_the_third_difference_and_the_guess_misses_by_its_cubic_term() {
        let (a, b, c, d) = (0.1, -0.3, 2.0, 5.0);
        let q = |t: f64| a + t * (b + t * (c + t * d));
        let h = 1e-3;
        let mass = vec![[2.0, 2.0, 0.5]];
        let mut history = SolverHistory::default();
        let vector = |t: f64| vec![[q(t), -q(t), 0.5 * q(t)]];
        for n in 0..3 {
            let t = n as f64 * h;
            history.end_step(&vector(t), (&vector(t + h), &vector(t + 0.5 * h)), &mass);
        }
        let norm = (2.0f64 + 2.0 + 0.25 * 0.5).sqrt();
        let expected = 6.0 * d * h.powi(3) * norm;
        let got = history.error.expect("three velocities were known");
        assert!(
            (got - expected).abs() <= 1e-6 * expected,
            "{got} vs {expected}"
        );
        // The history holds q(2h) and q(h); the next step starts from the last q_plus, q(3h).
        let t0 = 3.0 * h;
        for abscissa in [0.0, 0.5, 1.0] {
            history.stages = vec![vector(t0 - h + abscissa * h); 3];
            let mut out = Vec::new();
            assert!(history.guess(1, abscissa, &vector(t0), &mut out));
            let miss = out[0][0] - q(t0 + abscissa * h);
            let cubic = -3.0 * abscissa * (1.0 + abscissa) * d * h.powi(3);
            assert!(
                (miss - cubic).abs() <= 1e-6 * h.powi(3),
                "{abscissa}: {miss} vs {cubic}"
            );
        }
    }

    /// Without two earlier velocities and the stages there is no guess; the history fits only
    /// simulations of its size.
    #[test]
    fn no_guess_without_the_history_and_fits_checks_sizes() {
        let mut history = SolverHistory::default();
        let mut out = vec![[9.0; 3]];
        assert!(!history.guess(0, 0.5, &[[0.0; 3]], &mut out));
        assert_eq!(out, vec![[9.0; 3]]);
        history.end_step(&[[0.0; 3]], (&[[1.0; 3]], &[[0.5; 3]]), &[[1.0; 3]]);
        assert!(history.fits(1) && !history.fits(2));
        history.stages = vec![vec![[0.0; 3]]; 2];
        assert!(!history.fits(1));
    }
}
