//! `deasim frequency-response`: steady amplitude against drive frequency, swept up
//! and down (the library's [`deasim::response`]), its files and its figure.

use crate::cli::FrequencyResponseArgs;
use crate::plot::Format;
use crate::{output, simulate_cmd};
use anyhow::Result;
use deasim::units::{parse_quantity, Dimension};

/// Runs the sweeps and writes frequency_response.csv/.json (and the figure).
pub fn run(args: &FrequencyResponseArgs) -> Result<()> {
    let case = simulate_cmd::build_case(&args.case)?;
    let format = args.format.parse::<Format>()?.with_svg();
    let from = parse_quantity("from", &args.from, Dimension::Frequency)?;
    let to = parse_quantity("to", &args.to, Dimension::Frequency)?;
    let freqs = deasim::response::linear_frequencies(from, to, args.points)?;
    output::check_output_dir(&args.case.out)?;
    let r = deasim::response::frequency_response(&case, &freqs, args.periods)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "drive_frequency_hz",
        "response_frequency_hz",
        "up_amplitude",
        "down_amplitude",
        "up_center",
        "down_center",
    ])?;
    for (u, d) in r.up.iter().zip(&r.down) {
        w.write_record([
            format!("{}", u.drive_frequency_hz),
            format!("{}", 2.0 * u.drive_frequency_hz),
            format!("{:e}", u.amplitude),
            format!("{:e}", d.amplitude),
            format!("{:e}", u.center),
            format!("{:e}", d.center),
        ])?;
    }
    std::fs::create_dir_all(&args.case.out)?;
    let path = args.case.out.join("frequency_response.csv");
    output::write_atomic(&path, &w.into_inner().map_err(|e| e.into_error())?)?;
    let peak = |v: &[deasim::response::ResponsePoint]| {
        v.iter()
            .filter(|p| p.ok)
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
            .map(|p| (p.drive_frequency_hz, p.amplitude))
    };
    let fnat = case.model()?.natural_frequency_hz();
    let v = serde_json::json!({
        "natural_frequency_hz": fnat,
        "expected_peak_drive_frequency_hz": fnat / 2.0,
        "up_peak": peak(&r.up).map(|(f, a)| serde_json::json!({"drive_frequency_hz": f, "response_frequency_hz": 2.0 * f, "amplitude": a})),
        "down_peak": peak(&r.down).map(|(f, a)| serde_json::json!({"drive_frequency_hz": f, "response_frequency_hz": 2.0 * f, "amplitude": a})),
        "file": path.display().to_string(),
        "case": output::case_json(&case),
    });
    let mut text = serde_json::to_string_pretty(&v)?;
    text.push('\n');
    output::write_atomic(
        &args.case.out.join("frequency_response.json"),
        text.as_bytes(),
    )?;
    let figures = if args.plot {
        crate::figures::frequency_response_figure(&args.case.out, format)?
    } else {
        Vec::new()
    };
    if args.case.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "frequency response ({} points, {}–{} Hz drive = {}–{} Hz response, since V² forces at 2f); linearised fn = {:.2} Hz → expected peak at f = {:.2} Hz",
            args.points, from, to, 2.0 * from, 2.0 * to, fnat, fnat / 2.0
        );
        for (name, p) in [("up", peak(&r.up)), ("down", peak(&r.down))] {
            if let Some((f, a)) = p {
                println!(
                    "  {name}-sweep peak: As = {a:.6} at f = {f:.2} Hz (response at {:.2} Hz)",
                    2.0 * f
                );
            }
        }
        println!("  wrote {}", path.display());
        for f in &figures {
            println!("  wrote {}", f.display());
        }
    }
    Ok(())
}
