//! `optimize`: the Pareto design of a problem by NSGA-II (the library's
//! [`deasim::design::optimize`], run by [`deasim_study::optimize_files::run_optimize`], as
//! `deasim optimize`): every design a case of the problem's `[baseline]` with its
//! factors set, scored by the objectives (e.g. `max steady_amplitude`) under the
//! constraints, into a folder of `optimize.json`, `evaluations.csv`, `pareto.csv`
//! and `cases.csv`, journaled and resumable.

use crate::convert;
use crate::errors::{self, invalid};
use crate::study::{report, setting_text};
use deasim::design::optimize::Problem;
use deasim_study::folder::{IfExists, ResultDir};
use deasim_study::optimize_files::{apply_case_settings, run_optimize, OptimizeSettings};
use deasim_study::run::{Progress, Start};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The problem of `source`: a path to an optimisation TOML file, or a dict of its keys.
fn problem(source: &Bound<'_, PyAny>) -> PyResult<Problem> {
    if let Ok(s) = source.cast::<PyString>() {
        let path: String = s.extract()?;
        return Problem::from_toml_file(Path::new(&path)).map_err(errors::input);
    }
    if source.is_instance_of::<PyDict>() {
        let mut json = convert::to_json(source, "problem")?;
        if let Some(obj) = json.as_object_mut() {
            obj.entry("name")
                .or_insert_with(|| serde_json::Value::String("optimize".into()));
        }
        let text = convert::toml_text(&json, "problem")?;
        return Problem::from_toml_str(&text, Path::new("problem dict")).map_err(errors::input);
    }
    Err(invalid(
        "problem",
        &source.repr().map(|r| r.to_string()).unwrap_or_default(),
        "expected a path to an optimisation TOML file or a dict of its keys",
    ))
}

/// Runs the problem `source` (with the case `settings` on top of its baseline) into
/// the folder `out`, as `deasim optimize --out OUT` (`resume`, `force` as its flags;
/// `threads` 0: all cores, results do not depend on it); `progress(done, total)` is
/// called as evaluations finish. Returns the paths of the files written; Ctrl-C
/// stops it with the journal kept (`resume=True` continues).
#[pyfunction]
#[pyo3(signature = (source, settings, out, threads = 0, resume = false, force = false, max_cases = deasim::design::study::DEFAULT_MAX_CASES, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn optimize(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    settings: &Bound<'_, PyDict>,
    out: PathBuf,
    threads: usize,
    resume: bool,
    force: bool,
    max_cases: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<Vec<String>> {
    if resume && force {
        return Err(invalid(
            "resume",
            "True",
            "resume and force exclude each other",
        ));
    }
    deasim_study::source::check_threads(threads).map_err(errors::study)?;
    let mut problem = problem(source)?;
    let mut pairs = Vec::new();
    for (k, v) in settings.iter() {
        let key = deasim::run::case::canonical_key(&k.extract::<String>()?);
        let value = setting_text(&key, &v)?;
        pairs.push((key, value));
    }
    let pairs: Vec<(&str, &str)> = pairs
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect();
    apply_case_settings(&mut problem, &pairs).map_err(errors::study)?;
    problem.check_size(max_cases).map_err(errors::input)?;
    let total = problem.population * problem.generations;
    let stop = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let on_progress = |p: Progress| match p {
        Progress::Started { saved, .. } => {
            done.fetch_add(saved, Ordering::SeqCst);
        }
        Progress::CaseDone(_) => {
            done.fetch_add(1, Ordering::SeqCst);
        }
    };
    let (run, interrupted) = crate::interrupt::run(
        py,
        &stop,
        || {
            let rd = ResultDir::open(
                &out,
                IfExists::from_flags(resume, force),
                deasim_study::folder::Writer::Optimize,
            )?;
            let start = if resume && rd.had_files() {
                Start::Resume
            } else {
                Start::Fresh
            };
            let settings = OptimizeSettings {
                threads,
                stop: &stop,
                progress: &on_progress,
                max_cases,
            };
            let run = run_optimize(&problem, &out, start, &settings)?;
            rd.finish()?;
            Ok::<_, deasim_study::Error>(run)
        },
        {
            let (mut last, done, progress) = (None, &done, progress.as_ref());
            move |py| report(py, progress, &mut last, done.load(Ordering::SeqCst), total)
        },
    );
    match (run, interrupted) {
        (Ok(run), None) => Ok(run.files.iter().map(|p| p.display().to_string()).collect()),
        (Err(deasim_study::Error::Stopped { dir, .. }), why) => match why {
            Some(e) if !e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) => Err(e),
            _ => Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(format!(
                "interrupted: the evaluations so far are journaled in {}; optimize(..., out={:?}, resume=True) continues",
                dir.display(),
                dir.display().to_string()
            ))),
        },
        (Err(e), _) => Err(errors::study(e)),
        (Ok(_), Some(e)) => Err(e),
    }
}
