//! Section: thesis errata, each with the evidence computed here. Quoted numbers come from
//! [`dem_oracles::thesis_quotes`] and are labelled "quoted".

use super::Section;
use crate::cases::CaseOptions;
use crate::compare::collision::measure;
use crate::markdown::sig;
use dem_oracles::collision::{ContactModel, HeadOnCollision};
use dem_oracles::derived::{critical_beta, natural_frequency};
use dem_oracles::thesis_quotes as q;

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Thesis errata");
    s.push(
        "Each item is a printed formula or number of the thesis that our derivations or runs \
         contradict, with the evidence computed by this report (`quoted` marks the thesis's own \
         numbers). The oracle crate's tests check each one (`oracles/src/lib.rs`).",
    );
    let (k, g) = (q::NORMAL_STIFFNESS, q::GRAVITY);
    let m_sphere = q::sphere_mass(q::WALL_RADIUS);
    let m_disk = q::disk_mass(q::WALL_RADIUS);
    let beta_sphere = critical_beta(k, m_sphere);
    let beta_disk = critical_beta(k, m_disk);
    let zeta = |beta: f64, m: f64| beta * k / (2.0 * (k * m).sqrt());
    let mut items = Vec::new();
    items.push(format!(
        "**Critical contact damping (5.1.1).** Quoted: beta_c = {} s for the 7.5 mm particle, whose \
         quoted weight {} N and static deflection {} m are those of a sphere (computed: m g = {} N, \
         m g / k = {} m). For that sphere beta_c = 2 sqrt(m/k) = {} s; {} s is the value for a disk \
         of 1 m thickness (m = {} kg, beta_c = {} s). Consequence: with the stated weight, the \
         \"under-damped\" beta = {} s is over-damped (zeta = {:.3}) and the \"over-damped\" beta = {} s \
         has zeta = {:.2}; with disk mass the labels hold (zeta = {:.3} and {:.3}). The regimes the \
         figures name therefore hold under disk mass only, and the stated weight under sphere mass \
         only; the validation figures (periods of 0.3 s sampled every 0.02 s) must have used disk \
         mass.",
        q::WALL_CRITICAL_BETA,
        q::WALL_WEIGHT,
        q::WALL_STATIC_DEFLECTION,
        sig(m_sphere * g, 4),
        sig(m_sphere * g / k, 4),
        sig(beta_sphere, 3),
        q::WALL_CRITICAL_BETA,
        sig(m_disk, 4),
        sig(beta_disk, 3),
        q::WALL_BETA_CALLED_UNDER_DAMPED,
        zeta(q::WALL_BETA_CALLED_UNDER_DAMPED, m_sphere),
        q::WALL_BETA_CALLED_OVER_DAMPED,
        zeta(q::WALL_BETA_CALLED_OVER_DAMPED, m_sphere),
        zeta(q::WALL_BETA_CALLED_UNDER_DAMPED, m_disk),
        zeta(q::WALL_BETA_CALLED_OVER_DAMPED, m_disk),
    ));
    items.push(
        "**Under-damped disk-1 velocity (5.1.2).** The printed `x1' = 1/2 [e^{-zeta omega t} cos(...) \
         - zeta/(2 sqrt(1 - zeta^2)) e^{-zeta omega t} sin(...)] + 1/2` has a spurious factor 2: \
         differentiating the printed (correct) overlap gives `zeta / sqrt(1 - zeta^2)`. The \
         beta = 0 and over-damped forms are right."
            .to_string(),
    );
    items.push(
        "**Equations of motion (5.1.2).** Printed: `m x1'' = -k Delta'' - beta k Delta'` and the same \
         for x2. The spring term is `k Delta` (not `Delta''`), and the disks receive opposite \
         forces (`m x2'' = +k Delta + beta k Delta'`); with equal signs `Delta''` would vanish. The \
         derived `m Delta'' = -2 k Delta - 2 beta k Delta'` is right. Its initial condition \
         `Delta'(0) = 1` is v0 in cm/s: in SI the printed overlaps are to be multiplied by 0.01 m/s."
            .to_string(),
    );
    let m5 = q::sphere_mass(q::SMALLEST_RADIUS);
    items.push(format!(
        "**Time step ratio (3.3).** Quoted: dt = {} s equals {} sqrt(m/k) for the smallest particle. \
         Computed for r = 5 mm: {} with sphere mass, {} with disk mass.",
        q::TIME_STEP,
        q::QUOTED_DT_RATIO,
        sig(q::TIME_STEP / (m5 / k).sqrt(), 3),
        sig(q::TIME_STEP / (q::disk_mass(q::SMALLEST_RADIUS) / k).sqrt(), 3),
    ));
    let m10 = q::sphere_mass(q::LARGEST_RADIUS);
    items.push(format!(
        "**Static deflection (4.5).** Quoted: K_n = {k} N/m limits the self-weight deflection of the \
         10 mm particle to {} r. Computed: m g / k = {} r with sphere mass; the quote implies \
         k = {} N/m.",
        q::QUOTED_DEFLECTION_RATIO,
        sig(m10 * g / k / q::LARGEST_RADIUS, 3),
        sig(m10 * g / (q::QUOTED_DEFLECTION_RATIO * q::LARGEST_RADIUS), 3),
    ));
    let w_sphere = natural_frequency(k, m_sphere);
    let w_disk = natural_frequency(k, m_disk);
    items.push(format!(
        "**Global damping and the analytic solution (5.1.1).** The thesis says that with global \
         damping the results \"cannot be directly compared with analytical solutions\" and that \
         global damping \"did not affect the frequency\" and \"could not produce non-oscillatory \
         motion\". On the wall, `-alpha m V` acts on the overlap rate, so it is one more dashpot: \
         the overlap obeys the oscillator with zeta = (beta k / m + alpha) / (2 omega), compared \
         with in the convergence section (second order with the half-step start). It changes the \
         damped frequency by the factor sqrt(1 - zeta^2) and makes the motion non-oscillatory for \
         alpha >= 2 omega: {} 1/s for the sphere, {} 1/s for the disk mass (the thesis tried \
         alpha <= 10).",
        sig(2.0 * w_sphere, 3),
        sig(2.0 * w_disk, 3),
    ));
    let over = measure(&CaseOptions::thesis(1e-6, 0.1, 0.0), 0.03);
    let at_005 = measure(&CaseOptions::thesis(1e-6, 0.05, 0.0), 0.03);
    let pulling = HeadOnCollision {
        m1: m_sphere,
        m2: m_sphere,
        kn: k,
        beta: 0.1,
        v0: q::COLLISION_V0,
        model: ContactModel::PullingDashpot,
    };
    items.push(format!(
        "**Over-damped collision (5.1.2, Figs. 5-10, 5-12).** \"If the contact model is over-damped, \
         the two particles act as a single joint particle\": true only for the pulling-dashpot \
         analytic model (which never separates: restitution {}). With the no-tension contact \
         the thesis's code describes, the disks separate for every zeta: at beta = 0.1 s the \
         kernel measures e = {} (oracle {}), and the kinetic-energy change is {:.5} % at \
         beta = 0.05 s and {:.5} % at 0.1 s, close to but never at -50 %.",
        pulling.restitution().map_or("none".to_string(), |e| sig(e, 4)),
        sig(over.restitution, 4),
        sig(over.restitution_oracle, 4),
        100.0 * at_005.kinetic_change,
        100.0 * over.kinetic_change,
    ));
    items.push(
        "**Force on which disk (3.5).** The text says `dF_n = k_n dV_n dT` is the increment \"applied \
         to disk j by disk i\"; with `dV_n = (V(j) - V(i)) . n` negative while the disks approach, \
         that force on j would be attractive. The increments are consistent as forces on disk i \
         (as the later summation `sum F(i, j)` uses them), which is how the kernel reads them."
            .to_string(),
    );
    let mut list = String::new();
    for (n, it) in items.iter().enumerate() {
        list.push_str(&format!("{}. {}\n", n + 1, it));
    }
    s.push(&list);
    s
}
