//! The `motorsizer` command line. The library computes; this binary parses arguments, prints,
//! shows progress and turns library errors into readable messages and exit codes:
//! 0 success, 2 bad input (catalog, study, arguments), 1 anything else.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::dispatch(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("error: {}", failure.message);
            ExitCode::from(failure.code)
        }
    }
}
