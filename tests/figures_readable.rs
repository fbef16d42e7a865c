//! The figures of the report pages are readable: no text off its canvas, no tick label printed
//! twice along an axis (`dem_pages::plot::svg_text_defects`). Checked on the committed
//! figures that `validation.md`, `stability.md`, `errata.md` (written by `dem report`),
//! `slopes.md`, `packings.md` and `packings_disk.md` (written by `dem slopes`) link to; a failing figure is fixed
//! in its plot code and regenerated. The ensemble pages' figures are not in the list: they are
//! rewritten only by their checks (`dem slopes --ensemble-check`, an hour or more each).

use std::fs;
use std::path::Path;

/// The pages whose figures are checked.
const PAGES: [&str; 6] = [
    "validation.md",
    "stability.md",
    "errata.md",
    "slopes.md",
    "packings.md",
    "packings_disk.md",
];

#[test]
fn report_figures_have_no_text_off_the_canvas_and_no_repeated_tick_labels() {
    let reports = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports");
    let mut figures: Vec<String> = Vec::new();
    for page in PAGES {
        let text = fs::read_to_string(reports.join(page)).expect("a committed report page");
        for link in text.split("](figures/").skip(1) {
            let name = link.split(')').next().unwrap();
            if name.ends_with(".svg") && !figures.iter().any(|f| f == name) {
                figures.push(name.to_string());
            }
        }
    }
    assert!(
        figures.len() > 20,
        "the pages link their figures: {figures:?}"
    );
    let failures: Vec<String> = figures
        .iter()
        .filter_map(|name| {
            let svg = fs::read_to_string(reports.join("figures").join(name)).unwrap();
            let defects = dem_pages::plot::svg_text_defects(&svg);
            (!defects.is_empty())
                .then(|| format!("{name}: {} defects, e.g. {}", defects.len(), defects[0]))
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
