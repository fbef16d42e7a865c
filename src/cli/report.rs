//! `dem report [--out DIR] [--threads N] [--retime]`: regenerates the validation, errata and
//! stability pages of `reports/` from nothing (docs/command-line.md). Sections
//! are computed in parallel; the output does not depend on the thread count. Each file is
//! written to a temporary name and renamed into place, so a page is never left half-written.
//! The run times the pages quote come from `DIR/timings.csv` ([`dem_pages::timing`]) and
//! are measured only where it lacks them or with `--retime`; a page whose new text differs
//! from the file only in its revision stamp is left as it is. So a report run at a revision
//! that changes no result leaves `git status` clean.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use dem_pages::page::{keeps, Page, Provenance};
use dem_pages::timing;
use dem_verify::report::{errata_page, validation_page, validation_sections};
use indicatif::{ProgressBar, ProgressStyle};

use super::error::CliError;

/// Arguments of `dem report`.
#[derive(clap::Args)]
pub struct Args {
    /// Where the pages go.
    #[arg(long, value_name = "DIR", default_value = "reports")]
    out: PathBuf,
    /// Worker threads for the sweeps (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=super::MAX_THREADS))]
    threads: Option<u32>,
    /// Measure every run time again instead of reusing `DIR/timings.csv`.
    #[arg(long)]
    retime: bool,
}

/// The git revision of the working tree, `-dirty` if sources outside `reports/` have
/// uncommitted changes; `unknown` without git.
pub fn revision() -> String {
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match git(&["rev-parse", "--short=12", "HEAD"]) {
        None => "unknown".into(),
        Some(rev) => match git(&["status", "--porcelain", "--", ".", ":!reports"]) {
            Some(s) if !s.is_empty() => format!("{rev}-dirty"),
            _ => rev,
        },
    }
}

/// Writes `contents` to `path` through a temporary file in the same directory, removed again
/// when the write or the rename fails.
pub fn write_atomically(path: &Path, contents: &str) -> Result<(), CliError> {
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir).map_err(|e| CliError::io("creating", dir, e))?;
    }
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    let written = fs::write(&tmp, contents)
        .map_err(|e| CliError::io("writing", &tmp, e))
        .and_then(|()| {
            fs::rename(&tmp, path).map_err(|e| CliError::io("moving into place", path, e))
        });
    if written.is_err() {
        // Nothing half-written stays behind.
        let _ = fs::remove_file(&tmp);
    }
    written
}

/// Writes a page and its figures under `dir`; a figure identical to its file is not
/// rewritten, and a page file that says the same but for its revision stamp is kept ([`keeps`]:
/// unless that stamp is `-dirty` and the new one is not) when none of its figures changed
/// either, so the stamp names a revision that generates the page and every figure.
pub fn write_page(dir: &Path, page: &Page) -> Result<(), CliError> {
    let unchanged = |path: &Path, new: &str, same: fn(&str, &str) -> bool| {
        fs::read_to_string(path).is_ok_and(|old| same(&old, new))
    };
    let mut figures_changed = false;
    for f in &page.figures {
        let path = dir.join(&f.file);
        if !unchanged(&path, &f.svg, |a, b| a == b) {
            write_atomically(&path, &f.svg)?;
            figures_changed = true;
        }
    }
    let path = dir.join(&page.file);
    if figures_changed || !unchanged(&path, &page.markdown, keeps) {
        write_atomically(&path, &page.markdown)?;
    }
    Ok(())
}

/// Runs the subcommand.
pub fn main(args: Args) -> Result<(), CliError> {
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build_global()
            .map_err(|e| CliError::bad_input(format!("--threads {n}: {e}")))?;
    }
    let prov = Provenance {
        command: "cargo run --release -- report".into(),
        revision: revision(),
    };
    let timings = args.out.join(timing::FILE);
    let stored = match fs::read_to_string(&timings) {
        Ok(text) => Some(text),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(CliError::io("reading", &timings, e)),
    };
    timing::load(stored.as_deref(), args.retime, &prov.revision)
        .map_err(|e| CliError::bad_input(format!("{}: {e}", timings.display())))?;
    let bar = ProgressBar::new(validation_sections().len() as u64);
    bar.set_style(
        ProgressStyle::with_template("report {bar:30} {pos}/{len} sections, {elapsed}")
            .expect("valid template"),
    );
    let page = validation_page(&prov, &|| bar.inc(1));
    bar.finish_and_clear();
    write_page(&args.out, &page)?;
    println!("wrote {}", args.out.join(&page.file).display());
    let errata = errata_page(&prov, &|| {});
    write_page(&args.out, &errata)?;
    println!("wrote {}", args.out.join(&errata.file).display());
    let stability = dem_verify::stability::page::stability_page(&prov, &|| {});
    write_page(&args.out, &stability)?;
    println!("wrote {}", args.out.join(&stability.file).display());
    if let Some(text) = timing::changed_file() {
        write_atomically(&timings, &text)?;
        println!("wrote {}", timings.display());
    }
    Ok(())
}
