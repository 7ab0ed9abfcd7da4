//! `deasim rank`: ranks the cases of a study's cases.csv with the radar-chart design
//! method (the library's [`deasim::ranking`]), writes the ranking files and, with
//! `--plot`, the radar charts.

use crate::args::DesignArgs;
use crate::terminal;
use anyhow::Result;
use clap::Args;
use std::path::{Path, PathBuf};

/// `deasim rank`.
#[derive(Debug, Args)]
pub struct RankArgs {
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

/// Ranks, writes the files (and figures), prints the top 10.
pub fn run(args: &RankArgs) -> Result<()> {
    let settings = args.design.settings()?;
    let format = args.format.with_svg();
    let records = deasim_study::cases::read_cases(&args.cases)?;
    deasim_study::cases::check_modulator(&records, args.modulator)?;
    let rows = deasim_study::cases::design_rows(&records, args.modulator);
    let ranking = deasim::ranking::rank(&rows, &settings)?;
    check_input_outside(&args.cases, &args.out)?;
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
    print!("{}", terminal::ranking_table(&ranking, 10));
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    println!("wrote {}", names.join(", "));
    Ok(())
}

/// Refuses an `--out` folder that holds the input file (`--force` would remove it).
fn check_input_outside(input: &Path, out: &Path) -> Result<()> {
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
