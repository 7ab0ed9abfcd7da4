//! `bifurcation` and `regime_map`: the regime of a case over one varied key, with
//! the stroboscopic samples λ(jT) of every point, or over a grid of two (the
//! library's [`deasim::analysis::bifurcation`]: each point's largest Lyapunov exponent and
//! cycle test), with the files of `deasim bifurcation` and `deasim regime-map`
//! ([`deasim_study::regime_files`]).

use crate::convert::to_python;
use crate::errors::{self, invalid};
use crate::study::setting_text;
use deasim::analysis::bifurcation::{self as sweep, Axis, Spacing};
use deasim_study::regime_files;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;

/// The axis of `key` from `start` to `stop` (numbers in SI, or strings with units)
/// over `points` values spaced by `scale`; a key also given in `settings` is refused.
fn axis(
    settings: &Bound<'_, PyDict>,
    what: &str,
    key: &str,
    (start, stop): (&Bound<'_, PyAny>, &Bound<'_, PyAny>),
    points: usize,
    scale: &str,
) -> PyResult<Axis> {
    let def = sweep::sweep_key(what, key).map_err(errors::input)?;
    use deasim::run::case::keys::quantity;
    for (k, v) in settings.iter() {
        let given = deasim::run::case::canonical_key(&k.extract::<String>()?);
        // One quantity, however spelt: `film_voltage` sets what `voltage` sweeps.
        if quantity(&given) == quantity(def.name) {
            return Err(invalid(
                &given,
                &setting_text(&given, &v)?,
                &format!(
                    "{what}={:?} sweeps it from its start to its stop: remove {given}=...",
                    def.name
                ),
            ));
        }
    }
    let spacing: Spacing = scale.parse().map_err(errors::input)?;
    let a = sweep::parse_bound(
        def,
        &format!("{what} start"),
        &setting_text(def.name, start)?,
    )
    .map_err(errors::input)?;
    let b = sweep::parse_bound(def, &format!("{what} stop"), &setting_text(def.name, stop)?)
        .map_err(errors::input)?;
    Axis::new(def.name, a, b, points, spacing).map_err(errors::input)
}

/// The regimes of `cases`, Ctrl-C live.
fn analyse(
    py: Python<'_>,
    cases: &[deasim::run::case::Case],
) -> PyResult<Vec<deasim::Result<deasim::run::regime::RegimeAnalysis>>> {
    crate::interrupt::long(py, || sweep::analyse_cases(cases, &|| {}))
}

/// Opens `out` (when given) for `writer`, and runs `write` into it.
fn write_into(
    out: Option<&PathBuf>,
    force: bool,
    writer: deasim_study::folder::Writer,
    write: impl FnOnce(&std::path::Path) -> deasim_study::Result<()>,
) -> PyResult<()> {
    let Some(dir) = out else { return Ok(()) };
    (|| {
        let rd = deasim_study::folder::ResultDir::open(
            dir,
            deasim_study::folder::IfExists::from_force(force),
            writer,
        )?;
        write(dir)?;
        rd.finish()
    })()
    .map_err(errors::study)?;
    Ok(())
}

/// The record and the CSV files' bytes as a dict: `record`, and the file names.
fn result<'py>(
    py: Python<'py>,
    record: &regime_files::SweepJson,
    files: &[(&str, &[u8])],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("record", to_python(py, record)?)?;
    for (name, bytes) in files {
        d.set_item(*name, PyBytes::new(py, bytes))?;
    }
    Ok(d)
}

/// The bifurcation diagram of the case `settings` (on top of `config`) over `key`
/// from `start` to `stop` (`points` values, `scale` linear or log), keeping the last
/// `periods` stroboscopic samples of each run: a dict of `record`
/// (bifurcation.json's) and the bytes of `bifurcation.csv` and
/// `bifurcation_points.csv`; with `out`, writes the three files there, as
/// `deasim bifurcation`.
#[pyfunction]
#[pyo3(signature = (settings, config, key, start, stop, points, scale = "linear", periods = 64, out = None, force = false))]
#[allow(clippy::too_many_arguments)]
pub fn bifurcation<'py>(
    py: Python<'py>,
    settings: &Bound<'py, PyDict>,
    config: Option<PathBuf>,
    key: &str,
    start: &Bound<'py, PyAny>,
    stop: &Bound<'py, PyAny>,
    points: usize,
    scale: &str,
    periods: usize,
    out: Option<PathBuf>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let config = config.map(|p| p.to_string_lossy().into_owned());
    let builder = crate::convert::case_builder(settings, config.as_deref())?;
    let axis = axis(settings, "vary", key, (start, stop), points, scale)?;
    let cases = sweep::grid_cases(&builder, std::slice::from_ref(&axis)).map_err(errors::input)?;
    regime_files::check_bifurcation(&cases, periods).map_err(errors::study)?;
    let results = analyse(py, &cases)?;
    let strobes = regime_files::bifurcation_csv(&axis, &results, periods).map_err(errors::study)?;
    let points_csv =
        regime_files::bifurcation_points_csv(&axis, &results).map_err(errors::study)?;
    let record =
        regime_files::sweep_json("bifurcation", &cases[0], &[&axis], &results, Some(periods));
    let files = [
        ("bifurcation.csv", &strobes[..]),
        ("bifurcation_points.csv", &points_csv[..]),
    ];
    write_into(
        out.as_ref(),
        force,
        deasim_study::folder::Writer::Bifurcation,
        |dir| regime_files::write_bifurcation(dir, &cases[0], &axis, &results, periods).map(|_| ()),
    )?;
    result(py, &record, &files)
}

/// The regime map of the case `settings` (on top of `config`) over the grid of `x`
/// (`x_start`..`x_stop`, `x_points`, `x_scale`) and `y` (likewise), x outermost: a
/// dict of `record` (regime_map.json's) and the bytes of `regime_map.csv`; with
/// `out`, writes both files there, as `deasim regime-map`.
#[pyfunction]
#[pyo3(signature = (settings, config, x, x_range, x_points, x_scale, y, y_range, y_points, y_scale, out = None, force = false))]
#[allow(clippy::too_many_arguments)]
pub fn regime_map<'py>(
    py: Python<'py>,
    settings: &Bound<'py, PyDict>,
    config: Option<PathBuf>,
    x: &str,
    x_range: (Bound<'py, PyAny>, Bound<'py, PyAny>),
    x_points: usize,
    x_scale: &str,
    y: &str,
    y_range: (Bound<'py, PyAny>, Bound<'py, PyAny>),
    y_points: usize,
    y_scale: &str,
    out: Option<PathBuf>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let config = config.map(|p| p.to_string_lossy().into_owned());
    let builder = crate::convert::case_builder(settings, config.as_deref())?;
    let xa = axis(
        settings,
        "x",
        x,
        (&x_range.0, &x_range.1),
        x_points,
        x_scale,
    )?;
    let ya = axis(
        settings,
        "y",
        y,
        (&y_range.0, &y_range.1),
        y_points,
        y_scale,
    )?;
    let cases = sweep::grid_cases(&builder, &[xa.clone(), ya.clone()]).map_err(errors::input)?;
    let results = analyse(py, &cases)?;
    let csv = regime_files::regime_map_csv(&xa, &ya, &results).map_err(errors::study)?;
    let record = regime_files::sweep_json("regime-map", &cases[0], &[&xa, &ya], &results, None);
    let files = [("regime_map.csv", &csv[..])];
    write_into(
        out.as_ref(),
        force,
        deasim_study::folder::Writer::RegimeMap,
        |dir| regime_files::write_regime_map(dir, &cases[0], &xa, &ya, &results).map(|_| ()),
    )?;
    result(py, &record, &files)
}
