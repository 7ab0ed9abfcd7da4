//! `deasim statics`: the static voltage–stretch curve, pull-in and natural frequency
//! (the library's [`deasim::statics`]), its files and its figure.

use crate::cli::StaticsArgs;
use crate::tables;
use anyhow::Result;

/// Computes and prints the statics of a design; writes the curve (and its figure).
pub fn run(args: &StaticsArgs) -> Result<()> {
    use deasim::case::{CaseBuilder, RawValue};
    let mut b = CaseBuilder::new();
    for (k, v) in [
        ("material", &args.material),
        ("prestretch", &args.prestretch),
        ("thickness", &args.thickness),
        ("length", &args.length),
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
            ("critical voltage", 2.0 * p.field * h0),
        ]);
    }
    if let Some((what, x)) = printed.iter().find(|(_, x)| !x.is_finite()) {
        anyhow::bail!(deasim::Error::invalid(
            "statics",
            &format!("{what} = {x}"),
            "this design gives a result that is not a finite number; check the material and geometry"
        ));
    }
    tables::print_warnings(&b.plausibility(&case));
    let v = serde_json::json!({
        "material": case.material.name(),
        "prestretch": case.prestretch,
        "preload": case.preload.name(),
        "thickness_m": h0,
        "prestress_pa": model.prestress(),
        "has_instability": peak.is_some(),
        "critical_nominal_field_v_per_m": peak.map(|p| p.field),
        "critical_voltage_v": peak.map(|p| p.field * h0),
        "critical_lambda": peak.map(|p| p.lambda),
        "critical_in_plane_stretch": peak.map(|p| p.in_plane_stretch()),
        "valleys": curve.valleys.iter().map(|p| serde_json::json!({"nominal_field_v_per_m": p.field, "voltage_v": p.field * h0, "lambda": p.lambda})).collect::<Vec<_>>(),
        "natural_frequency_hz": model.natural_frequency_hz(),
        "rest_lambda": model.rest_stretch(),
    });
    if let Some(path) = &args.curve {
        // Replace a regular file only: never a device, FIFO or folder given by mistake.
        if let Ok(m) = std::fs::symlink_metadata(path) {
            if !m.is_file() {
                anyhow::bail!(deasim::Error::invalid(
                    "curve",
                    &path.display().to_string(),
                    "exists and is not a regular file: give a new file name or a CSV file to replace",
                ));
            }
        }
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record([
            "lambda",
            "in_plane_stretch",
            "nominal_field_v_per_m",
            "voltage_v",
            "stable",
        ])?;
        for p in &curve.points {
            w.write_record([
                format!("{:e}", p.lambda),
                format!("{:e}", 1.0 / p.lambda.sqrt()),
                format!("{:e}", p.field),
                format!("{:e}", p.field * h0),
                p.stable.to_string(),
            ])?;
        }
        deasim_study::folder::write_atomic(path, &w.into_inner().map_err(|e| e.into_error())?)?;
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
                case.material.name(), case.prestretch, case.preload, p.field, tables::si(p.field * h0, "V"), tables::si(2.0 * p.field * h0, "V"), p.lambda, p.in_plane_stretch(), model.natural_frequency_hz()
            ),
            None => println!(
                "{} at λp = {} ({}): no static pull-in down to λ = {:.3e} (strain stiffening); natural frequency at 0 V {:.2} Hz",
                case.material.name(), case.prestretch, case.preload, 1e-3 * model.rest_stretch(), model.natural_frequency_hz()
            ),
        }
    }
    Ok(())
}
