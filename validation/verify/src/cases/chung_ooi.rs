//! The particle-impact tests of Chung & Ooi (Granular Matter 13:643-656, 2011) in their 2D
//! linear-spring form, on the kernel: the normal impact of two disks and of a disk on a wall
//! over a sweep of restitution coefficients (their tests 1-3), the oblique impact on a wall at
//! a constant speed over incidence angles (test 4) and the impact with spin at a constant
//! normal speed (test 6). Against [`dem_oracles::oblique`] and
//! [`dem_oracles::collision::no_tension`]: closed forms where they apply, the RK4 reference of
//! the continuous law where the contact sticks and slides in turn.
//!
//! Table 4-1 material (K_n = 200 N/m, K_t = 20 N/m, phi = 35 deg), sphere mass, 7.5 mm disks,
//! the default sliding split ([`DissipativeCoulomb`]), no gravity, no global damping; the
//! contact damping beta set per target restitution by inverting the no-tension closed form.
//! The impact speed is 0.1 m/s (the studies' 3.9 m/s would overlap Table 4-1's soft spring by
//! two radii); the disk touches at [`TOUCH`], inside the first step at every step size.

use dem_kernel::{
    AllPairs, DissipativeCoulomb, MassModel, Material, Particles, SchemeOptions, Setup, Simulation,
    Vec2, Wall,
};
use dem_oracles::oblique::{beta_for_restitution, Rebound, WallImpact};
use dem_scene::run_loop::steps;

/// Radius, m.
pub const RADIUS: f64 = 0.0075;
/// Impact speed, m/s.
pub const SPEED: f64 = 0.1;
/// Time of the touch, s: the initial gap is the approach speed times this.
pub const TOUCH: f64 = 3.7e-5;
/// Simulated time, s: the touch, the longest contact (15 ms, undamped on the wall) and free
/// flight after it.
pub const DURATION: f64 = 0.02;

/// The material of an impact with contact damping `beta`.
pub fn material(beta: f64) -> Material {
    Material {
        beta,
        alpha: 0.0,
        ..Material::table_4_1()
    }
}

/// Mass of a disk, kg.
pub fn mass() -> f64 {
    let m = Material::table_4_1();
    m.mass_model.mass(RADIUS, m.density)
}

/// The normal restitution of two equal disks, one at rest, the other at [`SPEED`], with the
/// damping for restitution `e` (reduced mass m/2): `(v2' - v1') / SPEED`, or `None` if a run
/// stopped.
pub fn two_disks(e: f64, scheme: SchemeOptions, dt: f64) -> Option<f64> {
    let material = material(beta_for_restitution(e, 200.0, 0.5 * mass()));
    let mut particles = Particles::new();
    let push = |p: &mut Particles, x: f64, v: f64| {
        p.push(
            Vec2::new(x, 0.0),
            Vec2::new(v, 0.0),
            0.0,
            RADIUS,
            material.density,
            MassModel::Sphere,
        )
    };
    push(&mut particles, 0.0, SPEED);
    push(&mut particles, 2.0 * RADIUS + SPEED * TOUCH, 0.0);
    let setup = Setup {
        particles,
        walls: Vec::new(),
        material,
        gravity: Vec2::zeros(),
        dt,
        options: scheme,
    };
    let mut sim = Simulation::builder(setup)
        .detector(AllPairs)
        .law(DissipativeCoulomb)
        .build();
    steps(&mut sim, dem_kernel::steps_in(DURATION, dt)).ok()?;
    let v = &sim.particles().vel;
    Some((v[1].x - v[0].x) / SPEED)
}

/// A disk's impact on a floor: its approach speed, its centre's tangential velocity and spin
/// before the impact, and the target normal restitution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    /// Normal approach speed, m/s.
    pub v_n: f64,
    /// Tangential velocity of the centre, m/s.
    pub v_t: f64,
    /// Spin, rad/s (counter-clockwise).
    pub omega: f64,
    /// Target normal restitution.
    pub e: f64,
}

impl Impact {
    /// Test 4: speed [`SPEED`] at `degrees` from the normal, no spin.
    pub fn incidence(degrees: f64, e: f64) -> Self {
        let th = degrees.to_radians();
        Impact {
            v_n: SPEED * th.cos(),
            v_t: SPEED * th.sin(),
            omega: 0.0,
            e,
        }
    }

    /// Test 6: normal speed [`SPEED`], no tangential velocity, spin `omega`.
    pub fn spin(omega: f64, e: f64) -> Self {
        Impact {
            v_n: SPEED,
            v_t: 0.0,
            omega,
            e,
        }
    }

    /// The oracle's impact: the same disk, springs, friction and damping.
    pub fn oracle(&self) -> WallImpact {
        let base = Material::table_4_1();
        let m = mass();
        WallImpact {
            mass: m,
            radius: RADIUS,
            inertia: base.mass_model.inertia(RADIUS, m),
            kn: base.kn,
            kt: base.kt,
            beta: beta_for_restitution(self.e, base.kn, m),
            mu: base.friction_angle_deg.to_radians().tan(),
            v_n: self.v_n,
            v_t: self.v_t,
            omega: self.omega,
        }
    }

    /// The expected rebound: the gross-sliding closed form where the reference slides
    /// throughout, else the reference, with whether it is the closed form.
    pub fn expected(&self) -> (Rebound, bool) {
        let o = self.oracle();
        let r = o.reference(dem_oracles::oblique::STEPS);
        if r.slid_throughout {
            (o.gross_sliding(), true)
        } else {
            (r, false)
        }
    }

    /// The kernel's rebound, or `None` if the run stopped.
    pub fn run(&self, scheme: SchemeOptions, dt: f64) -> Option<Rebound> {
        let material = material(self.oracle().beta);
        let mut particles = Particles::new();
        particles.push(
            Vec2::new(0.0, RADIUS + self.v_n * TOUCH),
            Vec2::new(self.v_t, -self.v_n),
            self.omega,
            RADIUS,
            material.density,
            material.mass_model,
        );
        let setup = Setup {
            particles,
            walls: vec![Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).expect("a floor")],
            material,
            gravity: Vec2::zeros(),
            dt,
            options: scheme,
        };
        let mut sim = Simulation::builder(setup).law(DissipativeCoulomb).build();
        steps(&mut sim, dem_kernel::steps_in(DURATION, dt)).ok()?;
        let p = sim.particles();
        Some(Rebound {
            v_n: p.vel[0].y,
            v_t: p.vel[0].x,
            omega: p.omega[0],
            slid_throughout: false,
            first_slip: None,
        })
    }
}

/// The restitution sweep of tests 1-3.
pub const RESTITUTIONS: [f64; 6] = [0.1, 0.3, 0.5, 0.7, 0.9, 1.0];
/// The normal restitution of the oblique tests.
pub const OBLIQUE_E: f64 = 0.9;
/// The incidence angles of test 4, degrees.
pub const ANGLES: [f64; 12] = [
    5.0, 15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0, 80.0, 83.0, 86.0, 89.0,
];
/// The spins of test 6, as the initial slip over the normal speed, `omega r / v_n`.
pub const SPINS: [f64; 8] = [-12.0, -8.0, -4.0, -1.0, 1.0, 4.0, 8.0, 12.0];

/// The schemes and steps the section and the test run: the thesis scheme at 1e-5 and 1e-6 s,
/// the second-order one at the study's 1e-4 s and at 1e-5 s.
pub fn runs() -> [(&'static str, SchemeOptions, f64); 4] {
    [
        ("thesis", SchemeOptions::thesis(), 1e-5),
        ("thesis", SchemeOptions::thesis(), 1e-6),
        ("second_order", SchemeOptions::second_order(), 1e-4),
        ("second_order", SchemeOptions::second_order(), 1e-5),
    ]
}
