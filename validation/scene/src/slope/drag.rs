//! The flow-generated drag of thesis section 4.4 and the flow velocity it stands for.
//!
//! On every surface particle a horizontal force in the downslope direction (+x: the heaps are
//! high at the left wall) of magnitude
//!
//! `F_D(i, t) = H r(i) min(t / t_ramp, 1)`, `t_ramp = 1 s`,
//!
//! held from `t_ramp` to the end of the run (3 s). The vertical drag component is taken as
//! cancelled by buoyancy, as the thesis assumes, so only the horizontal force is applied.
//!
//! The thesis states the flow velocities from the drag equation `F_D = 1/2 rho V^2 C_d A`
//! with `F_D = H r`, `rho = 1000 kg/m^3`, `C_d = 0.75` and `A = 2 r` (per metre of the plane
//! problem): `V = sqrt(2 H r / (rho C_d 2 r)) = sqrt(H / (rho C_d))`, independent of r.
//! [`flow_velocity`] evaluates it; the report compares it with the stated 0.65/0.73/0.76 m/s.

/// Density of water in the drag equation, kg/m^3 (thesis 4.4).
pub const WATER_DENSITY: f64 = 1000.0;
/// Drag coefficient (thesis 4.4: between 0.5 for a sphere and 0.8 for a cube).
pub const DRAG_COEFFICIENT: f64 = 0.75;
/// Duration of the linear ramp of the drag, s (thesis 4.4).
pub const RAMP: f64 = 1.0;

/// The drag law: `H r min(t / ramp, 1)` along +x.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Drag {
    /// Coefficient H, N/m.
    pub h: f64,
    /// Ramp duration, s.
    pub ramp: f64,
}

impl Drag {
    /// The thesis's drag with coefficient `h` (N/m) and its 1 s ramp.
    pub fn thesis(h: f64) -> Self {
        Drag { h, ramp: RAMP }
    }

    /// Magnitude on a particle of radius `r` at time `t`, N.
    #[inline]
    pub fn magnitude(&self, r: f64, t: f64) -> f64 {
        let s = if self.ramp > 0.0 {
            (t / self.ramp).clamp(0.0, 1.0)
        } else {
            1.0
        };
        self.h * r * s
    }
}

/// The flow velocity that the drag coefficient `h` implies, m/s:
/// `H r = 1/2 rho V^2 C_d (2 r)` gives `V = sqrt(H / (rho C_d))`.
pub fn flow_velocity(h: f64) -> f64 {
    (h / (WATER_DENSITY * DRAG_COEFFICIENT)).sqrt()
}

/// The drag coefficient that a flow velocity implies, N/m (inverse of [`flow_velocity`]).
pub fn drag_coefficient_for(v: f64) -> f64 {
    WATER_DENSITY * DRAG_COEFFICIENT * v * v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_and_hold() {
        let d = Drag::thesis(4.0);
        assert_eq!(d.magnitude(0.01, 0.0), 0.0);
        assert!((d.magnitude(0.01, 0.5) - 0.02).abs() < 1e-15);
        assert_eq!(d.magnitude(0.01, 2.0), 0.04);
    }

    #[test]
    fn velocity_is_independent_of_radius_and_inverts() {
        let v = flow_velocity(4.0);
        assert!((v - (4.0f64 / 750.0).sqrt()).abs() < 1e-15);
        assert!((drag_coefficient_for(v) - 4.0).abs() < 1e-12);
    }
}
