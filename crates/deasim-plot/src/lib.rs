//! # deasim-plot — figures and the HTML report, drawn from result folders
//!
//! Everything here reads what a run wrote (`deasim-study`'s folders and figure
//! data) and draws it, so a figure can be redrawn from the folder alone:
//! - [`plot`]: the primitives (line panels, bars, radars, tables; SVG and PNG with
//!   the embedded DejaVu Sans, text sized for a journal column);
//! - [`figures`]: the figures of a simulation, a study, a ranking, a frequency
//!   response, a static curve (the paper's Figs. 2–11);
//! - [`report`]: the self-contained HTML report of `reproduce`;
//! - [`Error`]: what can go wrong, bad input told from I/O failures
//!   ([`Error::is_bad_input`]).
//!
//! ## Features
//! - `clap`: derives `clap::ValueEnum` for [`plot::Format`], so that a command-line
//!   front end takes `--format svg|png|both` as a typed value.

#![warn(missing_docs)]

mod error;
pub mod figures;
pub mod plot;
pub mod report;

pub use error::{Error, Result};
