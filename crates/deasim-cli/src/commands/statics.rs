//! `deasim statics`: computes the static voltage–stretch curve, pull-in and natural
//! frequency (the library's [`deasim::physics::statics`]), with its files and its figure.

use crate::terminal;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
/// `deasim statics`.
pub struct StaticsArgs {
    /// Material: preset name or material TOML file. [default: VHB4910]
    #[arg(long)]
    pub material: Option<String>,
    /// Equi-biaxial pre-stretch ratio (>= 1). [default: 1.6]
    #[arg(long, allow_hyphen_values = true)]
    pub prestretch: Option<String>,
    /// Half-thickness H0. [default: 1mm]
    #[arg(long, allow_hyphen_values = true)]
    pub thickness: Option<String>,
    /// Thickness 2H0 of the whole film (instead of --thickness). [default: 2mm]
    #[arg(long, allow_hyphen_values = true)]
    pub film_thickness: Option<String>,
    /// Half-length L0 (enters the natural frequency). [default: 40mm]
    #[arg(long, allow_hyphen_values = true)]
    pub length: Option<String>,
    /// Side 2L0 of the whole film (instead of --length). [default: 80mm]
    #[arg(long, allow_hyphen_values = true)]
    pub film_length: Option<String>,
    /// Voltage V0 (one-eighth model) of the force–stroke line. [default: 10kV]
    #[arg(long, allow_hyphen_values = true)]
    pub voltage: Option<String>,
    /// Voltage 2V0 across the whole film (instead of --voltage). [default: 20kV]
    #[arg(long, allow_hyphen_values = true)]
    pub film_voltage: Option<String>,
    /// dead-load or released. [default: dead-load]
    #[arg(long)]
    pub preload: Option<String>,
    /// Write the whole curve to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub curve: Option<PathBuf>,
    /// Replace an existing --curve file that deasim wrote (never another file).
    #[arg(long, requires = "curve")]
    pub force: bool,
    /// Also draw the curve (needs --curve; written next to it as .svg/.png).
    #[arg(long, requires = "curve")]
    pub plot: bool,
    /// Image format of the figure: svg, png or both (SVG is always written).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    pub format: deasim_plot::plot::Format,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Computes and prints the statics of a design; writes the curve (and its figure).
pub fn run(args: &StaticsArgs) -> Result<()> {
    use deasim::run::case::{CaseBuilder, RawValue};
    let mut b = CaseBuilder::new();
    for (k, v) in [
        ("material", &args.material),
        ("prestretch", &args.prestretch),
        ("thickness", &args.thickness),
        ("film_thickness", &args.film_thickness),
        ("length", &args.length),
        ("film_length", &args.film_length),
        ("voltage", &args.voltage),
        ("film_voltage", &args.film_voltage),
        ("preload", &args.preload),
    ] {
        if let Some(v) = v {
            b.set(k, &RawValue::Text(v.clone()), None)?;
        }
    }
    let case = b.build()?;
    let format = args.format.with_svg();
    let model = case.model()?;
    let curve = model.static_curve(2000);
    let h0 = case.geometry.half_thickness();
    let peak = curve.peaks.first();
    // Every number printed is finite, or the design is refused before anything is
    // written (limits of the library keep this from happening; this is the last guard).
    let mut printed = vec![
        ("prestress", model.prestress()),
        ("natural frequency", model.natural_frequency_hz()),
    ];
    if let Some(p) = peak {
        printed.extend([
            ("critical field", p.field),
            ("critical voltage", p.field * h0),
        ]);
    }
    if let Some((what, x)) = printed.iter().find(|(_, x)| !x.is_finite()) {
        anyhow::bail!(deasim::Error::invalid(
            "statics",
            &format!("{what} = {x}"),
            "this design gives a result that is not a finite number; check the material and geometry"
        ));
    }
    terminal::print_warnings(&b.plausibility(&case));
    let v = deasim_study::records::StaticsJson::new(&case, &model, &curve);
    if let Some(path) = &args.curve {
        let bytes = deasim_study::records::static_curve_csv(&curve, h0)?;
        // Never over a user's file, nor a device, FIFO or folder given by mistake; an
        // earlier curve (its header line) with --force.
        let header = String::from_utf8_lossy(&bytes)
            .lines()
            .next()
            .unwrap_or("")
            .to_string();
        let inputs: Vec<&std::path::Path> = args
            .material
            .as_deref()
            .map(std::path::Path::new)
            .into_iter()
            .collect();
        deasim_study::folder::check_output_file(path, "--curve", args.force, &inputs, &|first| {
            first == header
        })?;
        deasim_study::folder::write_atomic(path, &bytes)?;
        if args.plot {
            deasim_plot::figures::statics_figure(
                path,
                &format!(
                    "{} at λp = {} ({})",
                    case.material.name(),
                    case.prestretch,
                    case.preload
                ),
                format,
            )?;
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        match peak {
            Some(p) => println!(
                "{} at λp = {} ({}): pull-in at E = {:.4e} V/m, V0 = {} ({} across the film), λ = {:.4} (in-plane {:.4}); natural frequency at 0 V {:.2} Hz",
                case.material.name(), case.prestretch, case.preload, p.field, terminal::si(p.field * h0, "V"), terminal::si(2.0 * p.field * h0, "V"), p.lambda, p.in_plane_stretch(), model.natural_frequency_hz()
            ),
            None => println!(
                "{} at λp = {} ({}): no static pull-in down to λ = {:.3e} (strain stiffening); natural frequency at 0 V {:.2} Hz",
                case.material.name(), case.prestretch, case.preload, 1e-3 * model.rest_stretch(), model.natural_frequency_hz()
            ),
        }
        let fs = &v.force_stroke;
        println!(
            "force–stroke line at V0 = {} ({} across the film), whole film: blocked force {} per edge, free stroke {} per edge",
            terminal::si(fs.voltage_v, "V"),
            terminal::si(fs.film_voltage_v, "V"),
            terminal::si(fs.blocked_force_n, "N"),
            fs.free_stroke_m.map_or_else(|| "— (past static pull-in)".to_string(), |u| terminal::si(u, "m"))
        );
        match model.dynamic_pull_in() {
            Some(d) => println!(
                "dynamic pull-in of a step from the pre-stretched state: V0 = {} ({} across the film), E = {:.4e} V/m, barrier at λ = {:.4} (energy method, undamped)",
                terminal::si(d.field * h0, "V"), terminal::si(2.0 * d.field * h0, "V"), d.field, d.lambda
            ),
            None => println!(
                "no dynamic pull-in of a step from the pre-stretched state (the film stiffens before any barrier)"
            ),
        }
    }
    Ok(())
}
