//! The thesis's Figs. 5-13 to 5-32 redrawn from our runs, plus pictures of the surface rules
//! and the reinforcing patterns. Bar charts of the thesis are drawn as markers against the
//! packing slope, one series per pattern.

use std::collections::BTreeMap;

use dem_kernel::Vec2;
use dem_oracles::thesis_quotes as q;

use super::analysis::{at_drag, change_vs_unreinforced, percent};
use super::study::{on_specimen, uncertainty_copy, RANDOM, SPECIMEN_SEEDS, UNCERTAINTY_COPIES};
use crate::packing::svg::{colour, Panel, PanelGrid};
use crate::stats::{mean_sd, range};
use dem_pages::page::Section;
use dem_pages::plot::{LinePlot, Scale, Series, Style};
use dem_scene::packing::PackingState;
use dem_scene::slope::pattern::Pattern;
use dem_scene::slope::run::reinforcement;
use dem_scene::slope::spec::RunResult;
use dem_scene::slope::surface::{box_width, SurfaceRule};

fn plot(title: &str, x: &str, y: &str, series: Vec<Series>) -> LinePlot {
    LinePlot {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
    }
}

/// A plot against slope: one point per packing, not joined (nothing lies between two
/// packings to interpolate), each pattern in its own colour in every figure (its place in
/// [`Pattern::ALL`]), and the thesis's numbers, where a figure has them, as dashed lines.
struct SlopePlot {
    series: Vec<Series>,
    colours: Vec<usize>,
    references: Vec<usize>,
    /// The error bars (two-point series drawn as solid lines, unlabelled).
    bars: Vec<usize>,
    /// How many patterns stand side by side at each packing.
    patterns: usize,
}

impl SlopePlot {
    /// Adds a reference drawn as a dashed line through `points`, in a colour no pattern has.
    fn reference(mut self, label: String, points: Vec<(f64, f64)>) -> Self {
        self.references.push(self.series.len());
        self.colours
            .push(Pattern::ALL.len() + self.references.len() - 1);
        self.series.push(Series { label, points });
        self
    }

    /// The range of the points' slopes (`None` without points): where a reference is drawn.
    fn slopes(&self) -> Option<(f64, f64)> {
        range(
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
        )
    }

    /// The thesis's fit `a x slope + b` (cm, degrees) across the slopes of the points.
    fn thesis_fit(self, (a, b): (f64, f64)) -> Self {
        let Some((lo, hi)) = self.slopes() else {
            return self;
        };
        let label = if b == 0.0 {
            format!("thesis: {a} x slope")
        } else {
            format!("thesis: {a} x slope + {b}")
        };
        self.reference(label, vec![(lo, a * lo + b), (hi, a * hi + b)])
    }

    /// A horizontal reference at `y` across the slopes of the points.
    fn thesis_level(self, label: String, y: f64) -> Self {
        let Some((lo, hi)) = self.slopes() else {
            return self;
        };
        self.reference(label, vec![(lo, y), (hi, y)])
    }

    fn has_points(&self) -> bool {
        self.series.iter().any(|s| !s.points.is_empty())
    }

    /// The caption's note on the error bars and the patterns' places (empty for neither).
    fn bars_note(&self) -> String {
        let mut note = String::new();
        if !self.bars.is_empty() {
            note.push_str(
                "; bars: ± 1 sd of one realisation over the study's run, its copies and its runs \
                 on the other specimens",
            );
        }
        if self.patterns > 1 {
            note.push_str(&format!(
                "; the patterns stand {DODGE_DEG} deg apart about each packing's slope"
            ));
        }
        note
    }

    fn svg(self, title: &str, x: &str, y: &str) -> String {
        let mut lines = self.references.clone();
        lines.extend(&self.bars);
        let style = Style {
            points_only: true,
            colours: self.colours,
            lines,
            dashed: self.references,
            ..Style::default()
        };
        plot(title, x, y, self.series).to_svg_styled(&style)
    }
}

fn select<'a>(all: &'a [RunResult], set: &str, h: f64) -> Vec<&'a RunResult> {
    all.iter()
        .filter(|r| r.spec.set == set && r.spec.h == h)
        .collect()
}

/// How far apart the patterns' markers stand at one packing, degrees of slope.
const DODGE_DEG: f64 = 0.12;

/// A run's figure on one of the page's plots, computed in the context of the runs `all`
/// (where its unreinforced run, or its run at another drag, is looked up).
type Value<'a> = &'a dyn Fn(&[RunResult], &RunResult) -> Option<f64>;

/// `(slope, value)` per pattern, sorted by slope, the patterns [`DODGE_DEG`] apart about each
/// packing's slope; with `spread`, each point's error bar: ± the
/// sample sd of one realisation of that run's value over the study's run, its perturbed copies
/// and its runs on the other specimen sets present in `spread` (drawn in the pattern's colour,
/// with three values at least).
fn per_pattern(
    runs: &[&RunResult],
    patterns: &[Pattern],
    context: &[RunResult],
    value: Value,
    spread: Option<&[RunResult]>,
) -> SlopePlot {
    let colour_of = |p: Pattern| {
        Pattern::ALL
            .iter()
            .position(|q| *q == p)
            .expect("a pattern")
    };
    let mut plot = SlopePlot {
        series: Vec::new(),
        colours: Vec::new(),
        references: Vec::new(),
        bars: Vec::new(),
        patterns: patterns.len(),
    };
    let mut bars = Vec::new();
    for (k, &pat) in patterns.iter().enumerate() {
        // Side by side about the packing's slope, so no pattern's marker or bar hides another.
        let dodge = (k as f64 - (patterns.len() as f64 - 1.0) / 2.0) * DODGE_DEG;
        let mut points: Vec<(f64, f64)> = Vec::new();
        for r in runs.iter().filter(|r| r.spec.pattern == pat) {
            let Some(v) = value(context, r) else { continue };
            let x = r.slope_deg + dodge;
            points.push((x, v));
            if let Some(sd) = spread.and_then(|every| realisation_sd(every, r, value)) {
                bars.push((colour_of(pat), x, v, sd));
            }
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        plot.series.push(Series {
            label: pat.label().into(),
            points,
        });
        plot.colours.push(colour_of(pat));
    }
    for (colour, x, y, sd) in bars {
        plot.bars.push(plot.series.len());
        plot.colours.push(colour);
        plot.series.push(Series {
            label: String::new(),
            points: vec![(x, y - sd), (x, y + sd)],
        });
    }
    plot
}

/// The sample sd of `value` over one realisation of run `r`: `r` itself, its uncertainty
/// copies and its runs on the other specimen sets found in `every` (each computed in the
/// context of `every`); `None` with fewer than three.
fn realisation_sd(every: &[RunResult], r: &RunResult, value: Value) -> Option<f64> {
    let copies = (1..=UNCERTAINTY_COPIES).map(|k| uncertainty_copy(&r.spec, k));
    let specimens = SPECIMEN_SEEDS.into_iter().map(|s| on_specimen(&r.spec, s));
    let values: Vec<f64> = std::iter::once(r.spec.clone())
        .chain(copies)
        .chain(specimens)
        .filter_map(|spec| every.iter().find(|x| x.spec == spec))
        .filter_map(|x| value(every, x))
        .collect();
    (values.len() >= 3).then(|| mean_sd(&values).1)
}

fn time_series(runs: &[&RunResult], label: &dyn Fn(&RunResult) -> String) -> Vec<Series> {
    runs.iter()
        .map(|r| Series {
            label: label(r),
            points: r.series.iter().map(|s| (s[0], 100.0 * s[1])).collect(),
        })
        .collect()
}

const REINFORCED: [Pattern; 4] = [
    Pattern::Net,
    Pattern::Shallow25,
    Pattern::Deep25,
    Pattern::Shallow50,
];

fn add(sec: &mut Section, name: &str, caption: &str, svg: String) {
    sec.figure(&format!("figures/slopes_{name}.svg"), caption, svg);
}

/// Figures of one set at one drag: time average (with the thesis's fit, where it gives one)
/// and percent change, with error bars from the realisations in `every`.
fn set_figures(
    sec: &mut Section,
    (all, every): (&[RunResult], &[RunResult]),
    (set, h): (&str, f64),
    figs: (&str, &str),
    fit: Option<(f64, f64)>,
) {
    let runs = select(all, set, h);
    if runs.is_empty() {
        return;
    }
    let mut avg = per_pattern(&runs, &Pattern::ALL, all, &time_average, Some(every));
    if let Some(fit) = fit {
        avg = avg.thesis_fit(fit);
    }
    let title = format!("Fig. {}: {set}, H = {h} N/m", figs.0);
    let note = avg.bars_note();
    add(
        sec,
        &format!("{}_{set}_h{:.0}", figs.0.replace('-', "_"), 10.0 * h),
        &format!(
            "Fig. {} redrawn: time-averaged Delta-S, {set}, H = {h} N/m{}{note}",
            figs.0,
            if fit.is_some() {
                " (dashed: the thesis's fit)"
            } else {
                ""
            }
        ),
        avg.svg(&title, "slope (degrees)", "<Delta-S> (cm)"),
    );
    let chg = per_pattern(
        &runs,
        &REINFORCED,
        all,
        &change_vs_unreinforced,
        Some(every),
    );
    let title = format!("Fig. {}: {set}, H = {h} N/m", figs.1);
    let note = chg.bars_note();
    add(
        sec,
        &format!("{}_{set}_h{:.0}", figs.1.replace('-', "_"), 10.0 * h),
        &format!(
            "Fig. {} redrawn: percent change of <Delta-S> against unreinforced, {set}, H = {h} \
             N/m{note}",
            figs.1
        ),
        chg.svg(&title, "slope (degrees)", "change (%)"),
    );
}

/// The time-averaged Delta-S of `r`, cm.
fn time_average(_: &[RunResult], r: &RunResult) -> Option<f64> {
    Some(100.0 * r.ds_time_avg)
}

/// The percent change of `<Delta-S>` of `r` for a drag raised from `from`.
fn drag_effect(from: f64) -> impl Fn(&[RunResult], &RunResult) -> Option<f64> {
    move |all, r| at_drag(all, r, from).map(|b| percent(r.ds_time_avg, b.ds_time_avg))
}

/// Panels of each packing in `names` with each of `patterns`, two to a row.
fn pictures(
    packings: &BTreeMap<String, PackingState>,
    names: &[&str],
    patterns: &[Pattern],
) -> Option<String> {
    let specs = super::study::runs(false);
    let mut panels = Vec::new();
    let mut height: f64 = 0.0;
    for name in names {
        let state = packings.get(*name)?;
        let p = &state.particles;
        height = height.max(
            (0..p.len())
                .map(|i| p.pos[i].y + p.radius[i])
                .fold(0.0, f64::max),
        );
        for &pat in patterns {
            let spec = specs
                .iter()
                .find(|s| s.packing == *name && s.pattern == pat)?;
            let (surface, springs) = reinforcement(spec, state);
            let mut panel = Panel {
                title: format!("{name} {} ({})", pat.label(), spec.rule.name()),
                ..Panel::default()
            };
            for i in 0..p.len() {
                let fill = if surface.binary_search(&i).is_ok() {
                    colour::SURFACE
                } else {
                    colour::PARTICLE
                };
                panel.disks.push((p.pos[i], p.radius[i], fill));
            }
            for s in &springs.list {
                panel.lines.push((p.pos[s.i], p.pos[s.j], "black"));
            }
            panels.push(panel);
        }
    }
    let width = packings.values().next().and_then(|s| box_width(&s.walls))?;
    Some(
        PanelGrid {
            width,
            height: height + 0.01,
            cols: 2,
            scale: 1200.0,
            panels,
        }
        .to_svg(),
    )
}

fn surface_rules(packings: &BTreeMap<String, PackingState>, name: &str) -> Option<String> {
    let state = packings.get(name)?;
    let p = &state.particles;
    let width = box_width(&state.walls)?;
    let height = (0..p.len())
        .map(|i| p.pos[i].y + p.radius[i])
        .fold(0.0, f64::max);
    let panels = [SurfaceRule::LinearFixed, SurfaceRule::Envelope]
        .iter()
        .map(|rule| {
            let set = rule.select(&p.pos, &p.radius, width);
            let mut panel = Panel {
                title: format!(
                    "{name}: {} rule, {} surface particles",
                    rule.name(),
                    set.len()
                ),
                ..Panel::default()
            };
            for i in 0..p.len() {
                let fill = if set.binary_search(&i).is_ok() {
                    colour::SURFACE
                } else {
                    colour::PARTICLE
                };
                panel.disks.push((p.pos[i], p.radius[i], fill));
            }
            if *rule == SurfaceRule::LinearFixed && set.len() >= 2 {
                // The line through the two side-strip particles: the highest of each strip.
                let strip = |keep: &dyn Fn(f64) -> bool| {
                    set.iter()
                        .copied()
                        .filter(|&i| keep(p.pos[i].x))
                        .max_by(|&a, &b| p.pos[a].y.total_cmp(&p.pos[b].y))
                };
                if let (Some(a), Some(b)) = (strip(&|x| x < 0.04), strip(&|x| x > width - 0.04)) {
                    let (pa, pb) = (p.pos[a], p.pos[b]);
                    let y = |x: f64| pa.y + (pb.y - pa.y) * (x - pa.x) / (pb.x - pa.x);
                    panel
                        .lines
                        .push((Vec2::new(0.0, y(0.0)), Vec2::new(width, y(width)), "blue"));
                }
            }
            panel
        })
        .collect();
    Some(
        PanelGrid {
            width,
            height: height + 0.01,
            cols: 1,
            scale: 1500.0,
            panels,
        }
        .to_svg(),
    )
}

/// The figure sections of the page: `all` the study's own runs, `every` them with their
/// copies and their runs on other specimen sets (the error bars).
pub fn sections(
    all: &[RunResult],
    every: &[RunResult],
    packings: &BTreeMap<String, PackingState>,
    quick: bool,
) -> Vec<Section> {
    let mut out = Vec::new();
    let mut s = Section::new("Surface rules and reinforcing patterns");
    if let Some(svg) = surface_rules(packings, "packing_j") {
        add(&mut s, "surface_rules", "Both surface rules on packing (j) at t = 0 (surface particles red; the linear rule's line blue)", svg);
    }
    let names: Vec<&str> = if quick {
        vec!["packing_a", "packing_j"]
    } else {
        vec![
            "packing_a",
            "packing_j_bf057",
            "packing_j_bf025",
            "packing_j",
        ]
    };
    if let Some(svg) = pictures(packings, &names, &REINFORCED) {
        add(&mut s, "patterns", "Figs. 5-16 to 5-19 and 5-22 redrawn: the four patterns (springs as black lines) on packings of both sets: the random set's lowest and steepest, (a) and (j), and the two body-force packings", svg);
    }
    if !quick {
        if let Some(svg) = pictures(packings, &RANDOM, &[Pattern::Deep25]) {
            add(&mut s, "patterns_random", "Every random packing, (a) to (j), with the 25 % deep pattern (surface particles red, springs black): which particles the linear rule fixed at t = 0 finds and reinforces on each", svg);
        }
    }
    out.push(s);
    let mut s = Section::new("Random packings (5.2.1)");
    let random = select(all, "random", 4.0);
    let none: Vec<&RunResult> = random
        .iter()
        .copied()
        .filter(|r| r.spec.pattern == Pattern::None)
        .collect();
    add(
        &mut s,
        "5_13",
        "Fig. 5-13 redrawn: Delta-S(t) of the unreinforced random packings, H = 4.0",
        plot(
            "Fig. 5-13: unreinforced, H = 4.0 N/m",
            "t (s)",
            "Delta-S (cm)",
            time_series(&none, &|r| {
                format!("{} ({:.1} deg)", r.spec.packing, r.slope_deg)
            }),
        )
        .to_svg(),
    );
    let end = per_pattern(
        &random,
        &[Pattern::None],
        all,
        &|_, r| Some(100.0 * r.ds_end),
        Some(every),
    );
    add(
        &mut s,
        "5_14",
        &format!(
            "Fig. 5-14 redrawn: Delta-S at the end of the run against the slope{}",
            end.bars_note()
        ),
        end.svg(
            "Fig. 5-14: unreinforced, end of run",
            "slope (degrees)",
            "Delta-S(T) (cm)",
        ),
    );
    set_figures(
        &mut s,
        (all, every),
        ("random", 4.0),
        ("5-20", "5-21"),
        None,
    );
    out.push(s);
    let mut s = Section::new("Identical-particle packings, linear rule every step (5.2.2)");
    let lin = select(all, "identical-linear", 4.0);
    let lin_none: Vec<&RunResult> = lin
        .iter()
        .copied()
        .filter(|r| r.spec.pattern == Pattern::None)
        .collect();
    if !lin_none.is_empty() {
        add(
            &mut s,
            "5_15",
            "Fig. 5-15 redrawn: Delta-S(t), unreinforced identical-particle packings, H = 4.0",
            plot(
                "Fig. 5-15: linear rule every step, H = 4.0 N/m",
                "t (s)",
                "Delta-S (cm)",
                time_series(&lin_none, &|r| format!("{:.1} deg", r.slope_deg)),
            )
            .to_svg(),
        );
    }
    set_figures(
        &mut s,
        (all, every),
        ("identical-linear", 4.0),
        ("5-23", "5-24"),
        None,
    );
    let inc = per_pattern(
        &select(all, "identical-linear", 4.4),
        &Pattern::ALL,
        all,
        &drag_effect(4.0),
        Some(every),
    );
    if inc.has_points() {
        add(
            &mut s,
            "5_25",
            &format!(
                "Fig. 5-25 redrawn: percent change of <Delta-S> for +10 % drag (H = 4.4 vs \
                 4.0){}",
                inc.bars_note()
            ),
            inc.svg(
                "Fig. 5-25: linear rule, 4.4 vs 4.0",
                "slope (degrees)",
                "change (%)",
            ),
        );
    }
    let mid: Vec<&RunResult> = all
        .iter()
        .filter(|r| {
            r.spec.set == "identical-linear"
                && r.spec.packing == "packing_j_bf025"
                && r.spec.pattern == Pattern::None
        })
        .collect();
    if !mid.is_empty() {
        add(
            &mut s,
            "5_26",
            "Fig. 5-26 redrawn: Delta-S(t) of the unreinforced 12.9 degree packing, H = 4.0 and 4.4",
            plot(
                "Fig. 5-26: packing_j_bf025, unreinforced",
                "t (s)",
                "Delta-S (cm)",
                time_series(&mid, &|r| format!("H = {}", r.spec.h)),
            )
            .to_svg(),
        );
    }
    out.push(s);
    let mut s = Section::new("Identical-particle packings, envelope rule, K_r = 100 K_n (5.2.2)");
    let envelope = "identical-envelope";
    let fit_32 = (q::FIT_H32_SLOPE, 0.0);
    set_figures(
        &mut s,
        (all, every),
        (envelope, 3.2),
        ("5-27", "5-28"),
        Some(fit_32),
    );
    set_figures(
        &mut s,
        (all, every),
        (envelope, 4.0),
        ("5-30", "5-31"),
        Some(q::FIT_H40),
    );
    for h in [3.2, 4.0] {
        let runs = select(all, "identical-envelope", h);
        if runs.is_empty() {
            continue;
        }
        let tension = per_pattern(
            &runs,
            &REINFORCED,
            all,
            &|_, r| Some(r.max_tension),
            Some(every),
        )
        .thesis_level(
            format!("thesis: least, {} N", q::MAX_SPRING_FORCE.0),
            q::MAX_SPRING_FORCE.0,
        )
        .thesis_level(
            format!("thesis: most, {} N", q::MAX_SPRING_FORCE.1),
            q::MAX_SPRING_FORCE.1,
        );
        add(
            &mut s,
            &format!("5_29_h{:.0}", 10.0 * h),
            &format!(
                "Fig. 5-29 redrawn: maximum spring tension, H = {h} (dashed: the thesis's range \
                 of maximum spring forces, {} to {} N){}",
                q::MAX_SPRING_FORCE.0,
                q::MAX_SPRING_FORCE.1,
                tension.bars_note()
            ),
            tension.svg(
                &format!("Fig. 5-29: envelope rule, H = {h} N/m"),
                "slope (degrees)",
                "max tension (N)",
            ),
        );
    }
    let inc = per_pattern(
        &select(all, "identical-envelope", 4.0),
        &Pattern::ALL,
        all,
        &drag_effect(3.2),
        Some(every),
    );
    if inc.has_points() {
        add(
            &mut s,
            "5_32",
            &format!(
                "Fig. 5-32 redrawn: percent change of <Delta-S> for +25 % drag (H = 4.0 vs \
                 3.2){}",
                inc.bars_note()
            ),
            inc.svg(
                "Fig. 5-32: envelope rule, 4.0 vs 3.2",
                "slope (degrees)",
                "change (%)",
            ),
        );
    }
    out.push(s);
    out
}
