//! `[material]`: Table 4-1 defaults, range checks, and `damping_ratio` as an alternative to
//! `beta`.
//!
//! Damping ratio: a linear spring-dashpot contact of stiffness `k_n` and dashpot `c = beta k_n`
//! between a particle of mass `m` and a wall has the damping ratio
//! `zeta = c / (2 sqrt(k_n m))`, so `beta = 2 zeta sqrt(m / k_n)`. The ratio therefore holds
//! exactly for one particle size only: `damping_ratio_radius` names it, and `m` is the mass of a
//! particle of that radius under the scene's density and mass model (a wall contact; two equal
//! particles have the reduced mass m/2 and hence the ratio `zeta / sqrt(2)`).

use dem_kernel::{MassModel, Material, NormalLaw};

use super::error::{Key, SceneError};
use super::file::{MassModelName, MaterialFile, NormalLawName};

/// The validated material. `warnings` receives notes about keys that have no effect.
pub(super) fn material(
    file: &MaterialFile,
    warnings: &mut Vec<String>,
) -> Result<Material, SceneError> {
    let key = |name| Key::of("material", name);
    let table = Material::table_4_1();
    let or = |v: Option<f64>, default: f64| v.unwrap_or(default);
    let density = key("density").positive(or(file.density, table.density))?;
    let kn = key("kn").positive(or(file.kn, table.kn))?;
    let kt = key("kt").non_negative(or(file.kt, table.kt))?;
    let phi =
        key("friction_angle_deg").finite(or(file.friction_angle_deg, table.friction_angle_deg))?;
    if !(0.0..90.0).contains(&phi) {
        return Err(key("friction_angle_deg").error(format!("must be in [0, 90), got {phi}")));
    }
    let cohesion = key("cohesion").non_negative(or(file.cohesion, table.cohesion))?;
    let alpha = key("alpha").non_negative(or(file.alpha, table.alpha))?;
    let thickness = key("thickness").positive(or(file.thickness, 1.0))?;
    let mass_model = match file.mass_model.unwrap_or_default() {
        MassModelName::Sphere => {
            if file.thickness.is_some() {
                warnings.push(
                    "material.thickness: ignored with mass_model = \"sphere\" (it applies to \
                     mass_model = \"disk\" only)"
                        .to_string(),
                );
            }
            MassModel::Sphere
        }
        MassModelName::Disk => MassModel::Disk { thickness },
    };
    let beta = beta(file, density, kn, mass_model, table.beta)?;
    Ok(Material {
        density,
        kn,
        kt,
        friction_angle_deg: phi,
        cohesion,
        beta,
        alpha,
        mass_model,
        normal_law: match file.normal_law.unwrap_or_default() {
            NormalLawName::NoTension => NormalLaw::NoTension,
            NormalLawName::DashpotPulls => NormalLaw::DashpotPulls,
        },
    })
}

/// `beta` as given, or converted from `damping_ratio` (see the module documentation).
fn beta(
    file: &MaterialFile,
    density: f64,
    kn: f64,
    model: MassModel,
    default: f64,
) -> Result<f64, SceneError> {
    let key = |name| Key::of("material", name);
    match (file.beta, file.damping_ratio, file.damping_ratio_radius) {
        (Some(_), Some(_), _) => Err(Key::top("material")
            .error("give either beta or damping_ratio, not both (they set the same dashpot)")),
        (_, None, Some(_)) => Err(key("damping_ratio_radius")
            .error("is only used with damping_ratio, which is not given")),
        (_, Some(_), None) => Err(key("damping_ratio_radius").error(
            "is required with damping_ratio: the radius (m) of the particle the ratio is meant for",
        )),
        (beta, None, None) => key("beta").non_negative(beta.unwrap_or(default)),
        (None, Some(zeta), Some(radius)) => {
            let zeta = key("damping_ratio").non_negative(zeta)?;
            let radius = key("damping_ratio_radius").positive(radius)?;
            let beta = 2.0 * zeta * (model.mass(radius, density) / kn).sqrt();
            if beta.is_finite() {
                Ok(beta)
            } else {
                Err(key("damping_ratio").error(format!(
                    "converts to a non-finite beta = {beta} s (damping_ratio_radius = {radius} m)"
                )))
            }
        }
    }
}
