//! `deasim regime-map`: the regime of a case over a grid of two varied keys (the
//! library's [`deasim::analysis::bifurcation`]), with its files
//! ([`deasim_study::regime_files`]) and its figure.

use super::bifurcation::{analyse, axis, counts_line, failures, range, show, timing, warnings};
use crate::args::SimulateArgs;
use crate::terminal;
use anyhow::Result;
use clap::Args;
use deasim::analysis::bifurcation;

/// `deasim regime-map`.
#[derive(Debug, Args)]
pub struct RegimeMapArgs {
    /// The case key along x: a number the regime depends on (voltage, frequency,
    /// thickness, length, prestretch, damping_ratio, …).
    #[arg(long, value_name = "KEY")]
    pub x: String,
    /// The first x value (units accepted: 1kV, 0.2mm, 5Hz).
    #[arg(long, allow_hyphen_values = true)]
    pub x_from: String,
    /// The last x value.
    #[arg(long, allow_hyphen_values = true)]
    pub x_to: String,
    /// Number of x values (2 or more; at most 10000 grid points in all).
    #[arg(long)]
    pub x_points: usize,
    /// Spacing of the x values: linear or log.
    #[arg(long, default_value = "linear")]
    pub x_scale: String,
    /// The case key along y.
    #[arg(long, value_name = "KEY")]
    pub y: String,
    /// The first y value.
    #[arg(long, allow_hyphen_values = true)]
    pub y_from: String,
    /// The last y value.
    #[arg(long, allow_hyphen_values = true)]
    pub y_to: String,
    /// Number of y values.
    #[arg(long)]
    pub y_points: usize,
    /// Spacing of the y values: linear or log.
    #[arg(long, default_value = "linear")]
    pub y_scale: String,
    /// Also draw regime_map.svg (the grid's cells coloured by regime).
    #[arg(long)]
    pub plot: bool,
    /// Image format of the figure: svg, png or both (SVG is always written).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    pub format: deasim_plot::plot::Format,
    /// Replace the results in a non-empty --out.
    #[arg(long)]
    pub force: bool,
    /// The case: every `simulate` flag except the two varied keys' own (refused);
    /// the duration defaults to max(5 s, 3/f) at each point. --out is the folder for
    /// regime_map.csv and regime_map.json; --json prints the record of
    /// regime_map.json instead of the summary.
    #[command(flatten)]
    pub case: SimulateArgs,
}

/// Checks everything, runs the grid, writes the files (and the figure), prints the
/// summary. Nothing is written for bad input.
pub fn run(args: &RegimeMapArgs) -> Result<()> {
    let builder = args.case.case_builder()?;
    let x = axis(
        &args.case,
        "x",
        &args.x,
        ("x-from", &args.x_from),
        ("x-to", &args.x_to),
        args.x_points,
        &args.x_scale,
    )?;
    let y = axis(
        &args.case,
        "y",
        &args.y,
        ("y-from", &args.y_from),
        ("y-to", &args.y_to),
        args.y_points,
        &args.y_scale,
    )?;
    let cases = bifurcation::grid_cases(&builder, &[x.clone(), y.clone()])?;
    terminal::print_warnings(&warnings(&builder, &cases, &[&x, &y]));
    terminal::announce_points(&cases, deasim::analysis::bifurcation::threads())?;
    let format = args.format.with_svg();
    let out = args.case.out_dir("out/regime-map");
    let rd = deasim_study::folder::ResultDir::open(
        &out,
        deasim_study::folder::IfExists::from_force(args.force),
        deasim_study::folder::Writer::RegimeMap,
    )?;
    let (results, took) = analyse(&cases, args.case.json)?;
    let (mut files, record) =
        deasim_study::regime_files::write_regime_map(&out, &cases[0], &x, &y, &results)?;
    if args.plot {
        files.extend(deasim_plot::figures::regime_map_figure(&out, format)?);
    }
    rd.finish()?;
    if args.case.json {
        println!("{}", serde_json::to_string_pretty(&record)?);
        return Ok(());
    }
    let ends = |a: &bifurcation::Axis| {
        format!(
            "{} {} – {} ({} {})",
            a.key.name,
            show(a, a.values[0]),
            show(a, a.values[a.values.len() - 1]),
            a.values.len(),
            a.spacing.name()
        )
    };
    println!(
        "regime map of {} × {}: {} points",
        ends(&x),
        ends(&y),
        cases.len()
    );
    println!("  regimes: {}", counts_line(&record.regimes));
    let ny = y.values.len();
    let at = |i: usize| {
        format!(
            "{} = {}, {} = {}",
            x.key.name,
            show(&x, x.values[i / ny]),
            y.key.name,
            show(&y, y.values[i % ny])
        )
    };
    let chaotic: Vec<usize> = results
        .iter()
        .enumerate()
        .filter(|(_, r)| matches!(r, Ok(a) if a.regime == deasim::run::regime::Regime::Chaotic))
        .map(|(i, _)| i)
        .collect();
    if chaotic.is_empty() {
        println!("  no chaos found");
    } else {
        // The bounding box of the chaotic cells, in both keys.
        let span = |v: &dyn Fn(usize) -> f64| {
            let (lo, hi) = chaotic
                .iter()
                .map(|&i| v(i))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            (lo, hi)
        };
        let (x0, x1) = span(&|i| x.values[i / ny]);
        let (y0, y1) = span(&|i| y.values[i % ny]);
        println!(
            "  chaotic in {} of {} cells, within {} = {} and {} = {}",
            chaotic.len(),
            cases.len(),
            x.key.name,
            range(&x, x0, x1),
            y.key.name,
            range(&y, y0, y1)
        );
    }
    for f in failures(&results, at) {
        println!("  failed: {f}");
    }
    println!("  {} points in {}", cases.len(), timing(took));
    for f in &files {
        println!("  wrote {}", f.display());
    }
    Ok(())
}
