//! `frequency_response`: the drive frequency swept up and down (the library's
//! [`deasim::analysis::response`]): at each drive frequency f the film runs a number of drive
//! periods from where the previous frequency left it, and the steady amplitude As of
//! the last period is measured; the Maxwell stress goes as V², so the film responds at
//! 2f and the linearised peak is expected at f = fₙ/2.

use crate::convert::{self, to_python};
use crate::errors;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The sweep of the case `settings` over `points` drive frequencies from `start` to
/// `stop` (Hz, or strings such as `"100Hz"`), `periods` drive periods at each: the
/// record of `frequency_response.json` with numpy arrays of `frequency_response.csv`'s
/// columns; with `out`, also writes both files there (as `deasim frequency-response`).
#[pyfunction]
#[pyo3(signature = (settings, start, stop, points, periods, out = None, force = false))]
#[allow(clippy::too_many_arguments)]
pub fn frequency_response<'py>(
    py: Python<'py>,
    settings: &Bound<'py, PyDict>,
    start: &Bound<'py, PyAny>,
    stop: &Bound<'py, PyAny>,
    points: usize,
    periods: f64,
    out: Option<std::path::PathBuf>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let builder = convert::case_builder(settings, None)?;
    for key in deasim::analysis::response::SWEEP_OWNED_KEYS {
        if builder.is_set(key) {
            let why = match key {
                "frequency" => "frequency_response sweeps the drive frequency (give start, stop and points)",
                "duration" => "frequency_response runs `periods` drive periods at each frequency, so the duration follows from them",
                _ => "frequency_response computes no spectrum",
            };
            return Err(errors::invalid(key, "(set)", &format!("{why}; remove it")));
        }
    }
    let case = builder.build().map_err(errors::input)?;
    let dim = deasim::base::units::Dimension::Frequency;
    let from = crate::simulation::number("start", start, dim)?;
    let to = crate::simulation::number("stop", stop, dim)?;
    let freqs =
        deasim::analysis::response::linear_frequencies(from, to, points).map_err(errors::input)?;
    let output_step = builder.is_set("output_step").then_some(case.output_step);
    deasim::analysis::response::check_sweep(&case, &freqs, periods, output_step)
        .map_err(errors::input)?;
    let r = crate::interrupt::long(py, || {
        deasim::analysis::response::frequency_response_sampled(&case, &freqs, periods, output_step)
    })?;
    let record = match &out {
        Some(dir) => py
            .detach(|| {
                let rd = deasim_study::folder::ResultDir::open(
                    dir,
                    deasim_study::folder::IfExists::from_force(force),
                    deasim_study::folder::Writer::FrequencyResponse,
                )?;
                let (_, record) = deasim_study::records::write_frequency_response(
                    dir,
                    &case,
                    &freqs,
                    &r,
                    periods,
                    output_step,
                )?;
                rd.finish()?;
                Ok::<_, deasim_study::Error>(record)
            })
            .map_err(errors::study)?,
        None => deasim_study::records::frequency_response_record(
            &case,
            &freqs,
            &r,
            periods,
            output_step,
            std::path::Path::new(""),
        )
        .map_err(errors::study)?,
    };
    let d = to_python(py, &record)?.cast_into::<PyDict>()?;
    if out.is_none() {
        d.del_item("file")?;
    }
    let col = |v: &[deasim::analysis::response::ResponsePoint],
               f: fn(&deasim::analysis::response::ResponsePoint) -> f64|
     -> Vec<f64> { v.iter().map(f).collect() };
    d.set_item("drive_frequency_hz", freqs.clone().into_pyarray(py))?;
    d.set_item("up_amplitude", col(&r.up, |p| p.amplitude).into_pyarray(py))?;
    d.set_item(
        "down_amplitude",
        col(&r.down, |p| p.amplitude).into_pyarray(py),
    )?;
    d.set_item("up_center", col(&r.up, |p| p.center).into_pyarray(py))?;
    d.set_item("down_center", col(&r.down, |p| p.center).into_pyarray(py))?;
    let status = |v: &[deasim::analysis::response::ResponsePoint]| -> Vec<&'static str> {
        v.iter().map(|p| p.status).collect()
    };
    d.set_item("up_status", status(&r.up))?;
    d.set_item("down_status", status(&r.down))?;
    let restarted = |v: &[deasim::analysis::response::ResponsePoint]| -> Vec<bool> {
        v.iter().map(|p| p.restarted).collect()
    };
    d.set_item("up_restarted", restarted(&r.up).into_pyarray(py))?;
    d.set_item("down_restarted", restarted(&r.down).into_pyarray(py))?;
    Ok(d)
}
