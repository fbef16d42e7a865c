//! `dem`: the command line of the verification-first 2D DEM kernel (DESIGN.md, "Command line
//! contract"). Each subcommand is one file under `src/cli/`; adding one is a variant of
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
    /// Runs one scene and writes DIR/trajectory.csv and DIR/summary.json.
    Run(cli::run::Args),
    /// Regenerates the validation pages of reports/ (the main job).
    Report(cli::report::Args),
}

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Run(args) => cli::run::main(args),
        Command::Report(args) => cli::report::main(args),
    };
    cli::error::exit(result)
}
