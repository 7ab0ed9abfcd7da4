//! Typed errors of the library.
//!
//! Every variant names the offending parameter or file and carries the value that
//! explains it, so that a caller (the CLI, a study runner, a Python binding) can report
//! it without re-deriving context. The library never prints and never exits.

use std::path::PathBuf;

/// Result alias used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong before or while setting up a simulation.
///
/// A run that *starts* and then fails numerically (collapse, divergence, step-size
/// underflow) is not an error: it is a [`crate::numerics::solver::Termination`] outcome.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A numeric parameter is outside its admissible range.
    #[error("{name} = {} is out of range: {expected}", number(*value))]
    OutOfRange {
        /// Parameter name as the user spells it (`thickness`, `prestretch`, …).
        name: String,
        /// The rejected value, in SI units.
        value: f64,
        /// The admissible range, in words.
        expected: String,
    },
    /// A value could not be understood at all (a word where a number belongs, an
    /// unknown waveform, a quantity with the wrong unit).
    #[error("{name}: cannot use '{value}': {expected}")]
    InvalidValue {
        /// Parameter name as the user spells it.
        name: String,
        /// The rejected text.
        value: String,
        /// What is accepted instead.
        expected: String,
    },
    /// A configuration key that does not exist.
    #[error("unknown key '{key}'{}; accepted keys: {accepted}", suggestion.as_ref().map(|s| format!(" (did you mean '{s}'?)")).unwrap_or_default())]
    UnknownKey {
        /// The key as written.
        key: String,
        /// The closest accepted key, if one is close.
        suggestion: Option<String>,
        /// The list of accepted keys.
        accepted: String,
    },
    /// A material name that is neither a preset nor a readable file.
    #[error("unknown material '{name}': use one of the presets {presets} or a path to a material TOML file")]
    UnknownMaterial {
        /// The name as given.
        name: String,
        /// The preset names.
        presets: String,
    },
    /// A material whose small-strain shear modulus is not positive.
    #[error("material '{name}' is unstable at small strain: its shear modulus Σ μᵢαᵢ/2 = {shear_modulus} Pa must be > 0")]
    UnstableMaterial {
        /// Material name.
        name: String,
        /// The computed small-strain shear modulus, Pa.
        shear_modulus: f64,
    },
    /// A file (material, case) that could not be read or parsed.
    #[error("{}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What went wrong, with line and column where known.
        message: String,
    },
    /// An iterative inversion that did not converge.
    #[error("{what} did not converge: {detail}")]
    NoConvergence {
        /// What was being solved.
        what: String,
        /// Why it stopped.
        detail: String,
    },
    /// The computation was stopped from outside ([`crate::base::interrupt::request`]:
    /// Ctrl-C, SIGTERM, `KeyboardInterrupt`) before it finished: there is no result.
    #[error("interrupted before the computation finished")]
    Interrupted,
}

impl Error {
    /// Shorthand for [`Error::OutOfRange`].
    pub fn out_of_range(name: &str, value: f64, expected: &str) -> Self {
        Error::OutOfRange {
            name: name.to_string(),
            value,
            expected: expected.to_string(),
        }
    }

    /// Shorthand for [`Error::InvalidValue`].
    pub fn invalid(name: &str, value: &str, expected: &str) -> Self {
        Error::InvalidValue {
            name: name.to_string(),
            value: value.to_string(),
            expected: expected.to_string(),
        }
    }
}

/// A number as a person writes it, for messages: plain in [1e-4, 1e7), in exponent
/// form outside (so `1e300` is not printed with three hundred digits), `0` for ±0,
/// always round-tripping.
pub fn number(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if !x.is_finite() || (1e-4..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn require_positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::out_of_range(
            name,
            value,
            "must be a finite number > 0",
        ))
    }
}

/// Checks that `value` is finite.
pub(crate) fn require_finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::out_of_range(name, value, "must be a finite number"))
    }
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn numbers_read_as_written() {
        assert_eq!(number(1e-300), "1e-300");
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(40.0), "40");
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(0.0001), "0.0001");
    }
}
