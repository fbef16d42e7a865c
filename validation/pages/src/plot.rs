//! SVG line plots with plotters (svg backend only: no system fonts needed).

use plotters::prelude::*;

/// One named curve.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label (empty: no legend entry).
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
    /// Linear axis that reaches down to zero: sizes read as shares of the largest, and curves
    /// bunched in a narrow band leave a free corner for the legend.
    LinearFromZero,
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
    /// The corner whose box covers the fewest curve samples (the default).
    #[default]
    Auto,
    /// Upper right corner.
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
    /// Right edge, half way up: for a figure whose curves fill every corner (none of the
    /// [`Legend::Auto`] candidates).
    MiddleRight,
}

impl Legend {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Legend::Auto | Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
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
    /// Draw the points only, no line between them: for points that are separate cases (one
    /// packing each, say), between which nothing can be interpolated. Implies markers.
    pub points_only: bool,
    /// Indices of the series drawn dashed.
    pub dashed: Vec<usize>,
    /// Palette index of each series (by series index); series beyond its length, or all when
    /// empty, take their own index.
    pub colours: Vec<usize>,
    /// Indices of the series drawn as lines even with [`Style::points_only`]: a reference
    /// among separate cases, such as a published fit drawn over one point per packing.
    pub lines: Vec<usize>,
}

/// Points of each series.
type Curves = Vec<Vec<(f64, f64)>>;

/// Canvas size in px.
const CANVAS: (u32, u32) = (720, 450);
/// The layout [`LinePlot::draw`] builds, px: margin all round, label areas left of and below
/// the plot, and the caption's height (an 18 px font with its spacing, measured on the SVG).
const MARGIN: u32 = 12;
const Y_LABEL_AREA: u32 = 64;
const X_LABEL_AREA: u32 = 40;
const CAPTION: u32 = 25;
/// The plotting area inside the canvas, px (left, top, right, bottom).
const AREA: (f64, f64, f64, f64) = (
    (MARGIN + Y_LABEL_AREA) as f64,
    (MARGIN + CAPTION) as f64,
    (CANVAS.0 - MARGIN) as f64,
    (CANVAS.1 - MARGIN - X_LABEL_AREA) as f64,
);

/// One legend label for series that coincide. Labels made of `/`-separated parts (such as
/// `start/onset/damping`) whose set is every combination of the parts that vary are written
/// once with the alternatives in braces (`{thesis|half_step}/increment/lagged`); otherwise the
/// labels are joined by " = ".
fn merged_label(labels: &[&str]) -> String {
    let split: Vec<Vec<&str>> = labels.iter().map(|l| l.split('/').collect()).collect();
    let parts = split.first().map_or(0, Vec::len);
    if labels.len() > 1 && parts > 1 && split.iter().all(|p| p.len() == parts) {
        let mut values: Vec<Vec<&str>> = vec![Vec::new(); parts];
        for p in &split {
            for (v, &part) in values.iter_mut().zip(p) {
                if !v.contains(&part) {
                    v.push(part);
                }
            }
        }
        let combinations: usize = values.iter().map(Vec::len).product();
        let mut distinct = split.clone();
        distinct.sort();
        distinct.dedup();
        if combinations == distinct.len() {
            return values
                .iter()
                .map(|v| match v.as_slice() {
                    [one] => one.to_string(),
                    many => format!("{{{}}}", many.join("|")),
                })
                .collect::<Vec<_>>()
                .join("/");
        }
    }
    labels.join(" = ")
}

/// The legend box's size in px for `labels`: 6.5 px per character of the longest label plus
/// 45 px of sample line and padding, 16 px per entry plus 10 (plotters' default label font;
/// measured on rendered figures).
fn legend_size(labels: &[&str]) -> (f64, f64) {
    let chars = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    (6.5 * chars as f64 + 45.0, 16.0 * labels.len() as f64 + 10.0)
}

fn transform(v: f64, s: Scale) -> Option<f64> {
    match s {
        Scale::Linear | Scale::LinearFromZero => v.is_finite().then_some(v),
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

/// Tick labels with as many decimals as the axis's tick spacing needs, so neighbouring ticks
/// never print alike, and no negative zero.
struct TickFormat {
    /// Decimals in fixed notation, or `None` for scientific notation.
    decimals: Option<usize>,
    /// Significant digits in scientific notation.
    digits: usize,
}

impl TickFormat {
    /// The format for an axis over `[lo, hi]`. Plotters places about ten ticks at multiples of
    /// 1, 2 or 5 times a power of ten; `10^floor(log10((hi - lo)/10))` bounds that spacing
    /// from below, so its decimals separate every pair of ticks.
    fn new(lo: f64, hi: f64) -> Self {
        let step = 10f64.powf(
            ((hi - lo).abs().max(f64::MIN_POSITIVE) / 10.0)
                .log10()
                .floor(),
        );
        let magnitude = lo.abs().max(hi.abs());
        let decimals = (-step.log10()).ceil().max(0.0) as usize;
        if (1e-3..1e6).contains(&magnitude) && decimals <= 6 {
            TickFormat {
                decimals: Some(decimals),
                digits: 0,
            }
        } else {
            let digits = (magnitude.log10().floor() - step.log10().floor()).max(0.0) as usize + 1;
            TickFormat {
                decimals: None,
                digits: digits.min(12),
            }
        }
    }

    fn format(&self, v: f64) -> String {
        let text = match self.decimals {
            Some(d) => format!("{v:.d$}"),
            None => format!("{:.*e}", self.digits.saturating_sub(1), v),
        };
        match text.strip_prefix('-') {
            Some(rest) if rest.chars().all(|c| matches!(c, '0' | '.' | 'e')) => rest.to_string(),
            _ => text,
        }
    }
}

/// What is wrong with an SVG's text: an element whose anchor lies off the canvas, or a label
/// printed twice along one axis line (the same text at the same x or the same y). Empty for
/// a readable figure. Reads the `width`/`height` of the root element and each
/// `<text x=".." y="..">` (the form plotters writes).
pub fn svg_text_defects(svg: &str) -> Vec<String> {
    let attr = |tag: &str, name: &str| -> Option<f64> {
        let key = format!(" {name}=\"");
        let at = tag.find(&key)? + key.len();
        tag[at..].split('"').next()?.parse().ok()
    };
    let root = svg.split('>').next().unwrap_or("");
    let (width, height) = (
        attr(root, "width").unwrap_or(f64::INFINITY),
        attr(root, "height").unwrap_or(f64::INFINITY),
    );
    let mut texts: Vec<(f64, f64, String)> = Vec::new();
    for chunk in svg.split("<text").skip(1) {
        let Some((tag, rest)) = chunk.split_once('>') else {
            continue;
        };
        let content = rest
            .split("</text>")
            .next()
            .unwrap_or("")
            .trim()
            .to_string();
        if let (Some(x), Some(y)) = (attr(tag, "x"), attr(tag, "y")) {
            texts.push((x, y, content));
        }
    }
    let mut defects = Vec::new();
    for (x, y, c) in &texts {
        if !(0.0..=width).contains(x) || !(0.0..=height).contains(y) {
            defects.push(format!(
                "\"{c}\" at ({x}, {y}) is off the {width} x {height} canvas"
            ));
        }
    }
    for (k, a) in texts.iter().enumerate() {
        for b in &texts[k + 1..] {
            if a.2 == b.2 && (a.0 == b.0 || a.1 == b.1) {
                defects.push(format!(
                    "\"{}\" repeats at ({}, {}) and ({}, {})",
                    a.2, a.0, a.1, b.0, b.1
                ));
            }
        }
    }
    defects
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
            let backend = SVGBackend::with_string(&mut svg, CANVAS);
            self.draw(backend, style)
                .expect("drawing into a string cannot fail");
        }
        svg
    }

    /// Each series' points on the axes' scales (log10 for a log axis), unplottable ones left
    /// out, and the axis ranges.
    fn transformed(&self) -> (Curves, (f64, f64), (f64, f64)) {
        let data: Curves = self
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
        let xs = bounds(data.iter().flatten().map(|p| p.0));
        let zero = (self.y_scale == Scale::LinearFromZero).then_some(0.0);
        let ys = bounds(data.iter().flatten().map(|p| p.1).chain(zero));
        (data, xs, ys)
    }

    /// Each series' points in canvas px, from [`Self::transformed`]'s points and ranges.
    fn pixels(data: &Curves, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Curves {
        let (left, top, right, bottom) = AREA;
        data.iter()
            .map(|pts| {
                pts.iter()
                    .map(|&(x, y)| {
                        (
                            left + (x - x0) / (x1 - x0) * (right - left),
                            bottom - (y - y0) / (y1 - y0) * (bottom - top),
                        )
                    })
                    .collect()
            })
            .collect()
    }

    /// The corner for [`Legend::Auto`] given the curves in px and their legend labels: of the
    /// four boxes the legend could fill, the one that
    /// covers the fewest points of the drawn curves (each segment sampled every few px, so a
    /// line through a corner counts as well as its end points); ties go to upper right, upper
    /// left, lower right, lower left in that order.
    fn legend_corner(px: &Curves, labels: &[String], points_only: bool) -> Legend {
        let labels: Vec<&str> = labels
            .iter()
            .map(String::as_str)
            .filter(|l| !l.is_empty())
            .collect();
        let (w, h) = legend_size(&labels);
        let (left, top, right, bottom) = AREA;
        let pad = 6.0;
        let mut samples = Vec::new();
        for pts in px {
            samples.extend(pts.iter().copied());
            if points_only {
                continue;
            }
            for pair in pts.windows(2) {
                let ((ax, ay), (bx, by)) = (pair[0], pair[1]);
                let n = ((bx - ax).hypot(by - ay) / 4.0).ceil().min(400.0) as usize;
                for k in 1..n {
                    let f = k as f64 / n as f64;
                    samples.push((ax + f * (bx - ax), ay + f * (by - ay)));
                }
            }
        }
        let corners = [
            (Legend::UpperRight, right - pad - w, top + pad),
            (Legend::UpperLeft, left + pad, top + pad),
            (Legend::LowerRight, right - pad - w, bottom - pad - h),
            (Legend::LowerLeft, left + pad, bottom - pad - h),
        ];
        let covered = |x: f64, y: f64| {
            samples
                .iter()
                .filter(|&&(px, py)| {
                    px >= x - 3.0 && px <= x + w + 3.0 && py >= y - 3.0 && py <= y + h + 3.0
                })
                .count()
        };
        corners
            .iter()
            .map(|&(c, x, y)| (covered(x, y), c))
            .min_by_key(|&(n, _)| n)
            .map_or(Legend::UpperRight, |(_, c)| c)
    }

    /// The legend label of each series. Series drawn over entirely by a later one (the same
    /// points to the pixel), which the reader cannot see, share one entry: the last one drawn
    /// carries the labels of all, joined by " = ", and the hidden ones have none.
    fn labels(&self, px: &Curves) -> Vec<String> {
        let px: Vec<Vec<(i64, i64)>> = px
            .iter()
            .map(|pts| {
                pts.iter()
                    .map(|&(x, y)| (x.round() as i64, y.round() as i64))
                    .collect()
            })
            .collect();
        let n = self.series.len();
        let drawn_over = |k: usize| (k + 1..n).any(|j| !px[k].is_empty() && px[j] == px[k]);
        (0..n)
            .map(|k| {
                if self.series[k].label.is_empty() || drawn_over(k) {
                    return String::new();
                }
                let same: Vec<&str> = (0..=k)
                    .filter(|&j| px[j] == px[k] && !self.series[j].label.is_empty())
                    .map(|j| self.series[j].label.as_str())
                    .collect();
                merged_label(&same)
            })
            .collect()
    }

    fn draw(
        &self,
        backend: SVGBackend,
        style: &Style,
    ) -> Result<(), Box<dyn std::error::Error + '_>> {
        let root = backend.into_drawing_area();
        root.fill(&WHITE)?;
        let (data, (x0, x1), (y0, y1)) = self.transformed();
        let px = Self::pixels(&data, (x0, x1), (y0, y1));
        let labels = self.labels(&px);
        let legend = match style.legend {
            Legend::Auto => Self::legend_corner(&px, &labels, style.points_only),
            chosen => chosen,
        };
        let label = |l: &str, s: Scale| match s {
            Scale::Linear | Scale::LinearFromZero => l.to_string(),
            Scale::Log => format!("log10 {l}"),
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 18))
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        let (x_ticks, y_ticks) = (TickFormat::new(x0, x1), TickFormat::new(y0, y1));
        chart
            .configure_mesh()
            .x_desc(label(&self.x_label, self.x_scale))
            .y_desc(label(&self.y_label, self.y_scale))
            .x_label_formatter(&|v| x_ticks.format(*v))
            .y_label_formatter(&|v| y_ticks.format(*v))
            .draw()?;
        for (k, pts) in data.iter().enumerate() {
            let color = PALETTE[style.colours.get(k).copied().unwrap_or(k) % PALETTE.len()];
            let line = color.stroke_width(2);
            let points_only = style.points_only && !style.lines.contains(&k);
            let drawn = if points_only {
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))?
            } else if style.dashed.contains(&k) {
                chart.draw_series(DashedLineSeries::new(pts.iter().copied(), 6, 4, line))?
            } else {
                chart.draw_series(LineSeries::new(pts.iter().copied(), line))?
            };
            let dashed = style.dashed.contains(&k);
            if labels[k].is_empty() {
                continue;
            }
            drawn.label(labels[k].clone()).legend(move |(x, y)| {
                // A dashed series shows two dashes in the legend, a solid one a line (drawn as
                // two abutting halves, so both are the same element type), a points-only one
                // a dot (two short thick strokes crossing).
                let thin = color.stroke_width(2);
                let (a, b) = if points_only {
                    let thick = color.stroke_width(6);
                    (
                        PathElement::new(vec![(x + 7, y), (x + 11, y)], thick),
                        PathElement::new(vec![(x + 9, y - 2), (x + 9, y + 2)], thick),
                    )
                } else {
                    let (first, second) = if dashed { (7, 11) } else { (9, 9) };
                    (
                        PathElement::new(vec![(x, y), (x + first, y)], thin),
                        PathElement::new(vec![(x + second, y), (x + 18, y)], thin),
                    )
                };
                EmptyElement::at((0, 0)) + a + b
            });
            if style.markers && !style.points_only {
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
            }
        }
        chart
            .configure_series_labels()
            .position(legend.position())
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

    fn plot(points: Vec<(f64, f64)>, series: usize) -> LinePlot {
        LinePlot {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: (0..series)
                .map(|k| Series {
                    label: format!("series {k}"),
                    points: points.iter().map(|&(x, y)| (x, y + k as f64)).collect(),
                })
                .collect(),
        }
    }

    /// A linear axis from zero reaches below zero's pad; a plain one fits the data only.
    #[test]
    fn linear_from_zero_includes_zero() {
        let mut p = plot(vec![(1.0, 75.0), (2.0, 120.0)], 1);
        let (_, _, (lo, hi)) = p.transformed();
        assert!(lo > 70.0 && hi < 125.0, "{lo} {hi}");
        p.y_scale = Scale::LinearFromZero;
        let (_, _, (lo, hi)) = p.transformed();
        assert!(lo < 0.0 && lo > -10.0 && hi > 120.0, "{lo} {hi}");
    }

    /// Narrow ranges far from zero, tiny and huge values, and ranges across zero print
    /// distinct tick labels and no "-0".
    #[test]
    fn tick_labels_never_repeat() {
        for (a, b) in [
            (0.0, 0.004),
            (-0.04, 0.03),
            (14.2, 14.6),
            (1e-9, 3e-9),
            (2e7, 2.0001e7),
        ] {
            let svg = plot(vec![(a, a), (b, b)], 1).to_svg();
            assert_eq!(svg_text_defects(&svg), Vec::<String>::new(), "[{a}, {b}]");
            assert!(
                !svg.contains(">-0<") && !svg.contains(">-0.0"),
                "[{a}, {b}]"
            );
        }
    }

    /// The checker finds what it claims: sixty legend entries run off the canvas, and a
    /// hand-written repeated tick label.
    #[test]
    fn the_checker_finds_off_canvas_text_and_repeated_labels() {
        let crowded = plot(vec![(0.0, 0.0), (1.0, 1.0)], 60).to_svg();
        assert!(svg_text_defects(&crowded)
            .iter()
            .any(|d| d.contains("off the")));
        let repeated = r#"<svg width="100" height="100"><text x="10" y="90">0.0</text><text x="50" y="90">0.0</text></svg>"#;
        assert_eq!(svg_text_defects(repeated).len(), 1);
    }

    /// A dashed series is dashed in its legend too (a 7 px stroke, a gap, a 7 px stroke), a
    /// solid one a line (two abutting 9 px halves).
    #[test]
    fn dashed_series_have_dashed_legend_entries() {
        let p = plot(vec![(0.0, 0.0), (1.0, 1.0)], 2);
        let strokes = |svg: &str, length: i64| {
            svg.split("points=\"")
                .skip(1)
                .filter(|rest| {
                    let pts: Vec<i64> = rest
                        .split('"')
                        .next()
                        .unwrap_or("")
                        .split([' ', ','])
                        .filter_map(|v| v.parse().ok())
                        .collect();
                    pts.len() == 4 && pts[1] == pts[3] && pts[2] - pts[0] == length
                })
                .count()
        };
        let solid = p.to_svg();
        let dashed = p.to_svg_styled(&Style {
            dashed: vec![1],
            ..Style::default()
        });
        assert_eq!((strokes(&solid, 9), strokes(&solid, 7)), (4, 0));
        assert_eq!((strokes(&dashed, 9), strokes(&dashed, 7)), (2, 2));
    }

    /// The automatic legend leaves the corners the data run through: a curve rising to the
    /// upper right puts it upper left, one falling from the upper left puts it upper right.
    #[test]
    fn the_automatic_legend_avoids_the_data() {
        let corner = |pts: Vec<(f64, f64)>| {
            let p = plot(pts, 2);
            let (data, xs, ys) = p.transformed();
            let px = LinePlot::pixels(&data, xs, ys);
            LinePlot::legend_corner(&px, &p.labels(&px), false)
        };
        let rising = corner((0..=20).map(|i| (i as f64, (i * i) as f64)).collect());
        assert_eq!(rising, Legend::UpperLeft);
        let falling = corner((0..=20).map(|i| (i as f64, (20 - i) as f64)).collect());
        assert_eq!(falling, Legend::UpperRight);
    }

    /// A series drawn over entirely by a later one says so in the legend; one that differs
    /// does not; a points-only plot draws no line between its points.
    #[test]
    fn hidden_series_say_so_and_points_only_draws_no_line() {
        let mut p = plot(vec![(0.0, 0.0), (1.0, 1.0)], 3);
        p.series[1].points = p.series[0].points.clone();
        let svg = p.to_svg();
        assert!(svg.contains(">\nseries 0 = series 1\n<"), "{svg}");
        assert!(
            !svg.contains(">\nseries 0\n<"),
            "the hidden series has no entry of its own"
        );
        assert!(svg.contains(">\nseries 2\n<"));
        let lines = |svg: &str| svg.matches("<polyline").count();
        let points = p.to_svg_styled(&Style {
            points_only: true,
            ..Style::default()
        });
        assert!(lines(&points) + 3 <= lines(&svg), "three curves fewer");
        assert!(points.matches("<circle").count() >= 6);
        // A reference series among the points is drawn as a line (one curve more), its points
        // not as dots.
        let with_line = p.to_svg_styled(&Style {
            points_only: true,
            lines: vec![2],
            ..Style::default()
        });
        assert_eq!(lines(&with_line), lines(&points) + 1);
        assert!(with_line.matches("<circle").count() < points.matches("<circle").count());
    }

    #[test]
    fn merged_labels_write_a_product_of_alternatives_once() {
        let product = ["a/x/1", "a/y/1", "b/x/1", "b/y/1"];
        assert_eq!(merged_label(&product), "{a|b}/{x|y}/1");
        let not_product = ["a/x/1", "b/y/1"];
        assert_eq!(merged_label(&not_product), "a/x/1 = b/y/1");
        assert_eq!(merged_label(&["p", "q"]), "p = q");
        assert_eq!(merged_label(&["only"]), "only");
    }
}
