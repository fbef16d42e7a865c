//! The stages of one implicit step (module doc of [`super`]): the L-stable three-stage SDIRK
//! method or the trapezoidal rule, each stage a conjugate-gradient solve of
//! `(M + a h K) y = b` over the contact graph.

use crate::scheme::Damping;

use super::cg::{self, weighted_square, Workspace};
use super::contact::DampedContact;
use super::direct::Dense;
use super::operator::{add_damping, Link, Operator};
use super::warm::SolverHistory;

/// The SDIRK diagonal `gamma = (3 + sqrt 3)/6` of [`Damping::LStable`] (module doc): the
/// smallest for which the three-stage second-order L-stable factor never turns negative.
pub const GAMMA: f64 = 0.5 + 1.732_050_807_568_877_2 / 6.0;

/// `sqrt(3)`, to the last bit (checked in the tests).
const SQRT_3: f64 = 1.732_050_807_568_877_2;

/// The L-stable method's lower Butcher coefficients `a_ij`, `j < i` (module doc of
/// [`super`]): `a_21 = -gamma`, `a_31 = (1 - sqrt 3)/2`, `a_32 = 1/sqrt 3`.
const SDIRK_LOWER: [[f64; 2]; 3] = [
    [0.0, 0.0],
    [-GAMMA, 0.0],
    [0.5 * (1.0 - SQRT_3), 1.0 / SQRT_3],
];

/// The system of one step: `M q' = F - K q` over the velocity step `h`, `K = C + alpha M`.
pub(super) struct StepSystem<'a> {
    /// `(m, m, I)` per disk.
    pub mass: &'a [[f64; 3]],
    /// `(1/m, 1/m, 1/I)` per disk: the norm of the stopping rule ([`cg`]).
    pub inverse_mass: &'a [[f64; 3]],
    /// The velocities before the step, `q-`.
    pub q0: &'a [[f64; 3]],
    /// The non-dashpot forces F (springs, gravity, external) and torques, held over the step.
    pub force: &'a [[f64; 3]],
    /// Global damping alpha, 1/s.
    pub alpha: f64,
    /// The velocity step h, s.
    pub h: f64,
    /// Normal dashpot coefficient.
    pub cn: f64,
    /// Tangential dashpot coefficient (0 without a tangential law).
    pub ct: f64,
}

/// A solve's stopping rule: `|r|_{M^-1} <= max(relative |b - A start|_{M^-1}, absolute)`
/// per stage, `start` the stage's starting point before its guess (the previous stage's
/// solution, or `q-`); `relative = 0` skips the increment's measurement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Tolerance {
    /// Share of the stage's increment.
    pub relative: f64,
    /// Absolute, in the `M^-1` norm of the residual.
    pub absolute: f64,
}

/// Where a solve's stages start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Start {
    /// From the previous stage's solution (or `q-`) plus the Jacobi estimate of the increment.
    Cold,
    /// From the guesses of the solver's history ([`SolverHistory::guess`]).
    History,
    /// From the last round's solutions of the same step (statuses corrected since).
    LastRound,
}

/// The stages' vectors, reused between steps.
#[derive(Clone, Debug, Default)]
pub(super) struct Stages {
    links: Vec<Link>,
    /// The stages' solutions `Y_i` of the current step (the trapezoidal rule uses the last).
    pub y: [Vec<[f64; 3]>; 3],
    /// `a h C Y_j` of the first two stages, from their residuals.
    damped: [Vec<[f64; 3]>; 2],
    b: Vec<[f64; 3]>,
    /// The trapezoidal rule's `h/2 C q-`.
    explicit: Vec<[f64; 3]>,
    work: Workspace,
    /// Set: every stage is solved directly ([`super::direct`]) instead of by conjugate
    /// gradients.
    pub direct: bool,
    dense: Dense,
    /// How far the first stage's solution lies from its guess (empty when it did not start
    /// from one).
    miss: Vec<[f64; 3]>,
}

/// One stage: `(M s + a h C) y = M q- + c h F - h alpha M e - (1/a) D`, with `e` the
/// combination of the earlier stages' solutions and `D` that of their `a h C Y_j`.
#[derive(Clone, Copy, Debug)]
struct Stage {
    /// `a`: the implicit weight.
    implicit: f64,
    /// `c`: the stage's abscissa, its share of the step's forces.
    abscissa: f64,
}

impl Stages {
    /// Bytes its vectors hold.
    pub fn heap_bytes(&self) -> crate::memory::Bytes {
        use crate::memory::of;
        of(&self.links)
            + [&self.b, &self.explicit]
                .into_iter()
                .chain(&self.y)
                .chain(&self.damped)
                .map(of)
                .sum::<crate::memory::Bytes>()
            + self.work.heap_bytes()
            + self.dense.heap_bytes()
    }

    /// Prepares the stages' solver for the round's links: the dense factor, or the Jacobi
    /// preconditioner (every stage of a method has the same matrix).
    fn prepare(&mut self, s: &StepSystem, stage: Stage) {
        if self.direct {
            let scale = 1.0 + stage.implicit * s.alpha * s.h;
            self.dense.factor(&self.links, s.mass, scale);
        } else {
            let mut diag = std::mem::take(&mut self.work.diag);
            Self::operator(&self.links, s, stage).inverse_diagonal(&mut diag);
            self.work.diag = diag;
        }
    }

    /// Solves the step with the contacts' current statuses by `damping` (trapezoidal or
    /// L-stable) to `tolerance`, starting as `start` says; the stage solutions are then in
    /// [`Self::y`] and the velocity the damping acted at in `effective`. Returns the
    /// conjugate-gradient iterations.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        s: &StepSystem,
        contacts: &[DampedContact],
        damping: Damping,
        (tolerance, start): (Tolerance, Start),
        history: &SolverHistory,
        effective: &mut Vec<[f64; 3]>,
    ) -> usize {
        if damping == Damping::LStable {
            self.links_for(contacts, s, GAMMA);
            let stage = Stage {
                implicit: GAMMA,
                abscissa: 0.0,
            };
            self.prepare(s, stage);
            let mut iterations = 0;
            for (i, lower) in SDIRK_LOWER.into_iter().enumerate() {
                let stage = Stage {
                    implicit: GAMMA,
                    abscissa: GAMMA + lower.iter().take(i).sum::<f64>(),
                };
                self.stage_rhs(s, stage, &lower[..i]);
                iterations += self.solve_stage(s, stage, i, i > 0, (tolerance, start), history);
                if i < 2 {
                    self.keep_damped(s, stage, i);
                }
            }
            let [y1, y2, y3] = &self.y;
            let [a31, a32] = SDIRK_LOWER[2];
            effective.resize(s.q0.len(), [0.0; 3]);
            for (((e, y1), y2), y3) in effective
                .as_flattened_mut()
                .iter_mut()
                .zip(y1.as_flattened())
                .zip(y2.as_flattened())
                .zip(y3.as_flattened())
            {
                *e = a31 * y1 + a32 * y2 + GAMMA * y3;
            }
            iterations
        } else {
            self.links_for(contacts, s, 0.5);
            let stage = Stage {
                implicit: 0.5,
                abscissa: 1.0,
            };
            self.prepare(s, stage);
            // b = M (1 - alpha h/2) q- + h F - h/2 C q-.
            let n = s.q0.len();
            self.explicit.clear();
            self.explicit.resize(n, [0.0; 3]);
            add_damping(&self.links, s.q0, &mut self.explicit);
            let global = 1.0 - 0.5 * s.alpha * s.h;
            self.b.clear();
            self.b.extend(
                s.mass
                    .iter()
                    .zip(s.q0)
                    .zip(s.force.iter().zip(&self.explicit))
                    .map(|((m, q), (f, e))| {
                        [0, 1, 2].map(|c| m[c] * global * q[c] + s.h * f[c] - e[c])
                    }),
            );
            let iterations = self.solve_stage(s, stage, 2, false, (tolerance, start), history);
            effective.clear();
            effective.extend(
                s.q0.iter()
                    .zip(&self.y[2])
                    .map(|(a, b)| [0, 1, 2].map(|c| 0.5 * (a[c] + b[c]))),
            );
            iterations
        }
    }

    /// The links of the active dashpots, scaled by `a h`.
    fn links_for(&mut self, contacts: &[DampedContact], s: &StepSystem, a: f64) {
        let scale = a * s.h;
        self.links.clear();
        self.links.extend(
            contacts
                .iter()
                .filter_map(|c| Link::of(c, scale, s.cn, s.ct)),
        );
    }

    fn operator<'a>(links: &'a [Link], s: &StepSystem<'a>, stage: Stage) -> Operator<'a> {
        Operator {
            links,
            mass: s.mass,
            scale: 1.0 + stage.implicit * s.alpha * s.h,
        }
    }

    /// `b` of an SDIRK stage whose lower coefficients are `lower` (module doc of [`super`]):
    /// `M q- + c h F - h alpha M e - (1/a) sum_j a_ij (a h C Y_j)`, `e = sum_j a_ij Y_j`.
    fn stage_rhs(&mut self, s: &StepSystem, stage: Stage, lower: &[f64]) {
        let (global, ratio, impulse) = (s.alpha * s.h, 1.0 / stage.implicit, stage.abscissa * s.h);
        self.b.resize(s.q0.len(), [0.0; 3]);
        let base = self
            .b
            .as_flattened_mut()
            .iter_mut()
            .zip(s.mass.as_flattened())
            .zip(s.q0.as_flattened().iter().zip(s.force.as_flattened()));
        let (y, damped) = (&self.y, &self.damped);
        match *lower {
            [] => {
                for ((b, m), (q, f)) in base {
                    *b = m * q + impulse * f;
                }
            }
            [a1] => {
                let earlier = y[0].as_flattened().iter().zip(damped[0].as_flattened());
                for (((b, m), (q, f)), (y1, d1)) in base.zip(earlier) {
                    *b = m * (q - global * a1 * y1) + impulse * f - ratio * a1 * d1;
                }
            }
            [a1, a2] => {
                let earlier = y[0].as_flattened().iter().zip(y[1].as_flattened()).zip(
                    damped[0]
                        .as_flattened()
                        .iter()
                        .zip(damped[1].as_flattened()),
                );
                for (((b, m), (q, f)), ((y1, y2), (d1, d2))) in base.zip(earlier) {
                    let e = a1 * y1 + a2 * y2;
                    let d = a1 * d1 + a2 * d2;
                    *b = m * (q - global * e) + impulse * f - ratio * d;
                }
            }
            _ => unreachable!("an SDIRK stage has at most two earlier stages"),
        }
    }

    /// Keeps `a h C Y_i` of stage `i` from its solve: `A Y = b - r`, so
    /// `a h C Y = b - r - M s Y` (`r = 0` for a direct solve).
    fn keep_damped(&mut self, s: &StepSystem, stage: Stage, i: usize) {
        let scale = 1.0 + stage.implicit * s.alpha * s.h;
        let damped = &mut self.damped[i];
        damped.resize(s.q0.len(), [0.0; 3]);
        let solved = damped
            .as_flattened_mut()
            .iter_mut()
            .zip(self.b.as_flattened())
            .zip(s.mass.as_flattened().iter().zip(self.y[i].as_flattened()));
        if self.direct {
            for ((d, b), (m, y)) in solved {
                *d = b - m * scale * y;
            }
        } else {
            for (((d, b), (m, y)), r) in solved.zip(self.work.r.as_flattened()) {
                *d = b - r - m * scale * y;
            }
        }
    }

    /// Solves stage `i` for `self.y[i]` from `self.b` (the preconditioner already formed);
    /// its start is the previous stage's solution with `after_previous`, else `q-`.
    fn solve_stage(
        &mut self,
        s: &StepSystem,
        stage: Stage,
        i: usize,
        after_previous: bool,
        (tolerance, start): (Tolerance, Start),
        history: &SolverHistory,
    ) -> usize {
        let n = s.q0.len();
        if self.direct {
            self.dense.solve(&self.b, &mut self.y[i]);
            return 0;
        }
        let mut work = std::mem::take(&mut self.work);
        let mut y = std::mem::take(&mut self.y[i]);
        let op = Self::operator(&self.links, s, stage);
        let guessed = match start {
            Start::LastRound => y.len() == n,
            Start::History => {
                let guessed = history.guess(i, stage.abscissa, s.q0, &mut y);
                if guessed {
                    correct_guess(&self.miss, i, stage.abscissa, &mut y);
                }
                guessed
            }
            Start::Cold => false,
        };
        let from = if after_previous { &self.y[i - 1] } else { s.q0 };
        let mut target = tolerance.absolute.powi(2);
        if tolerance.relative > 0.0 || !guessed {
            // The stage's increment from its start, `b - A start`, which a cold start adds
            // its Jacobi estimate of to the start.
            work.r.resize(n, [0.0; 3]);
            op.apply(from, &mut work.r);
            for (r, b) in work.r.iter_mut().zip(&self.b) {
                *r = [0, 1, 2].map(|c| b[c] - r[c]);
            }
            let increment = weighted_square(&work.r, s.inverse_mass);
            target = target.max(tolerance.relative.powi(2) * increment);
            if !guessed {
                y.clear();
                y.extend(
                    from.iter()
                        .zip(&work.r)
                        .zip(&work.diag)
                        .map(|((f, r), d)| [0, 1, 2].map(|c| f[c] + r[c] * d[c])),
                );
            }
        }
        if i == 0 {
            self.miss.clear();
            if guessed && start == Start::History {
                self.miss.extend_from_slice(&y);
            }
        }
        let iterations = cg::solve(&op, &self.b, &mut y, s.inverse_mass, target, &mut work);
        if i == 0 && !self.miss.is_empty() {
            for (m, y) in self
                .miss
                .as_flattened_mut()
                .iter_mut()
                .zip(y.as_flattened())
            {
                *m = y - *m;
            }
        }
        self.y[i] = y;
        self.work = work;
        iterations
    }
}

/// Moves the history's guess `y` for stage `i > 0` at abscissa `c` by the first stage's
/// `miss` in proportion to the abscissae, `(c / c_1) (Y_1 - g_1)`: the part of the step the
/// extrapolation did not foresee grows over the step as the stages advance through it.
/// It takes the last stage's solve of the study's runs from four iterations to one (a
/// quarter fewer in all).
fn correct_guess(miss: &[[f64; 3]], i: usize, c: f64, y: &mut [[f64; 3]]) {
    if i == 0 || miss.len() != y.len() {
        return;
    }
    let share = c / GAMMA;
    for (y, m) in y.as_flattened_mut().iter_mut().zip(miss.as_flattened()) {
        *y += share * m;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tableau's constants: `sqrt 3` correctly rounded (IEEE sqrt is), `gamma = (3 +
    /// sqrt 3)/6`, the last row sums to 1 with `gamma` (stiffly accurate, consistent), and the
    /// abscissae are `gamma`, 0 and 1.
    #[test]
    fn tableau_constants() {
        assert_eq!(SQRT_3, 3f64.sqrt());
        assert!((GAMMA - (3.0 + 3f64.sqrt()) / 6.0).abs() <= f64::EPSILON);
        let [a31, a32] = SDIRK_LOWER[2];
        assert!((a31 + a32 + GAMMA - 1.0).abs() <= 2.0 * f64::EPSILON);
        assert_eq!(SDIRK_LOWER[1][0], -GAMMA);
        assert_eq!(GAMMA + SDIRK_LOWER[1][0], 0.0);
    }
}
