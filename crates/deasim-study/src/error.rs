//! Typed errors of the result folders and the study engine.
//!
//! Bad input keeps its type ([`Error::Input`] holds the science library's
//! [`deasim::Error`]), so a front end can tell "the user asked for something
//! impossible" (the CLI exits 2, Python raises `ValueError`) from "the machine failed"
//! (I/O: exit 1, `OSError`). Every I/O error names the file or folder.

use std::path::{Path, PathBuf};

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What can go wrong while writing or reading a result folder.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Bad input, refused by the science library or by a check of this crate phrased
    /// as one (a folder that is a symbolic link, a journal of another study).
    #[error(transparent)]
    Input(#[from] deasim::Error),
    /// A file or folder that cannot be read, written, created, locked or removed.
    #[error("{what} {}", path.display())]
    Io {
        /// What was being done: "cannot read", "cannot write to folder", ….
        what: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// Data that cannot be encoded as CSV or JSON (should not happen for finite
    /// records; named rather than unwrapped).
    #[error("cannot encode {what}")]
    Encode {
        /// What was being encoded.
        what: &'static str,
        /// The encoder's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A file that is not in the format deasim writes (a figure index that is not
    /// JSON, a CSV row that does not parse).
    #[error("{}: {what}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// What is wrong, in words.
        what: String,
        /// The parser's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A command stopped by SIGINT or SIGTERM: the message says what was saved and
    /// how to go on (the CLI prints it without `error:` and exits 130).
    #[error("{0}")]
    Interrupted(String),
    /// A study run stopped by its stop request ([`crate::run::RunSettings::stop`])
    /// before every case ran: what is saved, and where. A front end adds how to go on
    /// (the CLI: its command line with `--resume`) and reports an
    /// [`Error::Interrupted`].
    #[error("interrupted: {saved} of {cases} cases saved in {}", dir.display())]
    Stopped {
        /// Cases in the journal.
        saved: usize,
        /// Cases of the run (the study's, or its shard's).
        cases: usize,
        /// The study folder.
        dir: PathBuf,
    },
    /// Shards that do not make one study, or a shard that cannot be run or merged as
    /// asked: shards of different studies, a missing or repeated `K`, an incomplete
    /// shard, a bad `K/N`, Slurm's variables absent. Bad input (exit 2).
    #[error("{0}")]
    Shards(String),
    /// Another error with the context it happened in (`figures/index.json: group 'x'`).
    #[error("{context}")]
    Context {
        /// Where it happened.
        context: String,
        /// What happened.
        #[source]
        source: Box<Error>,
    },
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

    /// A file not in the expected format.
    pub fn malformed(
        path: &Path,
        what: impl Into<String>,
        source: impl std::error::Error + Send + Sync + 'static,
    ) -> Error {
        Error::Malformed {
            path: path.to_path_buf(),
            what: what.into(),
            source: Box::new(source),
        }
    }

    /// An encoding error.
    pub fn encode(
        what: &'static str,
        source: impl std::error::Error + Send + Sync + 'static,
    ) -> Error {
        Error::Encode {
            what,
            source: Box::new(source),
        }
    }

    /// This error inside `context`.
    pub fn context(self, context: impl Into<String>) -> Error {
        Error::Context {
            context: context.into(),
            source: Box::new(self),
        }
    }

    /// Whether the cause is bad input ([`Error::Input`], possibly under context).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Input(_) | Error::Shards(_) => true,
            Error::Context { source, .. } => source.is_bad_input(),
            _ => false,
        }
    }

    /// Whether this is an interruption ([`Error::Interrupted`] or [`Error::Stopped`]).
    pub fn is_interrupted(&self) -> bool {
        matches!(self, Error::Interrupted(_) | Error::Stopped { .. })
    }
}

/// `.map_err(io("cannot read", path))`: an [`Error::Io`] maker for `map_err`.
pub(crate) fn io<'a>(
    what: &'static str,
    path: &'a Path,
) -> impl FnOnce(std::io::Error) -> Error + 'a {
    move |e| Error::io(what, path, e)
}
