//! Typed errors of the figures and the report.
//!
//! Bad input keeps its type: [`Error::Input`] holds the science library's
//! [`deasim::Error`] (a folder that is no result folder) and [`Error::Study`] the
//! result folders' [`deasim_study::Error`], so a front end can tell "the user asked
//! for something impossible" ([`Error::is_bad_input`]: the CLI exits 2) from "the
//! machine failed" (I/O: exit 1). A file a run wrote that cannot be read as deasim
//! writes it names the file, and the row and column where it stops being so.

use std::path::{Path, PathBuf};

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What can go wrong while drawing the figures or writing the report.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Bad input refused by the science library, or by a check of this crate phrased
    /// as one (a folder for `deasim plot` that holds no deasim result).
    #[error(transparent)]
    Input(#[from] deasim::Error),
    /// An error of a result folder or of its figure data (`figures/index.json`).
    #[error(transparent)]
    Study(#[from] deasim_study::Error),
    /// A file or folder that cannot be read, written or created.
    #[error("{what} {}", path.display())]
    Io {
        /// What was being done: "cannot read", "cannot create", ….
        what: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file a run wrote that the science library's checked reader refuses (missing,
    /// a folder, too large, not UTF-8): bad input, like any other file the user names.
    #[error("cannot read {}", path.display())]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// Why, as the science library says it.
        #[source]
        source: deasim::Error,
    },
    /// A CSV file that cannot be opened or whose header cannot be read.
    #[error("cannot read {}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The CSV reader's error.
        #[source]
        source: csv::Error,
    },
    /// A CSV row that the CSV reader cannot read (wrong number of fields, not UTF-8).
    #[error("{}: bad row {row}", path.display())]
    BadRow {
        /// The file.
        path: PathBuf,
        /// The row, counted as a text editor counts lines (the header is row 1).
        row: u64,
        /// The CSV reader's error.
        #[source]
        source: csv::Error,
    },
    /// A column a figure is drawn from is not in the file.
    #[error("{}: no column '{column}' (was it written by deasim?)", path.display())]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The column.
        column: String,
    },
    /// A cell that should hold a number does not.
    #[error("{}: row {row}, column '{column}': '{cell}' is not a number", path.display())]
    NotANumber {
        /// The file.
        path: PathBuf,
        /// The row (the header is row 1).
        row: u64,
        /// The column.
        column: String,
        /// The cell's text.
        cell: String,
        /// The parser's error.
        #[source]
        source: std::num::ParseFloatError,
    },
    /// A JSON file of a run that is not JSON.
    #[error("{} is not JSON", path.display())]
    NotJson {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A figure to inline in the report that is not an SVG document.
    #[error("{} is not an SVG", path.display())]
    NotSvg {
        /// The file.
        path: PathBuf,
    },
    /// plotters failed to draw a figure (should not happen with the built-in
    /// backends; named rather than unwrapped).
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The PNG encoder failed.
    #[error(transparent)]
    Png(#[from] png::EncodingError),
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(what: &'static str, path: &Path, source: std::io::Error) -> Error {
        Error::Io {
            what,
            path: path.to_path_buf(),
            source,
        }
    }

    /// Whether the cause is bad input: [`Error::Input`], [`Error::Unreadable`], or an [`Error::Study`] that
    /// is ([`deasim_study::Error::is_bad_input`]).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Input(_) | Error::Unreadable { .. } => true,
            Error::Study(e) => e.is_bad_input(),
            _ => false,
        }
    }
}

/// `.map_err(io("cannot read", path))`: an [`Error::Io`] maker for `map_err`.
pub(crate) fn io<'a>(
    what: &'static str,
    path: &'a Path,
) -> impl FnOnce(std::io::Error) -> Error + 'a {
    move |e| Error::io(what, path, e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_is_told_from_machine_failures() {
        let bad = deasim::Error::invalid("plot", "x", "no such folder");
        assert!(Error::from(bad.clone()).is_bad_input());
        assert!(Error::from(deasim_study::Error::from(bad)).is_bad_input());
        let io = Error::io(
            "cannot read",
            Path::new("f.csv"),
            std::io::Error::other("gone"),
        );
        assert!(!io.is_bad_input());
        assert_eq!(io.to_string(), "cannot read f.csv");
    }
}
