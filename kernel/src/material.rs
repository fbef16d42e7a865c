//! Material properties (thesis Table 4-1) and the mass model.

use std::f64::consts::PI;

/// How a disk's mass and moment of inertia follow from its radius.
///
/// The thesis draws 2D disks but its numbers use sphere mass: a 7.5 mm particle
/// "weighs 4.44e-2 N" (section 5.1.1) = 4/3 pi r^3 rho g.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MassModel {
    /// m = 4/3 pi r^3 rho, I = 2/5 m r^2 (the default; the thesis's numbers).
    Sphere,
    /// m = pi r^2 rho t, I = 1/2 m r^2, for a disk of thickness t (metres).
    Disk {
        /// Disk thickness t in metres.
        thickness: f64,
    },
}

impl MassModel {
    /// Mass of a particle of radius `r` and density `rho`.
    pub fn mass(self, r: f64, rho: f64) -> f64 {
        match self {
            MassModel::Sphere => 4.0 / 3.0 * PI * r * r * r * rho,
            MassModel::Disk { thickness } => PI * r * r * rho * thickness,
        }
    }

    /// Moment of inertia about the centre, given the mass.
    pub fn inertia(self, r: f64, mass: f64) -> f64 {
        match self {
            MassModel::Sphere => 0.4 * mass * r * r,
            MassModel::Disk { .. } => 0.5 * mass * r * r,
        }
    }

    /// The name used in scene files and summaries.
    pub fn name(self) -> &'static str {
        match self {
            MassModel::Sphere => "sphere",
            MassModel::Disk { .. } => "disk",
        }
    }
}

/// What the normal dashpot may do while the disks overlap.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NormalLaw {
    /// The total normal force `F_n + D_n` is clamped so it never pulls (the default: thesis
    /// 3.5's "no-tension linear spring-dashpot"); a contact whose dashpot would pull lets go
    /// and coasts apart while it still overlaps.
    #[default]
    NoTension,
    /// The total normal force may pull while the disks overlap (the dashpot resists
    /// separation); the contact ends when the overlap does. The thesis's analytic model of
    /// 5.1, whose numbers its figures fit (`reports/errata.md`); friction needs compression
    /// (no Coulomb capacity but cohesion while the total pulls).
    DashpotPulls,
}

impl NormalLaw {
    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            NormalLaw::NoTension => "no_tension",
            NormalLaw::DashpotPulls => "dashpot_pulls",
        }
    }
}

/// Material and damping properties, SI units (thesis Table 4-1 is in N/cm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Particle density rho, kg/m^3.
    pub density: f64,
    /// Normal contact spring stiffness K_n, N/m.
    pub kn: f64,
    /// Tangential contact spring stiffness K_t, N/m.
    pub kt: f64,
    /// Friction angle phi in degrees, 0 <= phi < 90.
    pub friction_angle_deg: f64,
    /// Cohesion c, N (added to the Coulomb limit).
    pub cohesion: f64,
    /// Contact damping constant beta, s: dashpots c_n = beta K_n, c_t = beta K_t.
    pub beta: f64,
    /// Global damping constant alpha, 1/s (section 3.6).
    pub alpha: f64,
    /// Mass model.
    pub mass_model: MassModel,
    /// What the normal dashpot may do while the disks overlap.
    pub normal_law: NormalLaw,
}

impl Material {
    /// Table 4-1 of the thesis, converted to SI: K_n = 2.0 N/cm = 200 N/m, K_t = 20 N/m.
    pub fn table_4_1() -> Self {
        Material {
            density: 2560.0,
            kn: 200.0,
            kt: 20.0,
            friction_angle_deg: 35.0,
            cohesion: 0.0,
            beta: 0.15,
            alpha: 3.0,
            mass_model: MassModel::Sphere,
            normal_law: NormalLaw::NoTension,
        }
    }

    /// The constants the contact law needs, precomputed once.
    pub fn contact_physics(&self) -> ContactPhysics {
        ContactPhysics {
            kn: self.kn,
            kt: self.kt,
            cn: self.beta * self.kn,
            ct: self.beta * self.kt,
            tan_phi: self.friction_angle_deg.to_radians().tan(),
            cohesion: self.cohesion,
            pulls: self.normal_law == NormalLaw::DashpotPulls,
        }
    }
}

/// Contact physics shared by every contact (one material): springs, dashpots
/// `c = beta k` (section 3.5) and the Coulomb limit `tan(phi)`, `c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPhysics {
    /// Normal spring stiffness, N/m.
    pub kn: f64,
    /// Tangential spring stiffness, N/m.
    pub kt: f64,
    /// Normal dashpot coefficient beta K_n, N s/m.
    pub cn: f64,
    /// Tangential dashpot coefficient beta K_t, N s/m.
    pub ct: f64,
    /// Friction coefficient tan(phi).
    pub tan_phi: f64,
    /// Cohesion, N.
    pub cohesion: f64,
    /// Whether the total normal force may pull ([`NormalLaw::DashpotPulls`]).
    pub pulls: bool,
}

impl ContactPhysics {
    /// The Coulomb capacity of a contact whose total normal force on body i is `normal`
    /// (negative in compression): `|F_n| tan(phi) + c` in compression; only the cohesion while
    /// the total pulls ([`NormalLaw::DashpotPulls`]). For every `normal <= 0` the compression
    /// is `|normal|` to the bit.
    #[inline(always)]
    pub(crate) fn coulomb_cap(&self, normal: f64) -> f64 {
        let compression = if normal < 0.0 { -normal } else { 0.0 };
        compression * self.tan_phi + self.cohesion
    }
}
