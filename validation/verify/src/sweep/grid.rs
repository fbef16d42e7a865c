//! The parameter grids of the sweeps (issue 3, thesis 5.1).

use crate::cases::{wall, CaseOptions, OverlapSeries};
use crate::compare::{collision as collision_cmp, wall as wall_cmp};
use dem_kernel::{MassModel, Material};
use dem_oracles::collision::ContactModel;

/// The two mass models: sphere (the thesis's stated weight) and disk of 1 m thickness (the
/// convention its damping labels hold in; see the errata).
pub const MASS_MODELS: [MassModel; 2] = [MassModel::Sphere, MassModel::Disk { thickness: 1.0 }];

/// The global damping values of the sweep, 1/s (thesis Figures 5-6 and 5-7).
pub const ALPHAS: [f64; 5] = [0.0, 0.5, 1.0, 3.0, 10.0];

/// The fixed contact damping values of the sweep, s; the critical value of each scene and mass
/// model is added by [`wall_betas`] and [`collision_betas`].
pub const FIXED_BETAS: [f64; 5] = [0.0, 0.001, 0.01, 0.05, 0.1];

/// Time steps of the sweeps, largest first: the factor-of-2 ladder `1e-4 * 2^k`,
/// `k = 3 ..= -6` (8e-4 to 1.5625e-6 s) together with the decades 1e-3, 1e-5 and 1e-6 s, so the
/// thesis's 1e-4 s and a decade either side of it are all grid points.
pub fn dts() -> Vec<f64> {
    let mut v: Vec<f64> = (-6..=3).map(|k| 1e-4 * 2f64.powi(k)).collect();
    v.extend([1e-3, 1e-5, 1e-6]);
    v.sort_by(|a, b| b.total_cmp(a));
    v
}

/// Largest dt of the observed-order fits, s: the points at or below it are in the asymptotic
/// range for both mass models (`omega dt <= 0.021` for the sphere).
pub const FIT_DT_MAX: f64 = 1e-4;

fn with_critical(critical: f64) -> Vec<f64> {
    let mut v = FIXED_BETAS.to_vec();
    v.push(critical);
    v.sort_by(f64::total_cmp);
    v
}

/// Critical contact damping of the wall scene, `2 sqrt(m/k)`, s.
pub fn wall_critical_beta(mass_model: MassModel) -> f64 {
    let opt = CaseOptions::thesis(1e-4, 0.0, 0.0).with_mass_model(mass_model);
    wall_cmp::oracle(&opt).critical_beta()
}

/// Critical contact damping of the collision, `2 sqrt(mu/k)` with `mu = m/2`, s.
pub fn collision_critical_beta(mass_model: MassModel) -> f64 {
    let opt = CaseOptions::thesis(1e-4, 0.0, 0.0).with_mass_model(mass_model);
    collision_cmp::oracle(&opt, ContactModel::NoTension).critical_beta()
}

/// The wall's beta values, ascending: {0, 0.001, 0.01, critical, 0.05, 0.1} s.
pub fn wall_betas(mass_model: MassModel) -> Vec<f64> {
    with_critical(wall_critical_beta(mass_model))
}

/// The collision's beta values, ascending, with its own critical value.
pub fn collision_betas(mass_model: MassModel) -> Vec<f64> {
    with_critical(collision_critical_beta(mass_model))
}

/// Gravity of the wall scene in the sweeps and figures, m/s^2: the particle's weight is the
/// sphere's, `m g = 4.44e-2 N` as the thesis states (5.1.1), under both mass models. For the
/// sphere that is g = 9.81; the 1 m disk (m = 0.452 kg) gets g = 0.0981, so its static deflection
/// is the stated `0.03 r` too. At g = 9.81 the disk would settle `2.96 r` deep, and the kernel's
/// guard stops any contact deeper than r. The scene is linear in g, so errors relative to
/// `m g / k` do not depend on this choice ([`to_standard_gravity`]).
pub fn wall_gravity(mass_model: MassModel) -> f64 {
    let rho = Material::table_4_1().density;
    let sphere = MassModel::Sphere.mass(wall::RADIUS, rho);
    wall::GRAVITY * (sphere / mass_model.mass(wall::RADIUS, rho))
}

/// A wall run at [`wall_gravity`] rescaled to g = [`wall::GRAVITY`], the gravity of
/// [`crate::compare::wall::oracle`]: overlap and rates times `GRAVITY / wall_gravity` (exactly 1
/// for the sphere). Exact for the linear scene, up to rounding.
pub fn to_standard_gravity(mass_model: MassModel, s: &OverlapSeries) -> OverlapSeries {
    let f = wall::GRAVITY / wall_gravity(mass_model);
    let scale = |v: &[f64]| v.iter().map(|x| x * f).collect();
    OverlapSeries {
        dt: s.dt,
        overlap: scale(&s.overlap),
        rate_half: scale(&s.rate_half),
        rate: scale(&s.rate),
    }
}

/// Short name of a mass model for tables and legends.
pub fn mass_name(mass_model: MassModel) -> String {
    match mass_model {
        MassModel::Sphere => "sphere".into(),
        MassModel::Disk { thickness } => format!("disk {thickness} m"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ladder_spans_three_decades_and_holds_the_thesis_step() {
        let d = dts();
        assert_eq!((d[0], *d.last().unwrap()), (1e-3, 1e-6));
        assert!(d.contains(&1e-4) && d.contains(&1e-5));
        assert!(d
            .windows(2)
            .all(|w| w[0] > w[1] && w[0] / w[1] <= 2.0 + 1e-12));
    }

    #[test]
    fn critical_betas_match_the_errata() {
        let disk = MASS_MODELS[1];
        assert!((wall_critical_beta(disk) - 0.095).abs() < 5e-4);
        assert!((wall_critical_beta(MassModel::Sphere) - 0.0095).abs() < 5e-5);
        let ratio = wall_critical_beta(disk) / collision_critical_beta(disk);
        assert!((ratio - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(wall_betas(disk).len(), 6);
        assert_eq!(wall_gravity(MassModel::Sphere), wall::GRAVITY);
        assert!((wall_gravity(disk) - 0.0981).abs() < 1e-12);
    }
}
