//! `deasim`: the command-line interface of the deasim library.
//!
//! Thin by design: argument parsing, files and terminal output. All physics and
//! numerics live in the `deasim` library crate.

mod cli;
mod figures;
mod output;
mod plot;
mod report;
mod reproduce_cmd;
mod response_cmd;
mod simulate_cmd;
mod statics_cmd;
mod study_cmd;
mod tables;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            if let Some(i) = err.downcast_ref::<output::Interrupted>() {
                // SIGINT / SIGTERM: what was saved and how to go on, like a shell's 128 + 2.
                eprintln!("{i}");
                return ExitCode::from(130);
            }
            eprintln!("error: {err:#}");
            // Bad input (the library's typed errors) → 2, like clap's usage errors;
            // anything else (I/O) → 1.
            if err
                .chain()
                .any(|e| e.downcast_ref::<deasim::Error>().is_some())
            {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
