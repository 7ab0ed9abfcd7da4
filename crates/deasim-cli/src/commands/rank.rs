//! `deasim rank`: ranks the cases of a study's cases.csv with the radar-chart design
//! method (the library's [`deasim::design::ranking`]), writes the ranking files and, with
//! `--plot`, the radar charts. With `--weight-samples`, `--weight-bounds` or
//! `--indicator-noise` it also runs the acceptability analysis
//! ([`deasim::design::acceptability`], SMAA): how often each value ranks first over weights
//! drawn uniformly from the simplex.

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
    /// Margins as a criterion: a case whose least failure margin (static or dynamic
    /// pull-in, breakdown, rupture; 1 − load/limit) is below this, or whose run
    /// crossed a limit (loss of tension included), scores 0 on every axis like a
    /// failed run. [default: off]
    #[arg(long, allow_hyphen_values = true)]
    min_margin: Option<f64>,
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
    #[command(flatten)]
    smaa: SmaaArgs,
}

/// The acceptability analysis (SMAA) of `rank`.
#[derive(Debug, Args)]
pub struct SmaaArgs {
    /// Also rank under N weight vectors drawn uniformly from the simplex (SMAA):
    /// writes acceptability.csv (each value's probability of ranking first, its
    /// mean rank and central weights), rank_acceptability.csv (its whole rank
    /// distribution) and acceptability.json [default with --weight-bounds or
    /// --indicator-noise: 10000].
    #[arg(long, value_name = "N")]
    weight_samples: Option<usize>,
    /// Seed of the weight (and noise) draws: the same seed gives the same numbers.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Bounds on the drawn weights (which sum to 1), e.g. As=0.1..0.5; an empty end
    /// is 0 or 1 (Mp=..0.3). Repeatable or comma-separated.
    #[arg(long, value_name = "NAME=LO..HI", action = clap::ArgAction::Append)]
    weight_bounds: Vec<String>,
    /// Relative Gaussian noise on every indicator in every draw, e.g. 0.05 (5 %):
    /// how much of the ranking survives measurement-level changes.
    #[arg(long, value_name = "SIGMA", allow_hyphen_values = true)]
    indicator_noise: Option<f64>,
}

impl SmaaArgs {
    /// The draw settings, or `None` when no SMAA flag is given.
    pub fn settings(&self) -> Result<Option<deasim::design::acceptability::SmaaSettings>> {
        if self.weight_samples.is_none()
            && self.weight_bounds.is_empty()
            && self.indicator_noise.is_none()
        {
            return Ok(None);
        }
        let s = deasim::design::acceptability::SmaaSettings::from_options(
            self.weight_samples,
            self.seed,
            &self.weight_bounds.join(","),
            self.indicator_noise,
        )?;
        Ok(Some(s))
    }
}

/// Ranks, writes the files (and figures), prints the top 10.
pub fn run(args: &RankArgs) -> Result<()> {
    let settings = args.design.settings()?;
    let smaa_settings = args.smaa.settings()?;
    let format = args.format.with_svg();
    if let Some(m) = args.min_margin {
        // The bound is checked before the file is read (no rows: only the check).
        deasim_study::cases::require_margin(&mut [], &[], m)?;
    }
    let records = deasim_study::cases::read_cases(&args.cases)?;
    deasim_study::cases::check_modulator(&records, args.modulator)?;
    let mut rows = deasim_study::cases::design_rows(&records, args.modulator);
    if let Some(m) = args.min_margin {
        let n = deasim_study::cases::require_margin(&mut rows, &records, m)?;
        eprintln!(
            "{n} of {} cases excluded by --min-margin {m} (a margin below it or a limit crossed)",
            rows.len()
        );
    }
    let ranking = deasim::design::ranking::rank(&rows, &settings)?;
    let smaa = smaa_settings
        .map(|s| deasim::design::acceptability::smaa(&rows, &settings, &s))
        .transpose()?;
    check_input_outside(&args.cases, &args.out)?;
    let rd = deasim_study::folder::ResultDir::open(
        &args.out,
        deasim_study::folder::IfExists::from_force(args.force),
        deasim_study::folder::Writer::Rank,
    )?;
    let mut files = deasim_study::ranking_files::write_ranking(&args.out, &ranking)?;
    if let Some(a) = &smaa {
        files.extend(deasim_study::acceptability_files::write_acceptability(
            &args.out, a, &settings,
        )?);
    }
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
    if let Some(a) = &smaa {
        print!("{}", terminal::acceptability_table(a, 3));
    }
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
