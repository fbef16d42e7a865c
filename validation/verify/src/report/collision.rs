//! Section: the two-disk collision: restitution, duration, momentum and energy.

use crate::cases::CaseOptions;
use crate::compare::collision::{evaluate, measure, oracle};
use dem_oracles::collision::ContactModel;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;

/// The beta values of the thesis's collision figures plus the critical value for sphere mass.
pub fn betas() -> Vec<f64> {
    let opt = CaseOptions::thesis(1e-6, 0.0, 0.0);
    let critical = oracle(&opt, ContactModel::NoTension).critical_beta();
    vec![0.0, 0.001, critical, 0.01, 0.05, 0.1]
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Two-disk collision: restitution, duration, momentum, energy");
    s.push(
        "Restitution `e = -(v1 - v2)/v0` after separation, measured by the kernel at three time \
         steps, against the no-tension oracle (the force vanishes when `k delta + c delta'` reaches \
         zero; Schwager & Pöschel 2007), which is the model the kernel implements, and against the \
         thesis's analytic model (the dashpot may pull, the contact ends at zero overlap; for \
         zeta >= 1 it never ends). Sphere mass, so the critical beta of this collision is \
         `2 sqrt(mu / k)` with `mu = m/2`.",
    );
    let mut t = Table::new(&[
        "beta (s)",
        "zeta",
        "e kernel dt=1e-4",
        "e kernel dt=1e-5",
        "e kernel dt=1e-6",
        "e no-tension oracle",
        "rel. error at 1e-6",
        "e pulling-dashpot oracle",
        "duration kernel / oracle (ms), dt=1e-6",
        "momentum change",
        "KE change",
    ]);
    for beta in betas() {
        let runs: Vec<_> = [1e-4, 1e-5, 1e-6]
            .iter()
            .map(|&dt| measure(&CaseOptions::thesis(dt, beta, 0.0), 0.03))
            .collect();
        let fine = runs[2];
        let pulling = oracle(
            &CaseOptions::thesis(1e-6, beta, 0.0),
            ContactModel::PullingDashpot,
        );
        let zeta = pulling.zeta();
        t.row(vec![
            sig(beta, 4),
            format!("{zeta:.3}"),
            format!("{:.6}", runs[0].restitution),
            format!("{:.6}", runs[1].restitution),
            format!("{:.6}", fine.restitution),
            format!("{:.6}", fine.restitution_oracle),
            sig(
                (fine.restitution - fine.restitution_oracle).abs() / fine.restitution_oracle,
                2,
            ),
            pulling
                .restitution()
                .map_or("none (zeta >= 1)".into(), |e| format!("{e:.6}")),
            format!(
                "{:.4} / {:.4}",
                1e3 * fine.duration,
                1e3 * fine.duration_oracle
            ),
            sig(fine.momentum_change, 2),
            format!("{:.4} %", 100.0 * fine.kinetic_change),
        ]);
    }
    s.push(&t.render());
    s.push(&pulling_table());
    s.push(&second_order_table());
    s.push(
        "With no tension the disks always separate (e > 0 for every zeta, about 1/(4 zeta^2) for \
         large zeta), so the thesis's statement that over-damped disks \"act as a single joint \
         particle and proceed with the same velocity\" holds only for its pulling-dashpot analytic \
         model, not for the no-tension code it describes; the kinetic-energy loss approaches but \
         never reaches 50 %.",
    );
    s
}

/// The same collisions under the normal law whose dashpot may pull while the disks overlap
/// (`material.normal_law = "dashpot_pulls"`), against the thesis's analytic (pulling) model.
fn pulling_table() -> String {
    use dem_kernel::{NormalLaw, SchemeOptions};
    let mut t = Table::new(&[
        "beta (s)",
        "zeta",
        "e pulling-dashpot oracle",
        "e kernel, dashpot_pulls, second_order dt=1e-5",
        "e kernel, dashpot_pulls, thesis dt=1e-6",
        "overlap left at 0.03 s (mm), second_order",
        "KE change, second_order",
    ]);
    for beta in betas() {
        let run = |scheme, dt| {
            let opt = CaseOptions {
                scheme,
                normal_law: NormalLaw::DashpotPulls,
                ..CaseOptions::thesis(dt, beta, 0.0)
            };
            let steps = dem_kernel::steps_in(0.03, dt) as usize;
            let s = crate::cases::collision::run(&opt, steps);
            (evaluate(&opt, &s), s.overlap.overlap[s.overlap.len() - 1])
        };
        let (second, overlap) = run(SchemeOptions::second_order(), 1e-5);
        let (thesis, _) = run(SchemeOptions::thesis(), 1e-6);
        let o = oracle(
            &CaseOptions::thesis(1e-6, beta, 0.0),
            ContactModel::PullingDashpot,
        );
        t.row(vec![
            sig(beta, 4),
            format!("{:.3}", o.zeta()),
            o.restitution()
                .map_or("none (zeta >= 1)".into(), |e| format!("{e:.6}")),
            format!("{:.6}", second.restitution),
            format!("{:.6}", thesis.restitution),
            if overlap > 0.0 {
                format!("{:.4}", 1e3 * overlap)
            } else {
                "parted".into()
            },
            format!("{:.2} %", 100.0 * second.kinetic_change),
        ]);
    }
    format!(
        "The same collisions with the dashpot allowed to pull while the disks overlap \
         (`material.normal_law = \"dashpot_pulls\"`, the model `errata.md` infers behind 5.1's \
         numbers): the kernel follows the thesis's analytic model, the restitution \
         `exp(-zeta pi / sqrt(1 - zeta^2))` below critical damping (first order in dt: the \
         pulling force still acts where the overlap ends, and the step does not place that \
         end; `tests/dashpot_pulls.rs`) and, from zeta = 1 on, disks that never part: they \
         move on together, the kinetic energy lost tending to the 50 % of a perfectly plastic \
         collision (Fig. 5-12's plateau). \"e\" of disks still in contact is their closing \
         speed over v0 at 0.03 s.\n\n{}",
        t.render()
    )
}

/// The restitution error at beta = 0.001 s, sphere mass: the thesis scheme, the second-order
/// scheme, and LAMMPS as quoted.
fn second_order_table() -> String {
    use dem_kernel::SchemeOptions;
    use dem_oracles::thesis_quotes::peer::LAMMPS_RESTITUTION_ERROR;
    let rel = |scheme, dt| {
        let r = measure(
            &CaseOptions {
                scheme,
                ..CaseOptions::thesis(dt, 0.001, 0.0)
            },
            0.03,
        );
        ((r.restitution - r.restitution_oracle) / r.restitution_oracle).abs()
    };
    let trapezoidal = SchemeOptions {
        damping: dem_kernel::Damping::Trapezoidal,
        ..SchemeOptions::second_order()
    };
    let at_target = rel(SchemeOptions::second_order(), 1e-5);
    let trapezoidal_at_target = rel(trapezoidal, 1e-5);
    let mut t = Table::new(&[
        "dt (s)",
        "thesis scheme",
        "second-order scheme (l_stable)",
        "second order, damping = trapezoidal",
        "LAMMPS gran/hooke/history (quoted)",
    ]);
    for (dt, lammps) in LAMMPS_RESTITUTION_ERROR {
        t.row(vec![
            sig(dt, 1),
            sig(rel(SchemeOptions::thesis(), dt), 2),
            sig(rel(SchemeOptions::second_order(), dt), 2),
            sig(rel(trapezoidal, dt), 2),
            sig(lammps, 2),
        ]);
    }
    let verdict = |e: f64| if e <= 1e-6 { "met" } else { "not met" };
    format!(
        "Relative restitution error `|e - e_oracle| / e_oracle` against the no-tension oracle, \
         beta = 0.001 s, sphere mass. The thesis scheme and LAMMPS are first order; the \
         second-order scheme (`scheme = \"second_order\"`: half-step start, onset at the overlap \
         force with the dashpot acting from the estimated touch, L-stable implicit dashpots) \
         reaches {} at dt = 1e-5 s, so the first second-order work's target of 1e-6 is {} \
         (the trapezoidal dashpot, {}: {}). The L-stable method's third-order error constant is \
         4.3 times the trapezoidal rule's (0.359 against 1/12, see \"Per-mode amplification\" \
         below): the price of a dashpot that is right for every beta (\"Restitution map\").\n\n{}",
        sig(at_target, 2),
        verdict(at_target),
        sig(trapezoidal_at_target, 2),
        verdict(trapezoidal_at_target),
        t.render()
    )
}
