//! `dem`: the command line of the verification-first 2D DEM kernel (docs/command-line.md). Each subcommand is one file under `src/cli/`; adding one is a variant of
//! [`Command`] and an arm in `main`.

mod cli;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The command line.
#[derive(Parser)]
#[command(name = "dem", version, about = "A verification-first 2D DEM kernel")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The subcommands.
#[derive(Subcommand)]
enum Command {
    /// Runs one scene and writes DIR/trajectory.csv and DIR/summary.json (--vtk: a ParaView
    /// series; --plot: pictures of the last frame and of the kinetic energy).
    Run(cli::run::Args),
    /// Prints the predicted stable dt of a scene and warns when its dt exceeds it.
    Check(cli::check::Args),
    /// Regenerates the validation pages of reports/ (the main job).
    Report(cli::report::Args),
    /// Times one step on dense packings (and LAMMPS where installed); --write-report for reports/scaling.md.
    Bench(cli::bench::Args),
    /// The slope study of thesis 4.1 and 5.2: the twelve packings (--packings-only: only them,
    /// reports/packings.md), then the 122 runs of the parametric study of flow-generated
    /// displacement on reinforced slopes (reports/slopes.md, reports/slopes.csv; resumable,
    /// shardable with --shard/--merge), or the ensemble check (--ensemble-check).
    Slopes(cli::slopes::Args),
}

fn main() -> ExitCode {
    // Rust starts programs with SIGPIPE ignored, so printing to a closed pipe (`dem check
    // SCENE | head -1`) made println! panic (exit 101, a backtrace); the default action ends
    // the process quietly, as for any Unix tool. A staging directory it leaves is removed by
    // the next run on the same DIR, as after a kill.
    // SAFETY: called first, before any other thread exists; SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    if let Err(e) = cli::staged_dir::clean_up_on_signals() {
        eprintln!("dem: warning: no SIGINT/SIGTERM clean-up of output directories: {e}");
    }
    let result = match cli.command {
        Command::Run(args) => cli::run::main(args),
        Command::Check(args) => cli::check::main(args),
        Command::Report(args) => cli::report::main(args),
        Command::Bench(args) => cli::bench::main(args),
        Command::Slopes(args) => cli::slopes::main(args),
    };
    cli::error::exit(result)
}
