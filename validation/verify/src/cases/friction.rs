//! Frictional scenes for the order of accuracy where the tangential law acts (issue 12, item
//! 3): a disk hitting a floor obliquely, in gross sliding (v_t = 2 m/s) or through a
//! stick-slip transition (v_t = 0.05 m/s), and a disk on an incline above and below the
//! rolling limit. None has a closed form with the kernel's incremental tangential spring, so
//! the order is observed by self-convergence: with `q(h)` the measured quantity at step h,
//! `e(h) = |q(h) - q(h/2)|` falls as `h^p`.
//!
//! Table 4-1 material with its friction (K_t = 20 N/m, phi = 35 deg), sphere mass, 7.5 mm,
//! the default sliding split ([`DissipativeCoulomb`]), contact damping for zeta = 0.1 on the
//! wall, no global damping.

use dem_kernel::{
    DissipativeCoulomb, Material, Particles, SchemeOptions, Setup, Simulation, Vec2, Wall,
};
use dem_scene::run_loop::steps;

/// Radius, m.
pub const RADIUS: f64 = 0.0075;
/// Gravity, m/s^2.
pub const G: f64 = 9.81;

/// A frictional scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrictionCase {
    /// Oblique impact on a floor without gravity: normal speed 0.1 m/s, tangential `v_t`.
    Impact {
        /// Tangential speed, m/s.
        v_t: f64,
    },
    /// A disk released at rest on an incline of `degrees`, resting on it (static overlap).
    Incline {
        /// Slope angle.
        degrees: f64,
    },
}

impl FrictionCase {
    /// The cases of the report: gross sliding, stick-slip, and the incline at 70 deg (above the
    /// rolling limit tan theta <= 3.5 tan phi, 67.8 deg for phi = 35 deg: it slides) and 30
    /// deg (below it: it rolls without slip).
    pub fn all() -> [FrictionCase; 4] {
        [
            FrictionCase::Impact { v_t: 2.0 },
            FrictionCase::Impact { v_t: 0.05 },
            FrictionCase::Incline { degrees: 70.0 },
            FrictionCase::Incline { degrees: 30.0 },
        ]
    }

    /// Name for tables.
    pub fn name(&self) -> String {
        match self {
            FrictionCase::Impact { v_t } => format!("oblique impact, v_t = {v_t} m/s"),
            FrictionCase::Incline { degrees } => format!("incline {degrees} deg"),
        }
    }

    /// Simulated time, s: the impact and its separation (contact about 15 ms), or 0.2 s on
    /// the incline.
    pub fn duration(&self) -> f64 {
        match self {
            FrictionCase::Impact { .. } => 0.03,
            FrictionCase::Incline { .. } => 0.2,
        }
    }

    /// The contact damping of the scenes: zeta = 0.1 on the wall.
    pub fn beta() -> f64 {
        let base = Material::table_4_1();
        2.0 * 0.1 * (base.mass_model.mass(RADIUS, base.density) / base.kn).sqrt()
    }

    fn setup(&self, options: SchemeOptions, dt: f64, beta: f64) -> Setup {
        let base = Material::table_4_1();
        let m = base.mass_model.mass(RADIUS, base.density);
        let material = Material {
            beta,
            alpha: 0.0,
            ..base
        };
        let mut particles = Particles::new();
        let (normal, pos, vel, gravity) = match *self {
            FrictionCase::Impact { v_t } => (
                Vec2::new(0.0, 1.0),
                Vec2::new(0.0, RADIUS),
                Vec2::new(v_t, -0.1),
                Vec2::zeros(),
            ),
            FrictionCase::Incline { degrees } => {
                let th = degrees.to_radians();
                let n = Vec2::new(-th.sin(), th.cos());
                let rest = RADIUS - m * G * th.cos() / material.kn;
                (n, n * rest, Vec2::zeros(), Vec2::new(0.0, -G))
            }
        };
        particles.push(pos, vel, 0.0, RADIUS, material.density, material.mass_model);
        Setup {
            particles,
            walls: vec![Wall::new(Vec2::zeros(), normal).expect("a unit normal")],
            material,
            gravity,
            dt,
            options,
        }
    }

    /// The quantities at the end (or `None` if the run stopped): the velocity along and across
    /// the wall and the spin, `(v_t, v_n, omega)`; on the incline `v_t` is along the slope.
    /// Synchronous values at `t_N`, the mean of the half-step velocities either side (the
    /// half-step velocity alone is `v(t_N - dT/2)`, a first-order reading of `v(t_N)` wherever
    /// the disk accelerates). Contact damping `beta` ([`Self::beta`] in the report's main table).
    pub fn run(&self, options: SchemeOptions, dt: f64, beta: f64) -> Option<[f64; 3]> {
        let setup = self.setup(options, dt, beta);
        let n = setup.walls[0].normal;
        let t = Vec2::new(n.y, -n.x);
        let mut sim = Simulation::builder(setup).law(DissipativeCoulomb).build();
        steps(&mut sim, dem_kernel::steps_in(self.duration(), dt)).ok()?;
        let read = |p: &Particles| [p.vel[0].dot(&t), p.vel[0].dot(&n), p.omega[0]];
        let before = read(sim.particles());
        steps(&mut sim, 1).ok()?;
        let after = read(sim.particles());
        Some([0, 1, 2].map(|c| 0.5 * (before[c] + after[c])))
    }
}
