//! # deasim-py — the deasim engine for Python
//!
//! The compiled module `deasim._core` of the `deasim` Python package
//! (`python/deasim/`). Nothing of the science is written here: every number comes from
//! the `deasim` library (the model of Eq. 19 with the paper's symbols: λ the thickness
//! stretch, λₚ the pre-stretch, L₀ and H₀ the half-dimensions, V₀ the one-eighth-model
//! voltage, E = V₀/H₀) and every study from the `deasim-study` engine, exactly as the
//! `deasim` command line runs them: the same inputs give the same bits.
//!
//! What this layer does:
//! - turns Python values into the library's inputs: a case key and a number (SI) or a
//!   string (a unit string such as `"40mm"`, or a name), a material as a preset name,
//!   a file path or a dict of a material file's keys, a study as `"paper"`, a file or a
//!   dict of a study file's keys (`convert.rs`);
//! - runs every computation with the GIL released ([`Python::detach`]), so that Python
//!   threads and Dask workers run in parallel; long runs poll for Ctrl-C and stop
//!   cleanly (`interrupt.rs`);
//! - returns numpy arrays (trajectories, spectra) and JSON text of the library's own
//!   records (indicators.json, statics --json, cases.csv rows), which the Python layer
//!   turns into dicts;
//! - raises `deasim.DeasimError` (a `ValueError`) with the CLI's one-line message for
//!   bad input, and `OSError` for a file or folder the machine cannot read or write
//!   (`errors.rs`).

use pyo3::prelude::*;

mod convert;
mod envelope;
mod errors;
mod fitting;
mod interrupt;
mod optimize;
mod regimes;
mod response;
mod simulation;
mod study;

/// The module `deasim._core`.
#[pymodule]
#[pyo3(name = "_core")]
fn core_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("DeasimError", py.get_type::<errors::DeasimError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "DEFAULT_MAX_CASES",
        deasim::design::study::DEFAULT_MAX_CASES,
    )?;
    m.add_class::<simulation::Simulation>()?;
    m.add_class::<study::PlannedStudy>()?;
    m.add_class::<study::StudyFolder>()?;
    m.add_class::<study::StudyResult>()?;
    m.add_function(wrap_pyfunction!(simulation::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::work_note, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::analyse_regime, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::statics, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::prestress, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::prestretch_for_stress, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::materials, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::material, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::case_keys, m)?)?;
    m.add_function(wrap_pyfunction!(study::read_study, m)?)?;
    m.add_function(wrap_pyfunction!(study::case_columns, m)?)?;
    m.add_function(wrap_pyfunction!(response::frequency_response, m)?)?;
    m.add_function(wrap_pyfunction!(fitting::fit, m)?)?;
    m.add_function(wrap_pyfunction!(envelope::envelope, m)?)?;
    m.add_function(wrap_pyfunction!(optimize::optimize, m)?)?;
    m.add_function(wrap_pyfunction!(regimes::bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(regimes::regime_map, m)?)?;
    m.add_function(wrap_pyfunction!(envelope::critical_amplitude, m)?)?;
    m.add_function(wrap_pyfunction!(cli, m)?)?;
    Ok(())
}

/// Runs the `deasim` command with `args` (the program name first) and returns its
/// exit code: the CLI itself ([`deasim_cli::run`]), for the wheel's console entry
/// point (`deasim._cli`). It takes the process's signals and may exit it (`--help`,
/// `--version`, a usage error): not for use inside a running Python program.
#[pyfunction]
fn cli(py: Python<'_>, args: Vec<std::ffi::OsString>) -> u8 {
    py.detach(|| deasim_cli::run(args))
}
