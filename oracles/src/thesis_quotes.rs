//! Numbers quoted in the thesis (2017), SI units, each with its section, and
//! the two mass models needed to check them. The tests of this module
//! verify the errata listed in the crate doc by computation.

use std::f64::consts::PI;

/// Particle density `rho = 2.56 g/cm^3 = 2560 kg/m^3` (section 4.5, Table 4-1).
pub const PARTICLE_DENSITY: f64 = 2560.0;
/// Normal contact stiffness `K_n = 2.0 N/cm = 200 N/m` (section 4.5, Table 4-1; 5.1.1).
pub const NORMAL_STIFFNESS: f64 = 200.0;
/// Gravitational acceleration (m/s^2). Not printed; implied by the weight
/// and sphere mass of section 5.1.1 (`4.44e-2 N / 4.524e-3 kg = 9.81`).
pub const GRAVITY: f64 = 9.81;

/// Radius of the smallest particle, 5 mm (abstract and section 4.1: radii 5–10 mm).
pub const SMALLEST_RADIUS: f64 = 5e-3;
/// Time step of the packing simulations, `1e-6 s` (section 3.3, Table 4-1).
pub const TIME_STEP: f64 = 1e-6;
/// Quoted ratio `dt / sqrt(m/k) = 0.003` for the smallest particle (section 3.3).
pub const QUOTED_DT_RATIO: f64 = 0.003;

/// Radius of the largest particle, 10 mm (section 4.5).
pub const LARGEST_RADIUS: f64 = 10e-3;
/// Quoted self-weight deflection of the largest particle, `4e-4 r` (section 4.5).
pub const QUOTED_DEFLECTION_RATIO: f64 = 4e-4;

/// Radius of the wall-test particle, 7.5 mm (section 5.1.1).
pub const WALL_RADIUS: f64 = 7.5e-3;
/// Weight of the wall-test particle, `4.44e-2 N` (section 5.1.1).
pub const WALL_WEIGHT: f64 = 4.44e-2;
/// Static deflection `m g / K_n = 2.22e-2 cm` (section 5.1.1).
pub const WALL_STATIC_DEFLECTION: f64 = 2.22e-4;
/// The same deflection quoted as a fraction of the radius, `0.03 r` (section 5.1.1).
pub const WALL_DEFLECTION_RATIO: f64 = 0.03;
/// Quoted critical contact damping `beta = 0.095 (s)` (section 5.1.1).
pub const WALL_CRITICAL_BETA: f64 = 0.095;
/// Time step of the wall test, `1e-4 s` (section 5.1.1).
pub const WALL_TIME_STEP: f64 = 1e-4;
/// `beta = 0.01 s`, called under-damped (section 5.1.1, Figure 5-4).
pub const WALL_BETA_CALLED_UNDER_DAMPED: f64 = 0.01;
/// `beta = 0.1 s`, called over-damped (section 5.1.1, Figures 5-3 and 5-5).
pub const WALL_BETA_CALLED_OVER_DAMPED: f64 = 0.1;

/// Initial velocity of the two-disk test, `1 cm/s` (section 5.1.2).
pub const COLLISION_V0: f64 = 0.01;

/// Mass of a sphere of radius `r`: `4/3 pi r^3 rho` (kg), the model that
/// reproduces the thesis's quoted weight and static deflection (5.1.1).
pub fn sphere_mass(radius: f64) -> f64 {
    4.0 / 3.0 * PI * radius.powi(3) * PARTICLE_DENSITY
}

/// Mass of a disk of radius `r` and unit (1 m) thickness: `pi r^2 rho` (kg),
/// the model that reproduces the thesis's quoted `beta_c = 0.095` (5.1.1).
pub fn disk_mass(radius: f64) -> f64 {
    PI * radius * radius * PARTICLE_DENSITY
}

/// Sampling interval of the section 5.1 figures: "Data points for every 0.02 sec were used to
/// create the figures" (section 5.1.1).
pub const FIGURE_SAMPLING_INTERVAL: f64 = 0.02;
/// Figure 5-3: "Once the system was over-damped, beta = 0.1, [...] the particle settled into its
/// quasi-static equilibrium within about 0.5 seconds" (section 5.1.1), s.
pub const FIG_5_3_OVER_DAMPED_SETTLING_TIME: f64 = 0.5;
/// Figure 5-9: "the error increases to a maximum value of 3% for beta = 0.001" (section 5.1.2), %.
pub const FIG_5_9_PEAK_ERROR_BETA_0_001: f64 = 3.0;
/// Figure 5-9: "[...] and 8% for beta = 0.01" (section 5.1.2), %.
pub const FIG_5_9_PEAK_ERROR_BETA_0_01: f64 = 8.0;
/// Figure 5-9: "[...] and then decreases to about 1%" (section 5.1.2, the two under-damped
/// cases beta = 0.001 and 0.01), %.
pub const FIG_5_9_LATE_ERROR_UNDER_DAMPED: f64 = 1.0;
/// Figure 5-9: "The final error in calculating particle velocity after collision decreased from
/// about 6%" at beta = 0 (section 5.1.2), %.
pub const FIG_5_9_FINAL_ERROR_UNDAMPED: f64 = 6.0;
/// Figure 5-9: "[...] to 0.01% as the damping coefficient, beta, increased from zero to 0.1"
/// (section 5.1.2), %.
pub const FIG_5_9_FINAL_ERROR_BETA_0_1: f64 = 0.01;
/// Figure 5-9: for the over-damped contact the difference from the analytical solution "was
/// negligible, less than 0.16%, throughout the collision" (section 5.1.2), %.
pub const FIG_5_9_OVER_DAMPED_MAX_ERROR: f64 = 0.16;
/// The largest beta of Figures 5-9 to 5-12, 0.1 s, the over-damped collision (section 5.1.2).
pub const COLLISION_BETA_CALLED_OVER_DAMPED: f64 = 0.1;
/// Figure 5-11: "Change in momentum of the system was negligible in all simulations, less than
/// 10^-12 %" (section 5.1.2), %.
pub const FIG_5_11_MOMENTUM_CHANGE_BOUND: f64 = 1e-12;
/// Figure 5-12: the kinetic-energy change "increased from 0% to about 50%" (section 5.1.2), %.
pub const FIG_5_12_KINETIC_ENERGY_CHANGE: f64 = 50.0;
/// Figure 5-12: "[...] as the contact damping coefficient, beta, was increased from zero to
/// 0.05. The dissipation of the kinetic energy of the system did not change as beta increased
/// from 0.05 to 0.1" (section 5.1.2), s.
pub const FIG_5_12_PLATEAU_BETA: f64 = 0.05;

// Section 4.3-4.4 and 5.2: the reinforced-slope study.

/// Reinforcing spring stiffness as a multiple of K_n, `K_r = 0.2 K_n` (sections 4.3, 5.2.1).
pub const REINFORCEMENT_STIFFNESS_RATIO: f64 = 0.2;
/// Stiff, unbreakable variant `K_r = 100 K_n` (section 5.2.2, second set).
pub const STIFF_REINFORCEMENT_RATIO: f64 = 100.0;
/// Springs break when either end's speed exceeds 2 cm/s (section 4.3), m/s.
pub const REINFORCEMENT_BREAK_SPEED: f64 = 0.02;
/// Drag ramp duration, 1 s (sections 4.4, 5.2.1), s.
pub const DRAG_RAMP: f64 = 1.0;
/// Run length, 3 s (section 5.2.1), s.
pub const SLOPE_RUN_TIME: f64 = 3.0;
/// Drag coefficients H = 3.2, 4.0, 4.4 N/m (section 4.4).
pub const DRAG_H: [f64; 3] = [3.2, 4.0, 4.4];
/// The flow velocities stated for those H, 0.65, 0.73, 0.76 m/s (section 4.4).
pub const STATED_FLOW_VELOCITY: [f64; 3] = [0.65, 0.73, 0.76];
/// Water density of the drag equation, 1000 kg/m^3 (section 4.4).
pub const WATER_DENSITY: f64 = 1000.0;
/// Drag coefficient C_d = 0.75 (section 4.4).
pub const DRAG_COEFFICIENT: f64 = 0.75;
/// Surface-rule side strips: x < 4 cm and x > 48 cm (section 5.2.2), m.
pub const SURFACE_STRIPS: [f64; 2] = [0.04, 0.48];
/// Envelope ("more advanced") surface update interval, 0.01 s (section 5.2.2), s.
pub const SURFACE_UPDATE_INTERVAL: f64 = 0.01;
/// Linear fit `Delta-S = 0.52 x slope` (cm, degrees) at 0.65 m/s, H = 3.2 (section 6).
pub const FIT_H32_SLOPE: f64 = 0.52;
/// Linear fit `Delta-S = 0.74 x slope + 0.12` (cm, degrees) at 0.73 m/s, H = 4.0 (section 6).
pub const FIT_H40: (f64, f64) = (0.74, 0.12);
/// Reductions by reinforcement, 10 % to 65 % (identical packings, envelope rule, H = 3.2;
/// section 5.2.2, Fig. 5-28), %.
pub const REDUCTION_H32: (f64, f64) = (10.0, 65.0);
/// Reductions on the 8.7 degree packing, 29 % to 65 % (section 5.2.2), %.
pub const REDUCTION_H32_LOWEST_SLOPE: (f64, f64) = (29.0, 65.0);
/// Reductions at H = 4.0, 11 % to 64 % (section 5.2.2, Fig. 5-31), %.
pub const REDUCTION_H40: (f64, f64) = (11.0, 64.0);
/// 25 % deep and 50 % shallow: the most effective patterns, 32 % to 65 % (section 6), %.
pub const REDUCTION_BEST_PATTERNS: (f64, f64) = (32.0, 65.0);
/// Increase of displacements for +25 % drag (3.2 -> 4.0), 35 % to 96 % (Fig. 5-32), %.
pub const INCREASE_25_PERCENT_DRAG: (f64, f64) = (35.0, 96.0);
/// Maximum spring forces 0.24 to 0.67 N (section 5.2.2, Fig. 5-29), N.
pub const MAX_SPRING_FORCE: (f64, f64) = (0.24, 0.67);
/// Linear rule, 8.7 and 12.9 degree packings: reinforcement reduced displacements 2 % to 24 %
/// (section 5.2.2, Fig. 5-24), %.
pub const REDUCTION_LINEAR_RULE: (f64, f64) = (2.0, 24.0);
/// +10 % drag (4.0 -> 4.4), linear rule: 3 % to 45 % increase (section 5.2.2, Fig. 5-25), %.
pub const INCREASE_10_PERCENT_DRAG: (f64, f64) = (3.0, 45.0);
/// ... except the unreinforced 12.9 degree packing, 7 % decrease (section 5.2.2), %.
pub const DECREASE_10_PERCENT_DRAG_12_9: f64 = -7.0;
/// Random packings: reinforcement reduced displacements in 35 of 40 runs (section 6).
pub const RANDOM_REDUCED_RUNS: (usize, usize) = (35, 40);

/// Figures quoted from peer codes, not from the thesis: kept in this module so that every
/// quotation of the project lives in one place.
pub mod peer {
    /// LAMMPS `gran/hooke/history` with `limit_damping`, beta = 0.001 s, sphere mass: relative
    /// restitution error of the two-disk collision of 5.1.2 against the no-tension oracle at
    /// dt = 1e-4, 1e-5, 1e-6 s, measured on a machine of this project's kind (issue 3's text).
    pub const LAMMPS_RESTITUTION_ERROR: [(f64, f64); 3] =
        [(1e-4, 2.4e-3), (1e-5, 2.3e-4), (1e-6, 2.3e-5)];
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{ContactModel, HeadOnCollision};
    use crate::derived::critical_beta;
    use crate::testutil::central;
    use crate::wall::WallSettling;

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    /// Erratum 1 and its consequence for the damping labels.
    #[test]
    fn critical_beta_holds_for_a_disk_not_for_the_quoted_sphere() {
        let m = sphere_mass(WALL_RADIUS);
        assert!(
            rel(m * GRAVITY, WALL_WEIGHT) < 2e-3,
            "quoted weight is the sphere's"
        );
        assert!(rel(m * GRAVITY / NORMAL_STIFFNESS, WALL_STATIC_DEFLECTION) < 2e-3);
        assert!(rel(WALL_STATIC_DEFLECTION / WALL_RADIUS, WALL_DEFLECTION_RATIO) < 0.02);
        let sphere_beta_c = critical_beta(NORMAL_STIFFNESS, m);
        assert!(
            rel(sphere_beta_c, 9.5e-3) < 2e-3,
            "beta_c = {sphere_beta_c}"
        );
        assert!(rel(sphere_beta_c, WALL_CRITICAL_BETA) > 0.8);
        let disk_beta_c = critical_beta(NORMAL_STIFFNESS, disk_mass(WALL_RADIUS));
        assert!(
            rel(disk_beta_c, WALL_CRITICAL_BETA) < 2e-3,
            "beta_c = {disk_beta_c}"
        );
        // With the sphere the "under-damped" beta = 0.01 is over-damped (zeta = 1.05).
        let wall = |beta| WallSettling {
            mass: m,
            kn: NORMAL_STIFFNESS,
            beta,
            gravity: GRAVITY,
        };
        assert!(wall(WALL_BETA_CALLED_UNDER_DAMPED).zeta() > 1.0);
        assert!(wall(WALL_BETA_CALLED_OVER_DAMPED).zeta() > 10.0);
        let disk = WallSettling {
            mass: disk_mass(WALL_RADIUS),
            ..wall(WALL_BETA_CALLED_UNDER_DAMPED)
        };
        assert!(disk.zeta() < 1.0);
    }

    /// Two equal disks, section 5.1.2 set-up, with `v0` in cm/s as printed.
    fn equal_disks(zeta: f64, v0: f64) -> HeadOnCollision {
        let m = sphere_mass(WALL_RADIUS);
        let beta = zeta * critical_beta(NORMAL_STIFFNESS, 0.5 * m);
        HeadOnCollision {
            m1: m,
            m2: m,
            kn: NORMAL_STIFFNESS,
            beta,
            v0,
            model: ContactModel::PullingDashpot,
        }
    }

    /// Erratum 2: the under-damped `x1-dot` has `zeta/sqrt(1-zeta^2)`, not
    /// `zeta/(2 sqrt(1-zeta^2))`.
    #[test]
    fn under_damped_velocity_formula_has_a_spurious_half() {
        let zeta: f64 = 0.3;
        let p = equal_disks(zeta, 1.0);
        let (w, z) = (p.omega(), p.zeta());
        let wd = w * (1.0 - z * z).sqrt();
        let formula = |t: f64, factor: f64| {
            let decay = (-z * w * t).exp();
            0.5 * (decay * (wd * t).cos()
                - factor * z / (1.0 - z * z).sqrt() * decay * (wd * t).sin())
                + 0.5
        };
        let t = 0.3 * std::f64::consts::PI / wd;
        assert!((p.v1(t) - formula(t, 1.0)).abs() <= 16.0 * f64::EPSILON);
        assert!((p.v1(t) - formula(t, 0.5)).abs() > 0.02);
    }

    /// Erratum 3: the forces on the two disks are opposite (`m x1'' = -F`,
    /// `m x2'' = +F`, `F = k Delta + beta k Delta-dot`, not `Delta-double-dot`);
    /// with the printed equal signs `Delta'' = x1'' - x2''` would vanish. The
    /// printed result `m Delta'' = -2 k Delta - 2 beta k Delta'` is right.
    #[test]
    fn disk_forces_are_opposite() {
        let p = equal_disks(0.3, COLLISION_V0);
        let (w, m) = (p.omega(), p.m1);
        let t = 0.4 / w;
        let h = 0.1 / (w * 1.6);
        let noise = 32.0 * f64::EPSILON * p.v0;
        let mv = 1.6 * p.v0;
        let a1 = central(|s| p.v1(s), t, h, 1.6 * w, mv, noise);
        let a2 = central(|s| p.v2(s), t, h, 1.6 * w, mv, noise);
        let f = p.contact_force(t);
        assert!(f > 0.0);
        assert!((m * a1.d1 + f).abs() <= m * a1.tol1 && (m * a2.d1 - f).abs() <= m * a2.tol1);
        let dd = a1.d1 - a2.d1; // Delta'' (Delta' = v1 - v2), far from zero
        assert!(dd.abs() > 1e3 * (a1.tol1 + a2.tol1));
        let (k, c) = (p.kn, p.beta * p.kn);
        assert!(
            (m * dd + 2.0 * k * p.overlap(t) + 2.0 * c * p.overlap_rate(t)).abs()
                <= 2.0 * m * (a1.tol1 + a2.tol1)
        );
    }

    /// Erratum 4: `Delta-dot(0) = 1` is `v0 = 1 cm/s`; in SI the printed
    /// unit-rate `Delta(t)` must be scaled by `v0 = 0.01 m/s`.
    #[test]
    fn printed_overlap_is_per_unit_initial_rate() {
        let p = equal_disks(0.3, COLLISION_V0);
        let (w, z) = (p.omega(), p.zeta());
        let wd = w * (1.0 - z * z).sqrt();
        for t in [0.1 / w, 1.0 / w, 2.0 / w] {
            let printed = (-z * w * t).exp() * (wd * t).sin() / wd;
            assert!(
                (p.overlap(t) - COLLISION_V0 * printed).abs()
                    <= 16.0 * f64::EPSILON * COLLISION_V0 / w
            );
        }
    }

    /// Erratum 5: `dt = 1e-6 s` is `3.9e-4 sqrt(m/k)` for the 5 mm sphere,
    /// not `0.003 sqrt(m/k)`; the quote implies `k = m (0.003/dt)^2 = 1.2e4 N/m`.
    #[test]
    fn time_step_ratio_is_misquoted() {
        let m = sphere_mass(SMALLEST_RADIUS);
        let ratio = TIME_STEP / (m / NORMAL_STIFFNESS).sqrt();
        assert!(rel(ratio, 3.86e-4) < 2e-3, "ratio = {ratio}");
        let disk_ratio = TIME_STEP / (disk_mass(SMALLEST_RADIUS) / NORMAL_STIFFNESS).sqrt();
        assert!(
            rel(disk_ratio, QUOTED_DT_RATIO) > 0.9,
            "neither mass model gives 0.003"
        );
        let implied_k = m * (QUOTED_DT_RATIO / TIME_STEP).powi(2);
        assert!(rel(implied_k, 1.21e4) < 5e-3, "k = {implied_k}");
    }

    /// Erratum 6: `m g / k = 0.053 r` for the 10 mm sphere on 200 N/m, not
    /// `4e-4 r`; the quote implies `k = m g / (4e-4 r) = 2.6e4 N/m`.
    #[test]
    fn static_deflection_ratio_is_misquoted() {
        let weight = sphere_mass(LARGEST_RADIUS) * GRAVITY;
        let ratio = weight / NORMAL_STIFFNESS / LARGEST_RADIUS;
        assert!(rel(ratio, 0.0526) < 2e-3, "ratio = {ratio}");
        let implied_k = weight / (QUOTED_DEFLECTION_RATIO * LARGEST_RADIUS);
        assert!(rel(implied_k, 2.63e4) < 2e-3, "k = {implied_k}");
    }
}
