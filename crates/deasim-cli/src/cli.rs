//! The command line: [`Cli`], its commands, and the dispatch of each to its
//! module under [`crate::commands`].

use crate::commands::{
    bifurcation, envelope, fit, frequency_response, materials, merge, optimize, plot, prestress,
    rank, regime_map, reproduce, simulate, statics, study,
};
use anyhow::Result;
use clap::{Parser, Subcommand};

/// deasim simulates pre-stretched dielectric elastomer actuators (DEAs): the dynamic
/// model of Wu, Cole & Wongratanaphisan (Actuators 2026, 15, 252), its performance
/// indicators, spectra, statics, frequency response and the paper's design study.
///
/// Defaults are the paper's baseline: VHB4910, pre-stretch 1.6, L0 = 40 mm, H0 = 1 mm,
/// V0 = 10 kV, 10 Hz sine, pre-stretch held by dead loads. Values take unit suffixes
/// (40mm, 10kV, 10Hz, 5s, 558kPa); plain numbers are SI (--length 40 is 40 m).
#[derive(Debug, Parser)]
#[command(
    name = "deasim",
    version,
    about = "A simulator for pre-stretched dielectric elastomer actuators (DEAs), after Wu, Cole & Wongratanaphisan (Actuators 2026): dynamics, indicators, statics, frequency response and the design study. Defaults: the paper's baseline case (VHB4910, λp = 1.6, L0 = 40 mm, H0 = 1 mm, 10 kV, 10 Hz sine).",
    long_about = None
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Simulate one actuator: trajectory, indicators and spectrum.
    Simulate(Box<simulate::SimulateCommand>),
    /// List the built-in materials.
    Materials(materials::MaterialsArgs),
    /// Pre-stress for a pre-stretch, or the pre-stretch a stress holds.
    Prestress(prestress::PrestressArgs),
    /// Static voltage-stretch curve, pull-in (electromechanical instability) and natural frequency.
    Statics(statics::StaticsArgs),
    /// Failure envelope: the voltage at which each limit (pull-in, breakdown,
    /// rupture, loss of tension) is reached against the pre-stretch, for a slow ramp
    /// and for a step.
    Envelope(Box<envelope::EnvelopeArgs>),
    /// Fit a hyperelastic law to measured stress-stretch curves and write its material file.
    Fit(Box<fit::FitArgs>),
    /// Steady-state amplitude against drive frequency, swept up and down.
    FrequencyResponse(Box<frequency_response::FrequencyResponseArgs>),
    /// Bifurcation diagram: the regime (periodic, quasi-periodic, chaotic, …), the
    /// largest Lyapunov exponent and the stroboscopic samples against one varied key.
    Bifurcation(Box<bifurcation::BifurcationArgs>),
    /// Regime map: the regime over a grid of two varied keys.
    RegimeMap(Box<regime_map::RegimeMapArgs>),
    /// Run a parameter study (a study TOML file, or `paper` for Table A1).
    #[command(
        mut_arg("rtol", |a| a.help(crate::args::study_help("rtol", deasim::design::study::STUDY_RTOL))),
        mut_arg("atol", |a| a.help(crate::args::study_help("atol", deasim::design::study::STUDY_ATOL)))
    )]
    Study(Box<study::StudyArgs>),
    /// Multi-objective design: the Pareto front of indicators over ranges of keys
    /// (NSGA-II, journaled and resumable), under constraints.
    Optimize(Box<optimize::OptimizeArgs>),
    /// Rank the cases of a study with the radar-chart design method.
    Rank(rank::RankArgs),
    /// Run the paper's whole study in both preload modes, rank it, and write the data
    /// of Figs. 2-11 with a comparison to the paper's findings.
    Reproduce(reproduce::ReproduceArgs),
    /// Merge the shard folders of one study (`study --shard K/N`) into the folder the
    /// whole study writes, byte for byte.
    Merge(Box<merge::MergeArgs>),
    /// Redraw the figures of a result folder (simulate, study --plot, rank --plot,
    /// frequency-response or reproduce) from its saved files, without simulating again.
    Plot(plot::PlotArgs),
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Simulate(args) => simulate::run(&args),
        Command::FrequencyResponse(args) => frequency_response::run(&args),
        Command::Statics(args) => statics::run(&args),
        Command::Envelope(args) => envelope::run(&args),
        Command::Bifurcation(args) => bifurcation::run(&args),
        Command::RegimeMap(args) => regime_map::run(&args),
        Command::Study(args) => study::run(&args),
        Command::Optimize(args) => optimize::run(&args),
        Command::Rank(args) => rank::run(&args),
        Command::Reproduce(args) => reproduce::run(&args),
        Command::Merge(args) => merge::run(&args),
        Command::Plot(args) => plot::run(&args),
        Command::Materials(args) => materials::run(&args),
        Command::Prestress(args) => prestress::run(&args),
        Command::Fit(args) => fit::run(&args),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// `simulate`, `frequency-response` and `study` have one flag per key of the
    /// table, with its help (the tolerances' defaults of a study are its own), and
    /// hand back exactly the pairs given.
    #[test]
    fn case_flags_are_the_key_table() {
        let cli = Cli::command();
        for sub in ["simulate", "frequency-response", "study"] {
            let cmd = cli.find_subcommand(sub).unwrap();
            for key in deasim::run::case::KEYS {
                let arg = cmd
                    .get_arguments()
                    .find(|a| a.get_long() == Some(key.flag))
                    .unwrap_or_else(|| panic!("{sub}: no --{}", key.flag));
                assert_eq!(arg.get_id().as_str(), key.name);
                let help = match (sub, key.name) {
                    ("study", "rtol") => {
                        crate::args::study_help("rtol", deasim::design::study::STUDY_RTOL)
                    }
                    ("study", "atol") => {
                        crate::args::study_help("atol", deasim::design::study::STUDY_ATOL)
                    }
                    _ => key.help(),
                };
                assert_eq!(arg.get_help().unwrap().to_string(), help);
            }
        }
        let cli = Cli::try_parse_from([
            "deasim",
            "simulate",
            "--voltage",
            "-3kV",
            "--output-step",
            "1e-4",
            "--material",
            "PDMS-SC1",
        ])
        .unwrap();
        let Command::Simulate(args) = cli.command else {
            panic!("not simulate")
        };
        assert_eq!(
            args.case.pairs(),
            [
                ("material", "PDMS-SC1"),
                ("voltage", "-3kV"),
                ("output_step", "1e-4")
            ]
        );
    }

    /// The key table's JSON and CSV names are those the binary writes (the golden
    /// files of tests/golden.rs): every key is in `indicators.json`'s `case` object
    /// and in `cases.csv`'s header.
    #[test]
    fn key_table_names_are_the_written_names() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("released_indicators.json")).unwrap(),
        )
        .unwrap();
        let case = json["case"].as_object().unwrap();
        let csv = std::fs::read_to_string(dir.join("small_cases.csv")).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        for key in deasim::run::case::KEYS {
            assert!(case.contains_key(key.json_name), "{}", key.json_name);
            assert!(header.contains(&key.csv_column), "{}", key.csv_column);
        }
    }
}
