//! `deasim frequency-response`: sweeps the drive frequency up and down and measures
//! the steady amplitude at each (the library's [`deasim::analysis::response`]), with its files
//! and its figure.

use crate::args::SimulateArgs;
use crate::terminal;
use anyhow::Result;
use clap::Args;
use deasim::base::units::{parse_quantity, Dimension};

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

/// Case keys that a sweep cannot honour, with why: refused rather than replaced.
/// Why each key of [`deasim::analysis::response::SWEEP_OWNED_KEYS`] is refused, in the flags' words.
fn refused_because(key: &str) -> &'static str {
    match key {
        "frequency" => "frequency-response sweeps the drive frequency (set --from, --to and --points); remove it",
        "duration" => "frequency-response runs --periods drive periods at each frequency, so the duration follows from them; remove it and set --periods",
        _ => "frequency-response computes no spectrum; remove it",
    }
}

/// Runs the sweeps and writes frequency_response.csv/.json (and the figure).
/// Everything is checked before the first run: nothing is written for bad input.
pub fn run(args: &FrequencyResponseArgs) -> Result<()> {
    let builder = args.case.case_builder()?;
    for key in deasim::analysis::response::SWEEP_OWNED_KEYS {
        let why = refused_because(key);
        if builder.is_set(key) {
            let given = args
                .case
                .pairs()
                .into_iter()
                .find(|(k, _)| *k == key)
                .map_or_else(
                    || "(set in the case file)".to_string(),
                    |(_, v)| v.to_string(),
                );
            anyhow::bail!(deasim::Error::invalid(key, &given, why));
        }
    }
    let case = builder.build()?;
    let format = args.format.with_svg();
    let from = parse_quantity("from", &args.from, Dimension::Frequency)?;
    let to = parse_quantity("to", &args.to, Dimension::Frequency)?;
    let freqs = deasim::analysis::response::linear_frequencies(from, to, args.points)?;
    // The output step is honoured when given (flag or case file), else period/200.
    let output_step = builder.is_set("output_step").then_some(case.output_step);
    deasim::analysis::response::check_sweep(&case, &freqs, args.periods, output_step)?;
    let mut warnings = builder.plausibility(&case);
    if to > deasim::run::case::PLAUSIBLE_MAX_FREQUENCY {
        warnings.push(deasim::run::case::Warning {
            key: "to",
            value: to,
            unit: "Hz",
            message: "the plausible range of a DEA drive frequency (at most 10 kHz)".into(),
            suggestion: None,
        });
    }
    terminal::print_warnings(&warnings);
    let out = args.case.out_dir("out/frequency-response");
    let rd = deasim_study::folder::ResultDir::open(
        &out,
        deasim_study::folder::IfExists::from_force(args.force),
        deasim_study::folder::Writer::FrequencyResponse,
    )?;
    let r = deasim::analysis::response::frequency_response_sampled(
        &case,
        &freqs,
        args.periods,
        output_step,
    )?;
    let (path, v) = deasim_study::records::write_frequency_response(
        &out,
        &case,
        &freqs,
        &r,
        args.periods,
        output_step,
    )?;
    let fnat = v.natural_frequency_hz;
    let peak = |v: &[deasim::analysis::response::ResponsePoint]| {
        v.iter()
            .filter(|p| p.ok)
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
            .map(|p| (p.drive_frequency_hz, p.amplitude))
    };
    let failed = |v: &[deasim::analysis::response::ResponsePoint]| -> Vec<deasim::analysis::response::ResponsePoint> {
        v.iter().filter(|p| !p.ok).copied().collect()
    };
    let figures = if args.plot {
        deasim_plot::figures::frequency_response_figure(&out, format)?
    } else {
        Vec::new()
    };
    rd.finish()?;
    if args.case.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "frequency response ({} points, {}–{} Hz drive = {}–{} Hz response, since V² forces at 2f); linearised fn = {:.2} Hz → expected peak at f = {:.2} Hz",
            args.points, from, to, 2.0 * from, 2.0 * to, fnat, fnat / 2.0
        );
        if let Some(fc) = v.rc_corner_drive_frequency_hz {
            println!(
                "  source resistance: RC corner at f = {fc:.2} Hz (film voltage down by √2, a small drive's As by 2)"
            );
        }
        for (name, sweep) in [("up", &r.up), ("down", &r.down)] {
            if let Some((f, a)) = peak(sweep) {
                println!(
                    "  {name}-sweep peak: As = {a:.6} at f = {f:.2} Hz (response at {:.2} Hz)",
                    2.0 * f
                );
            }
            let bad = failed(sweep);
            if !bad.is_empty() {
                println!("  {}", failure_summary(name, &bad, sweep.len()));
            }
        }
        if failed(&r.up).is_empty() && failed(&r.down).is_empty() {
            println!("  all {} points completed in both sweeps", freqs.len());
        }
        println!("  wrote {}", path.display());
        for f in &figures {
            println!("  wrote {}", f.display());
        }
    }
    Ok(())
}

/// "up-sweep: 3 of 51 points failed (collapsed at f = 150, 152, 154 Hz); …".
fn failure_summary(
    name: &str,
    bad: &[deasim::analysis::response::ResponsePoint],
    n: usize,
) -> String {
    let mut kinds: Vec<&str> = bad.iter().map(|p| p.status).collect();
    kinds.dedup();
    kinds.sort_unstable();
    kinds.dedup();
    let parts: Vec<String> = kinds
        .iter()
        .map(|k| {
            let fs: Vec<String> = bad
                .iter()
                .filter(|p| p.status == *k)
                .map(|p| format!("{}", p.drive_frequency_hz))
                .collect();
            let shown = if fs.len() > 6 {
                format!("{}, … ({} points)", fs[..6].join(", "), fs.len())
            } else {
                fs.join(", ")
            };
            format!("{k} at f = {shown} Hz")
        })
        .collect();
    format!(
        "{name}-sweep: {} of {n} points failed ({}): amplitude NaN, status in the file; the sweep restarts from rest after each",
        bad.len(),
        parts.join("; ")
    )
}
