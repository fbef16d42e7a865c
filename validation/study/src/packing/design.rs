//! The design of the twelve packings: targets, the generation domain that produces each one,
//! and the material and time step.
//!
//! Domain design. Each heap is a trapezoid over the 52 cm box ([`Domain::heap`]): its mean
//! height `H` sets the particle count and its drop `hL - hR` the slope. The count is reached by
//! iterating `H <- H N / N_generated` (generation is cheap) until it is within
//! [`COUNT_TOLERANCE`]. Settling compacts the heap (generated solid fraction about 0.7, settled
//! about 0.88) and lets its surface slump, so the generated drop is the settled one divided by
//! [`SLOPE_RETENTION`]: `hL - hR = W tan(theta) / kappa`. After settling, a packing whose slope
//! misses the target by more than [`SLOPE_TOLERANCE_DEG`] is generated again, up to
//! [`KAPPA_ROUNDS`] times, with `kappa` re-estimated from all its tries so far (a secant on
//! the settled tangent against the generated one between the closest tries either side of
//! the target once there are such, else the least-squares ratio of settled to generated
//! tangents, a secant through the origin that averages the noise of the few surface particles
//! of the flattest heaps instead of chasing it), then up to [`SEED_RETRIES`] times more with that `kappa` and another seed. The try
//! closest to the target is kept.

use dem_kernel::Material;

use super::domain::Domain;
use super::generate::{generate, GenerationError, GenerationSpec, Specimen};

/// Box width, m (thesis 5.2.2: surface strips x < 4 cm and x > 48 cm).
pub const BOX_WIDTH: f64 = 0.52;
/// Smallest radius, m (thesis 4.1: 5 mm).
pub const R_MIN: f64 = 0.005;
/// Largest radius, m (thesis 4.1: 10 mm).
pub const R_MAX: f64 = 0.01;
/// Minimum distance of the random points, m: triangles of about 3 cm sides, whose incircles
/// (about 8 mm) sit in the band.
pub const SPACING: f64 = 0.03;
/// Relative tolerance on the particle count.
pub const COUNT_TOLERANCE: f64 = 0.03;
/// Ratio `tan(settled slope) / tan(generated slope)` assumed for the first try, from a trial
/// settling of a 363-disk heap generated at 19.1 degrees that settled at 11.6 degrees.
pub const SLOPE_RETENTION: f64 = 0.59;
/// A settled slope further than this from its target triggers one more try, degrees.
pub const SLOPE_TOLERANCE_DEG: f64 = 0.75;
/// Most kappa-correction rounds of a heap after its first try.
pub const KAPPA_ROUNDS: usize = 3;
/// Most retries with another seed after the kappa rounds.
pub const SEED_RETRIES: usize = 2;
/// Seed of retry `r` of a heap: its seed plus `r * SEED_STRIDE` (clear of the base seeds
/// `seed + k` of the ten heaps).
pub const SEED_STRIDE: u64 = 1000;
/// The body-force search stops within this of its target slope, degrees.
pub const PEAK_TOLERANCE_DEG: f64 = 0.5;
/// Most settling runs of the body-force search.
pub const PEAK_RUNS: usize = 6;
/// Disks per m^2 of domain for the first guess of `H` (observed: about 0.7 fill of 7 mm disks).
const DENSITY_GUESS: f64 = 4650.0;

/// Time step of the Table 4-1 packings, s (the thesis used 1e-6 s; see the report for the
/// measured stability limit and the safety factor).
pub const DT: f64 = 1e-5;
/// Time step of the stiff packings, s.
pub const DT_STIFF: f64 = 1e-6;

/// A packing to make: its label (thesis Fig. 4-3 (a)-(j)), particle count and slope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// Panel letter.
    pub label: char,
    /// Particle count.
    pub count: usize,
    /// Settled surface slope, degrees.
    pub slope_deg: f64,
}

/// The ten packings of thesis Fig. 4-3: counts 170 to 350 and slopes 7.6 to 16.5 degrees,
/// both spaced evenly (the thesis gives the ranges, not the individual values).
pub fn ten_targets() -> Vec<Target> {
    (0..10)
        .map(|k| Target {
            label: (b'a' + k as u8) as char,
            count: 170 + 20 * k,
            slope_deg: 7.6 + (16.5 - 7.6) * k as f64 / 9.0,
        })
        .collect()
}

/// Table 4-1, or with `stiff` the stiffness the thesis's static-deflection claim implies
/// ([`claimed_kn`]) with K_t kept at 0.1 K_n and beta scaled by `sqrt(K_n / K_n')`, which
/// keeps the contact damping ratio `zeta = beta sqrt(K_n / m) / 2` of every particle size.
pub fn material(stiff: bool) -> Material {
    let m = Material::table_4_1();
    if !stiff {
        return m;
    }
    let kn = claimed_kn(&m);
    Material {
        kn,
        kt: m.kt * kn / m.kn,
        beta: m.beta * (m.kn / kn).sqrt(),
        ..m
    }
}

/// The normal stiffness at which a 10 mm particle (sphere mass) deflects by `4e-4 r` under its
/// own weight (thesis 4.5's stated reason for K_n): `m g / (4e-4 r)`, N/m.
pub fn claimed_kn(m: &Material) -> f64 {
    let mass = m.mass_model.mass(R_MAX, m.density);
    mass * 9.81 / (4e-4 * R_MAX)
}

/// The disk thickness at which disks of radii `radii` weigh in total what spheres of them
/// do (the `disk-mass` ablation's reading, which keeps a packing's weight and so its balance
/// with the drag): `sum pi r^2 t rho = sum 4/3 pi r^3 rho`, so `t = 4/3 sum r^3 / sum r^2`, m.
pub fn equal_weight_thickness(radii: impl Iterator<Item = f64>) -> f64 {
    let (cubes, squares) = radii.fold((0.0, 0.0), |(c, s), r| (c + r * r * r, s + r * r));
    4.0 / 3.0 * cubes / squares
}

/// Generates a heap of about `target.count` disks whose drop is `W tan(slope) / kappa`.
pub fn heap_specimen(target: &Target, kappa: f64, seed: u64) -> Result<Specimen, GenerationError> {
    let drop = BOX_WIDTH * target.slope_deg.to_radians().tan() / kappa;
    let mut height = target.count as f64 / (DENSITY_GUESS * BOX_WIDTH);
    let mut best: Option<Specimen> = None;
    let miss = |s: &Specimen| (s.disks.len() as f64 - target.count as f64).abs();
    for _ in 0..12 {
        let (left, right) = (height + 0.5 * drop, height - 0.5 * drop);
        let domain = Domain::heap(BOX_WIDTH, left, right).ok_or_else(|| {
            GenerationError::BadSpec(format!(
                "{} disks cannot make a {:.1} degree heap over {} m: the domain would need a \
                 right-hand height of {:.3} m",
                target.count, target.slope_deg, BOX_WIDTH, right
            ))
        })?;
        let spec = GenerationSpec {
            domain,
            spacing: SPACING,
            r_min: R_MIN,
            r_max: R_MAX,
            seed,
        };
        let s = generate(&spec)?;
        let got = s.disks.len();
        if got == 0 {
            break;
        }
        // Half the proportional correction: the count of a given domain is noisy.
        height *= (1.0 + target.count as f64 / got as f64) / 2.0;
        if best.as_ref().is_none_or(|b| miss(&s) < miss(b)) {
            best = Some(s);
        }
    }
    if let Some(b) = best
        .as_ref()
        .filter(|b| miss(b) <= COUNT_TOLERANCE * target.count as f64)
    {
        return Ok(b.clone());
    }
    Err(GenerationError::BadSpec(format!(
        "could not reach {} disks (within {} %) for packing ({}); last try gave {}",
        target.count,
        100.0 * COUNT_TOLERANCE,
        target.label,
        best.map_or(0, |s| s.disks.len())
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_kernel::MassModel;

    #[test]
    fn disks_at_the_equal_weight_thickness_weigh_what_spheres_do() {
        let radii = [R_MIN, 0.0062, 0.0071, 0.0088, R_MAX];
        let t = equal_weight_thickness(radii.iter().copied());
        let total = |model: MassModel| radii.iter().map(|&r| model.mass(r, 2560.0)).sum::<f64>();
        let (disk, sphere) = (
            total(MassModel::Disk { thickness: t }),
            total(MassModel::Sphere),
        );
        assert!(
            (disk - sphere).abs() <= 1e-12 * sphere,
            "{disk} vs {sphere}"
        );
        // One size: the disk of thickness 4 r / 3 has the sphere's mass.
        let one = equal_weight_thickness([R_MAX; 3].into_iter());
        assert!((one - 4.0 / 3.0 * R_MAX).abs() <= 1e-15, "{one}");
    }
}
