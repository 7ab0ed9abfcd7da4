//! Which figures each command draws, and the data files they are drawn from.
//!
//! Every figure is drawn from files a run wrote, so `deasim plot DIR` redraws
//! exactly what the run drew, without simulating again; one module per kind of
//! result:
//! - [`simulation`]: the five figures of one `simulate` run (`trajectory.csv`,
//!   `spectrum.csv`, `indicators.json`);
//! - [`study`]: a study's panel set per parameter group (`figures/index.json`,
//!   `figures/PREFIX_*.csv`), its radars and comprehensive radar (the ranking files,
//!   `parameter_influence.csv`) and the pre-stretch modulator
//!   (`modulator/influence_by_prestretch.csv`): the paper's Figs. 2–11;
//! - [`acceptability`]: each value's rank over uniformly drawn weights
//!   (`rank_acceptability.csv`, `deasim rank --weight-samples`);
//! - [`response`]: the frequency response (`frequency_response.csv` and `.json`);
//! - [`statics`]: the static voltage–stretch curve of `deasim statics --curve`;
//! - [`regime`]: the bifurcation diagram and the regime map (`bifurcation.csv`,
//!   `bifurcation_points.csv`, `regime_map.csv` and their JSON);
//! - [`sensitivity`]: the Sobol' indices or Morris statistics of a sensitivity study
//!   (`sensitivity.csv`);
//! - [`pareto`]: the front of `deasim optimize` (`evaluations.csv`, `pareto.csv`,
//!   `optimize.json`);
//! - [`fit`]: a hyperelastic law fitted by `deasim fit` against its data
//!   (`NAME.fit.csv`, `NAME.fit_curve.csv`);
//! - `read` (private): the CSV and JSON readers they share.
//!
//! This module holds what they share: the [`PlotOptions`], the kinds of result
//! folder ([`ResultKind`], [`result_kind`]) and [`plot_dir`], which redraws any of
//! them.

pub mod acceptability;
pub mod envelope;
pub mod fit;
pub mod pareto;
pub(crate) mod read;
pub mod regime;
pub mod response;
pub mod sensitivity;
pub mod simulation;
pub mod statics;
pub mod study;

pub use acceptability::acceptability_figure;
pub use envelope::envelope_figure;
pub use fit::fit_figure;
pub use pareto::pareto_figure;
pub use regime::{bifurcation_figure, regime_map_figure};
pub use response::frequency_response_figure;
pub use sensitivity::sensitivity_figure;
pub use simulation::simulation_figures;
pub use statics::statics_figure;
pub use study::{ranking_figures, study_figures, MAX_RADAR};

use crate::plot::{Format, Series};
use crate::Result;
use deasim_study::figure_data::case_facts;
use deasim_study::folder::REPRODUCE_MODES;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// How figures are drawn.
#[derive(Debug, Clone, Copy)]
pub struct PlotOptions {
    /// Image formats.
    pub format: Format,
    /// Length of the steady-state detail window at the end of a run, s.
    pub steady_window: f64,
    /// Plot spectra with a logarithmic amplitude axis.
    pub log_spectrum: bool,
    /// Draw the drive voltage on a second axis of the time response.
    pub voltage_trace: bool,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            format: Format::Svg,
            steady_window: 0.02,
            log_spectrum: false,
            voltage_trace: true,
        }
    }
}

/// A title from the resolved case under `info["case"]`, without the `skip` facts.
fn facts_title(info: &Value, skip: &[&str]) -> String {
    info.get("case")
        .map(|c| {
            case_facts(c)
                .into_iter()
                .filter(|f| !skip.contains(&f.0))
                .map(|f| f.1)
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default()
}

fn series(label: &str, color: usize, x: Vec<f64>, y: Vec<f64>) -> Series {
    Series {
        label: label.to_string(),
        color,
        x,
        y,
        style: crate::plot::Style::Solid,
    }
}

/// Upper end of a spectrum plot: a few times the highest dominant frequency.
fn spectrum_top(dominant: impl Iterator<Item = f64>, data_top: f64) -> f64 {
    let d = dominant.filter(|f| f.is_finite()).fold(0.0, f64::max);
    if d > 0.0 {
        (4.0 * d).clamp(50.0, data_top.max(50.0))
    } else {
        data_top
    }
}

/// What kind of result folder `dir` is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResultKind {
    /// A `simulate` output.
    Simulation,
    /// A study (or one preload mode of `reproduce`) with figure data.
    Study,
    /// A `reproduce` output (both preload modes).
    Reproduce,
    /// A `frequency-response` output.
    FrequencyResponse,
    /// A `bifurcation` output.
    Bifurcation,
    /// A `regime-map` output.
    RegimeMap,
    /// A sensitivity study (`sensitivity.csv`).
    Sensitivity,
    /// An `optimize` output (`optimize.json`, `pareto.csv`).
    Optimize,
}

/// Recognises a result folder by its files.
pub fn result_kind(dir: &Path) -> Result<ResultKind> {
    if dir.join("trajectory.csv").is_file() {
        Ok(ResultKind::Simulation)
    } else if dir.join("frequency_response.csv").is_file() {
        Ok(ResultKind::FrequencyResponse)
    } else if dir.join("bifurcation.json").is_file() {
        Ok(ResultKind::Bifurcation)
    } else if dir.join("regime_map.json").is_file() {
        Ok(ResultKind::RegimeMap)
    } else if dir.join("optimize.json").is_file() && dir.join("pareto.csv").is_file() {
        Ok(ResultKind::Optimize)
    } else if dir.join("sensitivity.csv").is_file() {
        Ok(ResultKind::Sensitivity)
    } else if dir.join("figures/index.json").is_file() {
        Ok(ResultKind::Study)
    } else if REPRODUCE_MODES
        .iter()
        .all(|m| dir.join(m).join("figures/index.json").is_file())
    {
        Ok(ResultKind::Reproduce)
    } else if dir.join("cases.csv").is_file() && dir.join("study.json").is_file() {
        Err(deasim::Error::invalid(
            "plot",
            &dir.display().to_string(),
            "a study run without --plot has no figure data: add them with the same study command and --resume --plot (the cases the figures draw are simulated again), or `deasim merge … --plot` for shards",
        )
        .into())
    } else if dir.is_file() {
        Err(deasim::Error::invalid(
            "plot",
            &dir.display().to_string(),
            "is a file: deasim plot takes the result folder a command wrote (its --out)",
        )
        .into())
    } else if !dir.is_dir() {
        Err(deasim::Error::invalid("plot", &dir.display().to_string(), "no such folder").into())
    } else {
        Err(deasim::Error::invalid(
            "plot",
            &dir.display().to_string(),
            "not a deasim result: expected trajectory.csv (simulate), frequency_response.csv (frequency-response), bifurcation.json (bifurcation), regime_map.json (regime-map), sensitivity.csv (a sobol or morris study), optimize.json (optimize), figures/index.json (study --plot) or dead-load/ and released/ (reproduce)"
        )
        .into())
    }
}

/// `deasim plot DIR`: redraws every figure of a result folder.
pub fn plot_dir(dir: &Path, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    match result_kind(dir)? {
        ResultKind::Simulation => simulation_figures(dir, opts),
        ResultKind::Study => study_figures(dir, opts),
        ResultKind::FrequencyResponse => frequency_response_figure(dir, opts.format),
        ResultKind::Bifurcation => bifurcation_figure(dir, opts.format),
        ResultKind::RegimeMap => regime_map_figure(dir, opts.format),
        ResultKind::Optimize => pareto_figure(dir, opts.format),
        ResultKind::Sensitivity => {
            let name = read::read_json(&dir.join("study.json"))
                .ok()
                .and_then(|v| v.get("name").and_then(Value::as_str).map(str::to_string))
                .unwrap_or_default();
            sensitivity_figure(dir, &name, opts.format)
        }
        ResultKind::Reproduce => {
            let mut files = Vec::new();
            for m in REPRODUCE_MODES {
                files.extend(study_figures(&dir.join(m), opts)?);
            }
            Ok(files)
        }
    }
}
