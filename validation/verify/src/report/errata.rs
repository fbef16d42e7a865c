//! The errata page (`reports/errata.md`): every erratum of the thesis the project has found, in
//! one numbered list in the order of the thesis text, each with the lines it quotes (from
//! [`dem_oracles::thesis_quotes::lines`]), what is wrong, the evidence (numbers computed here;
//! `quoted` marks the thesis's own) and the test that checks it. The validation page keeps a
//! short section that points here ([`pointer`]).

use crate::cases::CaseOptions;
use crate::compare::collision::{measure, oracle};
use crate::report::figures::metric::thesis_percent;
use crate::report::figures::{collision_run, DISK};
use crate::sweep::collision::duration;
use dem_oracles::collision::{ContactModel, HeadOnCollision};
use dem_oracles::damped::DampedOscillator;
use dem_oracles::derived::{critical_beta, natural_frequency};
use dem_oracles::thesis_quotes::{self as q, lines as l, printed, Line};
use dem_pages::markdown::sig;
use dem_pages::page::Section;

/// Where the tests named without a path live.
const QUOTES_TESTS: &str = "oracles/src/thesis_quotes.rs";

/// One erratum: its title (with the section), the line that is wrong, the lines that bear on it,
/// what is wrong, the evidence and where it is checked.
struct Erratum {
    title: &'static str,
    at: Line,
    context: Vec<Line>,
    wrong: String,
    evidence: String,
    checked: String,
}

/// `test` in [`QUOTES_TESTS`].
fn quotes_test(test: &str) -> String {
    format!("`{QUOTES_TESTS}`, test `{test}`")
}

/// Reading only: no computation can check it; the quotes are checked to be on their lines.
fn by_reading() -> String {
    format!(
        "by reading; `{QUOTES_TESTS}`, test `quoted_lines_are_where_the_thesis_has_them`, finds \
         each quote on its line"
    )
}

/// The errata, in the order of the thesis text (first quoted line).
fn errata() -> Vec<Erratum> {
    let (k, g) = (q::NORMAL_STIFFNESS, q::GRAVITY);
    let m_sphere = q::sphere_mass(q::WALL_RADIUS);
    let m_disk = q::disk_mass(q::WALL_RADIUS);
    let zeta = |beta: f64, m: f64| beta * k / (2.0 * (k * m).sqrt());
    let period = |m: f64| 2.0 * std::f64::consts::PI / natural_frequency(k, m);
    let mut v = Vec::new();

    let m5 = q::sphere_mass(q::SMALLEST_RADIUS);
    v.push(Erratum {
        title: "Time step ratio (3.3)",
        at: l::DT_RATIO,
        context: vec![],
        wrong: "dt = 1e-6 s is not 0.003 sqrt(m/k) for the smallest particle under either mass \
                model."
            .into(),
        evidence: format!(
            "for r = 5 mm, dt / sqrt(m/k) = {} with sphere mass and {} with disk mass (1 m \
             thick); the quote implies k = m (0.003 / dt)^2 = {} N/m for the sphere.",
            sig(q::TIME_STEP / (m5 / k).sqrt(), 3),
            sig(
                q::TIME_STEP / (q::disk_mass(q::SMALLEST_RADIUS) / k).sqrt(),
                3
            ),
            sig(m5 * (q::QUOTED_DT_RATIO / q::TIME_STEP).powi(2), 3),
        ),
        checked: quotes_test("time_step_ratio_is_misquoted"),
    });

    let df_n = k * -q::COLLISION_V0 * q::TIME_STEP;
    v.push(Erratum {
        title: "Force increments on which disk (3.5)",
        at: l::FORCE_INCREMENTS,
        context: vec![l::FORCES_ON_I],
        wrong: "the increments `dF_n = k_n dV_n dT`, `dF_t = k_t dV_t dT` are said to be applied \
                to disk j by disk i; they are consistent only as forces on disk i, as line 463 \
                and the sum `sum F(i, j)` of 3.7 use them (and as the kernel reads them)."
            .into(),
        evidence: format!(
            "`dV_n = (V(j) - V(i)) . n` is negative while the disks approach: two disks closing \
             at 1 cm/s give dF_n = {} N per step of 1e-6 s. As a force `dF_n n` on disk i it \
             points away from j (repulsive) and the disks lose the energy the spring stores; on \
             disk j it would pull j toward i and give the disks that energy as well.",
            sig(df_n, 3),
        ),
        checked: quotes_test("force_increments_push_only_as_forces_on_disk_i"),
    });

    v.push(Erratum {
        title: "Torque label (3.5)",
        at: l::TORQUE_LABEL,
        context: vec![l::TORQUE, l::TORQUE_ON_J],
        wrong: "the torque on particle i due to particle j is `tau(i, j)`, the one the formula \
                above the label defines; the label calls it `tau(j, i)`, which two lines later is \
                the torque on disk j."
            .into(),
        evidence: format!(
            "with the forces on disk i (line 463), `t = (n_y, -n_x)` and the contact point \
             `r(i) n` from i's centre, the cross product gives `r(i) n x F_t t = -F_t r(i)` on i \
             and `(-r(j) n) x (-F_t t) = -F_t r(j)` on j: the printed `tau(i, j)` is the torque \
             on i and `tau(j, i) = tau(i, j) r(j)/r(i)` the one on j. Read as the label has it, \
             the contact's power on the pair would miss the springs' storage rate \
             `F_n dV_n + F_t dV_t` by `F_t (r(j) - r(i)) (omega(i) - omega(j))`: for a {} mm and \
             a {} mm disk, off by half the torque.",
            q::SMALLEST_RADIUS * 1e3,
            q::LARGEST_RADIUS * 1e3,
        ),
        checked: quotes_test("torque_formula_is_the_torque_on_disk_i"),
    });

    let mut rows = vec![1; q::NBS_EXAMPLE_ROW.iter().max().map_or(0, |m| m + 1)];
    for i in q::NBS_EXAMPLE_ROW {
        rows[i] = 0;
    }
    let list = q::nbs_row_lists(&rows, 2).swap_remove(0);
    let arrows = |v: &[usize]| {
        v.iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(" -> ")
    };
    v.push(Erratum {
        title: "Fig. 4-6 caption (4.2)",
        at: l::NBS_CAPTION,
        context: vec![l::NBS_DESCENDING, l::NBS_EXAMPLE, l::NBS_FIGURE_TEXT],
        wrong: "the caption says the figure's row lists are ascending; the text, its example \
                and the mapping it describes make them descending."
            .into(),
        evidence: format!(
            "the mapping as the text describes it (particles visited in ascending order, each \
             becoming the head of its row's list, `A(row) = i`, pointing to the previous head, \
             `B(i)`), run here on the text's row of particles {}, gives {} (quoted: {}).",
            q::NBS_EXAMPLE_ROW
                .iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            arrows(&list),
            arrows(&q::NBS_EXAMPLE_LIST),
        ),
        checked: quotes_test("nbs_row_lists_descend_as_the_text_says"),
    });

    let velocity = |h: f64| (h / (q::WATER_DENSITY * q::DRAG_COEFFICIENT)).sqrt();
    let per_h = q::DRAG_H
        .iter()
        .zip(q::STATED_FLOW_VELOCITY)
        .map(|(h, stated)| {
            format!(
                "H = {h}: {} m/s, {} m/s if N/cm, quoted {stated} m/s",
                sig(velocity(*h), 3),
                sig(velocity(100.0 * h), 3)
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    v.push(Erratum {
        title: "Flow velocity implied by H (4.4)",
        at: l::FLOW_VELOCITIES,
        context: vec![l::DRAG_TERMS],
        wrong: "with H in N/m, as the simulations apply it (`H x r(i)` newtons, 4.4 and 5.2.1), \
                the drag equation gives a tenth of the stated velocities; they follow if H is \
                read in N/cm (or A = 2r per centimetre of disk thickness)."
            .into(),
        evidence: format!(
            "`H r = 1/2 rho V^2 C_d (2 r)` gives `V = sqrt(H / (rho C_d))`, independent of r, \
             with rho = {} kg/m^3 and C_d = {} (quoted): {per_h}. The slope study applies the \
             forces in N/m, as stated.",
            q::WATER_DENSITY,
            q::DRAG_COEFFICIENT,
        ),
        checked: format!(
            "{}; `tests/slope_model.rs`, test `drag_velocity_from_the_drag_equation`, for the \
             study's `flow_velocity`",
            quotes_test("flow_velocities_follow_h_in_newtons_per_centimetre")
        ),
    });

    let m10 = q::sphere_mass(q::LARGEST_RADIUS);
    v.push(Erratum {
        title: "Static deflection (4.5)",
        at: l::STATIC_DEFLECTION,
        context: vec![],
        wrong: "K_n = 200 N/m does not limit the self-weight deflection of the 10 mm particle to \
                4e-4 r."
            .into(),
        evidence: format!(
            "m g / k = {} r with sphere mass; the quote implies k = m g / (4e-4 r) = {} N/m.",
            sig(m10 * g / k / q::LARGEST_RADIUS, 3),
            sig(
                m10 * g / (q::QUOTED_DEFLECTION_RATIO * q::LARGEST_RADIUS),
                3
            ),
        ),
        checked: format!(
            "{}; `reports/packings.md` measures the deepest contact of each packing",
            quotes_test("static_deflection_ratio_is_misquoted")
        ),
    });

    let tau = 1.0;
    let critical = DampedOscillator {
        omega: 1.0,
        zeta: 1.0,
    };
    let d = 1e-6;
    v.push(Erratum {
        title: "The critically damped solution is missing (5.1.1, 5.1.2)",
        at: l::THREE_SOLUTIONS,
        context: vec![l::CASE_UNDAMPED, l::CASE_UNDER_DAMPED, l::CASE_OVER_DAMPED],
        wrong: "5.1.1 announces three solutions of the damped wall and prints two (under- and \
                over-damped); 5.1.2 lists beta = 0, zeta < 1 and zeta > 1. Neither gives \
                zeta = 1, where every printed form is 0/0: `y = (m g / k)(1 + omega t) \
                e^{-omega t}` on the wall and `Delta = Delta'(0) t e^{-omega t}` in the \
                collision (double root -omega)."
            .into(),
        evidence: format!(
            "evaluated here at omega t = {tau}: the printed wall forms give {} (under-damped) \
             and {} (over-damped) at zeta = 1, and {} at zeta = 1 - {d:e}, {} at 1 + {d:e}, \
             against (1 + omega t) e^{{-omega t}} = {} (the oracle, entire in omega_d^2, at \
             zeta = 1); the collision's give {} and {} at zeta = 1 against \
             omega t e^{{-omega t}} = {}. The quoted critical beta = {} s is zeta = {} with \
             disk mass, where the printed under-damped forms divide by {}.",
            printed::wall_height_under_damped(1.0, tau),
            printed::wall_height_over_damped(1.0, tau),
            sig(printed::wall_height_under_damped(1.0 - d, tau), 7),
            sig(printed::wall_height_over_damped(1.0 + d, tau), 7),
            sig(critical.unit_displacement(tau).pos, 7),
            printed::overlap_under_damped(1.0, tau),
            printed::overlap_over_damped(1.0, tau),
            sig(critical.unit_velocity(tau).pos, 7),
            q::WALL_CRITICAL_BETA,
            sig(zeta(q::WALL_CRITICAL_BETA, m_disk), 4),
            sig(
                (1.0 - zeta(q::WALL_CRITICAL_BETA, m_disk).powi(2)).sqrt(),
                3
            ),
        ),
        checked: quotes_test("critically_damped_solution_is_missing_from_both_lists"),
    });

    let (t_disk, t_sphere) = (period(m_disk), period(m_sphere));
    v.push(Erratum {
        title: "Critical contact damping (5.1.1)",
        at: l::WALL_PARTICLE,
        context: vec![],
        wrong: "beta_c = 0.095 s is not the critical damping of the particle whose weight and \
                static deflection are stated: those are a sphere's, and 0.095 s is a disk's of \
                1 m thickness."
            .into(),
        evidence: format!(
            "quoted weight {} N and deflection {} m; computed for the sphere m g = {} N, \
             m g / k = {} m, beta_c = 2 sqrt(m/k) = {} s; for the disk (m = {} kg) \
             beta_c = {} s. With the stated weight the \"under-damped\" beta = {} s is \
             over-damped (zeta = {:.3}) and the \"over-damped\" beta = {} s has zeta = {:.2}; \
             with disk mass the labels hold (zeta = {:.3} and {:.3}). The figures are \
             consistent with disk mass and not with the stated weight: besides the labels, \
             their sampling every {} s (quoted) resolves the disk's undamped period of {} s \
             ({:.1} samples) but not the sphere's {} s ({:.1} samples), too few to draw an \
             oscillation. The thesis does not say which mass its code used; the validation \
             page draws every figure of 5.1 in both.",
            q::WALL_WEIGHT,
            q::WALL_STATIC_DEFLECTION,
            sig(m_sphere * g, 4),
            sig(m_sphere * g / k, 4),
            sig(critical_beta(k, m_sphere), 3),
            sig(m_disk, 4),
            sig(critical_beta(k, m_disk), 3),
            q::WALL_BETA_CALLED_UNDER_DAMPED,
            zeta(q::WALL_BETA_CALLED_UNDER_DAMPED, m_sphere),
            q::WALL_BETA_CALLED_OVER_DAMPED,
            zeta(q::WALL_BETA_CALLED_OVER_DAMPED, m_sphere),
            zeta(q::WALL_BETA_CALLED_UNDER_DAMPED, m_disk),
            zeta(q::WALL_BETA_CALLED_OVER_DAMPED, m_disk),
            q::FIGURE_SAMPLING_INTERVAL,
            sig(t_disk, 3),
            t_disk / q::FIGURE_SAMPLING_INTERVAL,
            sig(t_sphere, 3),
            t_sphere / q::FIGURE_SAMPLING_INTERVAL,
        ),
        checked: format!(
            "{}; `validation/verify/src/sweep/grid.rs`, test `critical_betas_match_the_errata`",
            quotes_test("critical_beta_holds_for_a_disk_not_for_the_quoted_sphere")
        ),
    });

    let w_sphere = natural_frequency(k, m_sphere);
    let w_disk = natural_frequency(k, m_disk);
    v.push(Erratum {
        title: "Global damping and the analytic solution (5.1.1)",
        at: l::GLOBAL_DAMPING_NOT_COMPARABLE,
        context: vec![l::GLOBAL_DAMPING_FREQUENCY],
        wrong: "on the wall, global damping is one more dashpot: the motion has an analytic \
                solution, global damping changes its frequency and can make it \
                non-oscillatory."
            .into(),
        evidence: format!(
            "`-alpha m V` acts on the overlap rate, so the overlap obeys the oscillator with \
             zeta = (beta k / m + alpha) / (2 omega), to which the kernel converges at second \
             order with the half-step start (validation page, convergence section). The damped \
             frequency is sqrt(1 - zeta^2) omega, and the motion is non-oscillatory for \
             alpha >= 2 omega: {} 1/s for the sphere, {} 1/s for the disk mass (the thesis \
             tried alpha <= 10).",
            sig(2.0 * w_sphere, 3),
            sig(2.0 * w_disk, 3),
        ),
        checked: "`oracles/src/discrete/tests.rs`, test \
                  `global_damping_on_the_wall_is_a_centred_dashpot`"
            .into(),
    });

    v.push(Erratum {
        title: "Equations of motion (5.1.2)",
        at: l::EOM_DISK_1,
        context: vec![l::EOM_DISK_2],
        wrong: "the spring term is `k Delta` (not `k Delta''`), and the disks receive opposite \
                forces, `m x2'' = +k Delta + beta k Delta'`; with equal signs `Delta''` would \
                vanish. The derived `m Delta'' = -2 k Delta - 2 beta k Delta'` is right."
            .into(),
        evidence: "`Delta = 2r - (x2 - x1)` gives `Delta'' = x1'' - x2''`, which is \
                   `-2 (k Delta + beta k Delta') / m` only with opposite forces."
            .into(),
        checked: quotes_test("disk_forces_are_opposite"),
    });

    v.push(Erratum {
        title: "Initial rate in cm/s (5.1.2)",
        at: l::UNIT_INITIAL_RATE,
        context: vec![l::COLLISION_V0],
        wrong: "`Delta'(0) = 1` is v0 = 1 cm/s: the printed overlaps are per unit initial rate, \
                and in SI are to be multiplied by v0 = 0.01 m/s."
            .into(),
        evidence: "the overlap solves a linear equation with `Delta(0) = 0`, so it scales with \
                   `Delta'(0) = v0`; the printed forms are the oracle's with v0 = 1."
            .into(),
        checked: quotes_test("printed_overlap_is_per_unit_initial_rate"),
    });

    let z = 0.5;
    let p = HeadOnCollision {
        m1: m_sphere,
        m2: m_sphere,
        kn: k,
        beta: z * critical_beta(k, 0.5 * m_sphere),
        v0: 1.0,
        model: ContactModel::PullingDashpot,
    };
    let end = p.contact_duration().unwrap_or(0.0);
    let off = (0..=200)
        .map(|i| {
            let t = end * f64::from(i) / 200.0;
            (p.v1(t) - printed::disk_1_velocity_under_damped(p.zeta(), p.omega() * t)).abs()
        })
        .fold(0.0, f64::max);
    v.push(Erratum {
        title: "Under-damped disk-1 velocity (5.1.2)",
        at: l::UNDER_DAMPED_X1_DOT,
        context: vec![],
        wrong: "the sine term's factor is `zeta / sqrt(1 - zeta^2)`, not \
                `zeta / (2 sqrt(1 - zeta^2))`. The beta = 0 and over-damped forms are right."
            .into(),
        evidence: format!(
            "`x1' = (1 + Delta')/2` (momentum and `Delta' = x1' - x2'`), and differentiating the \
             printed (correct) overlap gives the factor without the 2. At zeta = {z} the \
             printed form is off by up to {} v0 during the contact.",
            sig(off, 3),
        ),
        checked: quotes_test("under_damped_velocity_formula_has_a_spurious_half"),
    });

    // The undamped collision of Fig. 5-9: equal disks swap velocities, so v1 ends at 0.
    let undamped = CaseOptions::thesis(1e-4, 0.0, 0.0).with_mass_model(DISK);
    let (swap, _) = collision_run(&undamped, duration(DISK));
    let end = swap.v1.len() - 1;
    let exact_end = oracle(&undamped, ContactModel::NoTension).v1(swap.overlap.time(end));
    v.push(Erratum {
        title: "Final velocity error of the undamped collision (5.1.2, 6)",
        at: l::FINAL_ERRORS,
        context: vec![l::FINAL_ERRORS_CONCLUDED],
        wrong: "the final error's \"about 6%\" at beta = 0 is a percentage of nothing: two \
                equal disks without damping exchange their velocities, so disk 1 ends at \
                v1 = 0 exactly, and `(v1_exact - v1_sim) / v1_exact` divides by zero (or by \
                round-off). The range \"from 6% to 0.01%\" repeated in chapter 6 starts from \
                an undefined number."
            .into(),
        evidence: format!(
            "disk mass, dt = 1e-4 s (Fig. 5-9): after the contact the exact v1 is {} v0 and the \
             kernel's {} v0, an error of {} % of v0; by the thesis's measure it is {} % \
             (`validation.md`, Fig. 5-9 table: \"x/0 points\").",
            sig(exact_end / q::COLLISION_V0, 3),
            sig(swap.v1[end] / q::COLLISION_V0, 3),
            sig(
                100.0 * (swap.v1[end] - exact_end).abs() / q::COLLISION_V0,
                3
            ),
            sig(thesis_percent(exact_end, swap.v1[end]).abs(), 3),
        ),
        checked: "`validation.md`, Fig. 5-9: the table's beta = 0 rows".into(),
    });

    let over = measure(&CaseOptions::thesis(1e-6, 0.1, 0.0), 0.03);
    let fig_5_9 =
        CaseOptions::thesis(1e-4, q::COLLISION_BETA_CALLED_OVER_DAMPED, 0.0).with_mass_model(DISK);
    let (run, _) = collision_run(&fig_5_9, duration(DISK));
    let last = run.v1.len() - 1;
    let off_pulling = thesis_percent(
        oracle(&fig_5_9, ContactModel::PullingDashpot).v1(run.overlap.time(last)),
        run.v1[last],
    )
    .abs();
    let at_005 = measure(&CaseOptions::thesis(1e-6, 0.05, 0.0), 0.03);
    let disks = |beta, model| HeadOnCollision {
        m1: m_disk,
        m2: m_disk,
        kn: k,
        beta,
        v0: q::COLLISION_V0,
        model,
    };
    let durations = |model| {
        [0.0, 0.001, 0.01, 0.05, q::COLLISION_BETA_CALLED_OVER_DAMPED]
            .iter()
            .map(|&b| {
                disks(b, model)
                    .contact_duration()
                    .map_or("never ends".to_string(), |t| sig(1e3 * t, 3))
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    v.push(Erratum {
        title: "Over-damped collision (5.1.2, Figs. 5-9, 5-10, 5-12)",
        at: l::JOINT_PARTICLE,
        context: vec![l::NO_TENSION, l::OVER_DAMPED_ERROR],
        wrong: "with the no-tension contact that 3.5 and chapter 6 describe, over-damped disks \
                do not move on as a joint particle, and the contact gets shorter, not longer, as \
                beta grows. The statements match the pulling-dashpot model (the thesis's \
                analytic one, whose contact ends only when the overlap does), which a \
                no-tension code cannot produce; the thesis does not show whether its code \
                lacked the clamp or the statements were read from the analytic model."
            .into(),
        evidence: format!(
            "contact durations over beta = 0, 0.001, 0.01, 0.05, 0.1 s (disk mass, ms): no \
             tension {}; pulling dashpot {}. Sphere mass, beta = 0.1 s: the kernel measures \
             restitution e = {} (no-tension oracle {}; the pulling dashpot never separates) and \
             a kinetic-energy change of {:.5} % at beta = 0.05 s and {:.5} % at 0.1 s, close to \
             but never at -50 %. Disk mass, beta = 0.1 s, dt = 1e-4 s (Fig. 5-9): by the \
             thesis's own measure the kernel's final v1 is {} % off the pulling-dashpot model, \
             not below {} % (quoted).",
            durations(ContactModel::NoTension),
            durations(ContactModel::PullingDashpot),
            sig(over.restitution, 4),
            sig(over.restitution_oracle, 4),
            100.0 * at_005.kinetic_change,
            100.0 * over.kinetic_change,
            sig(off_pulling, 3),
            q::FIG_5_9_OVER_DAMPED_MAX_ERROR,
        ),
        checked: format!(
            "{}; `tests/collision.rs` for the kernel's restitution and energy",
            quotes_test("over_damped_disks_part_unless_the_dashpot_pulls")
        ),
    });

    v.push(Erratum {
        title: "The drag's hold (5.2.1)",
        at: l::RANDOM_SET_AND_DRAG,
        context: vec![],
        wrong: "the drag ramps up over 0-1 s and is \"kept constant from t = 2 to t = 3 sec\", \
                leaving 1-2 s undefined; 4.4 has it rise for 1 s to its maximum. Read here as \
                held from 1 s to the end of the run (3 s)."
            .into(),
        evidence: "the two statements, lines 605 and 795.".into(),
        checked: format!(
            "{}; `validation/scene/src/slope/drag.rs`, test `ramp_and_hold`, for the reading used",
            by_reading()
        ),
    });

    v.push(Erratum {
        title: "Figure numbers of the patterns (5.2.1)",
        at: l::PATTERN_FIGURES,
        context: vec![
            l::FIG_5_15_CAPTION,
            l::PATTERN_FIGURES_2,
            l::FIG_5_16_CAPTION,
        ],
        wrong: "the net pattern is Fig. 5-16 (Fig. 5-15 is Delta-S over time), and the other \
                three patterns are Figs. 5-17 to 5-19, not 5-16 to 5-18."
            .into(),
        evidence: "the captions of Figs. 5-15 to 5-19.".into(),
        checked: by_reading(),
    });

    v.push(Erratum {
        title: "Fig. 5-19 caption (5.2.1)",
        at: l::FIG_5_19_CAPTION,
        context: vec![l::PATTERNS, l::PATTERNS_5_2_1, l::PATTERN_FIGURES_2],
        wrong: "the caption names a \"50% deep\" pattern; 4.3 and 5.2.1 (twice) list the fourth \
                pattern as 50 % shallow, and no 50 % deep pattern appears anywhere else."
            .into(),
        evidence: "three statements of the text against one caption; the slope study uses 50 % \
                   shallow (`validation/scene/src/slope/pattern.rs`)."
            .into(),
        checked: by_reading(),
    });

    v.push(Erratum {
        title: "Fig. 5-24 compared with itself (5.2.2)",
        at: l::FIG_5_24_SELF_REFERENCE,
        context: vec![],
        wrong: "the sentence, which has no verb, compares the results \"shown here\" (Fig. 5-24) \
                with Figs. 5-21 and 5-24; the earlier result of the 16.5 degree packing is \
                Fig. 5-21 (j) alone."
            .into(),
        evidence: "the sentence itself.".into(),
        checked: by_reading(),
    });

    v.push(Erratum {
        title: "Fig. 5-29 caption (5.2.2)",
        at: l::FIG_5_29_CAPTION,
        context: vec![l::FIG_5_27_CAPTION, l::FIG_5_29_TEXT, l::H40_SET_BEGINS],
        wrong: "the text presents Fig. 5-29 within the H = 3.2 N/m set (after Figs. 5-27 and \
                5-28, before \"the same simulations were carried out with a 25% increase in \
                drag force\", which introduces H = 4.0 N/m); its caption says H = 4.0 N/m. \
                Which set its 0.24 to 0.67 N belong to is therefore not known."
            .into(),
        evidence: "the order of the text against the caption; the slope page draws Fig. 5-29 \
                   for both H and its side-by-side row compares the quoted range with the \
                   forces of both sets."
            .into(),
        checked: by_reading(),
    });

    v.push(Erratum {
        title: "Effectiveness compared on Fig. 5-30 (5.2.2)",
        at: l::EFFECTIVENESS_COMPARISON,
        context: vec![l::FIG_5_30_CAPTION, l::FIG_5_31_CAPTION],
        wrong: "the effectiveness of the patterns at H = 4.0 N/m, the percent change, is \
                Fig. 5-31; Fig. 5-30 shows the displacements."
            .into(),
        evidence: "the captions of Figs. 5-28, 5-30 and 5-31.".into(),
        checked: by_reading(),
    });

    let (random, identical, shared) = (10, 3, 1);
    v.push(Erratum {
        title: "Number of packings (6)",
        at: l::PACKING_COUNT,
        context: vec![
            l::IDENTICAL_FROM_J,
            l::TEN_RANDOM_PACKINGS,
            l::IDENTICAL_16_5_IS_J,
        ],
        wrong: "13 counts packing (j) twice: the 16.5 degree packing of the identical set is \
                packing (j) of the random set."
            .into(),
        evidence: format!(
            "{random} random packings + {identical} identical-particle packings - {shared} \
             shared = {} distinct packings, the set the project builds (`reports/packings.md`).",
            random + identical - shared
        ),
        checked: by_reading(),
    });
    v
}

/// Renders one erratum as a numbered item with its parts indented under it.
fn render(n: usize, e: &Erratum) -> String {
    let quote = |line: &Line| format!("line {}: `{}`", line.number, line.text);
    let context = if e.context.is_empty() {
        String::new()
    } else {
        let c: Vec<String> = e.context.iter().map(quote).collect();
        format!("\n    - Beside: {}", c.join("; "))
    };
    format!(
        "{n}. **{}.**\n    - Thesis: {}{context}\n    - What is wrong: {}\n    - Evidence: {}\n    \
         - Checked: {}.\n",
        e.title,
        quote(&e.at),
        e.wrong,
        e.evidence,
        e.checked.trim_end_matches('.')
    )
}

/// Builds the section of the errata page.
pub fn section() -> Section {
    let mut s = Section::new("Errata");
    let mut list = String::new();
    for (n, e) in errata().iter().enumerate() {
        list.push_str(&render(n + 1, e));
    }
    s.push(&list);
    s
}

/// The intro of the errata page.
pub const INTRO: &str = "Every printed formula, number, label, figure reference or count of \
the thesis that the project's derivations, runs or reading contradict, in one numbered list in \
the order of the text. Line numbers are those of the thesis text \
`thesis/000_8e79418228121302.txt`; quotes are verbatim, LaTeX as the text has it, runs of \
spaces collapsed. Numbers in the evidence are computed by this report (`quoted` marks the \
thesis's own). Where the thesis is silent rather than wrong, the choices made are listed on the \
pages that make them (the slope page's \"Choices where the thesis is silent\").";

/// The validation page's section pointing to the errata page.
pub fn pointer() -> Section {
    let mut s = Section::new("Thesis errata");
    s.push(
        "The thesis's errata found by the project, each with the thesis's line, what is wrong, \
         the evidence and the test that checks it, are numbered on one page: \
         [errata.md](errata.md).",
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errata_are_in_the_order_of_the_text_and_each_names_a_check() {
        let all = errata();
        assert!(all.windows(2).all(|w| w[0].at.number <= w[1].at.number));
        for e in &all {
            assert!(!e.checked.is_empty(), "{}", e.title);
            assert!(
                std::iter::once(&e.at)
                    .chain(&e.context)
                    .all(|l| l::ALL.contains(l)),
                "{}",
                e.title
            );
        }
    }
}
