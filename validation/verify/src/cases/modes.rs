//! Free vibrations of a settled packing about its equilibrium, against the linearised cycle of
//! [`crate::stability::linearised`] (issue 12, item 4(a)).
//!
//! The packing is the stability page's [`Packing`] settled with Table 4-1's springs (K_n =
//! 200 N/m; K_t = 20 N/m, or none for the frictionless packing), vibrating with Table 4-1's
//! damping (beta = 0.15 s, alpha = 3 1/s): per mode of the material network
//! `zeta = (alpha + beta omega^2)/(2 omega)`, from about 2.5 to 46, the study's regime.
//!
//! Procedure. Two runs continue the packing from the same state: the base run as it is, and a
//! copy whose velocities are kicked by a fixed pseudo-random field. The kernel's first step
//! adds the loaded springs' increment `K V(0) dT` (the history it resumes describes the
//! positions one step before), so the copy's positions are also moved by `kick dT`, which
//! keeps its springs and positions consistent: the difference of the two runs starts at
//! `x(0) = kick dT`, `v(0) = kick`, whatever the base state's own residual motion (linear
//! superposition). Friction cannot slide (a cohesion far above any contact force), so no
//! contact changes regime; the kick is small (peak displacement [`PEAK`] against static overlaps
//! of 1e-6 m and more), so no contact opens.

use crate::stability::linearised::Linearised;
use crate::stability::packing::Packing;
use dem_kernel::{
    Failure, Frictionless, Material, Nbs, Particles, SchemeOptions, Setup, Simulation,
    TangentialLaw,
};
use dem_scene::packing::SettlingLaw;
use dem_scene::run_loop::advance;
use faer::linalg::solvers::Solve;
use faer::Mat;
use std::ops::ControlFlow;

/// Peak displacement of the kicked copy's difference, m.
pub const PEAK: f64 = 1e-7;

/// Simulated time of a vibration run, s: two time constants of the slowest decay
/// (`1/beta` = 6.7 1/s when over-damped) and one period of the lowest mode.
pub const DURATION: f64 = 0.3;

/// The shape of the kick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kick {
    /// The lowest non-zero mode of the material network ([`dem_scene::limits::network`]): a
    /// smooth field whose motion the study's step resolves (`z = (alpha + beta omega^2) dT`
    /// about 0.02 at dT = 1e-4 s).
    Lowest,
    /// A fixed pseudo-random field over every degree of freedom: every mode, the stiffest
    /// with `z` about 5.6 at dT = 1e-4 s, far from resolved.
    Random,
}

impl Kick {
    /// Name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Kick::Lowest => "lowest mode",
            Kick::Random => "random field",
        }
    }
}

/// The settled packing and its linearisation.
#[derive(Clone, Debug)]
pub struct PackingModes {
    /// The settled packing.
    pub packing: Packing,
    /// The material of the vibration runs: Table 4-1's damping, the packing's springs, and a
    /// cohesion no contact force reaches.
    pub material: Material,
    /// Whether the contacts have their tangential law (sticking) or none.
    pub friction: bool,
    /// The linearised cycle about the settled state.
    pub linear: Linearised,
    /// The kick's direction, per degree of freedom (scaled by [`Self::kick_scale`]).
    direction: Vec<f64>,
    /// Kick speed per unit of `direction` for a peak displacement of [`PEAK`].
    kick_scale: f64,
}

/// The state difference (copy minus base) at every step: `x_n` and `u_n = V^{n-1/2}`, per
/// degree of freedom of [`Linearised::slot`] (`u_0` is the kick, `v(0)`).
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    /// Time step, s.
    pub dt: f64,
    /// `x_n`.
    pub x: Vec<Vec<f64>>,
    /// `u_n`.
    pub u: Vec<Vec<f64>>,
}

/// A fixed pseudo-random field in [-1, 1) (Knuth's MMIX LCG, top 53 bits).
fn field(len: usize) -> Vec<f64> {
    let mut state: u64 = 12345;
    (0..len)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        })
        .collect()
}

impl PackingModes {
    /// A packing of `columns x rows` disks settled with Table 4-1's springs (without the
    /// tangential law when `friction` is false), vibrating with Table 4-1's damping.
    pub fn table_4_1(columns: usize, rows: usize, friction: bool, kick: Kick) -> Self {
        let table = Material::table_4_1();
        let kt = if friction { table.kt } else { 0.0 };
        let packing = Packing::settle_with(columns, rows, table.kn, kt);
        let material = Material {
            kn: table.kn,
            kt,
            cohesion: 1e3,
            ..table
        };
        let linear = Linearised::of(&packing, material.alpha, material.beta);
        let direction = match kick {
            Kick::Random => {
                let mut d = field(linear.dof());
                if !friction {
                    // Without the tangential law a disk's spin is free and feels nothing.
                    d.iter_mut().skip(2).step_by(3).for_each(|x| *x = 0.0);
                }
                d
            }
            Kick::Lowest => {
                let modes = packing
                    .network()
                    .modes()
                    .expect("a small packing's network is solved densely");
                let top = modes.omegas.last().copied().unwrap_or(0.0);
                let k = modes
                    .omegas
                    .iter()
                    .position(|&w| w > 1e-6 * top)
                    .expect("a settled packing has a non-zero mode");
                modes.shapes[k].clone()
            }
        };
        let mut modes = PackingModes {
            packing,
            material,
            friction,
            linear,
            direction,
            kick_scale: 1.0,
        };
        // Linear: the exact peak of a unit kick sets the scale.
        let unit = modes.exact(true, 1e-4, 1e-3, DURATION);
        let peak = unit
            .iter()
            .flat_map(|x| x.iter())
            .fold(0.0_f64, |a, v| a.max(v.abs()));
        modes.kick_scale = PEAK / peak;
        modes
    }

    /// The kick's velocity per degree of freedom.
    pub fn kick(&self) -> Vec<f64> {
        self.direction.iter().map(|d| d * self.kick_scale).collect()
    }

    /// The exact displacement difference at `t = 0, sample, 2 sample, ...` up to `duration`,
    /// with or without the geometric terms, through the runs' initial difference at step `dt`:
    /// `x(0) = kick dt` and, as the leapfrog state a resumed run starts from, the half-step
    /// velocity `v(-dt/2) = kick` (module doc). `v(0)` then solves
    /// `[e^{-A dt/2} (x(0), v(0))]_v = kick`.
    pub fn exact(&self, geometric: bool, dt: f64, sample: f64, duration: f64) -> Vec<Vec<f64>> {
        let n = self.linear.dof();
        let kick = self.kick();
        let back = self.linear.flow(geometric, -0.5 * dt);
        let vv = Mat::from_fn(n, n, |p, q| back[(p + n, q + n)]);
        let rhs = Mat::from_fn(n, 1, |p, _| {
            kick[p] - (0..n).map(|q| back[(p + n, q)] * kick[q] * dt).sum::<f64>()
        });
        let v0 = vv.partial_piv_lu().solve(&rhs);
        let flow = self.linear.flow(geometric, sample);
        let mut s = Mat::from_fn(
            2 * n,
            1,
            |p, _| {
                if p < n {
                    kick[p] * dt
                } else {
                    v0[(p - n, 0)]
                }
            },
        );
        let samples = (duration / sample).round() as usize;
        let mut out = Vec::with_capacity(samples + 1);
        for k in 0..=samples {
            if k > 0 {
                s = &flow * &s;
            }
            out.push((0..n).map(|p| s[(p, 0)]).collect());
        }
        out
    }

    /// Runs the base and the kicked copy for `steps` steps under `options` at `dt`; `Err` if
    /// either stopped (a blow-up the guards caught).
    pub fn response(
        &self,
        options: SchemeOptions,
        dt: f64,
        steps: usize,
    ) -> Result<Response, Box<Failure>> {
        let base = Setup {
            material: self.material,
            dt,
            options,
            ..self.packing.setup.clone()
        };
        let mut copy = base.clone();
        let kick = self.kick();
        let p = &mut copy.particles;
        for (i, &s) in self.linear.slot.iter().enumerate() {
            if s == usize::MAX {
                continue;
            }
            p.vel[i].x += kick[s];
            p.vel[i].y += kick[s + 1];
            p.omega[i] += kick[s + 2];
            p.pos[i].x += kick[s] * dt;
            p.pos[i].y += kick[s + 1] * dt;
            p.theta[i] += kick[s + 2] * dt;
        }
        if self.friction {
            self.difference::<SettlingLaw>(base, copy, steps)
        } else {
            self.difference::<Frictionless>(base, copy, steps)
        }
    }

    /// The two runs of [`Self::response`] under the tangential law `T`.
    fn difference<T: TangentialLaw>(
        &self,
        base: Setup,
        copy: Setup,
        steps: usize,
    ) -> Result<Response, Box<Failure>> {
        let dt = base.dt;
        let run = |setup: Setup| {
            let mut sim = Simulation::builder(setup)
                .detector(Nbs::new())
                .law(T::default())
                .build();
            sim.load_history(0, &self.packing.contacts);
            sim
        };
        let mut runs = (run(base), run(copy));
        let mut out = Response {
            dt,
            x: Vec::with_capacity(steps + 1),
            u: Vec::with_capacity(steps + 1),
        };
        let mut record = |(base, copy): &(Simulation<_, T, _, _>, Simulation<_, T, _, _>)| {
            let (x, u) = self.displacement(base.particles(), copy.particles());
            out.x.push(x);
            out.u.push(u);
            ControlFlow::<()>::Continue(())
        };
        let _ = record(&runs);
        advance(&mut runs, steps as u64, record).map_err(Box::new)?;
        Ok(out)
    }

    /// The copy's displacement and velocity from the base run, `(x, y, theta)` per disk of the
    /// linearised network ([`Linearised::slot`]).
    fn displacement(&self, pb: &Particles, pc: &Particles) -> (Vec<f64>, Vec<f64>) {
        let n = self.linear.dof();
        let (mut x, mut u) = (vec![0.0; n], vec![0.0; n]);
        for (i, &s) in self.linear.slot.iter().enumerate() {
            if s == usize::MAX {
                continue;
            }
            x[s..s + 3].copy_from_slice(&[
                pc.pos[i].x - pb.pos[i].x,
                pc.pos[i].y - pb.pos[i].y,
                pc.theta[i] - pb.theta[i],
            ]);
            u[s..s + 3].copy_from_slice(&[
                pc.vel[i].x - pb.vel[i].x,
                pc.vel[i].y - pb.vel[i].y,
                pc.omega[i] - pb.omega[i],
            ]);
        }
        (x, u)
    }

    /// `sqrt(sum_p m_p x_p^2)`.
    pub fn mass_norm(&self, x: &[f64]) -> f64 {
        x.iter()
            .zip(&self.linear.mass)
            .map(|(v, m)| m * v * v)
            .sum::<f64>()
            .sqrt()
    }

    /// Largest mass-norm distance of the response's displacements from `exact` (sampled every
    /// `exact.len() - 1`-th part of the run), relative to the largest exact mass norm.
    pub fn error_against(&self, response: &Response, exact: &[Vec<f64>]) -> f64 {
        let every = (response.x.len() - 1) / (exact.len() - 1);
        let (mut err, mut peak) = (0.0_f64, 0.0_f64);
        for (k, e) in exact.iter().enumerate() {
            let x = &response.x[k * every];
            let d: Vec<f64> = x.iter().zip(e).map(|(a, b)| a - b).collect();
            err = err.max(self.mass_norm(&d));
            peak = peak.max(self.mass_norm(e));
        }
        err / peak
    }

    /// Largest deviation of the response's steps from the one-step matrix `step` on
    /// `(x_n, u_n)` (from step 1 on: step 0 is the scheme's start), in the norm
    /// `sqrt(sum m (omega_top^2 x^2 + u^2))` relative to the state's.
    pub fn deviation_from(&self, response: &Response, step: &Mat<f64>) -> f64 {
        let n = self.linear.dof();
        let (w2, _) = self.linear.squared_frequencies(true);
        let top = w2.last().copied().unwrap_or(0.0).max(0.0);
        let norm = |x: &[f64], u: &[f64]| {
            (0..n)
                .map(|p| self.linear.mass[p] * (top * x[p] * x[p] + u[p] * u[p]))
                .sum::<f64>()
                .sqrt()
        };
        let mut worst: f64 = 0.0;
        for k in 1..response.x.len() - 1 {
            let (x, u) = (&response.x[k], &response.u[k]);
            let s = Mat::from_fn(2 * n, 1, |p, _| if p < n { x[p] } else { u[p - n] });
            let predicted = step * &s;
            let dx: Vec<f64> = (0..n)
                .map(|p| response.x[k + 1][p] - predicted[(p, 0)])
                .collect();
            let du: Vec<f64> = (0..n)
                .map(|p| response.u[k + 1][p] - predicted[(p + n, 0)])
                .collect();
            worst = worst.max(norm(&dx, &du) / norm(x, u));
        }
        worst
    }
}
