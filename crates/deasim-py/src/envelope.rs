//! `envelope`: the failure envelope of a film in the (λₚ, V₀) plane (the library's
//! [`deasim::physics::envelope::envelope`], checked and written by
//! [`deasim_study::envelope_files::EnvelopeSpec`], as `deasim envelope`): for each
//! pre-stretch, the voltage at which static pull-in, breakdown (E_B = E_B0·λ^(−k) on
//! the true field V₀/(H₀λ)) and rupture are first reached on a slow ramp, and dynamic
//! pull-in, breakdown, rupture and loss of tension for a step; and
//! `critical_amplitude`, the smallest drive amplitude V₀ whose run pulls in
//! ([`deasim::analysis::critical::critical_amplitude`], as `deasim simulate
//! --critical-amplitude`).

use crate::convert::{self, to_python};
use crate::errors;
use crate::simulation::number;
use deasim::base::units::Dimension;
use deasim_study::envelope_files::{EnvelopeJson, EnvelopeRecord, EnvelopeSpec, LimitOverrides};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// An optional number of `dim` (None: not given).
fn optional(key: &str, value: Option<&Bound<'_, PyAny>>, dim: Dimension) -> PyResult<Option<f64>> {
    value
        .filter(|v| !v.is_none())
        .map(|v| number(key, v, dim))
        .transpose()
}

/// The envelope of the film of `settings` (`material`, `thickness`, `preload`, …)
/// over `points` pre-stretches from `prestretch_from` to `prestretch_to` and the
/// voltages from `voltage_from` to `voltage_to` (V₀, one-eighth model; numbers in SI
/// or strings with units), with the limits `breakdown_field`,
/// `breakdown_field_exponent`, `rupture_stretch` laid on the material's. Returns
/// `envelope.json`'s record with numpy arrays of `envelope.csv`'s columns (NaN: not
/// reached); with `out`, writes both files there, as `deasim envelope`.
#[pyfunction]
#[pyo3(signature = (settings, prestretch_from, prestretch_to, points, voltage_from, voltage_to, breakdown_field = None, breakdown_field_exponent = None, rupture_stretch = None, out = None, force = false))]
#[allow(clippy::too_many_arguments)]
pub fn envelope<'py>(
    py: Python<'py>,
    settings: &Bound<'py, PyDict>,
    prestretch_from: &Bound<'py, PyAny>,
    prestretch_to: &Bound<'py, PyAny>,
    points: usize,
    voltage_from: &Bound<'py, PyAny>,
    voltage_to: &Bound<'py, PyAny>,
    breakdown_field: Option<&Bound<'py, PyAny>>,
    breakdown_field_exponent: Option<&Bound<'py, PyAny>>,
    rupture_stretch: Option<&Bound<'py, PyAny>>,
    out: Option<std::path::PathBuf>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let case = convert::case_builder(settings, None)?
        .build()
        .map_err(errors::input)?;
    let one = Dimension::Dimensionless;
    let limits = LimitOverrides {
        breakdown_field: optional("breakdown_field", breakdown_field, Dimension::Field)?,
        breakdown_field_exponent: optional(
            "breakdown_field_exponent",
            breakdown_field_exponent,
            one,
        )?,
        rupture_stretch: optional("rupture_stretch", rupture_stretch, one)?,
    };
    let spec = EnvelopeSpec::new(
        &case,
        (
            number("prestretch_range", prestretch_from, one)?,
            number("prestretch_range", prestretch_to, one)?,
        ),
        points,
        (
            number("voltage_range", voltage_from, Dimension::Voltage)?,
            number("voltage_range", voltage_to, Dimension::Voltage)?,
        ),
        limits,
    )
    .map_err(errors::study)?;
    let rows = crate::interrupt::long(py, || spec.compute())?;
    let record: EnvelopeJson = match &out {
        Some(dir) => py
            .detach(|| {
                let rd = deasim_study::folder::ResultDir::open(
                    dir,
                    deasim_study::folder::IfExists::from_force(force),
                    deasim_study::folder::Writer::Envelope,
                )?;
                spec.write(dir, &rows)?;
                rd.finish()?;
                deasim_study::envelope_files::read_envelope(dir).map(|(_, j)| j)
            })
            .map_err(errors::study)?,
        None => spec.record(&rows).map_err(errors::study)?,
    };
    let d = to_python(py, &record)?.cast_into::<PyDict>()?;
    let records: Vec<EnvelopeRecord> = rows.iter().map(EnvelopeRecord::from).collect();
    let col = |f: fn(&EnvelopeRecord) -> Option<f64>| -> Vec<f64> {
        records.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect()
    };
    d.set_item(
        "prestretch",
        records
            .iter()
            .map(|r| r.prestretch)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    for (name, f) in [
        (
            "static_pull_in_v",
            (|r| r.static_pull_in_v) as fn(&EnvelopeRecord) -> Option<f64>,
        ),
        ("static_breakdown_v", |r| r.static_breakdown_v),
        ("static_rupture_v", |r| r.static_rupture_v),
        ("static_allowable_v", |r| r.static_allowable_v),
        ("dynamic_pull_in_v", |r| r.dynamic_pull_in_v),
        ("step_breakdown_v", |r| r.step_breakdown_v),
        ("step_rupture_v", |r| r.step_rupture_v),
        ("step_tension_loss_v", |r| r.step_tension_loss_v),
        ("step_allowable_v", |r| r.step_allowable_v),
    ] {
        d.set_item(name, col(f).into_pyarray(py))?;
    }
    Ok(d)
}

/// The critical amplitude of the case `settings` (on top of the case file `config`):
/// the smallest V₀ up to the case's `voltage` whose run pulls in, by a scan of
/// `scan_points` amplitudes and bisection to `amplitude_tolerance` (relative).
/// Returns `critical_amplitude.json`'s record; with `out`, writes it there, as
/// `deasim simulate --critical-amplitude`.
#[pyfunction]
#[pyo3(signature = (settings, config = None, scan_points = 16, amplitude_tolerance = 1e-4, out = None, force = false))]
pub fn critical_amplitude<'py>(
    py: Python<'py>,
    settings: &Bound<'py, PyDict>,
    config: Option<std::path::PathBuf>,
    scan_points: usize,
    amplitude_tolerance: f64,
    out: Option<std::path::PathBuf>,
    force: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let case = crate::simulation::build(settings, config.as_deref())?;
    let found = crate::interrupt::long(py, || {
        deasim::analysis::critical::critical_amplitude(
            &case,
            case.drive.amplitude().abs(),
            scan_points,
            amplitude_tolerance,
        )
    })?;
    if let Some(dir) = &out {
        py.detach(|| {
            let rd = deasim_study::folder::ResultDir::open(
                dir,
                deasim_study::folder::IfExists::from_force(force),
                deasim_study::folder::Writer::Simulate,
            )?;
            deasim_study::envelope_files::write_critical_amplitude(dir, &case, &found)?;
            rd.finish()
        })
        .map_err(errors::study)?;
    }
    to_python(
        py,
        &deasim_study::envelope_files::critical_amplitude_record(&case, &found),
    )
}
