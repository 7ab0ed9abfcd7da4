//! The figures of one `simulate` run, drawn from its `trajectory.csv` (t, λ, dλ/dt,
//! voltage), `spectrum.csv` (the amplitude spectrum of λ over the steady part) and
//! `indicators.json` (the resolved case for the title, the dominant frequency and the
//! spectral peaks): the time response λ(t) with the drive voltage V0·w(t) on a
//! second axis, its early transient, its steady-state detail, the phase portrait
//! (dλ/dt against λ) and the spectrum with its peaks marked.

use super::read::{read_columns, read_json};
use super::{facts_title, series, spectrum_top, PlotOptions};
use crate::plot::{Figure, Lines, Mark, Panel};
use crate::Result;
use deasim_study::figure_data::{response_period, steady_window, TRANSIENT_WINDOW};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The figures of one `simulate` run in `dir`: `time`, `transient`, `steady`,
/// `phase` and `spectrum` (.svg and/or .png).
pub fn simulation_figures(dir: &Path, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    let tr = read_columns(
        &dir.join("trajectory.csv"),
        &["t", "lambda", "dlambda_dt", "voltage"],
    )?;
    let sp = read_columns(&dir.join("spectrum.csv"), &["frequency_hz", "amplitude"])?;
    let info = read_json(&dir.join("indicators.json"))?;
    let facts = facts_title(&info, &[]);
    let (t, lambda, rate, volt) = (&tr[0], &tr[1], &tr[2], &tr[3]);
    let end = t.last().copied().unwrap_or(0.0);
    let start = t.first().copied().unwrap_or(0.0);
    let lam = |c: usize| series("λ", c, t.clone(), lambda.clone());
    let volt_kv: Vec<f64> = volt.iter().map(|v| v / 1e3).collect();
    let mut files = Vec::new();
    let time = Lines {
        caption: format!("Time response over {} s", crate::plot::tick(end - start)),
        x_label: "t (s)".into(),
        y_label: "thickness stretch λ".into(),
        series: vec![lam(0)],
        secondary: opts.voltage_trace.then(|| {
            (
                "V0·w(t) (kV)".to_string(),
                series("voltage", 7, t.clone(), volt_kv),
            )
        }),
        ordered_x: true,
        ..Default::default()
    };
    files.extend(Figure::single(&facts, Panel::Lines(time)).save(&dir.join("time"), opts.format)?);
    let detail = |caption: String, from: f64, to: f64| Lines {
        caption,
        x_label: "t (s)".into(),
        y_label: "thickness stretch λ".into(),
        series: vec![lam(0)],
        x_range: Some((from, to)),
        ordered_x: true,
        ..Default::default()
    };
    let tw = TRANSIENT_WINDOW.min(end - start);
    files.extend(
        Figure::single(
            &facts,
            Panel::Lines(detail(
                format!("Early transient (first {} s)", crate::plot::tick(tw)),
                start,
                start + tw,
            )),
        )
        .save(&dir.join("transient"), opts.format)?,
    );
    let case = info.get("case");
    let drive = case
        .filter(|c| c.get("waveform").and_then(Value::as_str) != Some("dc"))
        .and_then(|c| c.get("frequency_hz"))
        .and_then(Value::as_f64);
    let dominant = info.get("dominant_frequency_hz").and_then(Value::as_f64);
    let sw = steady_window(opts.steady_window, response_period(dominant, drive)).min(end - start);
    files.extend(
        Figure::single(
            &facts,
            Panel::Lines(detail(
                format!("Steady-state detail (last {} s)", crate::plot::tick(sw)),
                end - sw,
                end,
            )),
        )
        .save(&dir.join("steady"), opts.format)?,
    );
    let phase = Lines {
        caption: "Phase portrait".into(),
        x_label: "λ".into(),
        y_label: "dλ/dt (1/s)".into(),
        series: vec![series("", 0, lambda.clone(), rate.clone())],
        ..Default::default()
    };
    files
        .extend(Figure::single(&facts, Panel::Lines(phase)).save(&dir.join("phase"), opts.format)?);
    let peaks: Vec<(f64, f64)> = info
        .get("spectrum_peaks")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|p| {
                    Some((
                        p.get("frequency_hz")?.as_f64()?,
                        p.get("amplitude")?.as_f64()?,
                    ))
                })
                .take(4)
                .collect()
        })
        .unwrap_or_default();
    let top = spectrum_top(
        peaks.iter().map(|p| p.0),
        sp[0].last().copied().unwrap_or(1.0),
    );
    let spectrum = Lines {
        caption: "Amplitude spectrum of λ(t) (steady part)".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "amplitude of λ".into(),
        series: vec![series("", 0, sp[0].clone(), sp[1].clone())],
        log_y: opts.log_spectrum,
        marks: peaks
            .iter()
            .map(|&(f, a)| Mark {
                x: f,
                y: a,
                text: format!(" {} Hz", crate::plot::tick(f)),
                color: 3,
            })
            .collect(),
        x_range: Some((0.0, top)),
        ordered_x: true,
        ..Default::default()
    };
    files.extend(
        Figure::single(&facts, Panel::Lines(spectrum)).save(&dir.join("spectrum"), opts.format)?,
    );
    Ok(files)
}
