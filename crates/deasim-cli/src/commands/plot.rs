//! `deasim plot`: redraws the figures of a result folder (and its report) from its
//! saved files, without simulating again.

use crate::args::FigureArgs;
use crate::commands::reproduce;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

/// `deasim plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A result folder: of `simulate`, `frequency-response`, `bifurcation`,
    /// `regime-map`, `study --plot` or `reproduce`.
    dir: PathBuf,
    /// Also (re)write report/index.html (always done for a reproduce folder).
    #[arg(long)]
    report: bool,
    #[command(flatten)]
    figures: FigureArgs,
}

/// Redraws the figures (and the report) and rewrites the folder's manifest.
pub fn run(args: &PlotArgs) -> Result<()> {
    let mut opts = args.figures.options()?;
    let kind = deasim_plot::figures::result_kind(&args.dir)?;
    // The folder must be one consistent set (its manifest), without links planted in
    // it, and is locked while its figures are redrawn; its manifest is rewritten at
    // the end.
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
        let (path, n) = reproduce::write_report(&args.dir)?;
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
