//! The manual's figures of "Where it fails" (docs/limits.md): a step just below and just above the
//! dynamic pull-in of a neo-Hookean film, and the RC roll-off of a frequency sweep
//! behind a source resistance against the low-pass prediction.
//!
//! `cargo run --release -p deasim-plot --example failure_figures -- docs/figures`

use deasim::analysis::response::{frequency_response, linear_frequencies};
use deasim::physics::drive::{Drive, Waveform};
use deasim::run::case::Case;
use deasim::run::simulate::simulate;
use deasim_plot::plot::{Figure, Format, Lines, Panel, Series, Style};
use std::path::PathBuf;

fn series(label: &str, color: usize, x: Vec<f64>, y: Vec<f64>, style: Style) -> Series {
    Series {
        label: label.into(),
        color,
        x,
        y,
        style,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "docs/figures".into()),
    );
    std::fs::create_dir_all(&out)?;

    // 1. Steps below and above the dynamic pull-in (examples/nh.toml, λp = 1).
    let nh = deasim::physics::material::Material::from_toml_str(
        &std::fs::read_to_string("examples/nh.toml")?,
        "nh",
    )?;
    let mut base = Case::paper_baseline();
    base.material = nh;
    base.prestretch = 1.0;
    base.duration = 0.2;
    base.lyapunov = deasim::run::regime::LyapunovMode::Off;
    let model = base.model()?;
    let vd = model
        .dynamic_pull_in_voltage()
        .ok_or("no dynamic pull-in")?;
    let barrier = model.dynamic_pull_in().ok_or("no dynamic pull-in")?.lambda;
    let mut curves = Vec::new();
    for (i, v) in [14.0e3, 14.4e3].into_iter().enumerate() {
        let mut c = base.clone();
        c.drive = Drive::new(Waveform::Dc, v, 10.0)?;
        let sim = simulate(&c)?;
        let tail = if sim.status.is_ok() {
            "survives".to_string()
        } else {
            format!("pulls in ({})", sim.status.name())
        };
        curves.push(series(
            &format!("step {:.1} kV: {tail}", v / 1e3),
            i,
            sim.trajectory.time.clone(),
            sim.trajectory.lambda.clone(),
            Style::Solid,
        ));
    }
    curves.push(series(
        &format!("barrier λ* = {barrier:.4}, V_d = {:.2} kV", vd / 1e3),
        7,
        vec![0.0, 0.2],
        vec![barrier, barrier],
        Style::Dashed,
    ));
    let lines = Lines {
        caption: "Step below and above the dynamic pull-in".into(),
        x_label: "time t (s)".into(),
        y_label: "thickness stretch λ".into(),
        series: curves,
        x_range: Some((0.0, 0.2)),
        ordered_x: true,
        ..Default::default()
    };
    let mut fig = Figure::single(
        "neo-Hookean film (μ = 20 kPa), λp = 1, undamped",
        Panel::Lines(lines),
    );
    fig.panel_size = (900, 720);
    for p in fig.save(&out.join("dynamic_pull_in"), Format::Both)? {
        println!("wrote {}", p.display());
    }

    // 2. The RC roll-off of a frequency sweep (VHB4910 baseline, ζ = 0.05, 1 kV).
    let mut ideal = Case::paper_baseline();
    ideal.damping_ratio = 0.05;
    ideal.drive = Drive::new(Waveform::Sine, 1e3, 10.0)?;
    ideal.lyapunov = deasim::run::regime::LyapunovMode::Off;
    let freqs = linear_frequencies(20.0, 400.0, 96)?;
    let a = frequency_response(&ideal, &freqs, 60.0)?;
    let mut curves = vec![series(
        "ideal source (R = 0)",
        0,
        freqs.clone(),
        a.up.iter().map(|p| p.amplitude).collect(),
        Style::Solid,
    )];
    for (i, r) in [1e6, 1e7].into_iter().enumerate() {
        let mut c = ideal.clone();
        c.circuit.source_resistance = r;
        let b = frequency_response(&c, &freqs, 60.0)?;
        let rest = 1.0 / (c.prestretch * c.prestretch);
        let cap = deasim::physics::circuit::capacitance(
            c.material.permittivity(),
            c.geometry.half_length(),
            c.geometry.half_thickness(),
            rest,
        );
        let tau = r * cap;
        curves.push(series(
            &format!("R = {} MΩ, RC = {:.2} ms", r / 1e6, tau * 1e3),
            i + 1,
            freqs.clone(),
            b.up.iter().map(|p| p.amplitude).collect(),
            Style::Solid,
        ));
        let w = |f: f64| 2.0 * std::f64::consts::PI * f * tau;
        // The prediction at every sixth frequency, as markers over the curves.
        let every: Vec<&deasim::analysis::response::ResponsePoint> =
            a.up.iter().step_by(6).collect();
        curves.push(series(
            if i == 0 {
                "ideal × 1/(1 + (ωRC)²)"
            } else {
                ""
            },
            7,
            every.iter().map(|p| p.drive_frequency_hz).collect(),
            every
                .iter()
                .map(|p| p.amplitude / (1.0 + w(p.drive_frequency_hz).powi(2)))
                .collect(),
            Style::Markers,
        ));
    }
    let lines = Lines {
        caption: "RC roll-off of the frequency response".into(),
        x_label: "drive frequency f (Hz); response at 2f".into(),
        y_label: "steady amplitude As".into(),
        series: curves,
        log_y: true,
        x_range: Some((20.0, 400.0)),
        ordered_x: true,
        ..Default::default()
    };
    let mut fig = Figure::single(
        "VHB4910, λp = 1.6, 1 kV sine, ζ = 0.05, source resistance R",
        Panel::Lines(lines),
    );
    fig.panel_size = (900, 720);
    for p in fig.save(&out.join("rc_rolloff"), Format::Both)? {
        println!("wrote {}", p.display());
    }
    Ok(())
}
