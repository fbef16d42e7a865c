//! Section: the restitution map, beta from 1e-4 to 10 s against dt from 1e-6 to 1e-3 s.

use crate::sweep::restitution::{map, omega, schemes, Cell, DTS};
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;
use dem_pages::plot::{LinePlot, Scale, Series, Style};

/// The accuracy the issue asks of the study's scheme, absolute in e.
pub const TOLERANCE: f64 = 1e-3;

/// The largest dt of [`DTS`] up to which every beta's error is within [`TOLERANCE`] (all the
/// smaller steps too), or `None` if not even the smallest.
pub fn largest_accurate_dt(rows: &[Vec<Cell>]) -> Option<f64> {
    let mut last = None;
    for (k, &dt) in DTS.iter().enumerate() {
        let ok = rows
            .iter()
            .all(|r| r[k].error().is_some_and(|e| e.abs() <= TOLERANCE));
        if !ok {
            break;
        }
        last = Some(dt);
    }
    last
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("Restitution map: strong damping and large steps");
    let w = omega();
    s.push(&format!(
        "The head-on collision of 5.1.2 (sphere mass, 7.5 mm, 1 cm/s) over contact damping beta \
         from 1e-4 to 10 s (damping ratio zeta = beta omega / 2 from {} to {}; Table 4-1's \
         beta = 0.15 s is zeta = {}) and dt from 1e-6 to 1e-3 s, every step below the spring's \
         own limit 2/omega = 2 sqrt(mu/k) = {} s (omega = {} rad/s, mu = m/2). Each cell is \
         `e_kernel - e_exact` against the no-tension closed form \
         (`dem_oracles::collision`); \"unstable\" is a run the guard rails stopped. The issue's \
         bound for \"the spring is resolved\", dt <= 0.1 x 2 sqrt(m/k), is {} s read with the \
         reduced mass of this mode and {} s with the disk's own mass.",
        sig(1e-4 * w / 2.0, 2),
        sig(10.0 * w / 2.0, 2),
        sig(0.15 * w / 2.0, 3),
        sig(2.0 / w, 3),
        sig(w, 4),
        sig(0.2 / w, 2),
        sig(0.2 * std::f64::consts::SQRT_2 / w, 2),
    ));
    let mut summary = Table::new(&[
        "scheme",
        "largest dt with abs(error) <= 1e-3 for every beta (s)",
        "worst abs(error) at dt = 1e-5 s",
        "worst abs(error) at dt = 1e-4 s",
        "worst cell at dt = 1e-4 s",
    ]);
    let mut figures = Vec::new();
    for (name, scheme) in schemes() {
        let rows = map(scheme);
        let worst_at = |dt: f64| {
            let k = DTS.iter().position(|&d| d == dt).expect("dt of the map");
            rows.iter()
                .map(|r| r[k])
                .max_by(|a, b| {
                    let e = |c: &Cell| c.error().map_or(f64::INFINITY, f64::abs);
                    e(a).total_cmp(&e(b))
                })
                .expect("rows")
        };
        let show = |c: Cell| c.error().map_or("unstable".into(), |e| sig(e.abs(), 2));
        let worst = worst_at(1e-4);
        summary.row(vec![
            name.to_string(),
            largest_accurate_dt(&rows).map_or("none".into(), |d| sig(d, 1)),
            show(worst_at(1e-5)),
            show(worst),
            format!("beta = {} s", sig(worst.beta, 2)),
        ]);
        let mut header = vec!["beta (s)".to_string(), "e exact".to_string()];
        header.extend(DTS.iter().map(|d| format!("dt = {}", sig(*d, 1))));
        let mut t = Table::new(&header);
        for r in &rows {
            let mut cells = vec![sig(r[0].beta, 2), sig(r[0].exact, 4)];
            cells.extend(
                r.iter()
                    .map(|c| c.error().map_or("unstable".into(), |e| sig(e, 2))),
            );
            t.row(cells);
        }
        figures.push((name, rows, t));
    }
    s.push(&summary.render());
    for (name, rows, t) in figures {
        s.push(&format!("`{name}`: `e_kernel - e_exact`\n\n{}", t.render()));
        let file = format!(
            "figures/restitution_map_{}.svg",
            name.split([' ', ',', '(', ')', '='])
                .filter(|w| !w.is_empty())
                .collect::<Vec<_>>()
                .join("_")
        );
        let series = [1e-6, 1e-5, 1e-4, 1e-3]
            .iter()
            .map(|&dt| {
                let k = DTS.iter().position(|&d| d == dt).expect("dt of the map");
                Series {
                    label: format!("dt = {}", sig(dt, 1)),
                    points: rows
                        .iter()
                        .filter_map(|r| r[k].error().map(|e| (r[k].beta, e.abs())))
                        .collect(),
                }
            })
            .collect();
        let plot = LinePlot {
            title: format!("{name}: restitution error against beta"),
            x_label: "beta (s)".into(),
            y_label: "|e_kernel - e_exact|".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            series,
        };
        let style = Style {
            markers: true,
            ..Style::default()
        };
        s.figure(
            &file,
            &format!(
                "{name}: |restitution error| against beta at four time steps (points: the \
                 table's cells; a missing point is an unstable run)"
            ),
            plot.to_svg_styled(&style),
        );
    }
    s.push(
        "Reading the map. The trapezoidal dashpot converges only once dt is below the dashpot's \
         own time scale mu/c: at beta = 10 s it restitutes about 0.74 at dt = 1e-5 s, because its \
         per-mode factor (1 - z/2)/(1 + z/2) tends to -1 and the relative velocity overshoots to \
         separating within the step, which a no-tension contact lets go. The L-stable method's \
         factor stays in (0, 1] (see \"Per-mode amplification\"), so its error falls as beta \
         grows. Where the damping is neither weak nor overwhelming (beta about 1e-2 to 0.15 s, \
         c dt / mu about 0.1 to 10 at the coarse steps) its larger error constant (0.359 against \
         the trapezoidal rule's 1/12) shows: the coarse-step errors there are 2 to 2.5 times \
         the trapezoidal rule's. The undamped spring \
         alone errs by O((omega dt)^2) through the phase of the contact's end within the step \
         (beta = 1e-4 s row), which no dashpot treatment removes: that, not the damping, bounds \
         the largest accurate dt at small beta.",
    );
    s
}
