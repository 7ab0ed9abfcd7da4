//! `deasim study`, `deasim merge` and the study glue shared with `deasim reproduce`:
//! the terminal side (progress bar, SIGINT/SIGTERM, printed estimate and warnings, the
//! resume command) of the engine in [`deasim_study::run`].

use anyhow::{Context, Result};
use deasim::ranking::{self, DesignSettings, Ranking};
use deasim::study::{PlannedCase, Study};
use deasim_plot::figures::PlotOptions;
use deasim_study::cases::{design_rows, CaseRecord};
use deasim_study::figure_data::{write_group_data, write_index, FigureIndex, MAX_OVERLAY};
use deasim_study::folder::{IfExists, ResultDir};
use deasim_study::ranking_files::write_ranking;
use deasim_study::records::case_json;
use deasim_study::run::{run_study, Progress, RunSettings, ShardSpec, Start};
use deasim_study::warnings::{estimate, plausibility_warnings};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// How to run a study.
pub struct RunOptions {
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// No progress bar.
    pub quiet: bool,
    /// Largest number of cases of a plan.
    pub max_cases: usize,
}

/// Largest `--threads`: this many times the cores (more only adds memory and
/// switching; results do not depend on it).
pub const THREADS_PER_CORE: usize = 4;

/// Refuses a thread count beyond [`THREADS_PER_CORE`] × the cores (at least 8).
pub fn check_threads(threads: usize) -> Result<()> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let max = (THREADS_PER_CORE * cores).max(8);
    if threads > max {
        anyhow::bail!(deasim::Error::out_of_range(
            "threads",
            threads as f64,
            &format!(
                "0 (all cores) to {max} ({THREADS_PER_CORE} × the {cores} cores of this machine)"
            )
        ));
    }
    Ok(())
}

/// The flag set by SIGINT or SIGTERM (installed on first use; a second signal exits
/// at once with 130).
pub fn stop_flag() -> &'static AtomicBool {
    static STOP: AtomicBool = AtomicBool::new(false);
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if STOP.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        });
    });
    &STOP
}

/// Sets the case flags of the command line on top of the study's `[baseline]` for
/// every case. A flag for a key the study varies (a `[vary]` axis, a `[[cases]]`
/// key, `[modulate]`'s pre-stretch, an extra group's key) is refused: it would be
/// either ignored or silently win over the study. `--preload` of the `paper`
/// study has chosen its mode already.
pub fn apply_case_flags(study: &mut Study, pairs: &[(&str, &str)], paper: bool) -> Result<()> {
    use deasim::case::{CaseBuilder, RawValue};
    let mut set = Vec::new();
    for &(key, value) in pairs {
        if paper && key == "preload" {
            continue;
        }
        let varied = study.axes.iter().any(|a| a.key == key)
            || study.cases.iter().flatten().any(|(k, _)| k == key)
            || study
                .extra
                .iter()
                .flat_map(|g| g.cases.iter().flatten())
                .any(|(k, _)| k == key)
            || (key == "prestretch" && !study.modulator.is_empty());
        if varied {
            anyhow::bail!(deasim::Error::invalid(
                key,
                value,
                &format!(
                    "study '{}' varies {key}: a flag may set only keys the study does not vary (change the study file instead)",
                    study.name
                )
            ));
        }
        let raw = RawValue::Text(value.to_string());
        // The value on its own first: the error names the flag and the value.
        CaseBuilder::new().set(key, &raw, None)?;
        study.baseline.push((key.to_string(), raw));
        set.push(format!("{key}={value}"));
    }
    if !set.is_empty() {
        study.name = format!("{} with {}", study.name, set.join(", "));
        study.baseline_case()?;
    }
    Ok(())
}

/// Refuses an `--out` folder that holds the input file (`--force` would remove it).
pub fn check_input_outside(input: &Path, out: &Path) -> Result<()> {
    let (Ok(input), Ok(out)) = (input.canonicalize(), out.canonicalize()) else {
        return Ok(());
    };
    if input.starts_with(&out) {
        anyhow::bail!(deasim::Error::invalid(
            "out",
            &out.display().to_string(),
            "holds the input file: choose another --out"
        ));
    }
    Ok(())
}

/// The command line that continues an interrupted study: this one, with `--resume`
/// instead of `--force`.
fn resume_command() -> String {
    let mut args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--force")
        .collect();
    if !args.iter().any(|a| a == "--resume") {
        args.push("--resume".into());
    }
    let quoted: Vec<String> = args
        .iter()
        .map(|a| {
            if a.is_empty() || a.contains(|c: char| c.is_whitespace() || "'\"$\\`".contains(c)) {
                format!("'{}'", a.replace('\'', "'\\''"))
            } else {
                a.clone()
            }
        })
        .collect();
    format!("deasim {}", quoted.join(" "))
}

/// A progress bar of `len` cases on stderr when it is a terminal (hidden otherwise).
pub fn progress_bar(len: usize, name: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} cases, {elapsed} (eta {eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    b.set_message(name.to_string());
    b
}

/// The study named on the command line: `paper` (its preload mode from `--preload`)
/// or a study file, with the case flags `pairs` set on top of its baseline.
pub fn load_study(arg: &str, pairs: &[(&str, &str)]) -> Result<Study> {
    let mut study = if arg == "paper" {
        let preload = match pairs.iter().find(|(k, _)| *k == "preload") {
            Some((_, v)) => v.parse()?,
            None => deasim::model::Preload::DeadLoad,
        };
        Study::paper(preload)
    } else {
        Study::from_toml_file(Path::new(arg))?
    };
    apply_case_flags(&mut study, pairs, arg == "paper")?;
    Ok(study)
}

/// An engine error as the CLI reports it: a stopped run becomes the interruption
/// message with the command that continues it.
pub fn interrupted(e: deasim_study::Error) -> anyhow::Error {
    match e {
        e @ deasim_study::Error::Stopped { .. } => anyhow::Error::new(
            deasim_study::Error::Interrupted(format!("{e}; continue with: {}", resume_command())),
        ),
        e => e.into(),
    }
}

/// The engine's progress on a progress bar.
pub fn on_bar(bar: &ProgressBar) -> impl Fn(Progress) + Sync + '_ {
    move |p| match p {
        Progress::Started { saved, .. } => bar.inc(saved as u64),
        Progress::CaseDone(_) => bar.inc(1),
    }
}

/// `deasim study`: plans `study`, opens `dir` (lock, `if_exists`), prints the
/// estimate of a big plan and the plausibility warnings, runs the study (or its
/// `shard`) with a progress bar and SIGINT/SIGTERM as the stop request, and with
/// `plot` writes the ranking, figure data and figures. The folder is returned
/// unfinished (the caller may add a report, then [`ResultDir::finish`]es it).
pub fn run_study_command(
    study: &Study,
    dir: &Path,
    opts: &RunOptions,
    if_exists: IfExists,
    save_trajectories: bool,
    plot: Option<(&PlotOptions, &DesignSettings)>,
    shard: Option<&ShardSpec>,
) -> Result<(Vec<CaseRecord>, ResultDir)> {
    let plan = study.plan_limited(opts.max_cases)?;
    let keep = figure_cases(&plan, save_trajectories, plot.is_some());
    let stop = stop_flag();
    let rd = ResultDir::open(dir, if_exists, true)?;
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
    let start = if if_exists == IfExists::Resume && rd.had_files() {
        Start::Resume
    } else {
        Start::Fresh
    };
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
    if let Some((plot, settings)) = plot {
        let all = run.kept_outcomes(opts.threads, &keep)?;
        study_plots(dir, study, &all, &records, plot, settings)?;
    }
    Ok((records, rd))
}

/// The cases whose trajectories a study keeps in memory: all with
/// `save_trajectories`; with `plot`, those of the main space in groups of at most
/// [`MAX_OVERLAY`] cases (the ones drawn).
pub fn figure_cases(
    plan: &[PlannedCase],
    save_trajectories: bool,
    plot: bool,
) -> impl Fn(&PlannedCase) -> bool + Sync {
    // Group sizes once: `keep` runs for every case, and a factorial has thousands.
    let mut sizes: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for p in plan {
        *sizes.entry(p.group.clone()).or_default() += 1;
    }
    move |p: &PlannedCase| {
        save_trajectories
            || (plot
                && p.modulator.is_none()
                && sizes.get(&p.group).copied().unwrap_or(0) <= MAX_OVERLAY)
    }
}

/// Figure data, ranking files and figures of a study run with `--plot`: one panel
/// set per group of at most [`MAX_OVERLAY`] cases of the main space (traces only for
/// the cases simulated in this run), radars and the comprehensive radar.
pub fn study_plots(
    dir: &Path,
    study: &Study,
    outcomes: &[deasim::study::CaseOutcome],
    records: &[CaseRecord],
    plot: &PlotOptions,
    settings: &DesignSettings,
) -> Result<Vec<PathBuf>> {
    let ranking = ranking::rank(&design_rows(records, None), settings)?;
    write_ranking(dir, &ranking)?;
    let fig = dir.join("figures");
    let mut index = FigureIndex {
        study: study.name.clone(),
        paper_numbers: false,
        groups: Vec::new(),
        baseline: case_json(&study.baseline_case()?),
    };
    let mut groups: Vec<&str> = Vec::new();
    for o in outcomes.iter().filter(|o| o.planned.modulator.is_none()) {
        if !groups.contains(&o.planned.group.as_str()) {
            groups.push(&o.planned.group);
        }
    }
    for g in groups {
        let cases: Vec<&deasim::study::CaseOutcome> =
            outcomes.iter().filter(|o| o.planned.group == g).collect();
        // The group's size in the study, not in this run (a resumed run holds fewer).
        if records.iter().filter(|r| r.group == g).count() > MAX_OVERLAY {
            continue;
        }
        let prefix: String = g
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        index.groups.push(write_group_data(
            &fig,
            &prefix,
            g,
            &cases,
            false,
            plot.steady_window,
        )?);
    }
    std::fs::create_dir_all(&fig).with_context(|| format!("cannot create {}", fig.display()))?;
    write_index(&fig, &index)?;
    Ok(deasim_plot::figures::study_figures(dir, plot)?)
}

/// Parses the design options of the CLI.
pub fn design_settings(weights: Option<&str>, directions: Option<&str>) -> Result<DesignSettings> {
    let mut s = DesignSettings::default();
    if let Some(w) = weights {
        s.set_weights(w)?;
    }
    if let Some(d) = directions {
        s.set_directions(d)?;
    }
    Ok(s)
}

/// A text table of a ranking (top `n`).
pub fn ranking_table(ranking: &Ranking, n: usize) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  {:>4}  {:<14} {:<12} {:>7} {:>7}",
        "rank", "parameter", "value", "score", "area"
    );
    for (i, r) in ranking.global.iter().take(n).enumerate() {
        let _ = writeln!(
            s,
            "  {:>4}  {:<14} {:<12} {:>7.4} {:>7.4}",
            i + 1,
            r.group,
            r.label,
            r.score,
            r.area
        );
    }
    let _ = writeln!(
        s,
        "  parameters by influence (spread of score across their values):"
    );
    for (i, inf) in ranking.influence.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:>4}  {:<14} spread {:.4}, best value {} (comprehensive score {:.4})",
            i + 1,
            inf.group,
            inf.spread,
            inf.best_label,
            inf.comprehensive_score
        );
    }
    s
}

/// Refuses an output folder that is one of the shard folders, or inside one, or
/// holds one (`--force` would remove it).
fn check_out_apart(out: &Path, shards: &[PathBuf]) -> Result<()> {
    // The nearest existing ancestor, resolved, and the rest (a new folder).
    let mut rest = Vec::new();
    let mut at = out;
    let o = loop {
        if let Ok(c) = at.canonicalize() {
            break rest.iter().rev().fold(c, |p: PathBuf, n| p.join(n));
        }
        match (at.parent(), at.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                at = if parent.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    parent
                };
            }
            _ => return Ok(()),
        }
    };
    for d in shards {
        let Ok(d) = d.canonicalize() else { continue };
        if o.starts_with(&d) || d.starts_with(&o) {
            anyhow::bail!(deasim::Error::invalid(
                "out",
                &out.display().to_string(),
                &format!(
                    "is or holds the shard folder {}: choose another output folder",
                    d.display()
                )
            ));
        }
    }
    Ok(())
}

/// `deasim merge`: checks the shard folders ([`deasim_study::merge::check_shards`]),
/// writes the merged study into `out` and, with `plot`, re-runs the cases the figures
/// need (planned again from the shards' source, which must give the same
/// `study.json`) and draws them. The folder is returned unfinished.
pub fn merge_command(
    out: &Path,
    shards: &[PathBuf],
    if_exists: IfExists,
    opts: &RunOptions,
    plot: Option<(&PlotOptions, &DesignSettings)>,
) -> Result<(deasim_study::merge::ShardSet, ResultDir)> {
    let set = deasim_study::merge::check_shards(shards)?;
    check_out_apart(out, shards)?;
    let rd = ResultDir::open(out, if_exists, false)?;
    deasim_study::merge::write_merged(out, &set)?;
    if let Some((plot, settings)) = plot {
        let first = &set.shards[0];
        let pairs: Vec<(&str, &str)> = first
            .source
            .case_flags
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        let study = load_study(&first.source.study, &pairs)?;
        let plan = study.plan_limited(first.cases.max(opts.max_cases))?;
        if deasim_study::study_file::study_json(&study, &plan)? != set.study_json {
            anyhow::bail!(deasim_study::Error::Shards(format!(
                "--plot re-runs the cases of the figures from the shards' study {}, but it no longer plans the study.json of the shards (was the file changed?): restore it, or merge without --plot",
                first.source.study
            )));
        }
        let keep = figure_cases(&plan, false, true);
        let redo: Vec<PlannedCase> = plan.iter().filter(|p| keep(p)).cloned().collect();
        let stop = stop_flag();
        let bar = progress_bar(redo.len(), &study.name, opts.quiet);
        let outcomes = deasim::study::run_until(&redo, opts.threads, &keep, &|_| bar.inc(1), stop)?;
        bar.finish_and_clear();
        if stop.load(Ordering::SeqCst) {
            anyhow::bail!(deasim_study::Error::Interrupted(format!(
                "interrupted: the merged cases are in {} but not its figures; merge again",
                out.display()
            )));
        }
        study_plots(out, &study, &outcomes, &set.records, plot, settings)?;
    }
    Ok((set, rd))
}
