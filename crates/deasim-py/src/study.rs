//! Studies: planned from `"paper"`, a study file or a dict; run here (in memory, or
//! into a result folder exactly as `deasim study` writes it) or case by case on other
//! machines (Dask workers), and put together bit for bit as one local run.
//!
//! Every case of a study is the library's `simulate` of a planned case, recorded as a
//! row of `cases.csv` ([`deasim_study::cases::CaseRecord`]); a record's JSON is a line
//! of the study's journal, and is what a worker sends back. A record is
//! deterministic (the same case gives the same bits on any machine with this build),
//! so where a case ran does not change the result.

use crate::convert::{self, to_python};
use crate::errors::{self, invalid};
use deasim::design::sensitivity::Sampling;
use deasim::design::study::{self, PlannedCase, Study};
use deasim_study::cases::{self, CaseRecord};
use deasim_study::folder::{sha256_hex, IfExists, ResultDir};
use deasim_study::run::{begin_run, BegunRun, Progress, RunSettings, Start};
use deasim_study::study_file::SamplingEntry;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyString};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Where a study came from, enough to plan it again on another machine.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Spec {
    /// `paper`, or None for a study file's text.
    paper: bool,
    /// The study file's text (a file's, or a dict's as TOML).
    toml: Option<String>,
    /// The study file's path (material paths are relative to its folder).
    path: Option<String>,
    /// Case settings on top of the baseline, as text.
    settings: Vec<(String, String)>,
    /// The largest plan accepted.
    max_cases: usize,
}

/// A planned study: its cases, and the text that plans it again anywhere.
#[pyclass(frozen, module = "deasim._core")]
pub struct PlannedStudy {
    study: Study,
    plan: Vec<PlannedCase>,
    spec: Spec,
    sha256: String,
}

/// The study file of a dict, as its path in messages.
const DICT_PATH: &str = "study dict (as TOML)";

fn plan(spec: Spec) -> PyResult<PlannedStudy> {
    let pairs: Vec<(&str, &str)> = spec
        .settings
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect();
    let study = if spec.paper {
        deasim_study::source::load_study("paper", &pairs).map_err(errors::study)?
    } else {
        let text = spec.toml.as_deref().unwrap_or_default();
        let path = PathBuf::from(spec.path.as_deref().unwrap_or(DICT_PATH));
        let mut s = Study::from_toml_str(text, &path).map_err(|e| {
            if spec.path.is_none() {
                convert::dict_error(e, DICT_PATH, "study dict", text)
            } else {
                errors::input(e)
            }
        })?;
        deasim_study::source::apply_case_settings(&mut s, &pairs, false).map_err(errors::study)?;
        s
    };
    let plan = study.plan_limited(spec.max_cases).map_err(errors::input)?;
    let json = deasim_study::study_file::study_json(&study, &plan).map_err(errors::study)?;
    Ok(PlannedStudy {
        study,
        plan,
        spec,
        sha256: sha256_hex(&json),
    })
}

/// A case setting's value as the text a flag would carry (numbers in their shortest
/// round-tripping form: SI, as a plain number in a file).
pub(crate) fn setting_text(key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(match convert::raw_value(key, value)? {
        deasim::run::case::RawValue::Number(x) => x.to_string(),
        deasim::run::case::RawValue::Text(t) => t,
    })
}

#[pymethods]
impl PlannedStudy {
    /// Plans `source` (`"paper"`, a study file's path, or a dict of a study file's
    /// keys) with the case `settings` set on top of its baseline.
    #[staticmethod]
    #[pyo3(signature = (source, settings, max_cases = study::DEFAULT_MAX_CASES))]
    fn new(
        py: Python<'_>,
        source: &Bound<'_, PyAny>,
        settings: &Bound<'_, PyDict>,
        max_cases: usize,
    ) -> PyResult<PlannedStudy> {
        let mut pairs = Vec::new();
        for (k, v) in settings.iter() {
            let key: String = k.extract()?;
            let key = deasim::run::case::canonical_key(&key);
            pairs.push((key.clone(), setting_text(&key, &v)?));
        }
        let mut spec = Spec {
            paper: false,
            toml: None,
            path: None,
            settings: pairs,
            max_cases,
        };
        if let Ok(s) = source.cast::<PyString>() {
            let s: String = s.extract()?;
            let s = s.as_str();
            if s == "paper" {
                spec.paper = true;
            } else {
                let path = Path::new(s);
                let text =
                    deasim::base::input::read_text(path, deasim::base::input::MAX_INPUT_BYTES)
                        .map_err(errors::input)?;
                spec.toml = Some(text);
                // Absolute, so that a worker in another folder resolves the study's
                // material paths as the client does.
                spec.path = Some(
                    path.canonicalize()
                        .map_or_else(|_| s.to_string(), |p| p.display().to_string()),
                );
            }
        } else if source.is_instance_of::<PyDict>() {
            let mut json = convert::to_json(source, "study")?;
            // A study dict without a name is "study" (a file's is its file name).
            if let Some(obj) = json.as_object_mut() {
                obj.entry("name")
                    .or_insert_with(|| serde_json::Value::String("study".into()));
            }
            spec.toml = Some(convert::toml_text(&json, "study")?);
        } else {
            return Err(invalid(
                "study",
                &source.repr().map(|r| r.to_string()).unwrap_or_default(),
                "expected \"paper\", a path to a study TOML file, or a dict of its keys",
            ));
        }
        py.detach(|| plan(spec))
    }

    /// The study planned again from [`PlannedStudy::spec`] (on a Dask worker).
    #[staticmethod]
    fn from_spec(py: Python<'_>, spec: &str) -> PyResult<PlannedStudy> {
        let spec: Spec = serde_json::from_str(spec).map_err(|e| {
            invalid(
                "study spec",
                spec,
                &format!("not a deasim study spec ({e})"),
            )
        })?;
        py.detach(|| plan(spec))
    }

    /// The text that plans this study again ([`PlannedStudy::from_spec`]).
    #[getter]
    fn spec(&self) -> String {
        serde_json::to_string(&self.spec).expect("a spec is JSON")
    }

    /// The SHA-256 of the study's `study.json`: its identity (settings, cases, deasim
    /// version).
    #[getter]
    fn plan_sha256(&self) -> &str {
        &self.sha256
    }

    /// The study's name.
    #[getter]
    fn name(&self) -> &str {
        &self.study.name
    }

    /// The number of planned cases.
    fn __len__(&self) -> usize {
        self.plan.len()
    }

    /// The planned cases as `cases.csv` rows without results.
    fn planned_cases<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let rows: Vec<CaseRecord> = self.plan.iter().map(cases::planned_record).collect();
        to_python(py, &rows)
    }

    /// What `deasim study` prints before it runs: the cost estimate of a big plan
    /// and the plausibility warnings of the cases.
    fn warnings(&self) -> Vec<String> {
        let mut w: Vec<String> = deasim_study::warnings::estimate(&self.plan, 0)
            .into_iter()
            .collect();
        w.extend(deasim_study::warnings::plausibility_warnings(
            &self.study,
            &self.plan,
        ));
        w
    }

    /// Runs the cases `ids` on `threads` threads (0: all cores) and returns their
    /// records as JSON text (journal lines without the newline), in `ids` order.
    #[pyo3(signature = (ids, threads = 1))]
    fn run_cases(&self, py: Python<'_>, ids: Vec<usize>, threads: usize) -> PyResult<Vec<String>> {
        deasim_study::source::check_threads(threads).map_err(errors::study)?;
        let selected: Vec<PlannedCase> = ids
            .iter()
            .map(|&i| {
                self.plan.get(i).cloned().ok_or_else(|| {
                    invalid(
                        "case id",
                        &i.to_string(),
                        &format!("this study has {} cases", self.plan.len()),
                    )
                })
            })
            .collect::<PyResult<_>>()?;
        let records = simulate_records(py, &selected, threads, None)?;
        let by_id: std::collections::HashMap<usize, CaseRecord> =
            records.into_iter().map(|r| (r.case_id, r)).collect();
        ids.iter()
            .map(|i| {
                serde_json::to_string(&by_id[i])
                    .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
            })
            .collect()
    }

    /// The result of records computed elsewhere (JSON text of [`PlannedStudy::run_cases`]),
    /// each checked against the plan; every case must be there once.
    fn result(&self, records: Vec<String>) -> PyResult<StudyResult> {
        let mut seen = vec![false; self.plan.len()];
        let mut out = Vec::with_capacity(records.len());
        for text in &records {
            let r = parse_record(text)?;
            deasim_study::journal::check_against_plan(&r, &self.plan, &mut seen)
                .map_err(|why| invalid("record", &r.case_id.to_string(), &why))?;
            out.push(r);
        }
        if let Some(missing) = seen.iter().position(|s| !s) {
            return Err(invalid(
                "records",
                &format!("{} of {}", out.len(), self.plan.len()),
                &format!("case {missing} is missing"),
            ));
        }
        out.sort_by_key(|r| r.case_id);
        Ok(StudyResult {
            name: self.study.name.clone(),
            records: out,
            folder: None,
            sampling: self.study.sampling.clone(),
        })
    }

    /// Runs the whole study here, in memory, on `threads` threads (0: all cores);
    /// `progress(done, total)` is called as cases finish. Ctrl-C stops it
    /// (`KeyboardInterrupt`; nothing is kept: give `out=` to keep finished cases).
    #[pyo3(signature = (threads = 0, progress = None))]
    fn run(
        &self,
        py: Python<'_>,
        threads: usize,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<StudyResult> {
        self.check_memory(threads)?;
        let records = simulate_records(py, &self.plan, threads, progress.as_ref())?;
        Ok(StudyResult {
            name: self.study.name.clone(),
            records,
            folder: None,
            sampling: self.study.sampling.clone(),
        })
    }

    /// Refuses `threads` beyond four per core, and a plan whose running cases could
    /// not fit in this machine's memory on `threads` threads (0: all cores), as
    /// `deasim study` does before it opens its folder.
    fn check_memory(&self, threads: usize) -> PyResult<()> {
        deasim_study::source::check_threads(threads).map_err(errors::study)?;
        deasim_study::warnings::check_memory(&self.plan, threads).map_err(errors::study)
    }

    /// Opens the result folder `out` for this study (its lock, `resume`/`force` as
    /// `deasim study --resume/--force`), writes `study.json` and starts its journal.
    #[pyo3(signature = (out, resume = false, force = false))]
    fn open_folder(
        &self,
        py: Python<'_>,
        out: PathBuf,
        resume: bool,
        force: bool,
    ) -> PyResult<StudyFolder> {
        if resume && force {
            return Err(invalid(
                "resume",
                "True",
                "resume and force exclude each other",
            ));
        }
        let (begun, rd) = py
            .detach(|| {
                let rd = ResultDir::open(
                    &out,
                    IfExists::from_flags(resume, force),
                    deasim_study::folder::Writer::Study,
                )?;
                let start = if resume && rd.had_files() {
                    Start::Resume
                } else {
                    Start::Fresh
                };
                let begun = begin_run(&self.study, &self.plan, &out, start, None)?;
                Ok::<_, deasim_study::Error>((begun, rd))
            })
            .map_err(errors::study)?;
        Ok(StudyFolder {
            name: self.study.name.clone(),
            sampling: self.study.sampling.clone(),
            dir: out,
            state: Mutex::new(Some((begun, rd))),
        })
    }
}

/// The records of `cases`, simulated here on `threads` threads with the GIL released;
/// `progress(done, total)` as they finish; Ctrl-C stops starting new ones and raises.
fn simulate_records(
    py: Python<'_>,
    cases: &[PlannedCase],
    threads: usize,
    progress: Option<&Py<PyAny>>,
) -> PyResult<Vec<CaseRecord>> {
    let stop = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let total = cases.len();
    let (outcomes, interrupted) = crate::interrupt::run(
        py,
        &stop,
        || {
            study::run_until(
                cases,
                threads,
                &|_| false,
                &|_| {
                    done.fetch_add(1, Ordering::SeqCst);
                },
                &stop,
            )
        },
        {
            let (mut last, done) = (None, &done);
            move |py| report(py, progress, &mut last, done.load(Ordering::SeqCst), total)
        },
    );
    if let Some(e) = interrupted {
        return Err(e);
    }
    Ok(outcomes
        .map_err(errors::input)?
        .iter()
        .map(cases::record)
        .collect())
}

/// Calls `progress(done, total)` when given and `done` has changed since the last
/// call (`last`).
pub(crate) fn report(
    py: Python<'_>,
    progress: Option<&Py<PyAny>>,
    last: &mut Option<usize>,
    done: usize,
    total: usize,
) -> PyResult<()> {
    if let Some(p) = progress.filter(|_| *last != Some(done)) {
        *last = Some(done);
        p.call1(py, (done, total))?;
    }
    Ok(())
}

fn parse_record(text: &str) -> PyResult<CaseRecord> {
    serde_json::from_str(text).map_err(|e| {
        let shown: String = text.chars().take(80).collect();
        invalid("record", &shown, &format!("not a deasim case record ({e})"))
    })
}

/// A study's result folder being written: locked, `study.json` written, the journal
/// open. Cases computed elsewhere are added with `append`; `run` computes the rest
/// here, writes `cases.csv` and the manifest.
#[pyclass(frozen, module = "deasim._core")]
pub struct StudyFolder {
    name: String,
    sampling: Option<Sampling>,
    dir: PathBuf,
    state: Mutex<Option<(BegunRun, ResultDir)>>,
}

impl StudyFolder {
    fn with<T>(&self, f: impl FnOnce(&mut (BegunRun, ResultDir)) -> PyResult<T>) -> PyResult<T> {
        let mut guard = self.state.lock().expect("folder lock");
        match guard.as_mut() {
            Some(state) => f(state),
            None => Err(invalid(
                "folder",
                &self.dir.display().to_string(),
                "this run has ended; open the folder again",
            )),
        }
    }
}

#[pymethods]
impl StudyFolder {
    /// The ids of the cases not journaled yet, ascending.
    fn todo(&self) -> PyResult<Vec<usize>> {
        self.with(|(b, _)| Ok(b.todo()))
    }

    /// The folder.
    #[getter]
    fn path(&self) -> PathBuf {
        self.dir.clone()
    }

    /// Journals records computed elsewhere (JSON text of `run_cases`), each checked
    /// against the plan and the cases still to do.
    fn append(&self, py: Python<'_>, records: Vec<String>) -> PyResult<()> {
        let parsed: Vec<CaseRecord> = records
            .iter()
            .map(|t| parse_record(t))
            .collect::<PyResult<_>>()?;
        self.with(|(b, _)| py.detach(|| b.append(&parsed)).map_err(errors::study))
    }

    /// Runs the cases not journaled yet here, on `threads` threads, writes
    /// `cases.csv` and the manifest (the folder is then complete) and returns the
    /// result. Ctrl-C stops it: the finished cases stay journaled, `resume=True`
    /// continues, and `KeyboardInterrupt` says so.
    #[pyo3(signature = (threads = 0, save_trajectories = false, progress = None))]
    fn run(
        &self,
        py: Python<'_>,
        threads: usize,
        save_trajectories: bool,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<StudyResult> {
        deasim_study::source::check_threads(threads).map_err(errors::study)?;
        if save_trajectories {
            deasim_study::run::check_saved_trajectories(&self.dir).map_err(errors::study)?;
        }
        let (begun, rd) = self
            .state
            .lock()
            .expect("folder lock")
            .take()
            .ok_or_else(|| {
                invalid(
                    "folder",
                    &self.dir.display().to_string(),
                    "this run has ended",
                )
            })?;
        let stop = AtomicBool::new(false);
        let done = AtomicUsize::new(0);
        let total = AtomicUsize::new(0);
        let on_progress = |p: Progress| match p {
            Progress::Started { cases, saved } => {
                total.store(cases, Ordering::SeqCst);
                done.store(saved, Ordering::SeqCst);
            }
            Progress::CaseDone(_) => {
                done.fetch_add(1, Ordering::SeqCst);
            }
        };
        let settings = RunSettings {
            threads,
            save_trajectories,
            keep_trajectories: &|_| false,
            stop: &stop,
            progress: &on_progress,
        };
        let (run, interrupted) = crate::interrupt::run(
            py,
            &stop,
            || {
                let run = begun.run(&settings)?;
                rd.finish()?;
                Ok::<_, deasim_study::Error>(run)
            },
            {
                let (mut last, done, total, progress) = (None, &done, &total, progress.as_ref());
                move |py| {
                    report(
                        py,
                        progress,
                        &mut last,
                        done.load(Ordering::SeqCst),
                        total.load(Ordering::SeqCst),
                    )
                }
            },
        );
        match (run, interrupted) {
            (Ok(run), None) => Ok(StudyResult {
                name: self.name.clone(),
                records: run.records,
                folder: Some(self.dir.clone()),
                sampling: self.sampling.clone(),
            }),
            (Err(deasim_study::Error::Stopped { saved, cases, dir }), why) => {
                let text = format!(
                    "interrupted: {saved} of {cases} cases saved in {}; run_study(..., out={:?}, resume=True) continues",
                    dir.display(),
                    dir.display().to_string()
                );
                match why {
                    Some(e) if !e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) => {
                        Err(e)
                    }
                    _ => Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(text)),
                }
            }
            (Err(e), _) => Err(errors::study(e)),
            (Ok(_), Some(e)) => Err(e),
        }
    }
}

/// A study's results: `cases.csv`'s rows, the ranking of the radar-chart design
/// method.
#[pyclass(frozen, module = "deasim._core")]
pub struct StudyResult {
    name: String,
    records: Vec<CaseRecord>,
    folder: Option<PathBuf>,
    /// The design of a sensitivity study.
    sampling: Option<Sampling>,
}

#[pymethods]
impl StudyResult {
    /// The study's name.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The result folder, when the study was run into one.
    #[getter]
    fn folder(&self) -> Option<PathBuf> {
        self.folder.clone()
    }

    /// The number of cases.
    fn __len__(&self) -> usize {
        self.records.len()
    }

    /// The records as JSON text (a journal's lines), for pickling
    /// ([`StudyResult::restore`]).
    fn records_json(&self) -> PyResult<Vec<String>> {
        self.records
            .iter()
            .map(|r| {
                serde_json::to_string(r)
                    .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
            })
            .collect()
    }

    /// The design of a sensitivity study as the JSON of `study.json`'s `sampling`
    /// (None for the other kinds), for pickling.
    fn sampling_json(&self) -> PyResult<Option<String>> {
        self.sampling
            .as_ref()
            .map(|s| {
                serde_json::to_string(&SamplingEntry::new(s))
                    .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
            })
            .transpose()
    }

    /// The bytes of `sensitivity.csv` of a sensitivity study (`[vary] mode = "sobol"`
    /// or `"morris"`), computed from the records as `deasim study` does; None for the
    /// other kinds.
    fn sensitivity_csv<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyBytes>>> {
        let Some(sampling) = &self.sampling else {
            return Ok(None);
        };
        let a = py
            .detach(|| deasim_study::sensitivity_files::sensitivity(sampling, &self.records))
            .map_err(errors::study)?;
        Ok(Some(PyBytes::new(py, &a.csv)))
    }

    /// A result again from its name, [`StudyResult::records_json`], folder and
    /// [`StudyResult::sampling_json`].
    #[staticmethod]
    #[pyo3(signature = (name, records, folder = None, sampling = None))]
    fn restore(
        name: String,
        records: Vec<String>,
        folder: Option<PathBuf>,
        sampling: Option<String>,
    ) -> PyResult<StudyResult> {
        let sampling = sampling
            .map(|t| {
                serde_json::from_str::<SamplingEntry>(&t)
                    .map_err(|e| e.to_string())
                    .and_then(|e| e.sampling())
                    .map_err(|e| invalid("sampling", &t, &e))
            })
            .transpose()?;
        let mut records: Vec<CaseRecord> = records
            .iter()
            .map(|t| parse_record(t))
            .collect::<PyResult<_>>()?;
        records.sort_by_key(|r| r.case_id);
        Ok(StudyResult {
            name,
            records,
            folder,
            sampling,
        })
    }

    /// The rows of `cases.csv` as dicts (column → value; None for an empty cell).
    fn cases<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.records)
    }

    /// The bytes of `cases.csv`.
    fn cases_csv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = cases::records_csv(&self.records).map_err(errors::study)?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// The radar-chart ranking of `deasim rank`: `weights` and `directions` map
    /// indicators (`As`, `Mp`, `Ts`, `lambda_max`, `lambda_min`) to a weight and to
    /// `max`/`min`; `modulator` ranks the `[modulate]` repeat at that pre-stretch.
    /// Returns a dict: `ranking` (ranking.csv's rows), `comprehensive`,
    /// `parameter_influence`; with `out`, also writes the four ranking files there.
    #[pyo3(signature = (weights = None, directions = None, modulator = None, out = None, force = false))]
    fn rank<'py>(
        &self,
        py: Python<'py>,
        weights: Option<&Bound<'py, PyDict>>,
        directions: Option<&Bound<'py, PyDict>>,
        modulator: Option<f64>,
        out: Option<PathBuf>,
        force: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let settings = design_settings(weights, directions)?;
        cases::check_modulator(&self.records, modulator).map_err(errors::study)?;
        let rows = cases::design_rows(&self.records, modulator);
        let ranking = deasim::design::ranking::rank(&rows, &settings).map_err(errors::input)?;
        if let Some(out) = out {
            py.detach(|| {
                let rd = ResultDir::open(
                    &out,
                    IfExists::from_force(force),
                    deasim_study::folder::Writer::Rank,
                )?;
                deasim_study::ranking_files::write_ranking(&out, &ranking)?;
                rd.finish()
            })
            .map_err(errors::study)?;
        }
        use deasim_study::ranking_files::{influence_rows, ranked_rows};
        let all = serde_json::json!({
            "ranking": ranked_rows(&ranking.global),
            "comprehensive": ranked_rows(&ranking.comprehensive),
            "parameter_influence": influence_rows(&ranking),
        });
        to_python(py, &numbers_as_floats(all))
    }

    /// The acceptability analysis (SMAA) of `deasim rank --weight-samples`: the
    /// ranking under `weight_samples` weight vectors drawn uniformly from the simplex
    /// (within `weight_bounds`, `As=0.1..0.5,Mp=..0.3`), from `seed`, with relative
    /// `indicator_noise`; `directions` and `modulator` as for `rank`. Returns the
    /// bytes of acceptability.csv, rank_acceptability.csv and acceptability.json by
    /// name; with `out`, also writes them there.
    #[pyo3(signature = (weight_samples = None, seed = 1, weight_bounds = "", indicator_noise = None, directions = None, modulator = None, out = None, force = false))]
    #[allow(clippy::too_many_arguments)]
    fn acceptability<'py>(
        &self,
        py: Python<'py>,
        weight_samples: Option<usize>,
        seed: u64,
        weight_bounds: &str,
        indicator_noise: Option<f64>,
        directions: Option<&Bound<'py, PyDict>>,
        modulator: Option<f64>,
        out: Option<PathBuf>,
        force: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        use deasim_study::acceptability_files as files;
        let settings = design_settings(None, directions)?;
        let smaa_settings = deasim::design::acceptability::SmaaSettings::from_options(
            weight_samples,
            seed,
            weight_bounds,
            indicator_noise,
        )
        .map_err(errors::input)?;
        cases::check_modulator(&self.records, modulator).map_err(errors::study)?;
        let rows = cases::design_rows(&self.records, modulator);
        let smaa = crate::interrupt::long(py, || {
            deasim::design::acceptability::smaa(&rows, &settings, &smaa_settings)
        })?;
        if let Some(out) = &out {
            py.detach(|| {
                let rd = ResultDir::open(
                    out,
                    IfExists::from_force(force),
                    deasim_study::folder::Writer::Rank,
                )?;
                files::write_acceptability(out, &smaa, &settings)?;
                rd.finish()
            })
            .map_err(errors::study)?;
        }
        let json = serde_json::to_vec_pretty(&files::AcceptabilityInfo::new(&smaa, &settings))
            .map_err(|e| errors::study(deasim_study::Error::encode("acceptability.json", e)))?;
        let d = PyDict::new(py);
        let contents = [
            files::acceptability_csv(&smaa).map_err(errors::study)?,
            files::rank_acceptability_csv(&smaa).map_err(errors::study)?,
            json,
        ];
        for (name, bytes) in files::ACCEPTABILITY_FILES.iter().zip(contents) {
            d.set_item(*name, PyBytes::new(py, &bytes))?;
        }
        Ok(d)
    }
}

/// The ranking's design settings of `weights` and `directions` (indicator → weight,
/// `max`/`min`).
fn design_settings(
    weights: Option<&Bound<'_, PyDict>>,
    directions: Option<&Bound<'_, PyDict>>,
) -> PyResult<deasim::design::ranking::DesignSettings> {
    let mut settings = deasim::design::ranking::DesignSettings::default();
    if let Some(w) = weights.filter(|w| !w.is_empty()) {
        settings
            .set_weights(&pairs_spec(w)?)
            .map_err(errors::input)?;
    }
    if let Some(d) = directions.filter(|d| !d.is_empty()) {
        settings
            .set_directions(&pairs_spec(d)?)
            .map_err(errors::input)?;
    }
    Ok(settings)
}

/// The ranking files write numbers as text (their shortest round-tripping form); in
/// Python they are floats again, the same bits.
fn numbers_as_floats(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Array(a) => Value::Array(a.into_iter().map(numbers_as_floats).collect()),
        Value::Object(o) => Value::Object(
            o.into_iter()
                .map(|(k, v)| {
                    let numeric = k.ends_with("_norm")
                        || ["score", "area", "spread", "comprehensive_score"].contains(&k.as_str());
                    let v = match (&v, numeric) {
                        (Value::String(s), true) => s
                            .parse::<f64>()
                            .ok()
                            .and_then(serde_json::Number::from_f64)
                            .map_or(v, Value::Number),
                        _ => numbers_as_floats(v),
                    };
                    (k, v)
                })
                .collect(),
        ),
        other => other,
    }
}

/// `NAME=VALUE,…` of a dict.
fn pairs_spec(d: &Bound<'_, PyDict>) -> PyResult<String> {
    let mut parts = Vec::new();
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        parts.push(format!("{key}={}", setting_text(&key, &v)?));
    }
    Ok(parts.join(","))
}

/// `cases.csv`'s columns in the file's order, and which of them hold text (the rest
/// hold numbers): what `Study.to_pandas` types its columns by.
#[pyfunction]
pub fn case_columns() -> (Vec<String>, Vec<String>) {
    (cases::case_columns(), cases::text_columns())
}

/// The result of a study folder written before (by `deasim study` or `run_study`):
/// its `cases.csv`, checked.
#[pyfunction]
pub fn read_study(py: Python<'_>, folder: PathBuf) -> PyResult<StudyResult> {
    let records = py
        .detach(|| cases::read_cases(&folder.join("cases.csv")))
        .map_err(errors::study)?;
    let file = std::fs::read(folder.join(deasim_study::study_file::STUDY_FILE))
        .ok()
        .and_then(|b| serde_json::from_slice::<deasim_study::study_file::StudyFile>(&b).ok());
    let sampling = match file.as_ref().and_then(|f| f.sampling.as_ref()) {
        Some(entry) => Some(
            entry
                .sampling()
                .map_err(|e| invalid("study.json", &folder.display().to_string(), &e))?,
        ),
        None => None,
    };
    let name = file
        .map(|f| f.name)
        .unwrap_or_else(|| folder.display().to_string());
    Ok(StudyResult {
        name,
        records,
        folder: Some(folder),
        sampling,
    })
}
