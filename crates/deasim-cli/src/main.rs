//! `deasim`: the command-line interface of the deasim library ([`deasim_cli::run`]).

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(deasim_cli::run(std::env::args_os()))
}
