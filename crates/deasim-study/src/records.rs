//! The records of one simulation: `trajectory.csv` (t, λ, λ̇, V and, for the 2-DOF
//! model, λ₁, λ₂), `spectrum.csv` (single-sided amplitude of λ − mean against
//! frequency) and `indicators.json` (the five indicators As, Mp, Ts, λmax, λmin, the
//! run's status, the linearised fₙ, and the resolved case in SI units, so that a run
//! can be repeated exactly).

use crate::error::{io, Error, Result};
use crate::folder::write_atomic;
use deasim::material::{ConstitutiveLaw, Hyperelastic, InvariantModel, Material};
use deasim::simulate::{Case, RunStatus, Simulation};
use serde_json::{json, Value};
use std::fs;
use std::path::{Path, PathBuf};

fn csv_bytes(header: &[&str], columns: &[&[f64]]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let bad = |e| Error::encode("a CSV file", e);
    w.write_record(header).map_err(bad)?;
    let rows = columns.first().map_or(0, |c| c.len());
    let mut record = Vec::with_capacity(columns.len());
    for i in 0..rows {
        record.clear();
        record.extend(columns.iter().map(|c| format!("{:e}", c[i])));
        w.write_record(&record).map_err(bad)?;
    }
    w.into_inner()
        .map_err(|e| Error::encode("a CSV file", e.into_error()))
}

/// Writes trajectory.csv, spectrum.csv and indicators.json into `dir`.
pub fn write_simulation(dir: &Path, case: &Case, sim: &Simulation) -> Result<Vec<PathBuf>> {
    fs::create_dir_all(dir).map_err(io("cannot create output folder", dir))?;
    let tr = &sim.trajectory;
    let mut written = Vec::new();
    let path = dir.join("trajectory.csv");
    let bytes = match &tr.in_plane {
        None => csv_bytes(
            &["t", "lambda", "dlambda_dt", "voltage"],
            &[&tr.time, &tr.lambda, &tr.dlambda_dt, &tr.voltage],
        )?,
        Some([l1, l2]) => csv_bytes(
            &[
                "t",
                "lambda",
                "dlambda_dt",
                "voltage",
                "lambda_1",
                "lambda_2",
            ],
            &[&tr.time, &tr.lambda, &tr.dlambda_dt, &tr.voltage, l1, l2],
        )?,
    };
    write_atomic(&path, &bytes)?;
    written.push(path);
    let path = dir.join("spectrum.csv");
    let (f, a) = sim.spectrum.as_ref().map_or((&[][..], &[][..]), |s| {
        (&s.frequencies[..], &s.amplitudes[..])
    });
    write_atomic(&path, &csv_bytes(&["frequency_hz", "amplitude"], &[f, a])?)?;
    written.push(path);
    let path = dir.join("indicators.json");
    let mut text = serde_json::to_string_pretty(&indicators_json(case, sim))
        .map_err(|e| Error::encode("indicators.json", e))?;
    text.push('\n');
    write_atomic(&path, text.as_bytes())?;
    written.push(path);
    Ok(written)
}

/// A material as JSON.
pub fn material_json(m: &Material) -> Value {
    let law = match m.law() {
        ConstitutiveLaw::Ogden(o) => json!({
            "model": "ogden",
            "mu": o.terms().iter().map(|t| t.mu).collect::<Vec<_>>(),
            "alpha": o.terms().iter().map(|t| t.alpha).collect::<Vec<_>>(),
        }),
        ConstitutiveLaw::Invariant(i) => match *i {
            InvariantModel::NeoHookean { shear_modulus } => {
                json!({"model": "neo-hookean", "shear_modulus": shear_modulus})
            }
            InvariantModel::MooneyRivlin { c10, c01 } => {
                json!({"model": "mooney-rivlin", "c10": c10, "c01": c01})
            }
            InvariantModel::Yeoh { c10, c20, c30 } => {
                json!({"model": "yeoh", "c10": c10, "c20": c20, "c30": c30})
            }
            InvariantModel::Gent {
                shear_modulus,
                jlim,
            } => json!({"model": "gent", "shear_modulus": shear_modulus, "jlim": jlim}),
            _ => json!({ "model": m.law().model_name() }),
        },
        _ => json!({ "model": m.law().model_name() }),
    };
    json!({
        "name": m.name(),
        "density": m.density(),
        "relative_permittivity": m.relative_permittivity(),
        "vacuum_permittivity": m.vacuum_permittivity(),
        "shear_modulus_pa": m.law().shear_modulus(),
        "law": law,
        "maxwell": m.maxwell().iter().map(|b| {
            let spring = match *b.spring() {
                InvariantModel::Gent { shear_modulus, jlim } => json!({"model": "gent", "shear_modulus": shear_modulus, "jlim": jlim}),
                s => json!({"model": s.name(), "shear_modulus": s.shear_modulus()}),
            };
            json!({"spring": spring, "relaxation_time_s": b.relaxation_time(), "viscosity_pa_s": b.viscosity()})
        }).collect::<Vec<_>>(),
    })
}

/// The resolved case as JSON (SI units), so a run can be repeated exactly.
pub fn case_json(case: &Case) -> Value {
    json!({
        "material": material_json(&case.material),
        "prestretch": case.prestretch,
        "length_m": case.geometry.half_length(),
        "thickness_m": case.geometry.half_thickness(),
        "voltage_v": case.drive.amplitude(),
        "frequency_hz": case.drive.frequency(),
        "waveform": case.drive.waveform().name(),
        "preload": case.preload.name(),
        "duration_s": case.duration,
        "output_step_s": case.output_step,
        "solver": case.solver.method.name(),
        "dt_s": case.solver.dt,
        "rtol": case.solver.rtol,
        "atol": case.solver.atol,
        "max_steps": case.solver.max_steps,
        "spectrum_window": case.spectrum_window.name(),
        "spectrum_start_s": case.spectrum_start,
        "damping_ratio": case.damping_ratio,
        "damping_coefficient_per_s": case.damping_coefficient,
        "prestretch_y": case.prestretch_y,
    })
}

/// indicators.json.
pub fn indicators_json(case: &Case, sim: &Simulation) -> Value {
    let ind = sim.indicators.as_ref();
    let failure = match sim.status {
        RunStatus::Ok => Value::Null,
        RunStatus::Failed {
            time,
            lambda,
            dlambda_dt,
            ..
        } => json!({ "time": time, "lambda": lambda, "dlambda_dt": dlambda_dt }),
    };
    json!({
        "steady_amplitude": ind.map(|i| i.steady_amplitude),
        "overshoot_percent": ind.and_then(|i| i.overshoot_percent),
        "overshoot_signed_percent": ind.and_then(|i| i.overshoot_signed_percent),
        "settling_time": ind.and_then(|i| i.settling_time),
        "lambda_max": ind.map(|i| i.lambda_max),
        "lambda_min": ind.map(|i| i.lambda_min),
        "dominant_frequency_hz": sim.dominant.map(|p| p.frequency_hz),
        "prestress_pa": sim.prestress_pa,
        "status": sim.status.name(),
        "status_detail": sim.status_detail(case.drive.amplitude()),
        "critical_voltage_v": sim.critical_voltage_v,
        "exceeds_critical_voltage": sim.exceeds_critical_voltage,
        "failure": failure,
        "note": ind.and_then(|i| i.note.clone()),
        "warnings": sim.warnings,
        "steady_center": ind.map(|i| i.steady_center),
        "steady_window_s": ind.map(|i| [i.steady_window.0, i.steady_window.1]),
        "dead_load_pa": sim.dead_load_pa,
        "natural_frequency_hz": sim.natural_frequency_hz,
        "natural_frequency_at_v0_hz": sim.natural_frequency_at_v0_hz,
        "dissipated_energy_j": sim.dissipated_energy_j,
        "spectrum_resolution_hz": sim.spectrum.as_ref().map(|s| s.resolution()),
        "spectrum_peaks": sim.spectrum.as_ref().map(|s| {
            s.peaks(8, 1e-3)
                .iter()
                .map(|p| json!({ "frequency_hz": p.frequency_hz, "amplitude": p.amplitude }))
                .collect::<Vec<_>>()
        }),
        "solver_stats": {
            "rhs_evaluations": sim.stats.rhs_evaluations,
            "accepted_steps": sim.stats.accepted_steps,
            "rejected_steps": sim.stats.rejected_steps,
        },
        "case": case_json(case),
        "deasim_version": env!("CARGO_PKG_VERSION"),
    })
}
