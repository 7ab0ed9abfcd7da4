//! The files of `deasim fit` (the library's [`deasim::analysis::fitting`]), next to the material
//! file `NAME.toml` it writes:
//!
//! - `NAME.fit.json` ([`FitJson`]): the law, its parameters with standard errors and
//!   95 % intervals, R² and RMS per mode, the small-strain shear modulus μ₀, where
//!   Drucker stability holds, the warnings and the material;
//! - `NAME.fit.csv` ([`FitPointRow`]): every data point beside the model's stress
//!   there and the relative residual P_model/P − 1;
//! - `NAME.fit_curve.csv` ([`FitCurveRow`]): the fitted law's nominal stress in all
//!   three modes (also those without data: its prediction there), up to 200 points
//!   each ([`fit_curve_csv`]).
//!
//! The figure (`deasim_plot::figures::fit_figure`) is drawn from the two CSV files.

use crate::cells::display;
use crate::error::{Error, Result};
use crate::records::MaterialRecord;
use deasim::analysis::fitting::{Curve, Fit, Mode};
use deasim::physics::material::Material;
use serde::{Deserialize, Serialize};

/// One fitted parameter in `NAME.fit.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParameterRecord {
    /// `mu_1`, `alpha_1`, …, `shear_modulus`, `jlim`, `c10`, ….
    pub name: String,
    /// Its value (Pa for moduli).
    pub value: f64,
    /// Its standard error (`None`: the data do not identify it).
    pub standard_error: Option<f64>,
    /// The 95 % confidence interval (`None` with the standard error).
    pub ci95: Option<[f64; 2]>,
}

/// How well one mode is fitted, in `NAME.fit.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeRecord {
    /// `uniaxial`, `equibiaxial` or `pure-shear`.
    pub mode: String,
    /// Its data points.
    pub points: usize,
    /// The smallest and largest stretch of its data.
    pub stretch_range: [f64; 2],
    /// R² of the stresses.
    pub r_squared: f64,
    /// RMS of P_model − P, Pa.
    pub rms_pa: f64,
    /// RMS of P_model/P − 1.
    pub rms_relative: f64,
}

/// Where a mode's Drucker stability holds, in `NAME.fit.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityRecord {
    /// The mode.
    pub mode: String,
    /// dP/dλ > 0 for λ from this (≥ 0.2) …
    pub stable_from: f64,
    /// … up to this (≤ 10).
    pub stable_to: f64,
    /// Whether the range ends below at the law's lock (a Gent film), not a loss of
    /// stability.
    pub locks_below: bool,
    /// Whether it ends above at the lock.
    pub locks_above: bool,
}

/// `NAME.fit.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitJson {
    /// The law fitted (`ogden:3`, `yeoh`, …).
    pub model: String,
    /// `relative` or `absolute`.
    pub error_measure: String,
    /// The weight of each mode, in the order uniaxial, equibiaxial, pure shear.
    pub mode_weights: [f64; 3],
    /// The parameters.
    pub parameters: Vec<ParameterRecord>,
    /// The small-strain shear modulus μ₀, Pa.
    pub shear_modulus_pa: f64,
    /// Per mode of the data.
    pub modes: Vec<ModeRecord>,
    /// Per mode (all three).
    pub stability: Vec<StabilityRecord>,
    /// The weighted sum of squared residuals at the optimum.
    pub objective: f64,
    /// Residuals minus parameters.
    pub degrees_of_freedom: usize,
    /// Starts tried.
    pub starts: usize,
    /// Starts that reached a stable law with μ₀ > 0.
    pub admissible_starts: usize,
    /// What the user should know.
    pub warnings: Vec<String>,
    /// The material written (`None`: no density and permittivity were given).
    pub material: Option<MaterialRecord>,
    /// The deasim that fitted it.
    pub deasim_version: String,
}

impl FitJson {
    /// The record of `fit` (with `weights`, and the material made of it, if any).
    pub fn new(fit: &Fit, weights: [f64; 3], material: Option<&Material>) -> FitJson {
        let finite = |x: f64| x.is_finite().then_some(x);
        FitJson {
            model: fit.model.to_string(),
            error_measure: match fit.error {
                deasim::analysis::fitting::ErrorMeasure::Relative => "relative".into(),
                deasim::analysis::fitting::ErrorMeasure::Absolute => "absolute".into(),
            },
            mode_weights: weights,
            parameters: fit
                .parameters
                .iter()
                .map(|p| ParameterRecord {
                    name: p.name.clone(),
                    value: p.value,
                    standard_error: finite(p.standard_error),
                    ci95: finite(p.standard_error).map(|_| p.ci95),
                })
                .collect(),
            shear_modulus_pa: fit.shear_modulus,
            modes: fit
                .modes
                .iter()
                .map(|m| ModeRecord {
                    mode: m.mode.name().into(),
                    points: m.points,
                    stretch_range: [m.range.0, m.range.1],
                    r_squared: m.r_squared,
                    rms_pa: m.rms_pa,
                    rms_relative: m.rms_relative,
                })
                .collect(),
            stability: fit
                .stability
                .iter()
                .map(|s| StabilityRecord {
                    mode: s.mode.name().into(),
                    stable_from: s.stable_from,
                    stable_to: s.stable_to,
                    locks_below: s.locks_below,
                    locks_above: s.locks_above,
                })
                .collect(),
            objective: fit.objective,
            degrees_of_freedom: fit.degrees_of_freedom,
            starts: fit.starts.0,
            admissible_starts: fit.starts.1,
            warnings: fit.warnings.clone(),
            material: material.map(MaterialRecord::from),
            deasim_version: env!("CARGO_PKG_VERSION").into(),
        }
    }
}

/// A row of `NAME.fit.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitPointRow {
    /// The mode.
    pub mode: String,
    /// λ.
    #[serde(serialize_with = "display")]
    pub stretch: f64,
    /// The measured nominal stress, Pa.
    #[serde(serialize_with = "display")]
    pub data_pa: f64,
    /// The model's, Pa.
    #[serde(serialize_with = "display")]
    pub model_pa: f64,
    /// model/data − 1 (empty where the data are 0).
    pub relative_residual: Option<f64>,
}

/// A row of `NAME.fit_curve.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitCurveRow {
    /// The mode.
    pub mode: String,
    /// λ.
    #[serde(serialize_with = "display")]
    pub stretch: f64,
    /// The fitted law's nominal stress, Pa.
    #[serde(serialize_with = "display")]
    pub model_pa: f64,
    /// Whether the fit had data in this mode.
    pub has_data: bool,
}

fn csv_of<T: Serialize>(what: &'static str, rows: &[T]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| Error::encode(what, e))?;
    }
    w.into_inner()
        .map_err(|e| Error::encode(what, e.into_error()))
}

/// The bytes of `NAME.fit.csv`.
pub fn fit_points_csv(fit: &Fit, curves: &[Curve]) -> Result<Vec<u8>> {
    let mut rows = Vec::new();
    for c in curves {
        for (l, s) in c.stretch.iter().zip(&c.stress) {
            let m = c.mode.nominal_stress(&fit.law, *l);
            rows.push(FitPointRow {
                mode: c.mode.name().into(),
                stretch: *l,
                data_pa: *s,
                model_pa: m,
                relative_residual: (*s != 0.0).then(|| m / s - 1.0),
            });
        }
    }
    csv_of("a fit's points", &rows)
}

/// Points per mode of `NAME.fit_curve.csv`.
pub const CURVE_POINTS: usize = 200;

/// The bytes of `NAME.fit_curve.csv`: per mode from λ = 1 to 1.1 × its largest data
/// stretch (a mode without data: 1.1 × the largest of all), ending early where the
/// law's stress passes 5 × the largest measured stress (a Gent film near its lock), so
/// that the figure's axes stay those of the data.
pub fn fit_curve_csv(fit: &Fit, curves: &[Curve]) -> Result<Vec<u8>> {
    let top_all = curves.iter().map(|c| c.range().1).fold(1.0_f64, f64::max);
    let cap = 5.0
        * curves
            .iter()
            .flat_map(|c| c.stress.iter().map(|s| s.abs()))
            .fold(0.0, f64::max);
    let mut rows = Vec::new();
    for mode in Mode::ALL {
        let data = curves.iter().find(|c| c.mode == mode);
        let top = 1.1 * data.map_or(top_all, |c| c.range().1.max(1.0));
        for k in 0..CURVE_POINTS {
            let l = 1.0 + (top - 1.0) * k as f64 / (CURVE_POINTS - 1) as f64;
            let p = mode.nominal_stress(&fit.law, l);
            if !(p.is_finite() && p.abs() <= cap) {
                break;
            }
            rows.push(FitCurveRow {
                mode: mode.name().into(),
                stretch: l,
                model_pa: p,
                has_data: data.is_some(),
            });
        }
    }
    csv_of("a fit's curve", &rows)
}

/// The files of a fit written as `out` (NAME.toml): NAME.toml, NAME.fit.json,
/// NAME.fit.csv, NAME.fit_curve.csv.
pub fn fit_paths(out: &std::path::Path) -> [std::path::PathBuf; 4] {
    let stem = out
        .file_stem()
        .map_or_else(|| "material".into(), |s| s.to_string_lossy().into_owned());
    let beside = |suffix: &str| out.with_file_name(format!("{stem}{suffix}"));
    [
        out.to_path_buf(),
        beside(".fit.json"),
        beside(".fit.csv"),
        beside(".fit_curve.csv"),
    ]
}

/// Refuses to write the files of a fit as `out` over one of the fit's `inputs`
/// (its data files), over anything but regular files, over an earlier fit's files
/// without `force`, and over files deasim did not write even with `force`
/// ([`crate::folder::check_output_file`]): the material file is deasim's when its
/// first line is a fit's header comment, the others by their own names.
pub fn check_fit_paths(
    out: &std::path::Path,
    force: bool,
    inputs: &[&std::path::Path],
) -> Result<()> {
    let [material, record, points, curve] = fit_paths(out);
    crate::folder::check_output_file(&material, "--out", force, inputs, &|first| {
        first.starts_with('#') && first.contains(" fitted by ")
    })?;
    // The others by their first line: the record's JSON object, the CSV headers.
    crate::folder::check_output_file(&record, "--out", force, inputs, &|first| first == "{")?;
    crate::folder::check_output_file(&points, "--out", force, inputs, &|first| {
        first.starts_with("mode,stretch,")
    })?;
    crate::folder::check_output_file(&curve, "--out", force, inputs, &|first| {
        first.starts_with("mode,stretch,model_pa")
    })?;
    Ok(())
}

/// Writes the files of `fit` of `curves` as `out` (see [`fit_paths`]): the material
/// file of `material` (its comment names the fit, the data's modes and `tool`, the
/// front end that fitted it), its record, points and curve. Returns their paths.
pub fn write_fit(
    out: &std::path::Path,
    fit: &Fit,
    curves: &[Curve],
    record: &FitJson,
    material: &Material,
    tool: &str,
) -> Result<Vec<std::path::PathBuf>> {
    let paths = fit_paths(out);
    let modes: Vec<&str> = curves.iter().map(|c| c.mode.name()).collect();
    let header = format!(
        "{}: {} fitted by {tool} {} to {} ({} error); see {}",
        material.name(),
        fit.model,
        env!("CARGO_PKG_VERSION"),
        modes.join(", "),
        record.error_measure,
        paths[1]
            .file_name()
            .map(|s| s.to_string_lossy())
            .unwrap_or_default()
    );
    crate::folder::write_atomic(&paths[0], material.to_toml_string(&header).as_bytes())?;
    let mut json =
        serde_json::to_string_pretty(record).map_err(|e| Error::encode("a fit's record", e))?;
    json.push('\n');
    crate::folder::write_atomic(&paths[1], json.as_bytes())?;
    crate::folder::write_atomic(&paths[2], &fit_points_csv(fit, curves)?)?;
    crate::folder::write_atomic(&paths[3], &fit_curve_csv(fit, curves)?)?;
    Ok(paths.to_vec())
}
