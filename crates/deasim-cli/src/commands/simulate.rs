//! `deasim simulate`: simulates one actuator and writes its trajectory, indicators and
//! spectrum (and figures), with a summary on the terminal.

use crate::args::{FigureArgs, SimulateArgs};
use crate::terminal;
use anyhow::Result;
use clap::Args;
use deasim::run::simulate::simulate;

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
    /// Instead of one run, find the critical amplitude of the drive: the smallest V0
    /// up to --voltage whose run pulls the film in (a scan of --scan-points
    /// amplitudes, then bisection); writes critical_amplitude.json.
    #[arg(long, conflicts_with = "plot")]
    pub critical_amplitude: bool,
    /// Amplitudes of the --critical-amplitude scan (1 to 1000).
    #[arg(long, default_value_t = 16, requires = "critical_amplitude")]
    pub scan_points: usize,
    /// Relative width at which the --critical-amplitude bisection stops.
    #[arg(long, default_value_t = 1e-4, requires = "critical_amplitude")]
    pub amplitude_tolerance: f64,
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
    terminal::announce_work(&case)?;
    let plot = cmd.figures.options()?;
    let out = args.out_dir("out/simulate");
    let rd = deasim_study::folder::ResultDir::open(
        &out,
        deasim_study::folder::IfExists::from_force(cmd.force),
        deasim_study::folder::Writer::Simulate,
    )?;
    if cmd.critical_amplitude {
        let found = deasim::analysis::critical::critical_amplitude(
            &case,
            case.drive.amplitude().abs(),
            cmd.scan_points,
            cmd.amplitude_tolerance,
        )?;
        let path = deasim_study::envelope_files::write_critical_amplitude(&out, &case, &found)?;
        rd.finish()?;
        if args.json {
            print!("{}", std::fs::read_to_string(&path)?);
        } else {
            print!("{}", terminal::critical_amplitude(&case, &found, &path));
        }
        return Ok(());
    }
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
