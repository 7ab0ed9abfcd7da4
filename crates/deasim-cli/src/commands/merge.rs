//! `deasim merge`: puts the shard folders of one study (`study --shard K/N`) back
//! together into the folder the whole study writes, byte for byte, and with `--plot`
//! draws its figures.

use crate::args::{DesignArgs, FigureArgs};
use crate::commands::study::{check_threads, load_study, study_plots, RunOptions};
use crate::terminal::{progress_bar, stop_flag};
use anyhow::Result;
use clap::Args;
use deasim::design::ranking::DesignSettings;
use deasim::design::study::PlannedCase;
use deasim_plot::figures::PlotOptions;
use deasim_study::figure_data::figure_cases;
use deasim_study::folder::{IfExists, ResultDir};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

/// `deasim merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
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

/// Merges the shards (and draws the figures), prints what it did.
pub fn run(args: &MergeArgs) -> Result<()> {
    check_threads(args.threads)?;
    let plot_opts = args.figures.options()?;
    let settings = args.design.settings()?;
    let opts = RunOptions {
        threads: args.threads,
        quiet: args.quiet,
        max_cases: deasim::design::study::DEFAULT_MAX_CASES,
    };
    let plot = args.plot.then_some((&plot_opts, &settings));
    let (set, rd, sensitivity) = merge_command(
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
    if let Some(files) = &sensitivity {
        crate::commands::study::print_sensitivity(files);
    }
    if plot.is_some() {
        println!("  figures in {}", args.out.join("figures").display());
    }
    Ok(())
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
) -> Result<(
    deasim_study::merge::ShardSet,
    ResultDir,
    Option<deasim_study::sensitivity_files::SensitivityFiles>,
)> {
    let set = deasim_study::merge::check_shards(shards)?;
    check_out_apart(out, shards)?;
    let rd = ResultDir::open(out, if_exists, deasim_study::folder::Writer::Study)?;
    let sensitivity = deasim_study::merge::write_merged(out, &set)?;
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
        let outcomes =
            deasim::design::study::run_until(&redo, opts.threads, &keep, &|_| bar.inc(1), stop)?;
        bar.finish_and_clear();
        if stop.load(Ordering::SeqCst) {
            anyhow::bail!(deasim_study::Error::Interrupted(format!(
                "interrupted: the merged cases are in {} but not its figures; merge again",
                out.display()
            )));
        }
        study_plots(out, &study, &outcomes, &set.records, plot, settings)?;
    }
    Ok((set, rd, sensitivity))
}
