//! A small settled packing for the stability measurements: polydisperse disks (radii uniform in
//! 5-10 mm, the thesis's range) dropped from a loose grid into a box (floor and two side walls)
//! and settled with strong damping, using the kernel's cell search ([`Nbs`]) and the Coulomb
//! limit of [`SettlingLaw`]. Deterministic (a fixed linear congruential sequence, no random crate).
//!
//! Settling: contact damping at the critical value of the smallest disk on one contact,
//! `beta = 2 sqrt(m_min / K_n)`, global damping `alpha = 20/s`, and a time step of a fifth of
//! the single-contact limit for the coordination-4 frequency `2 sqrt(K_n/m_min)`, for 2 s of
//! simulated time (the fall from the top row takes about 0.25 s).

use dem_kernel::SavedContacts;
use dem_kernel::{
    EnergyLedger, Frictionless, Material, Nbs, NoExternal, Particles, SchemeOptions, Setup,
    Simulation, TangentialLaw, Vec2, Wall,
};
use dem_scene::packing::SettlingLaw;

use dem_scene::limits::closed_form::lagged_dashpot_limit;
use dem_scene::limits::network::Network;
use dem_scene::run_loop;

/// A settled packing: its setup (half-step velocities as left by the settling) and its contact
/// history, so a run resumes exactly.
#[derive(Clone, Debug)]
pub struct Packing {
    /// Particles, walls, material and the settling dt.
    pub setup: Setup,
    /// The contact history at the end of the settling.
    pub contacts: SavedContacts,
    /// Largest particle speed at the end of the settling, m/s.
    pub residual_speed: f64,
}

/// Perturbation speed of [`Packing::perturb`], m/s.
pub const PERTURBATION: f64 = 1e-6;

/// A deterministic sequence in `[0, 1)` (Knuth's MMIX LCG, top 53 bits).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

impl Packing {
    /// Drops `columns x rows` disks into a box `columns x 22 mm` wide with normal stiffness `kn`
    /// (K_t = K_n/10) and settles them (module doc).
    pub fn settle(columns: usize, rows: usize, kn: f64) -> Packing {
        Self::settle_with(columns, rows, kn, kn / 10.0)
    }

    /// [`Self::settle`] with tangential stiffness `kt` (0: frictionless contacts, settled without
    /// the tangential law, so no tangential force at all).
    pub fn settle_with(columns: usize, rows: usize, kn: f64, kt: f64) -> Packing {
        let mut m = Material::table_4_1();
        m.kn = kn;
        m.kt = kt;
        let m_min = m.mass_model.mass(0.005, m.density);
        m.beta = 2.0 * (m_min / kn).sqrt();
        m.alpha = 20.0;
        let omega = 2.0 * (kn / m_min).sqrt();
        let dt = 0.2 * lagged_dashpot_limit(omega, 0.5 * m.beta * omega * omega / omega);
        let pitch = 0.022;
        let width = columns as f64 * pitch;
        let mut rng = Lcg(7);
        let mut particles = Particles::new();
        for row in 0..rows {
            for col in 0..columns {
                let r = 0.005 + 0.005 * rng.next();
                let jitter = 0.001 * (rng.next() - 0.5);
                let pos = Vec2::new(
                    (col as f64 + 0.5) * pitch + jitter,
                    0.011 + row as f64 * pitch,
                );
                particles.push(pos, Vec2::zeros(), 0.0, r, m.density, m.mass_model);
            }
        }
        let wall = |p: Vec2, n: Vec2| Wall::new(p, n).expect("unit normal");
        let walls = vec![
            wall(Vec2::zeros(), Vec2::new(0.0, 1.0)),
            wall(Vec2::zeros(), Vec2::new(1.0, 0.0)),
            wall(Vec2::new(width, 0.0), Vec2::new(-1.0, 0.0)),
        ];
        let setup = Setup {
            particles,
            walls,
            material: m,
            gravity: Vec2::new(0.0, -9.81),
            dt,
            options: SchemeOptions::default(),
        };
        if kt > 0.0 {
            Self::settled::<SettlingLaw>(setup)
        } else {
            Self::settled::<Frictionless>(setup)
        }
    }

    /// Settles `setup` for 2 s under the tangential law `T`.
    fn settled<T: TangentialLaw>(setup: Setup) -> Packing {
        let steps = dem_kernel::steps_covering(2.0, setup.dt);
        let mut sim = Simulation::builder(setup.clone())
            .detector(Nbs::new())
            .law(T::default())
            .build();
        run_loop::steps(&mut sim, steps).expect("the settling run is far below its limit");
        let p = sim.particles().clone();
        let residual_speed = p.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        Packing {
            setup: Setup {
                particles: p,
                ..setup
            },
            contacts: sim.saved_contacts(),
            residual_speed,
        }
    }

    /// The linearised contact network of the settled state (sticking contacts).
    pub fn network(&self) -> Network<'_> {
        let m = &self.setup.material;
        Network::from_contacts(
            &self.setup.particles,
            &self.setup.walls,
            self.contacts.pairs.iter().map(|c| (c.0, c.1)),
            self.contacts.walls.iter().map(|c| (c.0, c.1)),
            m.kn,
            m.kt,
        )
    }

    /// Adds a deterministic velocity perturbation of size [`PERTURBATION`] to every disk, so
    /// that every mode is excited.
    pub fn perturb(&self, p: &mut Particles) {
        let mut rng = Lcg(11);
        for i in 0..p.len() {
            let d = Vec2::new(rng.next() - 0.5, rng.next() - 0.5);
            p.vel[i] += d * (2.0 * PERTURBATION);
            p.omega[i] += (rng.next() - 0.5) * 2.0 * PERTURBATION / p.radius[i];
        }
    }

    /// A simulation that continues this settled packing from `setup` (its own [`Self::setup`],
    /// possibly with another dt, damping or perturbed velocities), the contact history loaded.
    pub fn simulation<L: EnergyLedger>(
        &self,
        setup: Setup,
        ledger: L,
    ) -> Simulation<Nbs, SettlingLaw, NoExternal, L> {
        let mut sim = Simulation::builder(setup)
            .detector(Nbs::new())
            .law(SettlingLaw::default())
            .ledger(ledger)
            .build();
        sim.load_history(0, &self.contacts);
        sim
    }
}
