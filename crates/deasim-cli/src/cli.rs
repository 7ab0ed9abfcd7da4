//! Argument definitions and dispatch.

use crate::{reproduce_cmd, response_cmd, simulate_cmd, statics_cmd, study_cmd, tables};
use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use deasim::material::{Hyperelastic, Material};
use deasim::prestretch::{nominal_prestress, prestretch_for_stress};
use deasim::units::{parse_quantity, Dimension};
use std::path::PathBuf;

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
    Simulate(Box<SimulateCommand>),
    /// List the built-in materials.
    Materials {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Pre-stress for a pre-stretch, or the pre-stretch a stress holds.
    Prestress(PrestressArgs),
    /// Static voltage-stretch curve, pull-in (electromechanical instability) and natural frequency.
    Statics(StaticsArgs),
    /// Steady-state amplitude against drive frequency, swept up and down.
    FrequencyResponse(Box<FrequencyResponseArgs>),
    /// Run a parameter study (a study TOML file, or `paper` for Table A1).
    Study(Box<StudyArgs>),
    /// Rank the cases of a study with the radar-chart design method.
    Rank(RankArgs),
    /// Run the paper's whole study in both preload modes, rank it, and write the data
    /// of Figs. 2-11 with a comparison to the paper's findings.
    Reproduce(ReproduceArgs),
    /// Merge the shard folders of one study (`study --shard K/N`) into the folder the
    /// whole study writes, byte for byte.
    Merge(Box<MergeArgs>),
    /// Redraw the figures of a result folder (simulate, study --plot, rank --plot,
    /// frequency-response or reproduce) from its saved files, without simulating again.
    Plot(PlotCommand),
}

/// How figures are drawn.
#[derive(Debug, Args)]
pub struct FigureArgs {
    /// Image format of the figures: svg, png or both (SVG is always written; png and
    /// both add a PNG of each figure).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    pub format: deasim_plot::plot::Format,
    /// Leave the drive voltage off the time-response figure of `simulate --plot`.
    #[arg(long)]
    pub no_voltage_trace: bool,
    /// Length of the steady-state detail at the end of a run.
    #[arg(long, default_value = "20ms", allow_hyphen_values = true)]
    pub steady_window: String,
    /// Logarithmic amplitude axis for spectra.
    #[arg(long)]
    pub log_spectrum: bool,
}

impl FigureArgs {
    /// The plot options, validated.
    pub fn options(&self) -> Result<deasim_plot::figures::PlotOptions> {
        let steady_window = parse_quantity("steady_window", &self.steady_window, Dimension::Time)?;
        if steady_window <= 0.0 {
            anyhow::bail!(deasim::Error::out_of_range(
                "steady_window",
                steady_window,
                "must be > 0 s"
            ));
        }
        Ok(deasim_plot::figures::PlotOptions {
            format: self.format.with_svg(),
            voltage_trace: !self.no_voltage_trace,
            steady_window,
            log_spectrum: self.log_spectrum,
        })
    }
}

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

#[derive(Debug, Args)]
struct PlotCommand {
    /// A result folder: of `simulate`, of `study --plot` or of `reproduce`.
    dir: PathBuf,
    /// Also (re)write report/index.html (always done for a reproduce folder).
    #[arg(long)]
    report: bool,
    #[command(flatten)]
    figures: FigureArgs,
}

/// `deasim frequency-response`.
#[derive(Debug, Args)]
pub struct FrequencyResponseArgs {
    /// Lowest drive frequency.
    #[arg(long, default_value = "100Hz", allow_hyphen_values = true)]
    pub from: String,
    /// Highest drive frequency.
    #[arg(long, default_value = "200Hz", allow_hyphen_values = true)]
    pub to: String,
    /// Number of frequencies (2 to 100000).
    #[arg(long, default_value_t = 51)]
    pub points: usize,
    /// Drive periods simulated at each frequency, 2 to 10000 (the last one is measured).
    #[arg(long, default_value_t = 60.0, allow_hyphen_values = true)]
    pub periods: f64,
    /// Also draw frequency_response.svg (both sweeps against f, with fn/2 marked).
    #[arg(long)]
    pub plot: bool,
    /// Image format of the figure: svg, png or both (SVG is always written).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    pub format: deasim_plot::plot::Format,
    /// Replace the results in a non-empty --out.
    #[arg(long)]
    pub force: bool,
    /// The case: every `simulate` flag except --frequency (swept), --duration (set by
    /// --periods) and the spectrum flags, which are refused; --solver and --output-step
    /// are honoured (default step: period/200); --out is the folder for
    /// frequency_response.csv and .json.
    #[command(flatten)]
    pub case: SimulateArgs,
}

#[derive(Debug, Args)]
/// `deasim statics`.
pub struct StaticsArgs {
    /// Material: preset name or material TOML file. [default: VHB4910]
    #[arg(long)]
    pub material: Option<String>,
    /// Equi-biaxial pre-stretch ratio (>= 1). [default: 1.6]
    #[arg(long, allow_hyphen_values = true)]
    pub prestretch: Option<String>,
    /// Half-thickness H0. [default: 1mm]
    #[arg(long, allow_hyphen_values = true)]
    pub thickness: Option<String>,
    /// Half-length L0 (enters the natural frequency). [default: 40mm]
    #[arg(long, allow_hyphen_values = true)]
    pub length: Option<String>,
    /// dead-load or released. [default: dead-load]
    #[arg(long)]
    pub preload: Option<String>,
    /// Write the whole curve to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub curve: Option<PathBuf>,
    /// Also draw the curve (needs --curve; written next to it as .svg/.png).
    #[arg(long, requires = "curve")]
    pub plot: bool,
    /// Image format of the figure: svg, png or both (SVG is always written).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    pub format: deasim_plot::plot::Format,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
struct StudyArgs {
    /// A study TOML file, or `paper` for the built-in Table A1 study.
    study: String,
    /// Case flags: set on top of the study's `[baseline]` for every case (as they
    /// override a case file in `simulate`); a flag for a key the study varies is
    /// refused. `--preload` of the `paper` study chooses its preload mode.
    #[command(flatten)]
    case: CaseFlags,
    /// Largest number of cases a study may plan (a bigger plan is refused before it
    /// is built).
    #[arg(long, default_value_t = deasim::study::DEFAULT_MAX_CASES)]
    max_cases: usize,
    /// Output folder for cases.csv and study.json.
    #[arg(long, default_value = "out/study")]
    out: PathBuf,
    /// Worker threads (0: all cores). Results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Also write each case's trajectory.csv, spectrum.csv and indicators.json under cases/ID/.
    #[arg(long)]
    save_trajectories: bool,
    /// Continue an interrupted study in --out: only the cases missing from its journal run.
    #[arg(long, conflicts_with = "force")]
    resume: bool,
    /// Start over in a non-empty --out (removes only files deasim wrote; refuses a
    /// folder holding others).
    #[arg(long)]
    force: bool,
    /// Run only shard K of N of the planned cases (round-robin by case id: the cases
    /// with id mod N = K - 1), for a cluster; `deasim merge` puts the shards back
    /// together. Figures are drawn at merge time (`merge --plot`).
    #[arg(long, value_name = "K/N", conflicts_with_all = ["plot", "report", "shard_from_env"])]
    shard: Option<String>,
    /// --shard from a Slurm array task: K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1,
    /// N = SLURM_ARRAY_TASK_COUNT (so `--array=1-N` and `--array=0-(N-1)` both work).
    #[arg(long, conflicts_with_all = ["plot", "report"])]
    shard_from_env: bool,
    /// Rank the study and draw, per parameter group of at most 10 cases, the paper's
    /// four-panel set (spectrum, indicators, steady-state detail, phase), the radar
    /// charts and the comprehensive radar into --out/figures.
    #[arg(long)]
    plot: bool,
    /// Also write --out/report/index.html (implies --plot).
    #[arg(long)]
    report: bool,
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    figures: FigureArgs,
}

#[derive(Debug, Args)]
struct DesignArgs {
    /// Weights of the indicators, e.g. As=2,Mp=1,Ts=1,lambda_max=1,lambda_min=1 (default all 1).
    #[arg(long)]
    weights: Option<String>,
    /// Directions, e.g. lambda_min=max (defaults: As, lambda_max max; Mp, Ts, lambda_min min).
    #[arg(long)]
    directions: Option<String>,
}

#[derive(Debug, Args)]
struct RankArgs {
    /// The cases.csv of a study.
    cases: PathBuf,
    #[command(flatten)]
    design: DesignArgs,
    /// Rank the modulator repeat at this pre-stretch instead of the main OAT space.
    #[arg(long)]
    modulator: Option<f64>,
    /// Output folder for ranking.csv, radar.csv, comprehensive.csv, parameter_influence.csv.
    #[arg(long, default_value = "out/rank")]
    out: PathBuf,
    /// Replace the results in a non-empty --out (only files deasim wrote).
    #[arg(long)]
    force: bool,
    /// Also draw the radar charts (figures/radar.svg, figures/comprehensive.svg).
    #[arg(long)]
    plot: bool,
    /// Image format of the figures: svg, png or both (SVG is always written).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    format: deasim_plot::plot::Format,
}

#[derive(Debug, Args)]
struct ReproduceArgs {
    /// Output folder.
    #[arg(long, default_value = "out/reproduce")]
    out: PathBuf,
    /// Replace the results in a non-empty --out (only files deasim wrote).
    #[arg(long)]
    force: bool,
    /// Continue an interrupted reproduce in --out: only the cases missing from its
    /// journals run.
    #[arg(long, conflicts_with = "force")]
    resume: bool,
    #[command(flatten)]
    design: DesignArgs,
    /// Worker threads (0: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    figures: FigureArgs,
}

#[derive(Debug, Args)]
struct MergeArgs {
    /// Output folder of the merged study.
    out: PathBuf,
    /// The --out folders of the shards (all N of them, in any order).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Replace the results in a non-empty OUT (only files deasim wrote).
    #[arg(long)]
    force: bool,
    /// Also rank the study and draw its figures, as `study --plot` does (the cases the
    /// figures need are simulated again: results are deterministic).
    #[arg(long)]
    plot: bool,
    /// Worker threads of --plot (0: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    figures: FigureArgs,
}

/// The case flags, shared by `simulate`, `frequency-response` and `study`: one
/// `--<flag>` per key of [`deasim::case::KEYS`] (its help and default from there).
/// Every flag is also a key of case files (`--config`) and of a study's `[baseline]`.
#[derive(Debug, Clone, Default)]
pub struct CaseFlags {
    /// The flags given, as (key, value), in table order.
    given: Vec<(&'static str, String)>,
}

impl CaseFlags {
    /// The (key, value) pairs given on the command line.
    pub fn pairs(&self) -> Vec<(&'static str, &str)> {
        self.given.iter().map(|(k, v)| (*k, v.as_str())).collect()
    }
}

impl clap::FromArgMatches for CaseFlags {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut flags = CaseFlags::default();
        flags.update_from_arg_matches(matches)?;
        Ok(flags)
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        for key in deasim::case::KEYS {
            if let Some(v) = matches.get_one::<String>(key.name) {
                self.given.retain(|(k, _)| *k != key.name);
                self.given.push((key.name, v.clone()));
            }
        }
        let order = |k: &str| deasim::case::KEYS.iter().position(|d| d.name == k);
        self.given.sort_by_key(|(k, _)| order(k));
        Ok(())
    }
}

impl Args for CaseFlags {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        deasim::case::KEYS.iter().fold(cmd, |cmd, key| {
            cmd.arg(
                clap::Arg::new(key.name)
                    .long(key.flag)
                    .value_name(key.name.to_ascii_uppercase())
                    .help(key.help())
                    .allow_hyphen_values(key.kind.is_numeric()),
            )
        })
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

/// Flags of `deasim simulate`. Every case flag is also a key of `--config` files.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Case file (TOML) with the same keys as these flags; flags override it.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// The case flags.
    #[command(flatten)]
    pub flags: CaseFlags,
    /// Output folder [default: out/simulate for simulate, out/frequency-response for
    /// frequency-response].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the indicators as JSON on stdout instead of the summary table.
    #[arg(long)]
    pub json: bool,
}

impl SimulateArgs {
    /// `--out`, or the command's default folder (each command has its own under
    /// `out/`, so that none is inside another's result folder).
    pub fn out_dir(&self, default: &str) -> PathBuf {
        self.out.clone().unwrap_or_else(|| PathBuf::from(default))
    }
}

impl SimulateArgs {
    /// The (key, value) pairs given on the command line.
    pub fn pairs(&self) -> Vec<(&'static str, &str)> {
        self.flags.pairs()
    }
}

#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("given").required(true).args(["prestretch", "stress"])))]
struct PrestressArgs {
    /// Material: preset name or material TOML file.
    #[arg(long, default_value = "VHB4910")]
    material: String,
    /// Pre-stretch ratio λp (>= 1): prints the nominal pre-stress s(λp).
    #[arg(long, conflicts_with = "stress", allow_hyphen_values = true)]
    prestretch: Option<String>,
    /// Nominal pre-stress (e.g. 558kPa): prints the pre-stretch that it holds.
    #[arg(long, allow_hyphen_values = true)]
    stress: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Simulate(args) => simulate_cmd::run(&args),
        Command::FrequencyResponse(args) => response_cmd::run(&args),
        Command::Statics(args) => statics_cmd::run(&args),
        Command::Study(args) => {
            study_cmd::check_threads(args.threads)?;
            let pairs = args.case.pairs();
            let study = study_cmd::load_study(&args.study, &pairs)?;
            let opts = study_cmd::RunOptions {
                threads: args.threads,
                quiet: args.quiet,
                max_cases: args.max_cases,
            };
            let if_exists = deasim_study::folder::IfExists::from_flags(args.resume, args.force);
            let shard = if args.shard_from_env {
                let var = |n: &str| std::env::var(n).ok();
                Some(deasim_study::shard::Shard::from_slurm(
                    var("SLURM_ARRAY_TASK_ID").as_deref(),
                    var("SLURM_ARRAY_TASK_COUNT").as_deref(),
                    var("SLURM_ARRAY_TASK_MIN").as_deref(),
                    var("SLURM_ARRAY_TASK_MAX").as_deref(),
                )?)
            } else {
                args.shard
                    .as_deref()
                    .map(str::parse::<deasim_study::shard::Shard>)
                    .transpose()?
            };
            let shard = shard.map(|shard| deasim_study::run::ShardSpec {
                shard,
                source: deasim_study::shard::StudySource {
                    study: if args.study == "paper" {
                        args.study.clone()
                    } else {
                        std::path::Path::new(&args.study)
                            .canonicalize()
                            .map_or(args.study.clone(), |p| p.display().to_string())
                    },
                    case_flags: pairs
                        .iter()
                        .map(|(k, v)| (k.to_string(), v.to_string()))
                        .collect(),
                },
            });

            // Options are validated before any case runs.
            let plot_opts = args.figures.options()?;
            let settings = study_cmd::design_settings(
                args.design.weights.as_deref(),
                args.design.directions.as_deref(),
            )?;
            let plot_opts = if args.report {
                deasim_plot::figures::PlotOptions {
                    format: plot_opts.format.with_svg(),
                    ..plot_opts
                }
            } else {
                plot_opts
            };
            let plot = (args.plot || args.report).then_some((&plot_opts, &settings));
            let started = std::time::Instant::now();
            let (records, rd) = study_cmd::run_study_command(
                &study,
                &args.out,
                &opts,
                if_exists,
                args.save_trajectories,
                plot,
                shard.as_ref(),
            )?;
            // The folder is complete (report and manifest) before anything is printed, so
            // a closed standard output cannot leave it unfinished.
            let report = if args.report {
                Some(deasim_plot::report::write_report(
                    &args.out,
                    &format!("deasim study — {}", study.name),
                    None,
                    &[deasim_plot::report::ReportStudy {
                        heading: study.name.clone(),
                        dir: args.out.clone(),
                    }],
                )?)
            } else {
                None
            };
            rd.finish()?;
            let failed = records.iter().filter(|r| r.status != "ok").count();
            println!(
                "study '{}'{}: {} cases ({} not ok) in {:.2} s → {}",
                study.name,
                shard
                    .as_ref()
                    .map(|s| format!(", shard {}", s.shard))
                    .unwrap_or_default(),
                records.len(),
                failed,
                started.elapsed().as_secs_f64(),
                args.out.join("cases.csv").display()
            );
            for r in records.iter().filter(|r| r.status != "ok") {
                println!(
                    "  case {} ({} {}): {} — {}",
                    r.case_id, r.group, r.value, r.status, r.reason
                );
            }
            if plot.is_some() {
                println!("  figures in {}", args.out.join("figures").display());
            }
            if let Some((path, n)) = report {
                println!("  report ({n} figures): {}", path.display());
            }
            Ok(())
        }
        Command::Rank(args) => {
            let settings = study_cmd::design_settings(
                args.design.weights.as_deref(),
                args.design.directions.as_deref(),
            )?;
            let format = args.format.with_svg();
            let records = deasim_study::cases::read_cases(&args.cases)?;
            deasim_study::cases::check_modulator(&records, args.modulator)?;
            let rows = deasim_study::cases::design_rows(&records, args.modulator);
            let ranking = deasim::ranking::rank(&rows, &settings)?;
            study_cmd::check_input_outside(&args.cases, &args.out)?;
            let rd = deasim_study::folder::ResultDir::open(
                &args.out,
                deasim_study::folder::IfExists::from_force(args.force),
                false,
            )?;
            let mut files = deasim_study::ranking_files::write_ranking(&args.out, &ranking)?;
            if args.plot {
                let opts = deasim_plot::figures::PlotOptions {
                    format,
                    ..Default::default()
                };
                let name = match args.modulator {
                    Some(lp) => format!("{} at λp = {lp}", args.cases.display()),
                    None => args.cases.display().to_string(),
                };
                files.extend(deasim_plot::figures::ranking_figures(
                    &args.out, &name, &opts,
                )?);
            }
            rd.finish()?;
            print!("{}", study_cmd::ranking_table(&ranking, 10));
            let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
            println!("wrote {}", names.join(", "));
            Ok(())
        }
        Command::Reproduce(args) => {
            study_cmd::check_threads(args.threads)?;
            let settings = study_cmd::design_settings(
                args.design.weights.as_deref(),
                args.design.directions.as_deref(),
            )?;
            let opts = study_cmd::RunOptions {
                threads: args.threads,
                quiet: args.quiet,
                max_cases: deasim::study::DEFAULT_MAX_CASES,
            };
            let mut plot = args.figures.options()?;
            // The report inlines the SVGs.
            plot.format = plot.format.with_svg();
            let rd = deasim_study::folder::ResultDir::open(
                &args.out,
                deasim_study::folder::IfExists::from_flags(args.resume, args.force),
                true,
            )?;
            reproduce_cmd::run(&args.out, &opts, &settings, &plot, args.resume)?;
            rd.finish()?;
            println!(
                "wrote {} (see summary.md and report/index.html)",
                args.out.display()
            );
            Ok(())
        }
        Command::Merge(args) => {
            study_cmd::check_threads(args.threads)?;
            let plot_opts = args.figures.options()?;
            let settings = study_cmd::design_settings(
                args.design.weights.as_deref(),
                args.design.directions.as_deref(),
            )?;
            let opts = study_cmd::RunOptions {
                threads: args.threads,
                quiet: args.quiet,
                max_cases: deasim::study::DEFAULT_MAX_CASES,
            };
            let plot = args.plot.then_some((&plot_opts, &settings));
            let (set, rd) = study_cmd::merge_command(
                &args.out,
                &args.shards,
                deasim_study::folder::IfExists::from_force(args.force),
                &opts,
                plot,
            )?;
            rd.finish()?;
            let failed = set.records.iter().filter(|r| r.status != "ok").count();
            println!(
                "merged {} shards of study '{}': {} cases ({} not ok) → {}",
                set.shards.len(),
                set.study_name(),
                set.records.len(),
                failed,
                args.out.join("cases.csv").display()
            );
            if plot.is_some() {
                println!("  figures in {}", args.out.join("figures").display());
            }
            Ok(())
        }
        Command::Plot(args) => {
            let mut opts = args.figures.options()?;
            let kind = deasim_plot::figures::result_kind(&args.dir)?;
            // The folder must be one consistent set (its manifest), and is locked
            // while its figures are redrawn; its manifest is rewritten at the end.
            let rd = deasim_study::folder::ResultDir::update(&args.dir)?;
            if args.report || kind == deasim_plot::figures::ResultKind::Reproduce {
                opts.format = opts.format.with_svg();
            }
            let files = deasim_plot::figures::plot_dir(&args.dir, &opts)?;
            println!(
                "drew {} figure files in {}",
                files.len(),
                args.dir.display()
            );
            if kind == deasim_plot::figures::ResultKind::Reproduce {
                let (path, n) = reproduce_cmd::write_report(&args.dir)?;
                println!("report ({n} figures): {}", path.display());
            } else if args.report {
                anyhow::ensure!(
                    kind == deasim_plot::figures::ResultKind::Study,
                    deasim::Error::invalid(
                        "report",
                        &args.dir.display().to_string(),
                        "a report needs a study or reproduce folder"
                    )
                );
                let name = deasim_study::figure_data::read_index(&args.dir.join("figures"))?.study;
                let (path, n) = deasim_plot::report::write_report(
                    &args.dir,
                    &format!("deasim study — {name}"),
                    None,
                    &[deasim_plot::report::ReportStudy {
                        heading: name.clone(),
                        dir: args.dir.clone(),
                    }],
                )?;
                println!("report ({n} figures): {}", path.display());
            }
            rd.finish()?;
            Ok(())
        }
        Command::Materials { json } => {
            let presets = Material::presets();
            if json {
                let list: Vec<_> = presets
                    .iter()
                    .map(deasim_study::records::material_json)
                    .collect();
                println!("{}", serde_json::to_string_pretty(&list)?);
            } else {
                print!("{}", tables::materials(&presets));
            }
            Ok(())
        }
        Command::Prestress(args) => {
            let material = Material::resolve(&args.material)?;
            let (lp, s) = match (&args.prestretch, &args.stress) {
                (Some(x), None) => {
                    let lp = parse_quantity("prestretch", x, Dimension::Dimensionless)?;
                    (lp, nominal_prestress(&material, lp)?)
                }
                (None, Some(x)) => {
                    let s = parse_quantity("stress", x, Dimension::Stress)?;
                    // −0 is 0 (printed as 0.00, not −0.00).
                    (prestretch_for_stress(&material, s)?, s + 0.0)
                }
                _ => unreachable!("clap requires exactly one of --prestretch, --stress"),
            };
            if args.json {
                let v = serde_json::json!({
                    "material": material.name(),
                    "prestretch": lp,
                    "prestress_pa": s,
                    "thickness_stretch": 1.0 / (lp * lp),
                });
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                println!(
                    "{}: pre-stretch λp = {lp:.6} ⇔ nominal pre-stress s = {:.2} kPa (thickness stretch λ = {:.6}; small-strain shear modulus {:.1} kPa)",
                    material.name(),
                    s / 1e3,
                    1.0 / (lp * lp),
                    material.law().shear_modulus() / 1e3
                );
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// `simulate`, `frequency-response` and `study` have one flag per key of the
    /// table, with its help, and hand back exactly the pairs given.
    #[test]
    fn case_flags_are_the_key_table() {
        let cli = Cli::command();
        for sub in ["simulate", "frequency-response", "study"] {
            let cmd = cli.find_subcommand(sub).unwrap();
            for key in deasim::case::KEYS {
                let arg = cmd
                    .get_arguments()
                    .find(|a| a.get_long() == Some(key.flag))
                    .unwrap_or_else(|| panic!("{sub}: no --{}", key.flag));
                assert_eq!(arg.get_id().as_str(), key.name);
                assert_eq!(arg.get_help().unwrap().to_string(), key.help());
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
        for key in deasim::case::KEYS {
            assert!(case.contains_key(key.json_name), "{}", key.json_name);
            assert!(header.contains(&key.csv_column), "{}", key.csv_column);
        }
    }
}
