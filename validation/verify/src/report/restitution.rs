//! Section: the restitution map, beta from 1e-4 to 10 s against dt from 1e-6 to 1e-3 s.

use crate::cases::CaseOptions;
use crate::sweep::restitution::{map, omega, schemes, small_pair_map, Cell, DTS, SMALL_RADIUS};
use dem_pages::fit::observed_order;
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

/// The error of the worst cell of `rows` at `dt` (an unstable cell counts as the worst).
fn worst_at(rows: &[Vec<Cell>], dt: f64) -> Cell {
    let k = DTS.iter().position(|&d| d == dt).expect("dt of the map");
    rows.iter()
        .map(|r| r[k])
        .max_by(|a, b| {
            let e = |c: &Cell| c.error().map_or(f64::INFINITY, f64::abs);
            e(a).total_cmp(&e(b))
        })
        .expect("rows")
}

fn show(c: Cell) -> String {
    c.error().map_or("unstable".into(), |e| sig(e.abs(), 2))
}

/// The summary row of one pair under one scheme.
fn summary_row(pair: &str, scheme: &str, rows: &[Vec<Cell>]) -> Vec<String> {
    let worst = worst_at(rows, 1e-4);
    vec![
        pair.to_string(),
        scheme.to_string(),
        largest_accurate_dt(rows).map_or("none".into(), |d| sig(d, 1)),
        show(worst_at(rows, 1e-5)),
        show(worst),
        format!("beta = {} s", sig(worst.beta, 2)),
    ]
}

/// Where the order under strong damping is read from: beta >= 1e-2 s (zeta >= 1.5 for the
/// 7.5 mm pair, over-damped).
const STRONG_BETA: f64 = 1e-2;

/// The steps of the order fit: the map's up to the study's dt, 1e-4 s.
fn order_dts() -> Vec<f64> {
    DTS.iter().copied().filter(|&dt| dt <= 1e-4).collect()
}

/// Cells that err by this much or more are saturated (the restitution lost, not converging)
/// and left out of an order fit.
const SATURATED: f64 = 0.1;

/// The observed order of one row over [`order_dts`] (least squares of log |error| against
/// log dt, over the cells erring by less than [`SATURATED`]), if at least two of them err.
pub fn row_order(row: &[Cell]) -> Option<f64> {
    let cells: Vec<&Cell> = row
        .iter()
        .filter(|c| c.dt <= 1e-4 && c.error().is_some_and(|e| e.abs() < SATURATED))
        .collect();
    let err: Vec<f64> = cells
        .iter()
        .map(|c| c.error().map_or(f64::NAN, f64::abs))
        .collect();
    let dts: Vec<f64> = cells.iter().map(|c| c.dt).collect();
    observed_order(&dts, &err).map(|f| f.order)
}

/// The cells of a map, `e_kernel - e_exact`, with each row's observed order.
fn cell_table(rows: &[Vec<Cell>]) -> Table {
    let mut header = vec!["beta (s)".to_string(), "e exact".to_string()];
    header.extend(DTS.iter().map(|d| format!("dt = {}", sig(*d, 1))));
    let fit = order_dts();
    header.push(format!(
        "order, dt {} to {} s (cells below {SATURATED})",
        sig(fit[0], 1),
        sig(fit[fit.len() - 1], 1)
    ));
    let mut t = Table::new(&header);
    for r in rows {
        let mut cells = vec![sig(r[0].beta, 2), sig(r[0].exact, 4)];
        cells.extend(
            r.iter()
                .map(|c| c.error().map_or("unstable".into(), |e| sig(e, 2))),
        );
        cells.push(row_order(r).map_or("-".into(), |p| format!("{p:.2}")));
        t.row(cells);
    }
    t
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
        "pair",
        "scheme",
        "largest dt with abs(error) <= 1e-3 for every beta (s)",
        "worst abs(error) at dt = 1e-5 s",
        "worst abs(error) at dt = 1e-4 s",
        "worst cell at dt = 1e-4 s",
    ]);
    let mut figures = Vec::new();
    let mut small = Vec::new();
    for (name, scheme) in schemes() {
        let rows = map(scheme);
        summary.row(summary_row("7.5 mm, touch at t = 0", name, &rows));
        let t = cell_table(&rows);
        figures.push((name, rows, t));
        let rows = small_pair_map(scheme);
        summary.row(summary_row("5 mm, worst of 5 touches", name, &rows));
        small.push((name, rows));
    }
    s.push(&summary.render());
    let big: Vec<(&str, Vec<Vec<Cell>>)> =
        figures.iter().map(|(n, r, _)| (*n, r.clone())).collect();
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
    let lstable = |rows: &[(&str, Vec<Vec<Cell>>)]| -> Vec<Vec<Cell>> {
        rows.iter()
            .find(|(n, _)| n.contains("l_stable"))
            .expect("the L-stable scheme is mapped")
            .1
            .clone()
    };
    let m_small = CaseOptions::thesis(1e-4, 0.0, 0.0)
        .material()
        .mass_model
        .mass(SMALL_RADIUS, dem_kernel::Material::table_4_1().density);
    s.push(&format!(
        "The study's lightest contact: two {} mm disks head-on (sphere mass {} kg, omega = {} \
         rad/s: omega dT = {} at the study's dt = 1e-4 s), measured as `dem check` measures \
         it (`dem_scene::limits::restitution`): the same impact started at five moments of \
         touch within a step (0.1 to 0.9 of it), the worst `e_kernel - e_exact` of the five in \
         each cell. Each scheme's summary row is above; the tables:",
        SMALL_RADIUS * 1e3,
        sig(m_small, 4),
        sig((200.0 / (0.5 * m_small)).sqrt(), 4),
        sig((200.0 / (0.5 * m_small)).sqrt() * 1e-4, 2),
    ));
    for (name, rows) in &small {
        s.push(&format!(
            "`{name}`, {} mm pair, worst of five touches: `e_kernel - e_exact`\n\n{}",
            SMALL_RADIUS * 1e3,
            cell_table(rows).render()
        ));
    }
    let strong = |rows: &[Vec<Cell>]| {
        let orders: Vec<f64> = rows
            .iter()
            .filter(|r| r[0].beta >= STRONG_BETA)
            .filter_map(|r| row_order(r))
            .collect();
        let lo = orders.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = orders.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        format!("{lo:.2} to {hi:.2}")
    };
    let fit = order_dts();
    // Heavy damping: the error against dt / beta at the study's dt.
    let release = |rows: &[Vec<Cell>]| {
        let k = DTS.iter().position(|&d| d == 1e-4).expect("dt of the map");
        let ratios: Vec<f64> = rows
            .iter()
            .filter(|r| r[0].beta >= 1.0)
            .filter_map(|r| r[k].error().map(|e| e.abs() * r[k].beta / r[k].dt))
            .collect();
        let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        format!("{lo:.2} to {hi:.2}")
    };
    s.push(&format!(
        "The order under strong damping, as it is. Fitted over dt = {} to {} s (cells erring \
         by less than {SATURATED}), the L-stable rows from beta = {STRONG_BETA} s up (zeta >= {} \
         for the 7.5 mm pair) show orders {} (7.5 mm, touch at t = 0) and {} (5 mm, worst of \
         five touches): 2 where the dashpot is resolved or moderate, falling towards 1 as beta \
         grows. Once c dT / mu >> 1 the error is about dt / beta, first order (|error| / (dt / \
         beta) = {} and {} at dt = 1e-4 s for beta >= 1 s): the heavily damped contact lets go \
         along its slow mode, of rate k/c = 1/beta, and the step places that release to within \
         a step. It is far below 1e-3 there (the restitution itself is 1e-5 or less), so the \
         study's point is not affected; where the error is largest (beta = 1e-2 to 3e-2 s, \
         the 5 mm pair beyond 1e-3 at dt = 1e-4 s) the rows are second order. `dem check` \
         measures this cell for a scene's own lightest disks, warns where it is beyond 1e-3, \
         and names the dt that is within it.",
        sig(fit[0], 1),
        sig(fit[fit.len() - 1], 1),
        sig(STRONG_BETA * w / 2.0, 2),
        strong(&lstable(&big)),
        strong(&lstable(&small)),
        release(&lstable(&big)),
        release(&lstable(&small)),
    ));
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
