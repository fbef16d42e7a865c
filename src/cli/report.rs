//! `dem report [--out DIR] [--threads N]`: regenerates the validation, errata and stability pages
//! of `reports/` from nothing (DESIGN.md, "Command line contract"). Sections are computed in
//! parallel; the output does not depend on the thread count. Each file is written to a temporary
//! name and renamed into place, so a page is never left half-written.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use dem_validation::report::{errata_page, validation_page, validation_sections, Page, Provenance};
use indicatif::{ProgressBar, ProgressStyle};

use super::error::CliError;

/// Arguments of `dem report`.
#[derive(clap::Args)]
pub struct Args {
    /// Where the pages go.
    #[arg(long, value_name = "DIR", default_value = "reports")]
    out: PathBuf,
    /// Worker threads for the sweeps (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    threads: Option<u32>,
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

/// Writes `contents` to `path` through a temporary file in the same directory.
pub fn write_atomically(path: &Path, contents: &str) -> Result<(), CliError> {
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir).map_err(|e| CliError::io("creating", dir, e))?;
    }
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    fs::write(&tmp, contents).map_err(|e| CliError::io("writing", &tmp, e))?;
    fs::rename(&tmp, path).map_err(|e| CliError::io("moving into place", path, e))
}

/// Writes a page and its figures under `dir`.
pub fn write_page(dir: &Path, page: &Page) -> Result<(), CliError> {
    for f in &page.figures {
        write_atomically(&dir.join(&f.file), &f.svg)?;
    }
    write_atomically(&dir.join(&page.file), &page.markdown)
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
    let stability = dem_validation::stability::page::stability_page(&prov, &|| {});
    write_page(&args.out, &stability)?;
    println!("wrote {}", args.out.join(&stability.file).display());
    Ok(())
}
