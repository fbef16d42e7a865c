//! Section: free vibrations of a settled Table 4-1 packing against its linearised cycle
//! ([`crate::cases::modes`], [`crate::stability::linearised`]; issue 12, item 4(a)).

use crate::cases::modes::{Kick, PackingModes, Response, DURATION};
use crate::stability::linearised::spectral_radius;
use dem_kernel::{Damping, SchemeOptions};
use dem_oracles::amplification::DashpotMethod;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use rayon::prelude::*;

/// Columns and rows of the packing (24 disks, 72 degrees of freedom).
pub const SIZE: (usize, usize) = (6, 4);

/// Sampling interval of the exact flow, s.
pub const SAMPLE: f64 = 1e-3;

/// The schemes of the section: the study's (L-stable) at its dt and half of it, the
/// trapezoidal variant, and the thesis scheme at the study's dt, at 1e-5 s and at its own
/// 1e-6 s.
pub fn schemes() -> Vec<(&'static str, SchemeOptions, DashpotMethod, f64)> {
    let trapezoidal = SchemeOptions {
        damping: Damping::Trapezoidal,
        ..SchemeOptions::second_order()
    };
    let l_stable = SchemeOptions::second_order();
    let thesis = SchemeOptions::thesis();
    vec![
        (
            "second_order (l_stable)",
            l_stable,
            DashpotMethod::LStable,
            1e-4,
        ),
        (
            "second_order (l_stable)",
            l_stable,
            DashpotMethod::LStable,
            5e-5,
        ),
        ("trapezoidal", trapezoidal, DashpotMethod::Trapezoidal, 1e-4),
        ("thesis", thesis, DashpotMethod::Lagged, 1e-4),
        ("thesis", thesis, DashpotMethod::Lagged, 1e-5),
        ("thesis", thesis, DashpotMethod::Lagged, 1e-6),
    ]
}

/// One row's measurements: spectral radius of the method's one-step map, and for a run that
/// finished its deviation from that map and its distances from the exact flow with and
/// without the geometric terms; or the failure.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Spectral radius of the one-step map.
    pub radius: f64,
    /// `(deviation, error with geometric terms, error without)`, or the guard's reason.
    pub run: Result<(f64, f64, f64), String>,
}

/// Runs one scheme at one step on `modes`.
pub fn measure(
    modes: &PackingModes,
    options: SchemeOptions,
    method: DashpotMethod,
    dt: f64,
) -> Measured {
    let step = modes.linear.step(method, dt);
    let radius = spectral_radius(&step);
    let steps = dem_kernel::steps_in(DURATION, dt) as usize;
    let run = modes
        .response(options, dt, steps)
        .map(|r: Response| {
            let error =
                |geometric| modes.error_against(&r, &modes.exact(geometric, dt, SAMPLE, DURATION));
            (modes.deviation_from(&r, &step), error(true), error(false))
        })
        .map_err(|f| format!("stopped: {} at t = {} s", f.reason, sig(f.t, 3)));
    Measured { radius, run }
}

/// The three cases of the section.
fn cases() -> [(bool, Kick); 3] {
    [
        (false, Kick::Lowest),
        (true, Kick::Lowest),
        (true, Kick::Random),
    ]
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Packing modes at the operating point");
    let (columns, rows) = SIZE;
    s.push(&format!(
        "A {columns} x {rows} packing of Table 4-1 disks (the stability page's polydisperse \
         packing, radii 5-10 mm, sphere mass, K_n = 200 N/m; K_t = 20 N/m, or settled and run \
         without the tangential law), vibrating about its settled state with Table 4-1's \
         damping, beta = 0.15 s and alpha = 3 1/s. Two runs continue the packing, one kicked \
         (peak displacement 1e-7 m, below every static overlap; friction cannot slide), and \
         their difference over {DURATION} s is held against the linearised cycle \
         (`validation/verify/src/stability/linearised.rs`): its exact flow `e^(A t)`, sampled every \
         {SAMPLE} s, and the one-step map of each method. The linearisation has, besides the \
         material stiffness of the stability page's eigenproblem, the geometric terms of the \
         kernel's contact law: without friction the preload turns with the normal (a central \
         force, softening the transverse motion by `f_n/L`); with friction the thesis's \
         history update carries the spring vector unchanged, but its moment is taken about the \
         turning normal, a non-symmetric torque `r f_n dphi`. Both are of order \
         `|f_n|/(K L)`, which at K_t = 20 N/m is tens of percent.",
    ));
    let built: Vec<(bool, Kick, PackingModes)> = cases()
        .into_par_iter()
        .map(|(f, k)| (f, k, PackingModes::table_4_1(columns, rows, f, k)))
        .collect();
    s.push(&spectrum_table(&built));
    let mut t = Table::new(&[
        "contacts",
        "kick",
        "scheme",
        "dt (s)",
        "spectral radius of the step",
        "kernel vs its step (max rel.)",
        "kernel vs exact flow",
        "kernel vs flow without geometric terms",
    ]);
    let jobs: Vec<_> = built
        .iter()
        .flat_map(|c| schemes().into_iter().map(move |sch| (c, sch)))
        .collect();
    let measured: Vec<Measured> = jobs
        .par_iter()
        .map(|(c, (_, options, method, dt))| measure(&c.2, *options, *method, *dt))
        .collect();
    for (((friction, kick, _), (name, _, _, dt)), m) in jobs.iter().zip(&measured) {
        let mut row = vec![
            contacts(*friction).into(),
            kick.name().into(),
            name.to_string(),
            sig(*dt, 2),
            format!("{:.6}", m.radius),
        ];
        match &m.run {
            Ok((dev, with, without)) => row.extend([sig(*dev, 2), sig(*with, 2), sig(*without, 2)]),
            Err(why) => row.extend([why.clone(), "-".into(), "-".into()]),
        }
        t.row(row);
    }
    s.push(&t.render());
    // The figures the prose quotes, from the rows above: per case, the observed order
    // between two rows of one scheme (`schemes()` indices), the worst per-step deviation of
    // the stable steps, and the range of the error without geometric terms.
    let per_case = schemes().len();
    let order = |case: usize, coarse: usize, fine: usize| {
        let at = |k: usize| measured[case * per_case + k].run.as_ref().ok().map(|r| r.1);
        let (c, f) = (at(coarse)?, at(fine)?);
        Some(format!(
            "{:.2}",
            (c / f).ln() / (schemes()[coarse].3 / schemes()[fine].3).ln()
        ))
    };
    let orders = |coarse, fine| {
        (0..built.len())
            .map(|c| {
                let (friction, kick, _) = &built[c];
                let o = order(c, coarse, fine).unwrap_or_else(|| "-".into());
                format!("{}, {}: {o}", contacts(*friction), kick.name())
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let stable = measured.iter().filter(|m| m.radius <= 1.0 + 1e-12);
    let worst_dev = stable
        .clone()
        .filter_map(|m| m.run.as_ref().ok().map(|r| r.0))
        .fold(0.0, f64::max);
    let (lo, hi) = stable
        .filter_map(|m| m.run.as_ref().ok().map(|r| r.2))
        .fold((f64::INFINITY, 0.0_f64), |(a, b), x| (a.min(x), b.max(x)));
    s.push(&format!(
        "Errors are the largest mass-weighted distance over the run relative to the largest \
         mass-weighted displacement; the deviation from the step is per step, in the norm \
         `sqrt(sum m (omega_top^2 x^2 + u^2))`. A spectral radius of 1 is the free spin angle \
         of a frictionless disk (a pure integrator). Measured: wherever the step's radius is \
         at most 1 the kernel is its linearised step to {} per step or better (the kick's own \
         nonlinearity is of order `1e-7 m / L`, 1e-5), for every method, so the packing's \
         motion is the network's, geometric terms included. Observed orders against the exact \
         flow, L-stable from 1e-4 to 5e-5 s: {}. The lowest-mode kick excites resolved modes \
         (small z in the spectrum table's terms), where the study's scheme is second order; \
         the random kick excites every mode, the stiffest far from resolved, where the \
         L-stable error falls at first order and stays below the trapezoidal one, as the \
         per-mode factors above predict. Thesis scheme from 1e-5 to 1e-6 s: {}; with friction \
         its lowest-mode error falls more slowly than first order, which this section does \
         not explain (its per-step deviation is no larger than elsewhere). The material \
         stiffness alone, the stability page's eigenproblem, misses the motion by {} to {} \
         (last column): the geometric terms move the lowest frequency far more than the \
         highest, which sets the explicit limit (spectrum table). The thesis scheme at the \
         study's dt has a step of spectral radius above 1 (its lagged dashpot, \
         beta omega^2 dT > 2 for the upper modes), and the kernel's runs grow as that radius \
         says; the kernel's own guards (overlap, displacement per step, finiteness) did not \
         stop them within the run: the growth is in the spins, which the cohesion that keeps \
         friction from sliding holds together.",
        sig(worst_dev, 1),
        orders(0, 1),
        orders(4, 5),
        sig(lo, 2),
        sig(hi, 2),
    ));
    s
}

/// "frictionless" or "sticking".
fn contacts(friction: bool) -> &'static str {
    if friction {
        "sticking friction"
    } else {
        "frictionless"
    }
}

/// The spectrum of each packing: frequencies of the material network (the stability page's)
/// and with the geometric terms, and the damping ratios of the Rayleigh form.
fn spectrum_table(built: &[(bool, Kick, PackingModes)]) -> String {
    let mut t = Table::new(&[
        "contacts",
        "degrees of freedom",
        "lowest omega, material (rad/s)",
        "lowest omega, with geometric terms",
        "highest omega, material",
        "highest omega, with geometric terms",
        "zeta range (material modes)",
        "largest z = (alpha + beta omega^2) dT at 1e-4 s",
    ]);
    for (friction, kick, m) in built {
        if *kick == Kick::Random {
            continue;
        }
        let lin = &m.linear;
        let positive = |w2: Vec<f64>, top: f64| -> Vec<f64> {
            w2.into_iter()
                .filter(|&x| x > 1e-9 * top)
                .map(f64::sqrt)
                .collect()
        };
        let (mat, _) = lin.squared_frequencies(false);
        let (geo, _) = lin.squared_frequencies(true);
        let top = mat.last().copied().unwrap_or(0.0);
        let (mat, geo) = (positive(mat, top), positive(geo, top));
        let zeta = |w: f64| (lin.alpha + lin.beta * w * w) / (2.0 * w);
        let (lo, hi) = (mat[0], *mat.last().unwrap());
        t.row(vec![
            contacts(*friction).into(),
            lin.dof().to_string(),
            sig(lo, 3),
            sig(geo[0], 3),
            sig(hi, 4),
            sig(*geo.last().unwrap(), 4),
            format!("{} - {}", sig(zeta(lo), 3), sig(zeta(hi), 3)),
            sig((lin.alpha + lin.beta * hi * hi) * 1e-4, 3),
        ]);
    }
    t.render()
}
