//! `deasim study`: runs a parameter study (a study TOML file, or `paper`), whole or
//! one shard, with its figures and report; and the study glue shared with `deasim
//! merge` and `deasim reproduce`: the terminal side (printed estimate and warnings,
//! progress bar) of the engine in [`deasim_study::run`].

use crate::args::{CaseFlags, DesignArgs, FigureArgs};
use crate::terminal::{interrupted, on_bar, progress_bar, stop_flag};
use anyhow::Result;
use clap::Args;
use deasim::design::ranking::DesignSettings;
use deasim::design::study::{PlannedCase, Study};
use deasim_plot::figures::PlotOptions;
use deasim_study::cases::CaseRecord;
use deasim_study::figure_data::{figure_cases, write_study_figure_data};
use deasim_study::folder::{IfExists, ResultDir};
use deasim_study::run::{run_study, RunSettings, ShardSpec, Start};
use deasim_study::sensitivity_files::SensitivityFiles;
use deasim_study::warnings::{estimate, plausibility_warnings};
use std::path::{Path, PathBuf};

/// `deasim study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// A study TOML file, or `paper` for the built-in Table A1 study.
    study: String,
    /// Case flags: set on top of the study's `[baseline]` for every case (as they
    /// override a case file in `simulate`); a flag for a key the study varies is
    /// refused. `--preload` of the `paper` study chooses its preload mode.
    #[command(flatten)]
    case: CaseFlags,
    /// Largest number of cases a study may plan (a bigger plan is refused before it
    /// is built).
    #[arg(long, default_value_t = deasim::design::study::DEFAULT_MAX_CASES)]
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

/// Runs the study (or its shard), writes its folder, prints what it did.
pub fn run(args: &StudyArgs) -> Result<()> {
    check_threads(args.threads)?;
    let pairs = args.case.pairs();
    let study = load_study(&args.study, &pairs)?;
    let opts = RunOptions {
        threads: args.threads,
        quiet: args.quiet,
        max_cases: args.max_cases,
    };
    let if_exists = deasim_study::folder::IfExists::from_flags(args.resume, args.force);
    let shard = if args.shard_from_env {
        Some(crate::terminal::slurm_shard()?)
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
    let settings = args.design.settings()?;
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
    let (records, rd, resumed, sensitivity) = run_study_command(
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
        "study '{}'{}: {} cases ({} not ok{}) in {:.2} s → {}",
        study.name,
        shard
            .as_ref()
            .map(|s| format!(", shard {}", s.shard))
            .unwrap_or_default(),
        records.len(),
        failed,
        if resumed > 0 {
            format!(
                "; {resumed} taken from the journal, {} run now",
                records.len() - resumed
            )
        } else {
            String::new()
        },
        started.elapsed().as_secs_f64(),
        args.out.join("cases.csv").display()
    );
    for r in records.iter().filter(|r| r.status != "ok") {
        println!(
            "  case {} ({} {}): {} — {}",
            r.case_id, r.group, r.value, r.status, r.reason
        );
    }
    println!(
        "  regimes: {}",
        deasim_study::cases::regime_counts(&records)
    );
    let chaotic: Vec<&CaseRecord> = records.iter().filter(|r| r.regime == "chaotic").collect();
    if !chaotic.is_empty() {
        println!(
            "  {} chaotic (their one-period indicators depend on the solver tolerance; ranked like failed runs; attractor_amplitude_* columns give their spread):",
            chaotic.len()
        );
        for r in chaotic.iter().take(10) {
            println!(
                "    case {} ({} {}): λ1 = {} /s, As {}–{}",
                r.case_id,
                r.group,
                r.value,
                r.largest_lyapunov_exponent_per_s
                    .map_or("—".into(), |x| format!("{x:.2}")),
                r.attractor_amplitude_min
                    .map_or("—".into(), |x| format!("{x:.4}")),
                r.attractor_amplitude_max
                    .map_or("—".into(), |x| format!("{x:.4}")),
            );
        }
        if chaotic.len() > 10 {
            println!(
                "    … and {} more (cases.csv, column regime)",
                chaotic.len() - 10
            );
        }
    }
    if let Some(files) = &sensitivity {
        print_sensitivity(files);
    }
    if plot.is_some() {
        println!("  figures in {}", args.out.join("figures").display());
    }
    if let Some((path, n)) = report {
        println!("  report ({n} figures): {}", path.display());
    }
    Ok(())
}

/// How to run a study.
pub struct RunOptions {
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// No progress bar.
    pub quiet: bool,
    /// Largest number of cases of a plan.
    pub max_cases: usize,
}

/// Refuses a `--threads` beyond four per core ([`deasim_study::source::check_threads`]).
pub fn check_threads(threads: usize) -> Result<()> {
    Ok(deasim_study::source::check_threads(threads)?)
}

/// The study named on the command line ([`deasim_study::source::load_study`]): `paper`
/// (its preload mode from `--preload`) or a study file, with the case flags `pairs` set
/// on top of its baseline; a flag for a key the study varies is refused.
pub fn load_study(arg: &str, pairs: &[(&str, &str)]) -> Result<Study> {
    Ok(deasim_study::source::load_study(arg, pairs)?)
}

/// `deasim study`: plans `study`, opens `dir` (lock, `if_exists`), prints the
/// estimate of a big plan and the plausibility warnings, runs the study (or its
/// `shard`) with a progress bar and SIGINT/SIGTERM as the stop request, and with
/// `plot` writes the ranking, figure data and figures. The folder is returned
/// unfinished (the caller may add a report, then [`ResultDir::finish`]es it), with
/// the number of cases taken from the journal of an earlier run.
pub fn run_study_command(
    study: &Study,
    dir: &Path,
    opts: &RunOptions,
    if_exists: IfExists,
    save_trajectories: bool,
    plot: Option<(&PlotOptions, &DesignSettings)>,
    shard: Option<&ShardSpec>,
) -> Result<(Vec<CaseRecord>, ResultDir, usize, Option<SensitivityFiles>)> {
    let plan = study.plan_limited(opts.max_cases)?;
    let keep = figure_cases(&plan, save_trajectories, plot.is_some());
    let stop = stop_flag();
    deasim_study::warnings::check_memory(&plan, opts.threads)?;
    let rd = ResultDir::open(dir, if_exists, deasim_study::folder::Writer::Study)?;
    let cases: Vec<PlannedCase> = match shard {
        Some(s) => s.shard.select(&plan),
        None => plan.clone(),
    };
    if let Some(e) = estimate(&cases, opts.threads) {
        eprintln!("{e}");
    }
    for w in plausibility_warnings(study, &cases) {
        eprintln!("warning: {w}");
    }
    for note in deasim_study::warnings::long_cases(&cases) {
        eprintln!("note: {note}; Ctrl-C stops the study, --resume continues it");
    }
    let start = if if_exists == IfExists::Resume && rd.had_files() {
        Start::Resume
    } else {
        Start::Fresh
    };
    if save_trajectories && matches!(start, Start::Resume) {
        deasim_study::run::check_saved_trajectories(dir)?;
    }
    let bar = progress_bar(cases.len(), &study.name, opts.quiet);
    let progress = on_bar(&bar);
    let settings = RunSettings {
        threads: opts.threads,
        save_trajectories,
        keep_trajectories: &keep,
        stop,
        progress: &progress,
    };
    let run = run_study(study, &plan, dir, start, shard, &settings);
    bar.finish_and_clear();
    let run = run.map_err(interrupted)?;
    let records = run.records.clone();
    let resumed = run.resumed.len();
    let sensitivity = run.sensitivity.clone();
    if let Some((plot, settings)) = plot {
        let all = run.kept_outcomes(opts.threads, &keep)?;
        study_plots(dir, study, &all, &records, plot, settings)?;
    }
    Ok((records, rd, resumed, sensitivity))
}

/// Prints a sensitivity study's indices (one line per output, a column per factor:
/// Sobol' ST with S1 in brackets, or Morris μ*) and says what they rest on.
pub fn print_sensitivity(files: &SensitivityFiles) {
    use deasim_study::sensitivity_files::SensitivityRow;
    let Some(first) = files.rows.first() else {
        return;
    };
    let sobol = matches!(first, SensitivityRow::Sobol { .. });
    let output = |r: &SensitivityRow| match r {
        SensitivityRow::Sobol { output, .. } | SensitivityRow::Morris { output, .. } => *output,
    };
    let parameter = |r: &SensitivityRow| match r {
        SensitivityRow::Sobol { parameter, .. } | SensitivityRow::Morris { parameter, .. } => {
            parameter.clone()
        }
    };
    let factors: Vec<String> = files
        .rows
        .iter()
        .take_while(|r| output(r) == output(first))
        .map(parameter)
        .collect();
    let width = factors.iter().map(String::len).max().unwrap_or(0).max(13);
    println!(
        "  {} (— where the output does not vary; 95 % half-widths in {}):",
        if sobol {
            "Sobol' indices: total ST (first-order S1)"
        } else {
            "Morris μ*: mean |elementary effect| (a step of Δ of each range), in the output's unit"
        },
        files.files[0].display(),
    );
    let mut head = format!("    {:<22}", "");
    for f in &factors {
        head.push_str(&format!(" {f:>width$}"));
    }
    println!("{head}");
    let fmt = |x: f64, w: usize| {
        if x.is_finite() {
            format!("{x:>w$.2}")
        } else {
            format!("{:>w$}", "—")
        }
    };
    let mut thin = Vec::new();
    for chunk in files.rows.chunks(factors.len().max(1)) {
        let mut line = format!("    {:<22}", output(&chunk[0]));
        for r in chunk {
            let cell = match r {
                SensitivityRow::Sobol { first, total, .. } => {
                    format!("{} ({})", fmt(total.value, 0), fmt(first.value, 0))
                }
                SensitivityRow::Morris { effect, .. } => {
                    if effect.mu_star == 0.0 {
                        "0".into()
                    } else if effect.mu_star.is_finite() {
                        format!("{:.3e}", effect.mu_star)
                    } else {
                        "—".into()
                    }
                }
            };
            line.push_str(&format!(" {cell:>width$}"));
        }
        println!("{line}");
        // The fewest a factor of this output rests on.
        let used = chunk
            .iter()
            .map(|r| match r {
                SensitivityRow::Sobol { samples_used, .. } => *samples_used,
                SensitivityRow::Morris { effect, .. } => effect.effects_used,
            })
            .min()
            .unwrap_or(0);
        thin.push((output(&chunk[0]), used));
    }
    let d = &files.dropped;
    if d.total() > 0 {
        eprintln!(
            "warning: {} of {} runs left out of every output ({} invalid, {} failed, {} chaotic): the indices are those of the runs that succeed",
            d.total(),
            files.runs,
            d.invalid,
            d.failed,
            d.chaotic
        );
    }
    let full = files.base;
    for (name, used) in thin {
        if used * 10 < full * 9 {
            eprintln!(
                "warning: {name} rests on {used} of {full} {} ({}): a longer duration lets more responses settle",
                if sobol { "base samples" } else { "elementary effects" },
                if name == "settling_time" {
                    format!("{} runs never settled", d.unsettled)
                } else {
                    "the others hold a missing value".to_string()
                }
            );
        }
    }
}

/// Ranking files, figure data ([`deasim_study::figure_data::write_study_figure_data`])
/// and figures of a study run with `--plot` (with the regime map of a factorial
/// study over two numeric keys).
pub fn study_plots(
    dir: &Path,
    study: &Study,
    outcomes: &[deasim::design::study::CaseOutcome],
    records: &[CaseRecord],
    plot: &PlotOptions,
    settings: &DesignSettings,
) -> Result<Vec<PathBuf>> {
    // A sensitivity study's runs are a design, not parameter groups: its figure is
    // the indices' (from sensitivity.csv), not a four-panel set or a radar per group.
    if study.sampling.is_some() {
        return Ok(deasim_plot::figures::sensitivity_figure(
            dir,
            &study.name,
            plot.format,
        )?);
    }
    write_study_figure_data(dir, study, outcomes, records, settings, plot.steady_window)?;
    // A factorial study over two numeric keys: the regime of its cases in their plane
    // (drawn by study_figures).
    let mut files =
        deasim_study::regime_files::write_study_regime_map(&dir.join("figures"), study, records)?
            .unwrap_or_default();
    files.extend(deasim_plot::figures::study_figures(dir, plot)?);
    Ok(files)
}
