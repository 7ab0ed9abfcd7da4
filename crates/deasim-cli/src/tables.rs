//! Human-readable terminal output.

use crate::cli::SimulateArgs;
use deasim::case::{CaseBuilder, RawValue, Warning};
use deasim::material::{ConstitutiveLaw, Material};
use deasim::simulate::{Case, Simulation};
use std::fmt::Write;
use std::path::PathBuf;

pub use deasim::units::format_si as si;

/// The settings of a command line's case as a builder: the `--config` file, then the
/// flags over it (what `simulate_cmd::build_case` builds), so that a command can ask
/// which keys were given, and whether as plain numbers.
pub fn case_builder(args: &SimulateArgs) -> anyhow::Result<CaseBuilder> {
    let mut builder = CaseBuilder::new();
    if let Some(path) = &args.config {
        builder.merge_toml_file(path)?;
    }
    for (key, value) in args.pairs() {
        builder.set(key, &RawValue::Text(value.to_string()), None)?;
    }
    Ok(builder)
}

/// The plausibility warnings of `case`, built from `args` (a unit suggestion only for
/// values typed as plain numbers).
pub fn case_warnings(args: &SimulateArgs, case: &Case) -> anyhow::Result<Vec<Warning>> {
    Ok(case_builder(args)?.plausibility(case))
}

/// Prints each warning on stderr as `warning: …`.
pub fn print_warnings(warnings: &[Warning]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// The damping of a case for a header: ` | damping ζ = 0.05` (or `c = 30 1/s`), or
/// nothing when undamped.
pub fn damping(case: &Case) -> String {
    if case.damping_ratio != 0.0 {
        format!(
            " | damping ζ = {}",
            deasim::error::number(case.damping_ratio)
        )
    } else if case.damping_coefficient != 0.0 {
        format!(
            " | damping c = {} 1/s",
            deasim::error::number(case.damping_coefficient)
        )
    } else {
        String::new()
    }
}

/// The table of `deasim materials`.
pub fn materials(presets: &[Material]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<10} {:>8} {:>5} {:>10} {:>12}  constitutive law",
        "name", "ρ kg/m³", "εr", "ε0 F/m", "μ0 (kPa)"
    );
    for m in presets {
        let law = match m.law() {
            ConstitutiveLaw::Ogden(o) => {
                let terms: Vec<String> = o
                    .terms()
                    .iter()
                    .map(|t| format!("μ={:.4e} Pa, α={}", t.mu, t.alpha))
                    .collect();
                format!("Ogden: {}", terms.join("; "))
            }
            other => other.model_name().to_string(),
        };
        let _ = writeln!(
            s,
            "{:<10} {:>8} {:>5} {:>10.4e} {:>12.2}  {law}",
            m.name(),
            m.density(),
            m.relative_permittivity(),
            m.vacuum_permittivity(),
            m.shear_modulus() / 1e3
        );
    }
    s
}

fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map_or_else(|| "—".to_string(), f)
}

/// The summary printed by `deasim simulate`.
pub fn summary(case: &Case, sim: &Simulation, written: &[PathBuf]) -> String {
    let mut s = String::new();
    let drive = &case.drive;
    let _ = writeln!(
        s,
        "deasim simulate: {} | {} ({}, s{} = {:.2} kPa) | L0 = {}, H0 = {} | V0 = {} {} at {}{} | {} s, {}",
        case.material.name(),
        match case.biaxial_y() {
            Some(y) => format!("λ0x = {}, λ0y = {y}, general biaxial (2 DOF)", case.prestretch),
            None => format!("λp = {}", case.prestretch),
        },
        case.preload,
        if case.biaxial_y().is_some() { "x" } else { "" },
        sim.prestress_pa / 1e3,
        si(case.geometry.half_length(), "m"),
        si(case.geometry.half_thickness(), "m"),
        si(drive.amplitude(), "V"),
        drive.waveform(),
        si(drive.frequency(), "Hz"),
        damping(case),
        case.duration,
        if case.solver.method.is_adaptive() {
            format!("{} (rtol {:e}, atol {:e})", case.solver.method, case.solver.rtol, case.solver.atol)
        } else {
            format!("rk4 (dt {:e} s)", case.solver.dt)
        }
    );
    let row = |s: &mut String, k: &str, v: String| {
        let _ = writeln!(s, "  {k:<26} {v}");
    };
    row(&mut s, "status", sim.status.name().to_string());
    if let Some(d) = sim.status_detail(case.drive.amplitude()) {
        row(&mut s, "", d);
    }
    if let Some(ind) = &sim.indicators {
        row(
            &mut s,
            "steady amplitude As",
            format!("{:.6}", ind.steady_amplitude),
        );
        row(
            &mut s,
            "overshoot Mp",
            opt(ind.overshoot_percent, |x| format!("{x:.3} %")),
        );
        row(
            &mut s,
            "settling time Ts",
            opt(ind.settling_time, |x| format!("{x:.4} s")),
        );
        row(&mut s, "max stretch λmax", format!("{:.6}", ind.lambda_max));
        row(&mut s, "min stretch λmin", format!("{:.6}", ind.lambda_min));
        if let Some(note) = &ind.note {
            row(&mut s, "note", note.clone());
        }
    }
    for w in &sim.warnings {
        row(&mut s, "warning", w.clone());
    }
    row(
        &mut s,
        "dominant frequency",
        opt(sim.dominant.map(|p| p.frequency_hz), |f| {
            format!("{f:.2} Hz")
        }),
    );
    row(
        &mut s,
        "natural frequency",
        format!(
            "{:.2} Hz (linearised about the rest state at 0 V{})",
            sim.natural_frequency_hz,
            if case.biaxial_y().is_some() {
                "; lowest of the two modes"
            } else if !case.material.maxwell().is_empty() {
                "; equilibrium spring only"
            } else {
                ""
            }
        ),
    );
    if let Some(d) = sim.dissipated_energy_j {
        row(
            &mut s,
            "dissipated energy",
            format!(
                "{} (Maxwell branches and damping, one-eighth model)",
                si(d, "J")
            ),
        );
    }
    row(
        &mut s,
        "static pull-in voltage",
        opt(sim.critical_voltage_v, |v| {
            format!(
                "{} (one-eighth model; {} across the film)",
                si(v, "V"),
                si(2.0 * v, "V")
            )
        }),
    );
    row(
        &mut s,
        "solver work",
        format!(
            "{} RHS evaluations, {} steps ({} rejected)",
            sim.stats.rhs_evaluations, sim.stats.accepted_steps, sim.stats.rejected_steps
        ),
    );
    let files: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    row(&mut s, "wrote", files.join(", "));
    s
}
