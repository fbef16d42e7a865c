//! Exit statuses of docs/command-line.md: 0 success, 1 I/O or internal error, 2 bad input (nothing
//! written), 3 the run went unstable.

use std::fmt;
use std::path::Path;
use std::process::ExitCode;

/// Why a subcommand did not succeed, as an exit status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// 1: an I/O or internal error.
    Io = 1,
    /// 2: bad input; nothing was written.
    BadInput = 2,
    /// 3: the run went unstable; its summary was written.
    Unstable = 3,
}

/// A failed subcommand: its exit status and the message for stderr.
#[derive(Debug)]
pub struct CliError {
    /// The exit status.
    pub status: Status,
    /// What went wrong, naming the file, key or particle concerned.
    pub message: String,
}

impl CliError {
    /// Bad input (exit status 2).
    pub fn bad_input(message: impl fmt::Display) -> Self {
        CliError {
            status: Status::BadInput,
            message: message.to_string(),
        }
    }

    /// An I/O error while `action` (e.g. "writing") on `path` (exit status 1).
    pub fn io(action: &str, path: &Path, err: std::io::Error) -> Self {
        CliError {
            status: Status::Io,
            message: format!("{action} {}: {err}", path.display()),
        }
    }

    /// A run that went unstable (exit status 3).
    pub fn unstable(message: impl fmt::Display) -> Self {
        CliError {
            status: Status::Unstable,
            message: message.to_string(),
        }
    }
}

/// Prints the error, if any, on stderr and turns the result into the process exit status.
pub fn exit(result: Result<(), CliError>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("dem: {}", e.message);
            ExitCode::from(e.status as u8)
        }
    }
}
