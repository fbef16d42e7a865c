//! `dem bench [--threads N] [--sizes N,..] [--write-report]`: the cost of one time step on dense
//! settled packings (issue 6): ns per particle-step split into contact detection, contact
//! forces and integration, peak memory per particle, the speed-up on N threads, and the same
//! packing run by LAMMPS (one rank) where `lmp` is installed, measured in the same run. With
//! `--write-report` it also writes `reports/scaling.md` and its figures.

use std::path::{Path, PathBuf};

use dem_bench::{lammps, page, user_path, Base, SizeResult};
use dem_pages::page::Provenance;

use super::error::CliError;
use super::report::{revision, write_page};

/// Arguments of `dem bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Threads of the multi-thread column (1 skips it).
    #[arg(long, value_name = "N", default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=super::MAX_THREADS))]
    threads: u32,
    /// Packing sizes (disks).
    #[arg(long, value_name = "N,..", value_delimiter = ',',
          default_values_t = [350usize, 1_000, 10_000, 100_000, 1_000_000])]
    sizes: Vec<usize>,
    /// Timing samples per size (the median is reported).
    #[arg(long, value_name = "K", default_value_t = 7)]
    samples: usize,
    /// Directory with settled_10000.data, W_10000.txt and in.dem2d.
    #[arg(long, value_name = "DIR", default_value = "bench-data")]
    data: PathBuf,
    /// Also time `dem run` of each packing up to this size written as a packing file (the
    /// user's path: 1000 steps, fewer above 2·10^5 disks; one thread and --threads; 0 skips it).
    #[arg(long, value_name = "N", default_value_t = 1_000_000)]
    run_max: usize,
    /// Skip LAMMPS even where `lmp` is installed.
    #[arg(long)]
    no_lammps: bool,
    /// Also write reports/scaling.md and reports/figures/scaling_*.svg.
    #[arg(long)]
    write_report: bool,
    /// Where the report goes.
    #[arg(long, value_name = "DIR", default_value = "reports")]
    out: PathBuf,
}

/// Runs the subcommand.
pub fn main(args: Args) -> Result<(), CliError> {
    // Read before the measurements: the page names the revision that was measured.
    let revision = revision();
    let base = Base::load(&args.data).map_err(CliError::bad_input)?;
    let threads = args.threads as usize;
    let load = page::load_average();
    eprintln!(
        "dem bench: {} cores, load average {}",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        load.as_deref().unwrap_or("unknown")
    );
    let lmp = if args.no_lammps {
        None
    } else {
        lammps::lmp_binary()
    };
    if lmp.is_none() {
        eprintln!(
            "LAMMPS: `lmp` not found{} — the LAMMPS column is skipped (Debian package `lammps`)",
            if args.no_lammps { " (--no-lammps)" } else { "" }
        );
    }
    let small = dem_bench::small_scenes(args.samples.max(3));
    for (name, ns) in &small {
        eprintln!("  {name:<42} {ns:>8.1} ns/step");
    }
    let mut rows: Vec<(SizeResult, Option<lammps::LammpsTiming>)> = Vec::new();
    let mut user = Vec::new();
    for &n in &args.sizes {
        let r = dem_bench::measure_size(&base, n, args.samples.max(1), threads);
        let l = match (&lmp, n >= 10_000) {
            (Some(lmp), true) => match run_lammps(lmp, &base, n, &args.data) {
                Ok(t) => Some(t),
                Err(e) => {
                    eprintln!("LAMMPS at n = {n}: {e}");
                    None
                }
            },
            _ => None,
        };
        eprintln!("{}", page::row_text(&r, l.as_ref()));
        rows.push((r, l));
        if n <= args.run_max {
            let counts: &[usize] = if threads > 1 { &[1, threads] } else { &[1] };
            let runs = user_path(&base, n, counts, args.samples.clamp(1, USER_PATH_ROUNDS));
            let one = runs.as_ref().map(|r| r[0]);
            let many = runs.as_ref().and_then(|r| r.get(1).copied());
            if let Some(o) = one {
                eprintln!(
                    "  dem run of the packing file: {:.1} ns/particle-step (process {:.1}){}",
                    o.run_ns,
                    o.process_ns,
                    many.map_or(String::new(), |m| format!(
                        "; {} threads {:.1}",
                        m.threads, m.run_ns
                    ))
                );
            }
            user.push((n, one, many));
        }
    }
    let command = format!(
        "cargo run --release -- bench --threads {threads}{}",
        if args.write_report {
            " --write-report"
        } else {
            ""
        }
    );
    let results = page::Results {
        small,
        sizes: rows,
        user,
        lammps: lmp.is_some(),
        load,
    };
    println!("{}", page::table(&results));
    if args.write_report {
        let prov = Provenance { command, revision };
        write_page(&args.out, &page::page(&results, &prov))?;
        eprintln!("wrote {}", args.out.join("scaling.md").display());
    }
    Ok(())
}

/// Steps of the timed `dem run` of `n` disks: the 1000 steps up to 2·10^5 disks, then
/// 2·10^8 particle-steps (200 steps at 10^6, where the memory target is judged; each run then
/// takes some 10-20 s, the file's reading included).
fn user_path_steps(n: usize) -> u64 {
    (200_000_000 / n.max(1)).clamp(100, 1000) as u64
}

/// At most this many timed `dem run`s per size and thread count (medians; each 10^5-disk run
/// takes about 4-8 s).
const USER_PATH_ROUNDS: usize = 3;

/// `dem run` (this executable) of the packing of `n` disks on each of `threads`, `rounds`
/// times alternated (medians); `None`, with the reason on stderr, when it could not be run.
fn user_path(
    base: &Base,
    n: usize,
    threads: &[usize],
    rounds: usize,
) -> Option<Vec<user_path::UserPath>> {
    let scratch = std::env::temp_dir().join(format!("dem-bench-run-{}", std::process::id()));
    let measured = std::env::current_exe()
        .map_err(|e| e.to_string())
        .and_then(|exe| {
            std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
            user_path::measure(&exe, base, n, user_path_steps(n), threads, rounds, &scratch)
        });
    let _ = std::fs::remove_dir_all(&scratch);
    measured
        .map_err(|e| eprintln!("dem run at n = {n}: {e}"))
        .ok()
}

/// Writes the packing of `n` disks for LAMMPS and times `in.dem2d` on it (one rank, same dt,
/// masses and Table 4-1 springs; steps chosen for about 1-3 s).
fn run_lammps(
    lmp: &Path,
    base: &Base,
    n: usize,
    dir: &Path,
) -> Result<lammps::LammpsTiming, String> {
    let scratch = std::env::temp_dir().join(format!("dem-bench-lammps-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
    let data = scratch.join(format!("packing_{n}.data"));
    let (disks, width) = base.packing(n);
    lammps::write_data(
        &data,
        disks.iter().copied(),
        disks.len(),
        width,
        base.data.y_range,
    )
    .map_err(|e| format!("writing {}: {e}", data.display()))?;
    drop(disks);
    let input = std::fs::canonicalize(dir.join("in.dem2d")).map_err(|e| e.to_string())?;
    let run = lammps::LammpsRun {
        input,
        data: data.clone(),
        width,
        beta: dem_bench::material().beta,
        dt: dem_bench::DT,
        warm: 5,
        steps: (20_000_000 / n).clamp(10, 1000),
    };
    let t = lammps::run_lammps(lmp, &run, &scratch);
    std::fs::remove_dir_all(&scratch).ok();
    t
}
