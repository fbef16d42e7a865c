//! Section: the Chung & Ooi benchmark in its 2D linear-spring form
//! ([`crate::cases::chung_ooi`]; issue 34).

use crate::cases::chung_ooi::{
    runs, two_disks, Impact, ANGLES, OBLIQUE_E, RADIUS, RESTITUTIONS, SPEED, SPINS,
};
use dem_oracles::oblique::Rebound;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::{LinePlot, Scale, Series, Style};
use rayon::prelude::*;

/// The quantities of an oblique impact that the tests compare: the tangential restitution
/// `v_t' / v_t` (test 4 only; `NaN` without tangential velocity), the rebound angle of the
/// contact point `atan(u' / v_n')` in degrees, and the final spin in rad/s.
pub fn quantities(impact: &Impact, r: &Rebound) -> [f64; 3] {
    [r.v_t / impact.v_t, r.rebound_angle_deg(RADIUS), r.omega]
}

/// One impact of a sweep: the expected quantities, whether they are the closed form (else
/// the RK4 reference), and the kernel's for each of [`runs`] (`None`: the run stopped).
pub struct Row {
    /// The sweep's parameter (incidence angle in degrees, or `omega r / v_n`).
    pub x: f64,
    /// Expected quantities ([`quantities`]).
    pub expected: [f64; 3],
    /// Whether `expected` is the gross-sliding closed form.
    pub closed_form: bool,
    /// The kernel's quantities per run.
    pub kernel: Vec<Option<[f64; 3]>>,
}

impl Row {
    /// The kernel's absolute error in quantity `q` for run `k`.
    pub fn error(&self, k: usize, q: usize) -> Option<f64> {
        self.kernel[k].map(|v| (v[q] - self.expected[q]).abs())
    }
}

/// A sweep of impacts: `(x, impact)` pairs run on every scheme of [`runs`].
pub fn sweep(impacts: &[(f64, Impact)]) -> Vec<Row> {
    impacts
        .par_iter()
        .map(|(x, impact)| {
            let (expected, closed_form) = impact.expected();
            Row {
                x: *x,
                expected: quantities(impact, &expected),
                closed_form,
                kernel: runs()
                    .iter()
                    .map(|&(_, scheme, dt)| impact.run(scheme, dt).map(|r| quantities(impact, &r)))
                    .collect(),
            }
        })
        .collect()
}

/// Test 4: the incidence angles at [`SPEED`].
pub fn test_4() -> Vec<Row> {
    let impacts: Vec<(f64, Impact)> = ANGLES
        .iter()
        .map(|&a| (a, Impact::incidence(a, OBLIQUE_E)))
        .collect();
    sweep(&impacts)
}

/// Test 6: the spins at [`SPEED`] normal, `omega = x v_n / r`.
pub fn test_6() -> Vec<Row> {
    let impacts: Vec<(f64, Impact)> = SPINS
        .iter()
        .map(|&x| (x, Impact::spin(x * SPEED / RADIUS, OBLIQUE_E)))
        .collect();
    sweep(&impacts)
}

/// One target restitution of tests 1-3: the target, and the kernel's restitution of two
/// disks and of a disk on the wall for each of [`runs`] (`None`: the run stopped).
pub type NormalRow = (f64, Vec<Option<f64>>, Vec<Option<f64>>);

/// Tests 1-3 over [`RESTITUTIONS`].
pub fn normal() -> Vec<NormalRow> {
    RESTITUTIONS
        .par_iter()
        .map(|&e| {
            let pair = runs()
                .iter()
                .map(|&(_, s, dt)| two_disks(e, s, dt))
                .collect();
            let wall = runs()
                .iter()
                .map(|&(_, s, dt)| {
                    let i = Impact::incidence(0.0, e);
                    i.run(s, dt).map(|r| r.v_n / i.v_n)
                })
                .collect();
            (e, pair, wall)
        })
        .collect()
}

/// The largest error of quantity `q` over the rows with (`closed`) or without a closed form,
/// for run `k`: `None` if there is no such row or a run stopped.
pub fn worst(rows: &[Row], k: usize, q: usize, closed: bool) -> Option<f64> {
    let errors: Option<Vec<f64>> = rows
        .iter()
        .filter(|r| r.closed_form == closed && r.expected[q].is_finite())
        .map(|r| r.error(k, q))
        .collect();
    errors?.into_iter().reduce(f64::max)
}

fn run_name(k: usize) -> String {
    let (name, _, dt) = runs()[k];
    format!("{name}, dt = {}", sig(dt, 1))
}

fn cell(x: Option<f64>) -> String {
    x.map_or("stopped".into(), |v| sig(v, 2))
}

/// The observed order between two runs of one scheme a decade apart (runs `k`, `k + 1`).
fn order(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if a > 0.0 && b > 0.0 => format!("{:.2}", (a / b).log10()),
        _ => "-".into(),
    }
}

/// The summary table of a sweep: the worst error per quantity, closed-form points and
/// reference points apart, per run, with the observed order of each scheme's two steps.
fn summary(rows: &[Row], names: &[&str], quantities: &[usize]) -> String {
    let mut header = vec!["run".to_string()];
    for closed in [true, false] {
        for &q in quantities {
            header.push(format!(
                "{} ({})",
                names[q],
                if closed { "closed form" } else { "reference" }
            ));
        }
    }
    let mut t = Table::new(&header);
    for k in 0..runs().len() {
        let mut row = vec![run_name(k)];
        for closed in [true, false] {
            for &q in quantities {
                row.push(cell(worst(rows, k, q, closed)));
            }
        }
        t.row(row);
        if k % 2 == 1 {
            let mut row = vec![format!("{}: observed order", runs()[k].0)];
            for closed in [true, false] {
                for &q in quantities {
                    row.push(order(
                        worst(rows, k - 1, q, closed),
                        worst(rows, k, q, closed),
                    ));
                }
            }
            t.row(row);
        }
    }
    t.render()
}

/// A figure of quantity `q` of a sweep: the expected curve as a line, the kernel's points at
/// the study's step under the second-order scheme and at 1e-6 s under the thesis's.
fn figure(s: &mut Section, rows: &[Row], q: usize, file: &str, title: &str, axes: (&str, &str)) {
    let kernel = |k: usize| Series {
        label: format!("kernel, {}", run_name(k)),
        points: rows
            .iter()
            .filter_map(|r| r.kernel[k].map(|v| (r.x, v[q])))
            .filter(|p| p.1.is_finite())
            .collect(),
    };
    let plot = LinePlot {
        title: title.into(),
        x_label: axes.0.into(),
        y_label: axes.1.into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series: vec![
            Series {
                label: "closed form / RK4 reference".into(),
                points: rows
                    .iter()
                    .map(|r| (r.x, r.expected[q]))
                    .filter(|p| p.1.is_finite())
                    .collect(),
            },
            kernel(2),
            kernel(1),
        ],
    };
    let style = Style {
        markers: true,
        dashed: vec![1, 2],
        ..Style::default()
    };
    s.figure(
        file,
        &format!(
            "{title}: the closed form (gross sliding) or the RK4 reference (solid), the kernel \
             (dashed, points)"
        ),
        plot.to_svg_styled(&style),
    );
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Chung & Ooi benchmark (2D linear-spring form)");
    s.push(
        "The particle-impact tests of Chung & Ooi (Granular Matter 13:643-656, 2011), as \
         LAMMPS's `unittest/granular` and Kratos's DEM benchmarks frame them, in the kernel's \
         2D linear form: Table 4-1's disk (7.5 mm, sphere mass, K_n = 200 N/m, K_t = 20 N/m, \
         phi = 35 deg), no gravity, no global damping, the default sliding split, the impact \
         speed 0.1 m/s (their 3.9 m/s would overlap this soft spring by two radii), the touch \
         37 us after the start. Contact damping beta per target restitution from the no-tension \
         closed form `e = exp(-2 zeta A(zeta))` inverted by bisection. The oblique tests use \
         e = 0.9. Their expected values: the no-tension restitution (tests 1-3); where the \
         contact slides throughout, the rigid-body sliding closed form `v_t' = v_t - mu (1 + e) \
         v_n`, `omega' = omega - mu (1 + e) v_n m r / I` (sign of the initial slip \
         `u = v_t + omega r`); elsewhere, where it sticks and slides in turn and no closed form \
         is known for the linear law, an RK4 integration of the continuous law with each \
         switch located by bisection (`dem_oracles::oblique`, converged to 3e-7 m/s). It \
         slides at onset iff `K_t |u| > mu K_n v_n` (|u| > 7 v_n here: incidence above 81.9 \
         deg). LAMMPS is not installed here (the apt package exists; it was not run), so there \
         is no LAMMPS column.",
    );
    let normal = normal();
    let mut t = Table::new(&[
        "target e",
        "closed form",
        "two disks: thesis 1e-5 / 1e-6",
        "two disks: second_order 1e-4 / 1e-5",
        "wall: thesis 1e-5 / 1e-6",
        "wall: second_order 1e-4 / 1e-5",
    ]);
    let pairs = |v: &[Option<f64>], e: f64, k: usize| {
        let err = |x: Option<f64>| x.map(|x| (x - e).abs());
        format!("{} / {}", cell(err(v[k])), cell(err(v[k + 1])))
    };
    for (e, pair, wall) in &normal {
        t.row(vec![
            sig(*e, 2),
            sig(Impact::incidence(0.0, *e).oracle().restitution(), 6),
            pairs(pair, *e, 0),
            pairs(pair, *e, 2),
            pairs(wall, *e, 0),
            pairs(wall, *e, 2),
        ]);
    }
    s.push(&format!(
        "Tests 1-3, normal impact: |e_kernel - e| of two disks (one at rest) and of a disk on \
         the wall, per scheme at two steps:\n\n{}",
        t.render()
    ));
    let restitution = LinePlot {
        title: "Tests 1-3: restitution error against the target".into(),
        x_label: "target restitution e".into(),
        y_label: "|e_kernel - e|".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Log,
        series: (0..runs().len())
            .map(|k| Series {
                label: format!("wall, {}", run_name(k)),
                points: normal
                    .iter()
                    .filter_map(|(e, _, w)| w[k].map(|x| (*e, (x - e).abs())))
                    .collect(),
            })
            .collect(),
    };
    s.figure(
        "figures/chung_ooi_restitution.svg",
        "Tests 1-3: the wall impact's |restitution error| against the target e, per run \
         (points; zero errors are left out of the log axis)",
        restitution.to_svg_styled(&Style {
            markers: true,
            ..Style::default()
        }),
    );

    let names = ["e_t", "rebound angle (deg)", "omega' (rad/s)"];
    let t4 = test_4();
    let mut t = Table::new(&[
        "incidence (deg)",
        "expected from",
        "e_t",
        "rebound angle (deg)",
        "omega' (rad/s)",
        "error e_t: second_order 1e-4 / 1e-5",
        "error omega': second_order 1e-4 / 1e-5",
        "error omega': thesis 1e-6",
    ]);
    for r in &t4 {
        t.row(vec![
            sig(r.x, 2),
            if r.closed_form {
                "closed form"
            } else {
                "reference"
            }
            .into(),
            sig(r.expected[0], 5),
            sig(r.expected[1], 4),
            sig(r.expected[2], 4),
            format!("{} / {}", cell(r.error(2, 0)), cell(r.error(3, 0))),
            format!("{} / {}", cell(r.error(2, 2)), cell(r.error(3, 2))),
            cell(r.error(1, 2)),
        ]);
    }
    s.push(&format!(
        "Test 4, oblique impact on the wall at 0.1 m/s over incidence angles (from the \
         normal): tangential restitution `e_t = v_t' / v_t` of the centre, rebound angle of \
         the contact point `atan(u' / v_n')` and final spin:\n\n{}\n\nWorst errors over the \
         angles:\n\n{}",
        t.render(),
        summary(&t4, &names, &[0, 1, 2])
    ));
    figure(
        &mut s,
        &t4,
        0,
        "figures/chung_ooi_test4_restitution.svg",
        "Test 4: tangential restitution",
        ("incidence angle (deg)", "v_t' / v_t"),
    );
    figure(
        &mut s,
        &t4,
        1,
        "figures/chung_ooi_test4_rebound.svg",
        "Test 4: rebound angle of the contact point",
        ("incidence angle (deg)", "rebound angle (deg)"),
    );
    figure(
        &mut s,
        &t4,
        2,
        "figures/chung_ooi_test4_spin.svg",
        "Test 4: final spin",
        ("incidence angle (deg)", "omega' (rad/s)"),
    );

    let t6 = test_6();
    s.push(&format!(
        "Test 6, impact with spin: normal speed 0.1 m/s, no tangential velocity, initial spin \
         `omega = x v_n / r` for x = {}; worst errors over the spins:\n\n{}",
        SPINS.map(|x| x.to_string()).join(", "),
        summary(&t6, &names, &[1, 2])
    ));
    figure(
        &mut s,
        &t6,
        2,
        "figures/chung_ooi_test6_spin.svg",
        "Test 6: final spin against the initial spin",
        (
            "initial slip over normal speed, omega r / v_n",
            "omega' (rad/s)",
        ),
    );
    s.push(READING);
    s
}

/// The reading of the measurements (issue 34); `tests/chung_ooi.rs` holds their bounds.
const READING: &str = "Reading it (measured at the commit of this section). Normal impacts \
     (tests 1-3): the second-order scheme's worst restitution error over the sweep falls from \
     2.2e-4 (two disks) and 1.1e-4 (wall) at dt = 1e-4 s to 1.5e-6 and 7.4e-7 at 1e-5 s, about \
     100x per decade (second order; single cells move irregularly, by the phase of the \
     contact's end within the step), the thesis scheme's by 10x per decade (2.7e-4 to 2.7e-5, \
     first order). Oblique impacts that slide throughout (incidence 83-89 deg; spins |x| >= 8) \
     match the rigid-body closed form: the second-order scheme's worst spin error falls from \
     9.0e-6 to 6.4e-7 rad/s (test 4) and from 7.4e-5 to 5.2e-6 rad/s (test 6) between 1e-4 \
     and 1e-5 s, 14x per decade, short of the 100x that its order promises over this decade \
     (the friction section's self-convergence shows order 2 in gross sliding); the thesis \
     scheme's falls 10x. Where the contact sticks and slides in turn (incidence 5-80 deg, \
     spins |x| <= 4) the kernel converges to the RK4 reference only at first order under \
     either scheme: the second-order scheme's worst spin error is 4.2e-3 rad/s at 1e-4 s and \
     still 3.8e-3 at 1e-5 s (0.046 and 0.043 deg in the rebound angle), and below that its \
     error in v_t and omega r falls 21x (15 deg) to 57x (45 deg) over the two decades to 1e-7 \
     s (`tests/chung_ooi.rs`); the thesis scheme's falls 0.77 decades per decade; the thesis scheme at 1e-6 s (6.1e-4 rad/s) is closer to the reference \
     than the second-order one at 1e-5 s. The kernel applies one regime to the whole step in \
     which the Coulomb limit switches (a non-smooth switch evaluated once per step), an \
     impulse error of O(dT) whose size depends on where in the step the switch falls; these \
     are the largest errors of this page, at the study's dt = 1e-4 s 0.05 deg in the rebound \
     angle against angles of 1-90 deg.";
