//! Errors as Python exceptions: bad input (the library's [`deasim::Error`], and the
//! study engine's errors that are bad input) raises `deasim.DeasimError`, a
//! `ValueError`, whose message is the CLI's one line (the error and its causes, joined
//! by `": "`); a file or folder that cannot be read or written raises `OSError`; a run
//! stopped by Ctrl-C raises `KeyboardInterrupt`, saying what was saved.

use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

pyo3::create_exception!(
    deasim,
    DeasimError,
    PyValueError,
    "Bad input to deasim: an unknown key, a value out of range, a file that is not a deasim file. The message is the one line `deasim` prints after `error:`."
);

/// The one-line message of `e` and its causes, as the CLI prints it (`{:#}` of anyhow).
pub fn message(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let next = s.to_string();
        if !text.ends_with(&next) {
            text.push_str(": ");
            text.push_str(&next);
        }
        source = s.source();
    }
    text
}

/// A [`deasim::Error`] (always bad input) as `DeasimError`.
pub fn input(e: deasim::Error) -> PyErr {
    DeasimError::new_err(message(&e))
}

/// A [`deasim_study::Error`] as the Python exception of its kind.
pub fn study(e: deasim_study::Error) -> PyErr {
    let text = message(&e);
    if e.is_bad_input() {
        DeasimError::new_err(text)
    } else if e.is_interrupted() || matches!(e, deasim_study::Error::Stopped { .. }) {
        PyKeyboardInterrupt::new_err(text)
    } else if matches!(e, deasim_study::Error::Io { .. }) {
        PyOSError::new_err(text)
    } else {
        PyRuntimeError::new_err(text)
    }
}

/// Bad input found by this layer (a Python value of the wrong type), as
/// `DeasimError` with the library's wording.
pub fn invalid(key: &str, value: &str, expected: &str) -> PyErr {
    input(deasim::Error::invalid(key, value, expected))
}
