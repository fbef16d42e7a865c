//! Measured stability limits: bisection on dt between a time step that stays bounded and one
//! that blows up, for the wall (thesis 5.1.1), the two-disk collision (5.1.2) and a settled
//! packing.
//!
//! Each trial runs a fixed simulated time `T = 1000 dt_pred` (about a thousand steps near the
//! limit, whatever binds it) and is *blown up* when the kernel stops it (`Err` from `step`:
//! non-finite state, overlap >= r, a step > r/4) or by an amplitude criterion:
//!
//! * wall and packing (persistent contacts): the peak total kinetic energy (translation and
//!   rotation) over the last quarter of the run exceeds that over the first quarter times
//!   `G`: `G = 1` with damping (a stable damped motion decays; an unstable mode grows by
//!   `rho^(N/2)`, so the bisection resolves `rho - 1 ~ 1/N`), `G = 2` without (a bounded
//!   undamped motion keeps its envelope up to the exchange between modes and springs). With
//!   damping it must also stay below 100 times the initial kinetic energy: beyond the limit the
//!   lagged dashpot's growth is stopped by the no-tension clamp within a few steps (once the
//!   dashpot's pull exceeds the static spring force), leaving a bounded chatter whose envelope
//!   no longer grows. The total energy, not the largest particle speed: in an undamped
//!   packing energy wanders between particles;
//! * collision (a transient: the disks separate): the restitution `e` (final over initial
//!   relative speed, divided by the free-flight decay `k^N` of global damping) must satisfy
//!   `e^2 <= 1 + 2 (omega dt)^2`: the exact collision loses energy, and the discrete one may
//!   gain at most `(omega dt)^2` of the approach energy where the contact starts and again where
//!   it ends (the boundary terms of [`dem_scene::limits::guard`]). For a one-step contact (`omega dt >
//!   sqrt 2` undamped) `e = (omega dt)^2 - 1`, which crosses the bound exactly at `omega dt = 2`.
//!
//! The bisection halves the bracket in log dt 16 times (relative resolution ~2e-5 of a
//! factor-4 bracket).

use dem_kernel::{
    AllPairs, Damping, ExternalForces, Material, NoLedger, PairDetector, Particles, SchemeOptions,
    Setup, Simulation, TangentialLaw, Vec2, Wall,
};

use super::packing::Packing;
use dem_scene::limits::closed_form::global_damping_factor;
use dem_scene::limits::network::{Link, Network};
use dem_scene::limits::predict::{network_limit, NetworkLimit};
use dem_scene::run_loop::{self, advance};
use std::ops::ControlFlow;

/// Simulated time of a trial in units of the predicted limit.
pub const TRIAL_LENGTH: f64 = 1000.0;
/// Bisection halvings.
pub const HALVINGS: usize = 16;

/// Parameters of a measured case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Contact damping beta, s.
    pub beta: f64,
    /// Global damping alpha, 1/s.
    pub alpha: f64,
    /// Normal stiffness K_n, N/m (K_t = K_n / 10 as in Table 4-1).
    pub kn: f64,
    /// Radius of the second disk over the first (collision only).
    pub radius_ratio: f64,
}

impl Params {
    /// The parameters in field order (the measured case lists are long tables of these).
    pub const fn new(beta: f64, alpha: f64, kn: f64, radius_ratio: f64) -> Self {
        Params {
            beta,
            alpha,
            kn,
            radius_ratio,
        }
    }
}

/// A scene whose stability is measured.
pub trait Case {
    /// The predicted limit (linearised network of the case's contacts).
    fn predicted(&self) -> NetworkLimit;
    /// Whether a run at `dt` over `t_end` stays bounded.
    fn bounded(&self, dt: f64, t_end: f64) -> bool;
}

fn material(p: &Params, friction: bool) -> Material {
    let mut m = Material::table_4_1();
    m.kn = p.kn;
    m.kt = p.kn / 10.0;
    m.beta = p.beta;
    m.alpha = p.alpha;
    if !friction {
        m.friction_angle_deg = 0.0;
    }
    m
}

/// Total kinetic energy (half-step velocities), J.
fn kinetic(p: &Particles) -> f64 {
    (0..p.len())
        .map(|i| 0.5 * (p.mass[i] * p.vel[i].norm_squared() + p.inertia[i] * p.omega[i].powi(2)))
        .sum()
}

/// The envelope test of the module doc on the quarters' peaks and the initial energy.
fn envelope_bounded(quarters: Option<(f64, f64)>, initial: f64, damped: bool) -> bool {
    match quarters {
        None => false,
        Some((first, last)) if damped => last <= first && last <= 100.0 * initial,
        Some((first, last)) => last <= 2.0 * first,
    }
}

/// Runs `sim` for `steps`; `None` if the kernel stopped it, else the peak kinetic energies of
/// the first and the last quarter.
fn quarters<D: PairDetector, T: TangentialLaw, E: ExternalForces>(
    sim: &mut Simulation<D, T, E, NoLedger>,
    steps: u64,
) -> Option<(f64, f64)> {
    let (mut first, mut last) = (0.0f64, 0.0f64);
    let mut n = 0;
    let finite = advance(sim, steps, |sim| {
        let v = kinetic(sim.particles());
        if !v.is_finite() {
            return ControlFlow::Break(());
        }
        if 4 * n < steps {
            first = first.max(v);
        }
        if 4 * n >= 3 * steps {
            last = last.max(v);
        }
        n += 1;
        ControlFlow::Continue(())
    });
    (finite == Ok(None)).then_some((first, last))
}

fn steps_of(t_end: f64, dt: f64) -> u64 {
    dem_kernel::steps_covering(t_end, dt).max(8)
}

/// Thesis 5.1.1's disk (radius 7.5 mm) on the floor, gravity on, resting at its static overlap
/// `m g / K_n` with a velocity perturbation of [`super::packing::PERTURBATION`]: the linear
/// regime the prediction is for. (Released from touch, as in 5.1.1, the contact opens at the
/// top of every undamped oscillation and the no-tension clamp truncates the dashpot beyond the
/// limit: that nonlinear scene is not a test of the linear limit.)
#[derive(Clone, Copy, Debug)]
pub struct WallCase(pub Params);

/// Wall disk radius, m.
pub const WALL_RADIUS: f64 = 0.0075;

impl WallCase {
    fn setup(&self, dt: f64) -> Setup {
        let m = material(&self.0, false);
        let mut particles = Particles::new();
        let r = WALL_RADIUS;
        let mass = m.mass_model.mass(r, m.density);
        let rest = r - mass * 9.81 / m.kn;
        let v = Vec2::new(0.0, super::packing::PERTURBATION);
        particles.push(Vec2::new(0.0, rest), v, 0.0, r, m.density, m.mass_model);
        Setup {
            particles,
            walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).expect("unit normal")],
            material: m,
            gravity: Vec2::new(0.0, -9.81),
            dt,
            options: SchemeOptions::default(),
        }
    }
}

impl Case for WallCase {
    fn predicted(&self) -> NetworkLimit {
        let s = self.setup(1.0);
        let link = Link {
            i: 0,
            j: None,
            n: Vec2::new(0.0, -1.0),
        };
        let net = Network::new(&s.particles, vec![link], s.material.kn, 0.0);
        network_limit(&net, self.0.beta, self.0.alpha, Damping::Lagged)
    }

    fn bounded(&self, dt: f64, t_end: f64) -> bool {
        let mut sim = Simulation::builder(self.setup(dt)).build();
        let damped = self.0.beta > 0.0 || self.0.alpha > 0.0;
        let initial = kinetic(sim.particles());
        envelope_bounded(quarters(&mut sim, steps_of(t_end, dt)), initial, damped)
    }
}

/// Thesis 5.1.2: disk 1 (7.5 mm) at 1 cm/s hits disk 2 (radius ratio x 7.5 mm) at rest;
/// frictionless, no gravity.
#[derive(Clone, Copy, Debug)]
pub struct CollisionCase(pub Params);

/// Approach speed, m/s.
pub const COLLISION_V0: f64 = 0.01;

impl CollisionCase {
    fn setup(&self, dt: f64) -> Setup {
        let m = material(&self.0, false);
        let (r1, r2) = (WALL_RADIUS, WALL_RADIUS * self.0.radius_ratio);
        let mut particles = Particles::new();
        let v0 = Vec2::new(COLLISION_V0, 0.0);
        particles.push(Vec2::zeros(), v0, 0.0, r1, m.density, m.mass_model);
        let at = Vec2::new(r1 + r2, 0.0);
        particles.push(at, Vec2::zeros(), 0.0, r2, m.density, m.mass_model);
        Setup {
            particles,
            walls: Vec::new(),
            material: m,
            gravity: Vec2::zeros(),
            dt,
            options: SchemeOptions::default(),
        }
    }
}

impl Case for CollisionCase {
    fn predicted(&self) -> NetworkLimit {
        let s = self.setup(1.0);
        let link = Link {
            i: 0,
            j: Some(1),
            n: Vec2::new(1.0, 0.0),
        };
        let net = Network::new(&s.particles, vec![link], s.material.kn, 0.0);
        network_limit(&net, self.0.beta, self.0.alpha, Damping::Lagged)
    }

    fn bounded(&self, dt: f64, t_end: f64) -> bool {
        let mut sim = Simulation::builder(self.setup(dt))
            .detector(AllPairs)
            .build();
        let steps = steps_of(t_end, dt);
        if run_loop::steps(&mut sim, steps).is_err() {
            return false;
        }
        let p = sim.particles();
        let relative = (p.vel[0].x - p.vel[1].x).abs();
        let decay = global_damping_factor(self.0.alpha, dt)
            .abs()
            .powf(steps as f64);
        let e = relative / (COLLISION_V0 * decay);
        let omega_dt = self.predicted().omega * dt;
        e.is_finite() && e * e <= 1.0 + 2.0 * omega_dt * omega_dt
    }
}

/// A settled packing with a small velocity perturbation (see [`Packing`]).
#[derive(Clone, Debug)]
pub struct PackingCase {
    /// The settled packing.
    pub packing: Packing,
    /// Damping of the measurement (the stiffness is the packing's).
    pub params: Params,
}

impl Case for PackingCase {
    fn predicted(&self) -> NetworkLimit {
        let net = self.packing.network();
        network_limit(&net, self.params.beta, self.params.alpha, Damping::Lagged)
    }

    fn bounded(&self, dt: f64, t_end: f64) -> bool {
        let mut setup = self.packing.setup.clone();
        setup.dt = dt;
        setup.material.beta = self.params.beta;
        setup.material.alpha = self.params.alpha;
        self.packing.perturb(&mut setup.particles);
        let mut sim = self.packing.simulation(setup, NoLedger);
        let damped = self.params.beta > 0.0 || self.params.alpha > 0.0;
        let initial = kinetic(sim.particles());
        envelope_bounded(quarters(&mut sim, steps_of(t_end, dt)), initial, damped)
    }
}

/// Predicted and measured limits of one case.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// The prediction.
    pub predicted: NetworkLimit,
    /// Largest dt found bounded, s.
    pub bounded_dt: f64,
    /// Smallest dt found blown up, s (`None` if none was found up to 16x the prediction).
    pub blown_dt: Option<f64>,
}

impl Measured {
    /// The measured limit: the midpoint (geometric) of the final bracket.
    pub fn limit(&self) -> Option<f64> {
        self.blown_dt.map(|b| (b * self.bounded_dt).sqrt())
    }
}

/// Bisection on dt around the prediction (module doc).
pub fn measure(case: &dyn Case) -> Measured {
    let predicted = case.predicted();
    let t_end = TRIAL_LENGTH * predicted.max_dt;
    let mut lo = 0.5 * predicted.max_dt;
    while !case.bounded(lo, t_end) && lo > predicted.max_dt / 16.0 {
        lo *= 0.5;
    }
    let mut hi = 2.0 * predicted.max_dt;
    while case.bounded(hi, t_end) {
        if hi >= 16.0 * predicted.max_dt {
            return Measured {
                predicted,
                bounded_dt: hi,
                blown_dt: None,
            };
        }
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..HALVINGS {
        let mid = (lo * hi).sqrt();
        if case.bounded(mid, t_end) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Measured {
        predicted,
        bounded_dt: lo,
        blown_dt: Some(hi),
    }
}
