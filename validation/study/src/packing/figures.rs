//! The figures of the packings page: Fig. 4-1 (generation steps), 4-2 (settling snapshots),
//! 4-3 / 4-4 (packings, surface particles highlighted, with the regression line) and
//! 4-5 / A-1 (size distributions).

use dem_kernel::Vec2;

use super::design::BOX_WIDTH;
use super::generate::{DiskKind, Specimen};
use super::study::{Frame, Packing};
use super::svg::{colour, Panel, PanelGrid};
use dem_pages::plot::{LinePlot, Scale, Series};

/// Pixels per metre of the disk drawings (a 52 cm box is 520 px wide).
const SCALE: f64 = 1000.0;

fn grid(height: f64, cols: usize, panels: Vec<Panel>) -> String {
    PanelGrid {
        width: BOX_WIDTH,
        height,
        cols,
        scale: SCALE,
        panels,
    }
    .to_svg()
}

/// Fig. 4-1: (a) the refined Delaunay mesh, (b) its incircles, (c) plus the vertex disks,
/// (d) plus the secondary incircles.
pub fn generation_steps(s: &Specimen) -> String {
    let height = s.points.iter().map(|p| p.y).fold(0.0, f64::max) + 0.01;
    let mesh: Vec<(Vec2, Vec2, &'static str)> = s
        .triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (s.points[t[k]], s.points[t[(k + 1) % 3]], "#777")))
        .collect();
    let stage = |upto: usize| {
        s.disks
            .iter()
            .filter(|d| d.kind as usize <= upto)
            .map(|d| {
                let fill = match d.kind {
                    DiskKind::Incircle => colour::INCIRCLE,
                    DiskKind::Vertex => colour::VERTEX,
                    DiskKind::Secondary => colour::SECONDARY,
                };
                (d.centre, d.r, fill)
            })
            .collect::<Vec<_>>()
    };
    let count = |k: DiskKind| s.disks.iter().filter(|d| d.kind == k).count();
    let panels = vec![
        Panel {
            title: format!(
                "(a) Delaunay mesh: {} points, {} triangles",
                s.points.len(),
                s.triangles.len()
            ),
            disks: Vec::new(),
            lines: mesh.clone(),
        },
        Panel {
            title: format!("(b) incircles: {}", count(DiskKind::Incircle)),
            disks: stage(0),
            lines: mesh.clone(),
        },
        Panel {
            title: format!("(c) vertex disks: {}", count(DiskKind::Vertex)),
            disks: stage(1),
            lines: mesh.clone(),
        },
        Panel {
            title: format!(
                "(d) secondary incircles: {} ({} disks)",
                count(DiskKind::Secondary),
                s.disks.len()
            ),
            disks: stage(2),
            lines: mesh,
        },
    ];
    grid(height, 2, panels)
}

/// Fig. 4-2: snapshots of a settling run at the frames closest to `times` (s).
pub fn settling_snapshots(frames: &[Frame], radius: &[f64], times: &[f64]) -> String {
    let height = frames
        .iter()
        .flat_map(|f| f.pos.iter().zip(radius).map(|(p, r)| p.y + r))
        .fold(0.0, f64::max)
        + 0.01;
    let panels = times
        .iter()
        .filter_map(|&t| {
            frames
                .iter()
                .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
        })
        .map(|f| Panel {
            title: format!("t = {:.1} s", f.t),
            disks: f
                .pos
                .iter()
                .zip(radius)
                .map(|(&p, &r)| (p, r, colour::PARTICLE))
                .collect(),
            lines: Vec::new(),
        })
        .collect();
    grid(height, 2, panels)
}

/// Figs. 4-3 / 4-4: settled packings, surface particles highlighted, with the regression line
/// of their centres.
pub fn packings(list: &[&Packing], cols: usize) -> String {
    let height = list.iter().map(|p| p.measured.height).fold(0.0, f64::max) + 0.01;
    let panels = list
        .iter()
        .map(|p| {
            let m = &p.measured;
            let st = &p.state.particles;
            let mut disks: Vec<(Vec2, f64, &'static str)> = (0..st.len())
                .map(|i| (st.pos[i], st.radius[i], colour::PARTICLE))
                .collect();
            for &i in &m.surface {
                disks[i].2 = colour::SURFACE;
            }
            let y = |x: f64| m.line.intercept + m.line.slope * x;
            Panel {
                title: format!(
                    "{} {} disks, {:.1} deg",
                    p.label,
                    m.count,
                    m.line.angle_deg()
                ),
                disks,
                lines: vec![(
                    Vec2::new(0.0, y(0.0)),
                    Vec2::new(BOX_WIDTH, y(BOX_WIDTH)),
                    "black",
                )],
            }
        })
        .collect();
    grid(height, cols, panels)
}

/// Figs. 4-5 / A-1: percent finer by mass against diameter, one curve per packing.
pub fn size_distributions(title: &str, list: &[&Packing]) -> String {
    LinePlot {
        title: title.to_string(),
        x_label: "diameter (mm)".into(),
        y_label: "percent finer by mass (%)".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series: list
            .iter()
            .map(|p| Series {
                label: p.label.clone(),
                points: p
                    .measured
                    .sizes
                    .iter()
                    .map(|&(d, pct)| (1e3 * d, pct))
                    .collect(),
            })
            .collect(),
    }
    .to_svg()
}
