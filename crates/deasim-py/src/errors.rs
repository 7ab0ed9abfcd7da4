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

/// The engine's advice in the CLI's words, and the same advice in Python's: its
/// flags become the keywords of `run_study` and `save` (in this order: the longer
/// phrases first).
const PYTHON_WORDS: [(&str, &str); 7] = [
    (
        "run the command again with --force",
        "run it again with force=True",
    ),
    (
        "a flag may set only keys the study does not vary (change the study file instead)",
        "a keyword may set only keys the study does not vary (change the study instead)",
    ),
    (
        "(--max-cases raises the limit)",
        "(max_cases= raises the limit)",
    ),
    ("--force replaces only", "force=True replaces only"),
    ("--resume", "resume=True"),
    ("--force", "force=True"),
    ("another --out", "another out="),
];

/// `text` with the CLI's flags in its advice replaced by Python's keywords.
pub fn python_words(text: &str) -> String {
    PYTHON_WORDS
        .iter()
        .fold(text.to_string(), |t, (cli, py)| t.replace(cli, py))
}

/// A [`deasim::Error`] (always bad input) as `DeasimError`.
pub fn input(e: deasim::Error) -> PyErr {
    DeasimError::new_err(python_words(&message(&e)))
}

/// A [`deasim_study::Error`] as the Python exception of its kind.
pub fn study(e: deasim_study::Error) -> PyErr {
    let text = python_words(&message(&e));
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
