//! The validation scenes of thesis section 5.1, built on the kernel and recorded step by step
//! so that they can be held against the oracles.

pub mod chung_ooi;
pub mod collision;
pub mod column;
pub mod friction;
pub mod modes;
pub mod wall;

use dem_kernel::{Failure, MassModel, NormalLaw, SchemeOptions};

/// A run that stopped early: the failure and what was recorded before it (boxed in the
/// `Result`s, being large).
#[derive(Clone, Debug)]
pub struct Unstable<S> {
    /// Why and where the kernel stopped.
    pub failure: Failure,
    /// The steps recorded before the failing one.
    pub partial: S,
}

/// The quantities of a one-dimensional validation scene after each step, indexed by step
/// number n = 0..=steps: the overlap at `t_n = n dT` and the overlap rate as the half-step value
/// before step n (`u_n = v_{n-1/2}`, the leapfrog state) and as the synchronous value
/// `(v_{n-1/2} + v_{n+1/2})/2`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OverlapSeries {
    /// Time step, s.
    pub dt: f64,
    /// Overlap delta_n, m.
    pub overlap: Vec<f64>,
    /// Half-step overlap rate `u_n`, m/s (u_0 is the scene's initial rate).
    pub rate_half: Vec<f64>,
    /// Synchronous overlap rate at t_n, m/s (the initial rate at n = 0).
    pub rate: Vec<f64>,
}

impl OverlapSeries {
    /// Time of step n.
    pub fn time(&self, n: usize) -> f64 {
        dem_kernel::StepClock::at(n as u64, self.dt).t
    }

    /// Number of recorded steps (entries).
    pub fn len(&self) -> usize {
        self.overlap.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.overlap.is_empty()
    }
}

/// Options shared by the validation scenes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaseOptions {
    /// Time step, s.
    pub dt: f64,
    /// Contact damping beta, s.
    pub beta: f64,
    /// Global damping alpha, 1/s.
    pub alpha: f64,
    /// Mass model.
    pub mass_model: MassModel,
    /// Scheme options.
    pub scheme: SchemeOptions,
    /// The normal law (the kernel's no-tension contact unless a table says otherwise).
    pub normal_law: NormalLaw,
}

impl CaseOptions {
    /// The thesis reading of the scheme with sphere mass.
    pub fn thesis(dt: f64, beta: f64, alpha: f64) -> Self {
        CaseOptions {
            dt,
            beta,
            alpha,
            mass_model: MassModel::Sphere,
            scheme: SchemeOptions::default(),
            normal_law: NormalLaw::NoTension,
        }
    }

    /// Table 4-1's density and K_n with these damping constants and mass model, frictionless
    /// (the 5.1 scenes are normal contacts only).
    pub fn material(&self) -> dem_kernel::Material {
        dem_kernel::Material {
            beta: self.beta,
            alpha: self.alpha,
            friction_angle_deg: 0.0,
            mass_model: self.mass_model,
            normal_law: self.normal_law,
            ..dem_kernel::Material::table_4_1()
        }
    }

    /// The same options with another mass model.
    pub fn with_mass_model(self, mass_model: MassModel) -> Self {
        CaseOptions { mass_model, ..self }
    }
}
