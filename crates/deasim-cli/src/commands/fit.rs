//! `deasim fit`: fits a hyperelastic law to measured stress–stretch curves (the
//! library's [`deasim::analysis::fitting`]), prints how good the fit is and writes a material
//! file every command accepts, with the fit's record, data and figure beside it.

use anyhow::{bail, Result};
use clap::Args;
use deasim::analysis::fitting::{fit, Curve, ErrorMeasure, Fit, FitSettings, Mode, ModelSpec};
use deasim::physics::material::{Material, VACUUM_PERMITTIVITY};
use deasim_study::fit_files::FitJson;
use std::fmt::Write as _;
use std::path::PathBuf;

/// `deasim fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// Uniaxial tension data: CSV with the header stretch,nominal_stress_pa (or _kpa, _mpa).
    #[arg(long, value_name = "FILE.csv")]
    uniaxial: Option<PathBuf>,
    /// Equibiaxial tension data (the DEA's own deformation), same format.
    #[arg(long, value_name = "FILE.csv")]
    equibiaxial: Option<PathBuf>,
    /// Pure shear (planar tension) data, same format.
    #[arg(long, value_name = "FILE.csv")]
    pure_shear: Option<PathBuf>,
    /// The law: neo-hookean, mooney-rivlin, yeoh, gent or ogden:N (N = 1…4).
    #[arg(long, default_value = "ogden:2")]
    model: String,
    /// The error measure: relative (each point alike) or absolute (stresses in Pa, scaled by the largest).
    #[arg(long, default_value = "relative")]
    error: String,
    /// Weights of the modes, e.g. `equibiaxial=2` (1 each by default; each mode counts as its weight whatever its number of points).
    #[arg(long, value_name = "MODE=W,...")]
    weights: Option<String>,
    /// Density of the film, kg/m³, for the material file.
    #[arg(long, allow_hyphen_values = true)]
    density: Option<f64>,
    /// Relative permittivity εr of the film, for the material file.
    #[arg(long, allow_hyphen_values = true)]
    relative_permittivity: Option<f64>,
    /// Vacuum permittivity ε0 of the material file, F/m [default: 8.8541878128e-12, CODATA].
    #[arg(long, allow_hyphen_values = true)]
    vacuum_permittivity: Option<f64>,
    /// The material's name [default: the file name of --out].
    #[arg(long)]
    name: Option<String>,
    /// The material file to write (NAME.toml); NAME.fit.json, NAME.fit.csv and NAME.fit_curve.csv go beside it.
    #[arg(long, value_name = "NAME.toml")]
    out: Option<PathBuf>,
    /// Replace the files of an earlier fit.
    #[arg(long)]
    force: bool,
    /// Also draw NAME.fit.svg (with --out): data and model per mode, with the relative residuals.
    #[arg(long)]
    plot: bool,
    /// Image format of the figure: svg, png or both (SVG is always written).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    format: deasim_plot::plot::Format,
    /// Print NAME.fit.json's record instead of the summary.
    #[arg(long)]
    json: bool,
}

/// The mode weights of `--weights`.
fn weights(spec: Option<&str>, curves: &[Curve]) -> Result<[f64; 3]> {
    let mut pairs = Vec::new();
    for part in spec
        .unwrap_or_default()
        .split(',')
        .filter(|p| !p.trim().is_empty())
    {
        let Some((k, v)) = part.split_once('=') else {
            bail!(deasim::Error::invalid(
                "weights",
                part,
                "expected MODE=WEIGHT, e.g. equibiaxial=2"
            ));
        };
        let w = v.trim().parse().map_err(|_| {
            deasim::Error::invalid("weights", v, "a weight is a finite number >= 0")
        })?;
        pairs.push((k.parse::<Mode>()?, w));
    }
    Ok(deasim::analysis::fitting::mode_weights(&pairs, curves)?)
}

/// Fits, writes, prints.
pub fn run(args: &FitArgs) -> Result<()> {
    let model: ModelSpec = args.model.parse()?;
    let error: ErrorMeasure = args.error.parse()?;
    let mut curves = Vec::new();
    for (mode, path) in [
        (Mode::Uniaxial, &args.uniaxial),
        (Mode::Equibiaxial, &args.equibiaxial),
        (Mode::PureShear, &args.pure_shear),
    ] {
        if let Some(p) = path {
            curves.push(Curve::from_csv_file(mode, p)?);
        }
    }
    if curves.is_empty() {
        bail!(deasim::Error::invalid(
            "data",
            "none",
            "give at least one of --uniaxial, --equibiaxial, --pure-shear (CSV: stretch,nominal_stress_pa)"
        ));
    }
    let mode_weights = weights(args.weights.as_deref(), &curves)?;
    // The material's other constants are checked before the fit runs.
    let electrical = match (args.density, args.relative_permittivity) {
        (Some(d), Some(e)) => Some((d, e)),
        (None, None) => None,
        (Some(d), None) => bail!(deasim::Error::invalid(
            "density",
            &d.to_string(),
            "a material needs --relative-permittivity too"
        )),
        (None, Some(e)) => bail!(deasim::Error::invalid(
            "relative_permittivity",
            &e.to_string(),
            "a material needs --density too"
        )),
    };
    if args.plot && args.out.is_none() {
        bail!(deasim::Error::invalid(
            "plot",
            "without --out",
            "the figure NAME.fit.svg is drawn beside the material file: give --out NAME.toml"
        ));
    }
    if args.out.is_some() && electrical.is_none() {
        bail!(deasim::Error::invalid(
            "out",
            &args.out.as_ref().map(|p| p.display().to_string()).unwrap_or_default(),
            "a material file needs --density and --relative-permittivity (the dynamics need ρ and ε)"
        ));
    }
    let name = args.name.clone().unwrap_or_else(|| {
        args.out
            .as_ref()
            .and_then(|p| p.file_stem())
            .map_or_else(|| "fitted".into(), |s| s.to_string_lossy().into_owned())
    });
    if let Some(out) = &args.out {
        let inputs: Vec<&std::path::Path> = [&args.uniaxial, &args.equibiaxial, &args.pure_shear]
            .into_iter()
            .flatten()
            .map(|p| p.as_path())
            .collect();
        deasim_study::fit_files::check_fit_paths(out, args.force, &inputs)?;
    }
    let settings = FitSettings {
        model,
        error,
        weights: mode_weights,
    };
    let f = fit(&curves, &settings)?;
    let material = electrical
        .map(|(d, e)| {
            Material::new(
                &name,
                d,
                e,
                args.vacuum_permittivity.unwrap_or(VACUUM_PERMITTIVITY),
                f.law.clone(),
            )
        })
        .transpose()?;
    let record = FitJson::new(&f, mode_weights, material.as_ref());
    let mut written = Vec::new();
    if let (Some(out), Some(m)) = (&args.out, &material) {
        let paths = deasim_study::fit_files::fit_paths(out);
        written.extend(deasim_study::fit_files::write_fit(
            out,
            &f,
            &curves,
            &record,
            m,
            "deasim fit",
        )?);
        if args.plot {
            written.extend(deasim_plot::figures::fit_figure(
                &paths[2],
                &paths[3],
                &format!("{name}: {model} fit"),
                args.format.with_svg(),
            )?);
        }
    }
    for w in &f.warnings {
        eprintln!("warning: {w}");
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&record)?);
    } else {
        print!("{}", summary(&f, &curves, &mode_weights, &written));
    }
    Ok(())
}

/// The printed summary of a fit.
fn summary(f: &Fit, curves: &[Curve], weights: &[f64; 3], written: &[PathBuf]) -> String {
    let mut s = String::new();
    let data: Vec<String> = curves
        .iter()
        .map(|c| {
            let w = weights[Mode::ALL.iter().position(|m| *m == c.mode).unwrap_or(0)];
            format!(
                "{} ({} points, λ {}–{}, weight {w})",
                c.mode.name(),
                c.stretch.len(),
                c.range().0,
                c.range().1
            )
        })
        .collect();
    let _ = writeln!(
        s,
        "deasim fit: {} to {}; {} error",
        f.model,
        data.join(", "),
        match f.error {
            ErrorMeasure::Relative => "relative",
            ErrorMeasure::Absolute => "absolute",
        }
    );
    let _ = writeln!(
        s,
        "  {:<14} {:>14} {:>12}  95 % interval",
        "parameter", "value", "std. error"
    );
    for p in &f.parameters {
        let unit = if p.name.starts_with("alpha") || p.name == "jlim" {
            ""
        } else {
            " Pa"
        };
        let _ = writeln!(
            s,
            "  {:<14} {:>14} {:>12}  [{:.5e}, {:.5e}]{unit}",
            p.name,
            format!("{:.6e}", p.value),
            format!("{:.2e}", p.standard_error),
            p.ci95[0],
            p.ci95[1]
        );
    }
    let _ = writeln!(
        s,
        "  small-strain shear modulus μ0 = {:.2} kPa",
        f.shear_modulus / 1e3
    );
    let _ = writeln!(
        s,
        "  {:<12} {:>6} {:>16} {:>9} {:>12} {:>10}",
        "mode", "points", "λ range", "R²", "RMS (kPa)", "RMS rel."
    );
    for m in &f.modes {
        let _ = writeln!(
            s,
            "  {:<12} {:>6} {:>16} {:>9.5} {:>12.3} {:>9.2} %",
            m.mode.name(),
            m.points,
            format!("{}–{}", m.range.0, m.range.1),
            m.r_squared,
            m.rms_pa / 1e3,
            100.0 * m.rms_relative
        );
    }
    let stab: Vec<String> = f
        .stability
        .iter()
        .map(|st| {
            let end = |lock: bool| if lock { " (lock)" } else { "" };
            format!(
                "{} λ ∈ [{:.3}{}, {:.3}{}]",
                st.mode.name(),
                st.stable_from,
                end(st.locks_below),
                st.stable_to,
                end(st.locks_above)
            )
        })
        .collect();
    let _ = writeln!(
        s,
        "  Drucker stability (dP/dλ > 0) on [0.2, 10]: {}",
        stab.join(", ")
    );
    let _ = writeln!(
        s,
        "  starts: {} of {} reached a stable law",
        f.starts.1, f.starts.0
    );
    if !written.is_empty() {
        let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        let _ = writeln!(s, "  wrote {}", names.join(", "));
    }
    s
}
