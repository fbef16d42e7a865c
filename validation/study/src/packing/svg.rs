//! Pictures of packings as plain SVG (no fonts needed to write them): panels of disks drawn to
//! scale inside the box outline, as the thesis draws its Figs. 4-1 to 4-4.

use std::fmt::Write;

use dem_kernel::Vec2;

/// Fill colours of the drawings.
pub mod colour {
    /// Ordinary particle.
    pub const PARTICLE: &str = "#c9c9c9";
    /// Surface particle (highlighted).
    pub const SURFACE: &str = "#d62728";
    /// Incircles (Fig. 4-1 b).
    pub const INCIRCLE: &str = "#1f77b4";
    /// Vertex disks (Fig. 4-1 c).
    pub const VERTEX: &str = "#ff7f0e";
    /// Secondary incircles (Fig. 4-1 d).
    pub const SECONDARY: &str = "#2ca02c";
    /// Loaded by the body force.
    pub const LOADED: &str = "#9467bd";
}

/// One panel: a title and what to draw in world coordinates (metres, y up).
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Caption drawn above the panel.
    pub title: String,
    /// Disks `(centre, radius, fill)`.
    pub disks: Vec<(Vec2, f64, &'static str)>,
    /// Line segments (a triangulation's edges, a surface line).
    pub lines: Vec<(Vec2, Vec2, &'static str)>,
}

/// Panels of a common world box `[0, width] x [0, height]` in a grid of `cols` columns, drawn
/// `scale` pixels per metre.
#[derive(Clone, Debug)]
pub struct PanelGrid {
    /// World width, m.
    pub width: f64,
    /// World height, m.
    pub height: f64,
    /// Columns of panels.
    pub cols: usize,
    /// Pixels per metre.
    pub scale: f64,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
}

const MARGIN: f64 = 12.0;
const CAPTION: f64 = 22.0;

impl PanelGrid {
    /// The SVG document.
    pub fn to_svg(&self) -> String {
        let pw = self.width * self.scale + 2.0 * MARGIN;
        let ph = self.height * self.scale + 2.0 * MARGIN + CAPTION;
        let rows = self.panels.len().div_ceil(self.cols.max(1));
        let (w, h) = (pw * self.cols as f64, ph * rows as f64);
        let mut s = String::new();
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" \
             viewBox=\"0 0 {w:.0} {h:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>"
        );
        for (k, panel) in self.panels.iter().enumerate() {
            let ox = (k % self.cols) as f64 * pw + MARGIN;
            let oy = (k / self.cols) as f64 * ph + MARGIN + CAPTION;
            let px = |p: Vec2| (ox + p.x * self.scale, oy + (self.height - p.y) * self.scale);
            let _ = writeln!(
                s,
                "<text x=\"{ox:.1}\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"14\">{}</text>",
                oy - 8.0,
                escape(&panel.title)
            );
            // The box: floor and side walls.
            let (a, b) = (px(Vec2::new(0.0, self.height)), px(Vec2::new(0.0, 0.0)));
            let (c, d) = (
                px(Vec2::new(self.width, 0.0)),
                px(Vec2::new(self.width, self.height)),
            );
            let _ = writeln!(
                s,
                "<polyline points=\"{:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"none\" \
                 stroke=\"black\" stroke-width=\"1.5\"/>",
                a.0, a.1, b.0, b.1, c.0, c.1, d.0, d.1
            );
            for &(centre, r, fill) in &panel.disks {
                let (x, y) = px(centre);
                let _ = writeln!(
                    s,
                    "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"{:.2}\" fill=\"{fill}\" stroke=\"#333\" \
                     stroke-width=\"0.4\"/>",
                    r * self.scale
                );
            }
            for &(p, q, stroke) in &panel.lines {
                let ((x1, y1), (x2, y2)) = (px(p), px(q));
                let _ = writeln!(
                    s,
                    "<line x1=\"{x1:.2}\" y1=\"{y1:.2}\" x2=\"{x2:.2}\" y2=\"{y2:.2}\" \
                     stroke=\"{stroke}\" stroke-width=\"0.6\"/>"
                );
            }
        }
        s.push_str("</svg>\n");
        s
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_circles_lines_and_titles() {
        let grid = PanelGrid {
            width: 0.52,
            height: 0.2,
            cols: 2,
            scale: 1000.0,
            panels: vec![Panel {
                title: "(a) a < b".into(),
                disks: vec![(Vec2::new(0.1, 0.1), 0.01, colour::PARTICLE)],
                lines: vec![(Vec2::zeros(), Vec2::new(0.1, 0.1), "black")],
            }],
        };
        let svg = grid.to_svg();
        assert!(svg.starts_with("<svg") && svg.contains("<circle") && svg.contains("<line"));
        assert!(svg.contains("(a) a &lt; b") && svg.trim_end().ends_with("</svg>"));
    }
}
