//! `deasim envelope`: the failure envelope of a material in the (λₚ, V₀) plane (the
//! library's [`deasim::physics::envelope::envelope`]) with its files
//! ([`deasim_study::envelope_files`]) and its figure.

use crate::terminal;
use anyhow::{Context, Result};
use clap::Args;
use deasim::base::units::{parse_quantity, Dimension};
use std::path::PathBuf;

/// `deasim envelope`.
#[derive(Debug, Args)]
pub struct EnvelopeArgs {
    /// Material: preset name or material TOML file (its breakdown_field,
    /// breakdown_field_exponent and rupture_stretch are the limits). [default: VHB4910]
    #[arg(long)]
    pub material: Option<String>,
    /// dead-load or released. [default: dead-load]
    #[arg(long)]
    pub preload: Option<String>,
    /// Half-thickness H0 (voltages scale with it). [default: 1mm]
    #[arg(long, allow_hyphen_values = true)]
    pub thickness: Option<String>,
    /// Thickness 2H0 of the whole film before pre-stretch (instead of --thickness).
    /// [default: 2mm]
    #[arg(long, allow_hyphen_values = true, conflicts_with = "thickness")]
    pub film_thickness: Option<String>,
    /// Pre-stretches λp, FROM..TO (>= 1).
    #[arg(long, default_value = "1..4", allow_hyphen_values = true)]
    pub prestretch_range: String,
    /// Number of pre-stretches (2 to 2000).
    #[arg(long, default_value_t = 61)]
    pub points: usize,
    /// Voltages V0 (one-eighth model), FROM..TO; a limit beyond TO is not reported.
    #[arg(long, default_value = "0..30kV", allow_hyphen_values = true)]
    pub voltage_range: String,
    /// Breakdown field E_B0 (true field; units: 30MV/m, 30V/um), instead of the
    /// material's.
    #[arg(long, allow_hyphen_values = true)]
    pub breakdown_field: Option<String>,
    /// k of E_B = E_B0·λ^(−k) (λ the thickness stretch), instead of the material's.
    #[arg(long, allow_hyphen_values = true)]
    pub breakdown_field_exponent: Option<String>,
    /// Rupture stretch (in-plane), instead of the material's.
    #[arg(long, allow_hyphen_values = true)]
    pub rupture_stretch: Option<String>,
    /// Folder for envelope.csv and envelope.json. [default: out/envelope]
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace the results in a non-empty --out.
    #[arg(long)]
    pub force: bool,
    /// Also draw envelope.svg.
    #[arg(long)]
    pub plot: bool,
    /// Image format of the figure: svg, png or both (SVG is always written).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    pub format: deasim_plot::plot::Format,
    /// Print envelope.csv's rows as JSON instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// `FROM..TO` as two SI values of `dim`.
fn range(name: &str, text: &str, dim: Dimension) -> Result<(f64, f64)> {
    let (a, b) = text.split_once("..").ok_or_else(|| {
        deasim::Error::invalid(name, text, "expected FROM..TO, e.g. 1..4 or 0..30kV")
    })?;
    // A unit on TO alone applies to FROM too (0..30kV).
    let unit: String = b
        .trim()
        .trim_start_matches(|c: char| c.is_ascii_digit() || "+-.eE".contains(c))
        .to_string();
    let a = a.trim();
    let a = if !a.is_empty() && a.chars().all(|c| c.is_ascii_digit() || "+-.eE".contains(c)) {
        format!("{a}{unit}")
    } else {
        a.to_string()
    };
    let from = parse_quantity(name, &a, dim)?;
    let to = parse_quantity(name, b, dim)?;
    if to <= from {
        anyhow::bail!(deasim::Error::invalid(
            name,
            text,
            "TO must be larger than FROM"
        ));
    }
    Ok((from, to))
}

/// Checks everything, computes the envelope, writes its files (and the figure) and
/// prints the summary. Nothing is written for bad input.
pub fn run(args: &EnvelopeArgs) -> Result<()> {
    use deasim::run::case::{CaseBuilder, RawValue};
    let mut b = CaseBuilder::new();
    for (k, v) in [
        ("material", &args.material),
        ("thickness", &args.thickness),
        ("film_thickness", &args.film_thickness),
        ("preload", &args.preload),
    ] {
        if let Some(v) = v {
            b.set(k, &RawValue::Text(v.clone()), None)?;
        }
    }
    let case = b.build()?;
    let (lp0, lp1) = range(
        "prestretch-range",
        &args.prestretch_range,
        Dimension::Dimensionless,
    )?;
    let (v0, v1) = range("voltage-range", &args.voltage_range, Dimension::Voltage)?;
    let number = |name: &str, v: &Option<String>, dim| -> Result<Option<f64>> {
        v.as_deref()
            .map(|t| parse_quantity(name, t, dim))
            .transpose()
            .map_err(Into::into)
    };
    let limits = deasim_study::envelope_files::LimitOverrides {
        breakdown_field: number("breakdown-field", &args.breakdown_field, Dimension::Field)?,
        breakdown_field_exponent: number(
            "breakdown-field-exponent",
            &args.breakdown_field_exponent,
            Dimension::Dimensionless,
        )?,
        rupture_stretch: number(
            "rupture-stretch",
            &args.rupture_stretch,
            Dimension::Dimensionless,
        )?,
    };
    let spec = deasim_study::envelope_files::EnvelopeSpec::new(
        &case,
        (lp0, lp1),
        args.points,
        (v0, v1),
        limits,
    )?;
    let rows = spec.compute().context("computing the envelope")?;
    let (material, h0) = (&spec.material, spec.half_thickness);
    let limits = material.limits();
    let format = args.format.with_svg();
    let out = args.out.clone().unwrap_or_else(|| "out/envelope".into());
    let rd = deasim_study::folder::ResultDir::open(
        &out,
        deasim_study::folder::IfExists::from_force(args.force),
        deasim_study::folder::Writer::Envelope,
    )?;
    let mut files = spec.write(&out, &rows)?;
    if args.plot {
        files.extend(deasim_plot::figures::envelope_figure(&out, format)?);
    }
    rd.finish()?;
    if args.json {
        let records: Vec<_> = rows
            .iter()
            .map(deasim_study::envelope_files::EnvelopeRecord::from)
            .collect();
        println!("{}", serde_json::to_string_pretty(&records)?);
        return Ok(());
    }
    println!(
        "failure envelope of {} ({}, H0 = {}), λp {}..{} ({} points), V0 up to {} (2V0 across the film):",
        material.name(),
        case.preload,
        terminal::si(h0, "m"),
        lp0,
        lp1,
        rows.len(),
        terminal::si(v1, "V"),
    );
    let limit_note = match (limits.breakdown_field(), material.rupture_stretch()) {
        (None, None) => {
            "no breakdown field or rupture stretch given: pull-in and loss of tension only"
                .to_string()
        }
        (e, r) => format!(
            "breakdown field {}, rupture stretch {}",
            e.map_or("none".into(), |e| format!(
                "{} at λ = 1{}",
                terminal::si(e, "V/m"),
                if limits.breakdown_field_exponent() != 0.0 {
                    format!(", ×λ^(−{})", limits.breakdown_field_exponent())
                } else {
                    String::new()
                }
            )),
            r.map_or("none".into(), |r| format!("{r:.4}"))
        ),
    };
    println!("  limits: {limit_note}");
    let kv = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{:.3}", v / 1e3));
    println!(
        "  {:>6}  {:>28}  {:>36}",
        "λp", "slow ramp: pull-in breakdown rupture", "step: pull-in breakdown rupture tension"
    );
    let every = rows.len().div_ceil(13).max(1);
    for (i, r) in rows.iter().enumerate() {
        if i % every != 0 && i + 1 != rows.len() {
            continue;
        }
        println!(
            "  {:>6.3}  {:>8} {:>9} {:>8} kV  {:>8} {:>9} {:>8} {:>7} kV",
            r.prestretch,
            kv(r.static_pull_in_v),
            kv(r.static_breakdown_v),
            kv(r.static_rupture_v),
            kv(r.dynamic_pull_in_v),
            kv(r.step_breakdown_v),
            kv(r.step_rupture_v),
            kv(r.step_tension_loss_v),
        );
    }
    println!(
        "  (— : not reached below {}; every row is in envelope.csv)",
        terminal::si(v1, "V")
    );
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    println!("  wrote {}", names.join(", "));
    Ok(())
}
