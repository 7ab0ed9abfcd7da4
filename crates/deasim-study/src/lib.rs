//! # deasim-study — the study engine and its result folders
//!
//! What every front end of deasim (the CLI, Python, a cluster runner) needs to run a
//! study and to write and read its results the same way, byte for byte. The library
//! never prints and never exits: progress is a callback ([`run::Progress`]), a stop
//! request is an `AtomicBool` passed in, warnings are returned as text, errors are
//! typed ([`Error`]).
//!
//! - [`run`]: [`run::run_study`], one journaled, resumable, stoppable run of a study
//!   (or of one shard of it) into its folder;
//! - [`journal`]: the journal as a small trait ([`journal::Journal`]) and its JSONL
//!   file ([`journal::JsonlJournal`]);
//! - [`cases`]: `cases.csv` ([`cases::CaseRecord`], one documented field a column);
//! - [`study_file`]: `study.json`, the resolved study and its identity;
//! - [`ranking_files`]: the ranking CSVs of the radar-chart design method;
//! - [`acceptability_files`]: the files of its acceptability analysis (SMAA: how
//!   much of the ranking survives unknown weights);
//! - [`warnings`]: the cost estimate of a big plan and the plausibility warnings;
//! - [`source`]: the `paper` study or a study file, with case settings on top;
//! - [`shard`] and [`merge`]: a study split for a cluster, and put back together
//!   byte-identical to the unsharded run;
//! - [`folder`]: a result folder as one consistent set (lock, `--force`/`--resume`,
//!   manifest with SHA-256, atomic writes);
//! - [`records`]: the files of one simulation (`trajectory.csv`, `spectrum.csv`,
//!   `indicators.json`) and the JSON of a resolved case and material;
//! - [`figure_data`]: the long-format data under `figures/` that the figures are
//!   drawn from;
//! - [`fit_files`]: the files of a material fit (`deasim fit`);
//! - [`regime_files`]: the files of a bifurcation diagram and a regime map;
//! - [`envelope_files`]: the files of a failure envelope (`deasim envelope`);
//! - [`sensitivity_files`]: `sensitivity.csv` of a Sobol' or Morris study;
//! - [`optimize_files`]: a design problem solved by NSGA-II generation by
//!   generation, journaled and resumable (`deasim optimize`);
//! - [`cells`]: how numbers are written in CSV cells.

//!
//! ## Example: a study into a result folder, as the CLI runs it
//! ```
//! use deasim::design::study::Study;
//! use deasim_study::folder::{IfExists, ResultDir, Writer};
//! use deasim_study::run::{run_study, RunSettings, Start};
//! use std::sync::atomic::AtomicBool;
//!
//! let study = Study::from_toml_str(
//!     "name = \"doc\"\n[baseline]\nduration = \"0.05s\"\n[vary]\nmode = \"oat\"\nvoltage = [\"1kV\", \"5kV\"]\n",
//!     std::path::Path::new("doc.toml"),
//! )?;
//! let plan = study.plan()?;
//! let dir = std::env::temp_dir().join(format!("deasim-study-doc-{}", std::process::id()));
//! // Locks the folder; refuses one with foreign files; `Resume` would continue a journal.
//! let folder = ResultDir::open(&dir, IfExists::Replace, Writer::Study)?;
//! let stop = AtomicBool::new(false); // a signal handler may set it: the run then ends
//! let run = run_study(
//!     &study,
//!     &plan,
//!     &dir,
//!     Start::Fresh,
//!     None, // or Some(&ShardSpec { .. }): one shard of the study
//!     &RunSettings {
//!         threads: 0,
//!         save_trajectories: false,
//!         keep_trajectories: &|_| false,
//!         stop: &stop,
//!         progress: &|_| {},
//!     },
//! )?;
//! folder.finish()?; // manifest.json, last: the folder is complete
//! assert_eq!(run.records.len(), 2);
//! assert!(dir.join("cases.csv").is_file() && dir.join("journal.jsonl").is_file());
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub use error::{Error, Result};

pub mod acceptability_files;
pub mod cases;
pub mod cells;
pub mod envelope_files;
pub mod error;
pub mod figure_data;
pub mod fit_files;
pub mod folder;
pub mod journal;
pub mod merge;
pub mod optimize_files;
pub mod ranking_files;
pub mod records;
pub mod regime_files;
pub mod run;
pub mod sensitivity_files;
pub mod shard;
pub mod source;
pub mod study_file;
pub mod warnings;
