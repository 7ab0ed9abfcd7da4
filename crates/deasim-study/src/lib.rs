//! # deasim-study — result folders and the study engine's file formats
//!
//! What every front end of deasim (the CLI, Python, a cluster runner) needs to write
//! and read results the same way, byte for byte:
//! - [`folder`]: a result folder as one consistent set (lock, `--force`/`--resume`,
//!   manifest with SHA-256, atomic writes);
//! - [`records`]: the files of one simulation (`trajectory.csv`, `spectrum.csv`,
//!   `indicators.json`) and the JSON of a resolved case and material;
//! - [`figure_data`]: the long-format data under `figures/` that the figures are
//!   drawn from.

#![warn(missing_docs)]

pub use error::{Error, Result};

pub mod error;
pub mod figure_data;
pub mod folder;
pub mod records;
