//! `deasim`: the command-line interface of the deasim library, as a library: the
//! cargo-built binary (`src/main.rs`) and the Python wheel's `deasim` command (a
//! console entry point into the extension module) both run [`run`], so the two are
//! one program.
//!
//! Thin by design: argument parsing, files and terminal output. All physics and
//! numerics live in the `deasim` library crate.

mod args;
mod cli;
mod commands;
mod terminal;

use clap::Parser;
use std::ffi::OsString;

/// A line on standard error; nothing when it is closed too (so that a closed pipe on
/// both streams ends the run with exit 1, not an abort from a panic in the panic hook).
fn say(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// A failed write to standard output (a closed pipe, a full disk) ends the run with
/// one `error:` line and exit 1, like any other I/O error, instead of the standard
/// library's panic; so does a failed write to standard error (silently: there is no
/// one to tell). Every other panic keeps the default report.
fn report_stdout_failures() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let msg = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if let Some(why) = msg.strip_prefix("failed printing to stdout: ") {
            say(&format!("error: cannot write to standard output: {why}"));
            std::process::exit(1);
        }
        if msg.starts_with("failed printing to stderr: ") {
            std::process::exit(1);
        }
        default(info);
    }));
}

/// Runs the `deasim` command with `args` (the program name first, as
/// `std::env::args_os` gives them) and returns its exit code: 0 done, 1 an I/O
/// failure, 2 bad input (also clap's usage errors), 130 interrupted by SIGINT or
/// SIGTERM. `--help`, `--version` and usage errors print and exit the process
/// (clap's behaviour), as does a failed write to standard output or error; the
/// signal handlers and the panic hook it installs are the process's from then on.
/// Standard output is flushed before it returns.
pub fn run(args: impl IntoIterator<Item = OsString>) -> u8 {
    report_stdout_failures();
    let args = cli::Cli::parse_from(args);
    // SIGINT and SIGTERM stop every command within a step of its integrations (also
    // where the shell started it with SIGINT ignored, as for a background job).
    let stop = terminal::stop_flag();
    let code = match cli::run(args) {
        Ok(()) => 0,
        Err(err) => {
            if let Some(i) = err
                .downcast_ref::<deasim_study::Error>()
                .filter(|e| e.is_interrupted())
            {
                // SIGINT / SIGTERM: what was saved and how to go on, like a shell's 128 + 2.
                say(&i.to_string());
                130
            } else if stop.load(std::sync::atomic::Ordering::SeqCst) {
                // Cut short by the signal (whatever the computation made of that):
                // a command that saves nothing until it completes saved nothing.
                say("interrupted before anything was saved: run it again");
                130
            } else {
                say(&format!("error: {err:#}"));
                // Bad input (the library's typed errors) → 2, like clap's usage
                // errors; anything else (I/O) → 1.
                if err.chain().any(|e| {
                    e.downcast_ref::<deasim::Error>().is_some()
                        || e.downcast_ref::<deasim_study::Error>()
                            .is_some_and(deasim_study::Error::is_bad_input)
                        || e.downcast_ref::<deasim_plot::Error>()
                            .is_some_and(deasim_plot::Error::is_bad_input)
                }) {
                    2
                } else {
                    1
                }
            }
        }
    };
    use std::io::Write;
    let _ = std::io::stdout().flush();
    code
}
