//! `deasim bifurcation`: the regime and the stroboscopic samples of a case over one
//! varied key (the library's [`deasim::analysis::bifurcation`]), with its files
//! ([`deasim_study::regime_files`]) and its figure.
//!
//! The helpers shared with `regime-map` (reading an axis, the warnings of every
//! point, the summary lines) are here too.

use crate::args::SimulateArgs;
use crate::terminal;
use anyhow::Result;
use clap::Args;
use deasim::analysis::bifurcation::{self, Axis, Spacing};
use deasim::run::case::Case;
use deasim::run::case::{CaseBuilder, Warning};
use deasim::run::regime::RegimeAnalysis;
use deasim_study::regime_files::RegimeCount;
use std::time::{Duration, Instant};

/// `deasim bifurcation`.
#[derive(Debug, Args)]
pub struct BifurcationArgs {
    /// The case key varied: a number the regime depends on (voltage, frequency,
    /// thickness, length, prestretch, prestretch_y, damping_ratio,
    /// damping_coefficient, duration, rtol, atol).
    #[arg(long, value_name = "KEY")]
    pub vary: String,
    /// The first value of KEY (units accepted: 1kV, 0.2mm, 5Hz).
    #[arg(long, allow_hyphen_values = true)]
    pub from: String,
    /// The last value of KEY.
    #[arg(long, allow_hyphen_values = true)]
    pub to: String,
    /// Number of values (2 to 100000).
    #[arg(long)]
    pub points: usize,
    /// Spacing of the values: linear or log.
    #[arg(long, default_value = "linear")]
    pub scale: String,
    /// Stroboscopic samples (one a drive period) kept per point: the last P.
    #[arg(long, default_value_t = 64, value_name = "P")]
    pub periods: usize,
    /// Also draw bifurcation.svg (stroboscopic λ and λ₁ against KEY, by regime).
    #[arg(long)]
    pub plot: bool,
    /// Image format of the figure: svg, png or both (SVG is always written).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    pub format: deasim_plot::plot::Format,
    /// Replace the results in a non-empty --out.
    #[arg(long)]
    pub force: bool,
    /// The case: every `simulate` flag except the varied key's own (refused); the
    /// duration defaults to max(5 s, 3/f) at each point. --out is the folder for
    /// bifurcation.csv, bifurcation_points.csv and bifurcation.json; --json prints
    /// the record of bifurcation.json instead of the summary.
    #[command(flatten)]
    pub case: SimulateArgs,
}

/// The axis of the options `--<what>`, `--<what>-from`/`-to`, … (`vary`, `x`, `y`):
/// the key checked (not also given as its own flag), the ends read in its unit, the
/// values spaced.
pub(crate) fn axis(
    args: &SimulateArgs,
    what: &str,
    key: &str,
    (from_flag, from): (&str, &str),
    (to_flag, to): (&str, &str),
    points: usize,
    scale: &str,
) -> Result<Axis> {
    let def = bifurcation::sweep_key(what, key)?;
    // One quantity, however spelt: `--film-voltage` sets what `--vary voltage` varies.
    let same = |k: &str| {
        deasim::run::case::keys::quantity(k) == deasim::run::case::keys::quantity(def.name)
    };
    if let Some((k, v)) = args.pairs().into_iter().find(|(k, _)| same(k)) {
        let flag = deasim::run::case::keys::find(k).map_or(k, |d| d.flag);
        anyhow::bail!(deasim::Error::invalid(
            k,
            v,
            &format!(
                "--{what} {} varies it from --{from_flag} to --{to_flag}: remove --{flag} {v}",
                def.name
            ),
        ));
    }
    let spacing: Spacing = scale.parse()?;
    let a = bifurcation::parse_bound(def, from_flag, from)?;
    let b = bifurcation::parse_bound(def, to_flag, to)?;
    Ok(Axis::new(def.name, a, b, points, spacing)?)
}

/// The plausibility warnings of every point, each once; a varied key's warnings
/// suggest no unit (its ends were read with theirs).
pub(crate) fn warnings(builder: &CaseBuilder, cases: &[Case], axes: &[&Axis]) -> Vec<Warning> {
    let mut out: Vec<Warning> = Vec::new();
    for c in cases {
        for mut w in builder.plausibility(c) {
            if axes.iter().any(|a| a.key.name == w.key) {
                w.suggestion = None;
            }
            if !out.iter().any(|o| o.key == w.key && o.message == w.message) {
                out.push(w);
            }
        }
    }
    out
}

/// Runs `cases` with a progress bar; returns the results and the time taken.
pub(crate) fn analyse(
    cases: &[Case],
    quiet: bool,
) -> deasim::Result<(Vec<deasim::Result<RegimeAnalysis>>, Duration)> {
    let bar = terminal::progress_bar(cases.len(), "regimes", quiet);
    let start = Instant::now();
    let results = bifurcation::analyse_cases(cases, &|| bar.inc(1));
    bar.finish_and_clear();
    Ok((results?, start.elapsed()))
}

/// "80 periodic, 30 chaotic, 10 quasi-periodic".
pub(crate) fn counts_line(counts: &[RegimeCount]) -> String {
    counts
        .iter()
        .map(|c| format!("{} {}", c.points, c.regime.replace('_', "-")))
        .collect::<Vec<_>>()
        .join(", ")
}

/// "8 kV – 10 kV", or "8 kV" for one value.
pub(crate) fn range(axis: &Axis, a: f64, b: f64) -> String {
    if a == b {
        show(axis, a)
    } else {
        format!("{} – {}", show(axis, a), show(axis, b))
    }
}

/// A value of `axis` for people: `8.4 kV`, `0.2 mm`, `1.2`.
pub(crate) fn show(axis: &Axis, v: f64) -> String {
    let unit = axis.key.unit;
    if unit == "—" || unit.contains('/') {
        let n = deasim::base::error::number(v);
        if unit == "—" {
            n
        } else {
            format!("{n} {unit}")
        }
    } else {
        terminal::si(v, unit)
    }
}

/// "points on 2 threads in 1 min 35 s".
pub(crate) fn timing(d: Duration) -> String {
    let s = d.as_secs_f64();
    let t = if s >= 60.0 {
        format!("{} min {:.0} s", (s / 60.0).floor(), s % 60.0)
    } else if s >= 1.0 {
        format!("{s:.1} s")
    } else {
        format!("{:.0} ms", 1e3 * s)
    };
    let n = bifurcation::threads();
    format!("{t} on {n} thread{}", if n == 1 { "" } else { "s" })
}

/// The failed points' errors, the first few.
pub(crate) fn failures(
    results: &[deasim::Result<RegimeAnalysis>],
    at: impl Fn(usize) -> String,
) -> Vec<String> {
    let bad: Vec<String> = results
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.as_ref().err().map(|e| format!("{}: {e}", at(i))))
        .collect();
    let n = bad.len();
    let mut shown: Vec<String> = bad.into_iter().take(3).collect();
    if n > 3 {
        shown.push(format!("… and {} more (see the note column)", n - 3));
    }
    shown
}

/// Checks everything, runs the points, writes the files (and the figure), prints
/// the summary. Nothing is written for bad input.
pub fn run(args: &BifurcationArgs) -> Result<()> {
    let builder = args.case.case_builder()?;
    let axis = axis(
        &args.case,
        "vary",
        &args.vary,
        ("from", &args.from),
        ("to", &args.to),
        args.points,
        &args.scale,
    )?;
    let cases = bifurcation::grid_cases(&builder, std::slice::from_ref(&axis))?;
    deasim_study::regime_files::check_bifurcation(&cases, args.periods)?;
    terminal::print_warnings(&warnings(&builder, &cases, &[&axis]));
    terminal::announce_points(&cases, deasim::analysis::bifurcation::threads())?;
    let format = args.format.with_svg();
    let out = args.case.out_dir("out/bifurcation");
    let rd = deasim_study::folder::ResultDir::open(
        &out,
        deasim_study::folder::IfExists::from_force(args.force),
        deasim_study::folder::Writer::Bifurcation,
    )?;
    let (results, took) = analyse(&cases, args.case.json)?;
    let (mut files, record) = deasim_study::regime_files::write_bifurcation(
        &out,
        &cases[0],
        &axis,
        &results,
        args.periods,
    )?;
    if args.plot {
        files.extend(deasim_plot::figures::bifurcation_figure(&out, format)?);
    }
    rd.finish()?;
    if args.case.json {
        println!("{}", serde_json::to_string_pretty(&record)?);
        return Ok(());
    }
    let last = axis.values[axis.values.len() - 1];
    println!(
        "bifurcation of {} from {} to {} ({} points, {} scale; up to the last {} drive periods of each run kept)",
        axis.key.name,
        show(&axis, axis.values[0]),
        show(&axis, last),
        axis.values.len(),
        axis.spacing.name(),
        args.periods
    );
    println!("  regimes: {}", counts_line(&record.regimes));
    if record.chaotic_ranges.is_empty() {
        println!("  no chaos found");
    } else {
        let ranges: Vec<String> = record
            .chaotic_ranges
            .iter()
            .map(|[a, b]| range(&axis, *a, *b))
            .collect();
        println!("  chaotic at {} = {}", axis.key.name, ranges.join(", "));
    }
    for f in failures(&results, |i| {
        format!("{} = {}", axis.key.name, show(&axis, axis.values[i]))
    }) {
        println!("  failed: {f}");
    }
    println!("  {} points in {}", cases.len(), timing(took));
    for f in &files {
        println!("  wrote {}", f.display());
    }
    Ok(())
}
