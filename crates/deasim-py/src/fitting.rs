//! `fit`: a hyperelastic law fitted to measured stress–stretch curves (the library's
//! [`deasim::analysis::fitting`]: nominal stresses P₁ = ∂W̃/∂λ₁ of the dynamics' own W in
//! uniaxial, equibiaxial and pure-shear tension, Levenberg–Marquardt from
//! deterministic starts), with the record `deasim fit --json` prints and the material
//! as a dict `simulate(material=...)` accepts.

use crate::convert::to_python;
use crate::errors;
use deasim::analysis::fitting::{
    fit as fit_law, Curve, ErrorMeasure, FitSettings, Mode, ModelSpec,
};
use deasim::physics::material::{Material, VACUUM_PERMITTIVITY};
use deasim_study::fit_files::FitJson;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

fn mode(name: &str) -> PyResult<Mode> {
    name.parse().map_err(errors::input)
}

/// Fits `model` to the curves: `files` (mode, CSV path) and `arrays` (mode,
/// stretches, nominal stresses in Pa). With `density` and `relative_permittivity` the
/// record holds the material, and `out` (NAME.toml) writes the files of `deasim fit
/// --out` (the material file, NAME.fit.json, NAME.fit.csv, NAME.fit_curve.csv).
/// `weights`: (mode, weight) pairs, 1 for a mode not named.
#[pyfunction]
#[pyo3(signature = (files, arrays, model, error, weights, density=None, relative_permittivity=None, vacuum_permittivity=None, name=None, out=None, force=false))]
#[allow(clippy::too_many_arguments)]
pub fn fit<'py>(
    py: Python<'py>,
    files: Vec<(String, PathBuf)>,
    arrays: Vec<(String, Vec<f64>, Vec<f64>)>,
    model: &str,
    error: &str,
    weights: Vec<(String, f64)>,
    density: Option<f64>,
    relative_permittivity: Option<f64>,
    vacuum_permittivity: Option<f64>,
    name: Option<String>,
    out: Option<PathBuf>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let model: ModelSpec = model.parse().map_err(errors::input)?;
    let error: ErrorMeasure = error.parse().map_err(errors::input)?;
    let mut curves = Vec::new();
    for (m, path) in &files {
        curves.push(Curve::from_csv_file(mode(m)?, path).map_err(errors::input)?);
    }
    for (m, stretch, stress) in arrays {
        curves.push(Curve::new(mode(&m)?, stretch, stress).map_err(errors::input)?);
    }
    curves.sort_by_key(|c| c.mode);
    let pairs = weights
        .iter()
        .map(|(m, w)| Ok((mode(m)?, *w)))
        .collect::<PyResult<Vec<_>>>()?;
    let weights =
        deasim::analysis::fitting::mode_weights(&pairs, &curves).map_err(errors::input)?;
    let electrical = match (density, relative_permittivity) {
        (Some(d), Some(e)) => Some((d, e)),
        (None, None) => None,
        (Some(d), None) => {
            return Err(errors::invalid(
                "density",
                &d.to_string(),
                "a material needs relative_permittivity too",
            ))
        }
        (None, Some(e)) => {
            return Err(errors::invalid(
                "relative_permittivity",
                &e.to_string(),
                "a material needs density too",
            ))
        }
    };
    if out.is_some() && electrical.is_none() {
        return Err(errors::invalid(
            "out",
            &out.as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            "a material file needs density and relative_permittivity (the dynamics need ρ and ε)",
        ));
    }
    if let Some(o) = &out {
        let inputs: Vec<&std::path::Path> = files.iter().map(|(_, p)| p.as_path()).collect();
        deasim_study::fit_files::check_fit_paths(o, force, &inputs).map_err(errors::study)?;
    }
    let name = name.unwrap_or_else(|| {
        out.as_ref()
            .and_then(|p| p.file_stem())
            .map_or_else(|| "fitted".into(), |s| s.to_string_lossy().into_owned())
    });
    let settings = FitSettings {
        model,
        error,
        weights,
    };
    let f = py
        .detach(|| fit_law(&curves, &settings))
        .map_err(errors::input)?;
    let material = electrical
        .map(|(d, e)| {
            Material::new(
                &name,
                d,
                e,
                vacuum_permittivity.unwrap_or(VACUUM_PERMITTIVITY),
                f.law.clone(),
            )
        })
        .transpose()
        .map_err(errors::input)?;
    let record = FitJson::new(&f, weights, material.as_ref());
    let mut written = Vec::new();
    if let (Some(o), Some(m)) = (&out, &material) {
        written = py
            .detach(|| deasim_study::fit_files::write_fit(o, &f, &curves, &record, m, "deasim.fit"))
            .map_err(errors::study)?;
    }
    let d = to_python(py, &record)?.cast_into::<PyDict>()?;
    // The material file's keys, so that simulate(material=...) takes it as it is.
    if let Some(m) = &material {
        let table: toml::Table = toml::from_str(&m.to_toml_string(""))
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        d.set_item("material_file", to_python(py, &table)?)?;
    }
    let model_stress: Vec<(String, Vec<f64>)> = f
        .modes
        .iter()
        .map(|m| (m.mode.name().to_string(), m.model_stress.clone()))
        .collect();
    d.set_item(
        "model_stress",
        model_stress
            .into_iter()
            .collect::<std::collections::BTreeMap<_, _>>(),
    )?;
    d.set_item(
        "written",
        written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}
