//! SVG line plots with plotters (svg backend only: no system fonts needed).

use plotters::prelude::*;

/// One named curve.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
}

/// Axis scaling.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear axis.
    Linear,
    /// Base-10 logarithmic axis (non-positive values are dropped).
    Log,
}

/// A line plot specification.
#[derive(Clone, Debug)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// x-axis scale.
    pub x_scale: Scale,
    /// y-axis scale.
    pub y_scale: Scale,
    /// Curves.
    pub series: Vec<Series>,
}

const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(0, 0, 0),
];

/// Where the legend box sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Legend {
    /// Upper right corner (the default).
    #[default]
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
}

impl Legend {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
        }
    }
}

/// Optional drawing style of a [`LinePlot`]; the default is what [`LinePlot::to_svg`] draws.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Style {
    /// Legend position.
    pub legend: Legend,
    /// Draw a small circle at every point (for sparse data such as sweeps over a parameter).
    pub markers: bool,
    /// Indices of the series drawn dashed.
    pub dashed: Vec<usize>,
    /// Palette index of each series (by series index); series beyond its length, or all when
    /// empty, take their own index.
    pub colours: Vec<usize>,
}

fn transform(v: f64, s: Scale) -> Option<f64> {
    match s {
        Scale::Linear => v.is_finite().then_some(v),
        Scale::Log => (v > 0.0 && v.is_finite()).then(|| v.log10()),
    }
}

fn bounds(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.04 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-300)
    };
    (lo - pad, hi + pad)
}

impl LinePlot {
    /// Renders the plot as an SVG document string. Log axes plot log10 of the values and say so
    /// in the axis label.
    pub fn to_svg(&self) -> String {
        self.to_svg_styled(&Style::default())
    }

    /// Renders the plot with the given [`Style`] (legend position, markers, dashes, colours).
    pub fn to_svg_styled(&self, style: &Style) -> String {
        let mut svg = String::new();
        {
            let backend = SVGBackend::with_string(&mut svg, (720, 450));
            self.draw(backend, style)
                .expect("drawing into a string cannot fail");
        }
        svg
    }

    fn draw(
        &self,
        backend: SVGBackend,
        style: &Style,
    ) -> Result<(), Box<dyn std::error::Error + '_>> {
        let root = backend.into_drawing_area();
        root.fill(&WHITE)?;
        let data: Vec<Vec<(f64, f64)>> = self
            .series
            .iter()
            .map(|s| {
                s.points
                    .iter()
                    .filter_map(|&(x, y)| {
                        Some((transform(x, self.x_scale)?, transform(y, self.y_scale)?))
                    })
                    .collect()
            })
            .collect();
        let (x0, x1) = bounds(data.iter().flatten().map(|p| p.0));
        let (y0, y1) = bounds(data.iter().flatten().map(|p| p.1));
        let label = |l: &str, s: Scale| match s {
            Scale::Linear => l.to_string(),
            Scale::Log => format!("log10 {l}"),
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(label(&self.x_label, self.x_scale))
            .y_desc(label(&self.y_label, self.y_scale))
            .draw()?;
        for (k, (s, pts)) in self.series.iter().zip(&data).enumerate() {
            let color = PALETTE[style.colours.get(k).copied().unwrap_or(k) % PALETTE.len()];
            let line = color.stroke_width(2);
            let drawn = if style.dashed.contains(&k) {
                chart.draw_series(DashedLineSeries::new(pts.iter().copied(), 6, 4, line))?
            } else {
                chart.draw_series(LineSeries::new(pts.iter().copied(), line))?
            };
            drawn.label(s.label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
            if style.markers {
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
            }
        }
        chart
            .configure_series_labels()
            .position(style.legend.position())
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_an_svg_with_the_labels() {
        let p = LinePlot {
            title: "t".into(),
            x_label: "dt".into(),
            y_label: "error".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            series: vec![Series {
                label: "curve".into(),
                points: vec![(1e-3, 1e-2), (1e-4, 1e-4), (0.0, 1.0)],
            }],
        };
        let svg = p.to_svg();
        assert!(svg.starts_with("<svg") && svg.contains("curve") && svg.contains("log10 error"));
    }
}
