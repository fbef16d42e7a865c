//! The study's report page (`reports/slopes.md`): choices, one table of all runs, energy
//! ledgers, the flow velocities, the time-step check, the side-by-side findings and the
//! thesis's Figs. 5-13 to 5-32 redrawn from our data ([`super::figures`]). Every number is
//! computed from the run results; the thesis's values are quotes from
//! [`dem_oracles::thesis_quotes`], labelled as such.

use std::collections::BTreeMap;
use std::fmt::Write;

use dem_oracles::thesis_quotes as q;

use super::analysis::change_vs_unreinforced;
use super::study::{self, DT, DT_FACTORS};
use super::{ablation, claims, figures, findings, specimens};
use crate::stats::mean_sd;
use dem_pages::markdown::Table;
use dem_pages::page::{Figure, Page, Provenance, Section};
use dem_scene::packing::PackingState;
use dem_scene::slope::drag::flow_velocity;
use dem_scene::slope::spec::RunResult;

fn cm(x: f64) -> String {
    format!("{:.3}", 100.0 * x)
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("–".into(), |v| format!("{v:.digits$}"))
}

/// The study's runs (not the time-step check).
pub fn study_runs(all: &[RunResult]) -> Vec<&RunResult> {
    all.iter()
        .filter(|r| r.spec.set != study::DT_CHECK_SET)
        .collect()
}

/// The choices the thesis leaves open, as stated in the report.
pub const CHOICES: &str = "\
- **Surface rule of the ten random packings (5.2.1)**: the linear rule of 5.2.2 evaluated once at t = 0 and kept (the set Fig. 4-3 highlights \"before flow-generated forces are applied\"); 5.2.2 says its per-step rule is a *different* approach from 5.2.1's.
- **Linear rule, above the line by centre or top**: by centre (a particle counts when its centre is on or above the line through the two side-strip particles' centres; those two count too).
- **Better rule (5.2.2, \"more advanced algorithm\")**: the upper envelope of the disks, sampled every 0.5 mm across the box; a disk is a surface particle when it is the topmost disk at one sample at least; updated every 0.01 s.
- **Time average**: of Delta-S(t) over the whole run, `(1/T) ∫_0^T Delta-S dt` (trapezoidal rule over the steps); Delta-S at the end is in the table too. Percent changes use the time average.
- **Delta-S**: exactly 5.2.1's cumulative mean of per-step displacement magnitudes, over the surface set of that step (a path length, not a distance from the start).
- **Anchor depths**: a shallow anchor is the non-surface particle nearest 2 cm below the surface particle's centre (the disk right under it), a deep anchor the one nearest 6 cm below (about four diameters).
- **Net pattern**: every pair of surface particles whose surfaces are within 2.5 mm (half the smallest radius) at t = 0.
- **Which surface particles get springs**: `round(f N_s)` of the run's surface set at t = 0, evenly spread along x (the k-th is number `floor((k + 1/2) N_s / m)` in x order); 25 % deep uses the same particles as 25 % shallow.
- **Compression**: springs resist tension only (a root is a cable); force `K_r max(L - L_0, 0)` along the line of centres, no torque, rest length the t = 0 distance.
- **Breaking**: at the first step where either end's half-step speed exceeds 2 cm/s; the spring's stored energy then is the broken-spring loss.
- **Run length of 5.2.2**: 3 s, 5.2.1's (the drag ramped over 1 s and held to 3 s); 5.2.2 gives none, and the time average grows with it (the `shorter-run` reading).
- **Drag**: +x (downslope: the heaps are high at the left wall), on the surface set of each step, `H r(i) min(t / 1 s, 1)`.
- **Identical-particle runs**: all five cases at both drags for both sets (the thesis's Figs. 5-23 to 5-32 need them).
- **Scheme and step**: the second-order scheme (implicit centred dashpots) at dt = 1e-4 s, see \"Time step\"; the thesis used its explicit scheme at 1e-6 s.
- **Sliding split (3.5)**: the Coulomb check is on the total `|F_t + D_t|`; when it binds, the spring only unloads to the limit and the tangential dashpot carries the rest of the capped total (kernel `DissipativeCoulomb`, in the settling runs too), so sliding cannot create energy. The Cundall-Strack split (the whole limit in the spring, dashpot off) loads the spring up or reverses it whenever the dashpot carried the contact over the limit, the usual case at beta = 0.15 s, creating stored energy that no force worked for (it showed as a negative slip loss in these ledgers and tripped the energy guard below the predicted step); `ensemble_spring.md` runs the ensemble check with it.
- **Mass model**: sphere (the thesis's numbers are a sphere's, `reports/errata.md`).";

/// The results table of all study runs (Markdown).
pub fn runs_table(all: &[RunResult]) -> String {
    let mut t = Table::new(&[
        "run",
        "packing",
        "slope (deg)",
        "rule",
        "pattern",
        "K_r/K_n",
        "H (N/m)",
        "N",
        "N_s(0)",
        "springs",
        "broken",
        "dS(T) (cm)",
        "<dS> (cm)",
        "change (%)",
        "max T (N)",
        "failure",
    ]);
    for r in study_runs(all) {
        let s = &r.spec;
        t.row(vec![
            s.set.clone(),
            s.packing.clone(),
            format!("{:.2}", r.slope_deg),
            s.rule.name().into(),
            s.pattern.label().into(),
            format!("{}", s.kr_over_kn),
            format!("{:.1}", s.h),
            r.particles.to_string(),
            r.surface_initial.to_string(),
            r.springs.to_string(),
            r.broken.to_string(),
            cm(r.ds_end),
            cm(r.ds_time_avg),
            opt(
                change_vs_unreinforced(all, r).filter(|_| s.pattern.name() != "none"),
                1,
            ),
            if r.springs > 0 {
                format!("{:.3}", r.max_tension)
            } else {
                "–".into()
            },
            r.failure.clone().unwrap_or_else(|| "–".into()),
        ]);
    }
    t.render()
}

/// CSV of all runs (one row per run, SI units).
pub fn csv(all: &[RunResult]) -> String {
    let mut s = String::from(
        "id,set,packing,slope_deg,rule,pattern,kr_over_kn,breakable,h,t_end,dt,particles,\
         surface_initial,springs,broken,ds_end_m,ds_time_avg_m,change_percent,max_tension_n,\
         drag_work_j,gravity_work_j,dashpot_j,friction_kernel_j,contact_spring_work_j,\
         contact_stored_change_j,global_j,broken_springs_j,reinforcement_stored_j,\
         reinforcement_work_j,kinetic_change_j,carried_j,failure\n",
    );
    for r in all {
        let (p, e) = (&r.spec, &r.energy);
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            p.id,
            p.set,
            p.packing,
            r.slope_deg,
            p.rule.name(),
            p.pattern.name(),
            p.kr_over_kn,
            p.breakable,
            p.h,
            p.t_end,
            p.dt,
            r.particles,
            r.surface_initial,
            r.springs,
            r.broken,
            r.ds_end,
            r.ds_time_avg,
            change_vs_unreinforced(all, r).map_or(String::new(), |v| v.to_string()),
            r.max_tension,
            e.drag_work,
            e.gravity_work,
            e.dashpot,
            e.friction,
            e.contact_spring_work,
            e.contact_stored_change,
            e.global,
            e.broken_springs,
            e.reinforcement_stored,
            e.reinforcement_work,
            e.kinetic_change,
            e.carried,
            r.failure.clone().unwrap_or_default()
        );
    }
    s
}

fn energy_table(all: &[RunResult]) -> String {
    let mut t = Table::new(&[
        "run",
        "packing",
        "pattern",
        "H",
        "drag W",
        "gravity W",
        "dashpots",
        "global",
        "contact springs (-W - dE)",
        "of which carried onto turned normals",
        "friction (kernel)",
        "broken springs",
        "reinf. stored",
        "dK",
        "books (W_drag + W_g - dK - D - D_g + W_c + W_r)",
    ]);
    let mj = |x: f64| format!("{:.3}", 1e3 * x);
    for r in study_runs(all) {
        let e = &r.energy;
        let contact = -e.contact_spring_work - e.contact_stored_change;
        let books = e.drag_work + e.gravity_work - e.kinetic_change - e.dashpot - e.global
            + e.contact_spring_work
            + e.reinforcement_work;
        t.row(vec![
            r.spec.set.clone(),
            r.spec.packing.clone(),
            r.spec.pattern.label().into(),
            format!("{:.1}", r.spec.h),
            mj(e.drag_work),
            mj(e.gravity_work),
            mj(e.dashpot),
            mj(e.global),
            mj(contact),
            mj(-e.carried),
            mj(e.friction),
            mj(e.broken_springs),
            mj(e.reinforcement_stored),
            mj(e.kinetic_change),
            format!("{:.1e}", books),
        ]);
    }
    t.render()
}

fn velocity_table() -> String {
    let mut t = Table::new(&[
        "H (N/m)",
        "V = sqrt(H / (rho C_d)) (m/s), ours",
        "thesis (quote, m/s)",
        "V for H in N/cm (m/s)",
    ]);
    for (h, v) in q::DRAG_H.iter().zip(q::STATED_FLOW_VELOCITY) {
        t.row(vec![
            format!("{h}"),
            format!("{:.4}", flow_velocity(*h)),
            format!("{v}"),
            format!("{:.3}", flow_velocity(100.0 * h)),
        ]);
    }
    t.render()
}

fn dt_section(all: &[RunResult]) -> String {
    let checks: Vec<&RunResult> = all
        .iter()
        .filter(|r| r.spec.set == study::DT_CHECK_SET)
        .collect();
    if checks.is_empty() {
        return "Not run in this mode.".into();
    }
    let mut t = Table::new(&[
        "dt (s)",
        "copy",
        "stable over the check's 1 s (not beyond)",
        "dS(1 s) (cm)",
        "<dS> (cm)",
        "max T (N)",
    ]);
    for r in &checks {
        t.row(vec![
            format!("{:.2e}", r.spec.dt),
            r.spec.perturbation.map_or(0, |p| p.seed).to_string(),
            r.failure
                .clone()
                .map_or("yes".into(), |f| format!("no: {f}")),
            cm(r.ds_end),
            cm(r.ds_time_avg),
            format!("{:.3}", r.max_tension),
        ]);
    }
    let mut s = t.render();
    let ens = |f: f64| -> Vec<f64> {
        checks
            .iter()
            .filter(|r| (r.spec.dt / (f * DT) - 1.0).abs() < 1e-9 && r.failure.is_none())
            .map(|r| r.ds_time_avg)
            .collect()
    };
    let (fine, base) = (ens(0.25), ens(1.0));
    if fine.len() > 1 && base.len() > 1 {
        let ((mf, sf), (mb, sb)) = (mean_sd(&fine), mean_sd(&base));
        let _ = write!(
            s,
            "\nEnsembles (the unperturbed run and its perturbed copies, positions moved by up to \
             1e-9 m): <dS> = {} ± {} cm at dt = {:.1e} s and {} ± {} cm at dt = {:.1e} s \
             (mean ± sample sd, {} and {} runs); the difference of the means is {:.2} % of the \
             fine mean, against a chaotic spread (sd) of {:.2} %.\n",
            cm(mf),
            cm(sf),
            0.25 * DT,
            cm(mb),
            cm(sb),
            DT,
            fine.len(),
            base.len(),
            100.0 * (mb - mf) / mf,
            100.0 * sf.max(sb) / mf
        );
    }
    let largest_stable = DT_FACTORS
        .iter()
        .filter(|&&f| {
            checks
                .iter()
                .any(|r| (r.spec.dt / (f * DT) - 1.0).abs() < 1e-9 && r.failure.is_none())
        })
        .fold(0.0f64, |a, &f| a.max(f * DT));
    let _ = write!(
        s,
        "\nLargest stable step probed: {largest_stable:.1e} s; the study's dt = {DT:.0e} s is \
         that divided by a safety factor of {:.0}.\n",
        largest_stable / DT
    );
    s
}

/// The page. `packings` are the packing states by name (for the pictures).
pub fn page(
    all: &[RunResult],
    packings: &BTreeMap<String, PackingState>,
    prov: &Provenance,
    quick: bool,
) -> Page {
    let file = "slopes.md";
    // The uncertainty copies feed the side-by-side tables and the ablations, the ablation
    // reruns the ablations only; every other table and figure is of the study's own runs (the
    // dt-check's copies included).
    let with_copies = all;
    let base: Vec<RunResult> = all
        .iter()
        .filter(|r| study::is_study_run(&r.spec))
        .cloned()
        .collect();
    let all = &base[..];
    let mut md = format!(
        "# Reinforced slopes under flow: the parametric study (thesis 5.2)\n\nGenerated by `{}` at \
         revision `{}`. Do not edit by hand.{}\n\n",
        prov.command,
        prov.revision,
        if quick {
            " **Quick mode**: packings (a) and (j) only, 1.5 s runs, a subset of cases; not the study."
        } else {
            ""
        }
    );
    let mut figs: Vec<Figure> = Vec::new();
    let mut sections = vec![];
    let mut s = Section::new("Choices where the thesis is silent");
    s.push(CHOICES);
    sections.push(s);
    let mut s = Section::new("Side by side: the thesis's stated findings and ours");
    s.push(&format!(
        "Uncertainty: every study run is repeated on {} copies of its packing whose centres are \
         moved by up to {:e} m per coordinate (the settled yardstick for chaotic flows; `dem \
         slopes --uncertainty [SET...]`, resumable, one copy of every run after another). A \
         finding is a statistic over many runs (a fit over packings, a range over patterns, a \
         count), so it is computed once per *realisation*: the study's own runs, copy k of every \
         run it reads, and every run it reads made on another specimen set (below). The \
         thesis's number is one realisation of its model, so it is held against the \
         distribution of one of ours, not against our mean's standard error: the \
         column gives the mean over the realisations ± the sample sd of one, and the distance \
         of the thesis's numbers from that mean in those sd (the largest over its numbers). \
         Verdict: *within 2 sd of one realisation* when that distance is at most 2; *same \
         sign, differs in size* when it is not but every number has the thesis's sign; \
         *contradicts* otherwise. The ablation table below reads the same yardstick. The \
         copies need not be centred on the study's own run (the opt-in test \
         `tests/slope_quick_regression.rs` records such a shift for packing (a)); both enter \
         the distribution.",
        study::UNCERTAINTY_COPIES,
        study::UNCERTAINTY_AMPLITUDE
    ));
    s.push(&findings::table(with_copies));
    s.push(&format!(
        "\nOther specimens: every run of the three sets is made again on {} other specimen \
         sets (`dem slopes --specimens`; `packings-specimens/seed<S>/`, made by `dem slopes \
         --packings-only --seed S --out packings-specimens/seedS` for S = {}): the same \
         generation, settling and targets from other seeds, so other heaps, where a copy moves \
         one heap's centres by 1e-4 m. Each is one more realisation above; the column *sd over \
         specimens / over copies* divides the sd over the study's runs and the other specimens \
         by that over the study's runs and their copies (the largest over a finding's numbers).\n\n{}",
        study::SPECIMEN_SEEDS.len(),
        study::SPECIMEN_SEEDS.map(|s| s.to_string()).join(", "),
        specimens::table(with_copies)
    ));
    sections.push(s);
    let mut s = Section::new("Side by side: the thesis's directional claims");
    s.push(
        "The statements of 5.2 and chapter 6 that give a direction, a trend or \"all cases\" \
         rather than a number, each tested by one statistic of the runs it speaks of (the rule \
         in the third column). Evaluated on the study's own runs and on every other realisation \
         (the perturbed copies and the other specimen sets, as above); the verdict counts the realisations in which the \
         claim holds, and a claim that holds in some and fails in others is not resolved by \
         this study.",
    );
    s.push(&claims::table(with_copies));
    s.push(&ablation::claims_under_readings(with_copies));
    sections.push(s);
    let (ablations, judged) = ablation::section(with_copies);
    let mut s = Section::new("Ablations: the silent choices, one at a time");
    s.push(&ablations);
    sections.push(s);
    // The conclusion first: what the readings leave of each finding.
    let mut s = Section::new("Conclusion: which findings of 5.2 are reproduced, and why not");
    s.push(&ablation::conclusion(
        &judged,
        findings::comparisons(with_copies).by_chance,
    ));
    sections.insert(0, s);
    let mut s = Section::new("All runs");
    s.push("Delta-S in cm; `<dS>` the time average over the run; change: of `<dS>` against the unreinforced run of the same set, packing and H; max T the largest spring tension.");
    s.push(&runs_table(all));
    sections.push(s);
    let mut s = Section::new("Energy ledger of each run (mJ)");
    s.push("Where the work of the drag and of gravity goes. The kernel's ledger closes exactly for the kinetic energy (`dK = W_drag + W_gravity + W_contact springs + W_reinforcement - dashpots - global`, the last column, round-off). The contact springs' loss is `-W - dE_stored` (Coulomb sliding plus the incremental springs' and history projection's non-conservation); the next column is the projection's share, minus the stored energy the history gained when it was carried onto turned normals (kernel ledger `carried`); the kernel's own slip-loss figure, `F_t (F_t,trial - F_t) / K_t` summed over sliding steps, is shown beside it (with the dissipative split never negative; it does not enter the books). Reinforcement work = `-(stored + broken)` to the scheme's accuracy.");
    s.push(&energy_table(all));
    sections.push(s);
    let mut s = Section::new("Flow velocity implied by H");
    s.push("The drag equation of thesis 4.4, `H r = 1/2 rho V^2 C_d (2 r)` with rho = 1000 kg/m^3, C_d = 0.75, gives `V = sqrt(H / (rho C_d))`. With H in N/m as the thesis's simulations use it, the velocities are ten times smaller than stated; the stated ones follow if H is read in N/cm (or A = 2r per centimetre of disk thickness). The study applies H in N/m, as 4.4 and 5.2 give the forces.");
    s.push(&velocity_table());
    sections.push(s);
    let mut s = Section::new("Time step");
    s.push("Stability and accuracy on packing (j), envelope rule, K_r = 100 K_n net (the stiffest springs), H = 4.0 N/m, 1 s, second-order scheme. Granular flow is chaotic: single runs at two steps differ by about as much as two runs whose initial positions differ by 1e-9 m, so accuracy is judged on ensemble means against their spread.");
    s.push(&dt_section(all));
    sections.push(s);
    let figure_sections = figures::sections(all, with_copies, packings, quick);
    sections.extend(figure_sections);
    for sec in sections {
        md.push_str(&sec.markdown);
        figs.extend(sec.figures);
    }
    figs.push(Figure {
        file: "slopes.csv".into(),
        svg: csv(all),
    });
    Page {
        file: file.into(),
        markdown: md,
        figures: figs,
    }
}
