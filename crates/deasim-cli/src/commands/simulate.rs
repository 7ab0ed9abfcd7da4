//! `deasim simulate`: simulates one actuator and writes its trajectory, indicators and
//! spectrum (and figures), with a summary on the terminal.

use crate::args::{FigureArgs, SimulateArgs};
use crate::terminal;
use anyhow::Result;
use clap::Args;
use deasim::simulate::simulate;

/// `deasim simulate`.
#[derive(Debug, Args)]
pub struct SimulateCommand {
    /// The case.
    #[command(flatten)]
    pub case: SimulateArgs,
    /// Also draw time, transient, steady-state, phase and spectrum figures into --out.
    #[arg(long)]
    pub plot: bool,
    /// Replace the results in a non-empty --out (only files deasim wrote).
    #[arg(long)]
    pub force: bool,
    /// Figure options.
    #[command(flatten)]
    pub figures: FigureArgs,
}

/// Builds the case, runs it, writes the files, prints a summary.
pub fn run(cmd: &SimulateCommand) -> Result<()> {
    let args = &cmd.case;
    // One builder for the case and its warnings: the `--config` file is read once.
    // Everything is validated here, before any file is touched.
    let builder = args.case_builder()?;
    let case = builder.build()?;
    terminal::print_warnings(&builder.plausibility(&case));
    let plot = cmd.figures.options()?;
    let out = args.out_dir("out/simulate");
    let rd = deasim_study::folder::ResultDir::open(
        &out,
        deasim_study::folder::IfExists::from_force(cmd.force),
        false,
    )?;
    let sim = simulate(&case)?;
    let mut written = deasim_study::records::write_simulation(&out, &case, &sim)?;
    if cmd.plot {
        written.extend(deasim_plot::figures::simulation_figures(&out, &plot)?);
    }
    rd.finish()?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&deasim_study::records::indicators_json(&case, &sim))?
        );
    } else {
        print!("{}", terminal::summary(&case, &sim, &written));
    }
    Ok(())
}
