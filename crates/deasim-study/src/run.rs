//! Running a study into its folder: journaled, resumable, stoppable, optionally one
//! shard of it. [`run_study`] is the one engine behind `deasim study`, `deasim
//! reproduce` and every shard of a cluster run.
//!
//! The folder after a complete run: `study.json` (the resolved study), `journal.jsonl`
//! (a record per case, appended in completion order and rewritten in case order
//! once every case is in), `cases.csv` (the records by id),
//! `cases/ID/` (with [`RunSettings::save_trajectories`]), for a `sobol` or `morris`
//! study `sensitivity.csv` ([`crate::sensitivity_files`], after `cases.csv`) and, for
//! a shard, `shard.json`. The caller holds the folder's lock ([`crate::folder::ResultDir`]) and
//! writes its manifest when everything else is there.
//!
//! Order of the writes, so that an interruption at any point loses nothing finished:
//! `study.json` first; then each case's files (`cases/ID/`) before its journal line,
//! so a journaled case is complete; `cases.csv` when every case is
//! journaled (a shard's `shard.json` is written first, with `study.json`: it names
//! the split the folder holds). Results are deterministic: a case run again (resumed, or re-run for a
//! figure) is the journal's to the bit, whatever the thread count.

use crate::cases::{record, records_csv, CaseRecord};
use crate::error::{Error, Result};
use crate::folder::write_atomic;
use crate::journal::{Journal, JsonlJournal};
use crate::sensitivity_files::{write_sensitivity_files, SensitivityFiles};
use crate::shard::{Shard, ShardFile, StudySource, RESULT_FORMAT, SHARD_FILE};
use crate::study_file::{study_json, STUDY_FILE};
use deasim::design::sensitivity::Sampling;
use deasim::design::study::{self, CaseOutcome, PlannedCase, Study};
use std::collections::HashSet;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// What a run reports as it goes (to draw a progress bar, or log).
#[derive(Debug, Clone, Copy)]
pub enum Progress<'a> {
    /// The run starts: `cases` in all, `saved` of them already in the journal.
    Started {
        /// Cases of the run (the study's, or its shard's).
        cases: usize,
        /// Cases already journaled (resumed).
        saved: usize,
    },
    /// A case finished and is journaled (called from a worker thread).
    CaseDone(&'a CaseRecord),
}

/// How to run a study.
pub struct RunSettings<'a> {
    /// Worker threads (0: all cores). Results do not depend on it.
    pub threads: usize,
    /// Write each case's `trajectory.csv`, `spectrum.csv` and `indicators.json`
    /// under `cases/ID/`.
    pub save_trajectories: bool,
    /// The cases whose trajectories and spectra are kept in memory and returned in
    /// [`StudyRun::outcomes`] (the ones figures need); the others are dropped as soon
    /// as their indicators are known, to bound memory.
    pub keep_trajectories: &'a (dyn Fn(&PlannedCase) -> bool + Sync),
    /// The stop request (a signal handler sets it): no new case starts once it is set;
    /// the running ones finish and are journaled, and the run ends with
    /// [`Error::Stopped`].
    pub stop: &'a AtomicBool,
    /// Called with the run's [`Progress`].
    pub progress: &'a (dyn Fn(Progress) + Sync),
}

/// One shard of a study, and where the study came from (for `shard.json`).
pub struct ShardSpec {
    /// The shard.
    pub shard: Shard,
    /// The study's source.
    pub source: StudySource,
}

/// How to treat the journal found in the folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// A new run: the folder is empty (or was emptied by `--force`).
    Fresh,
    /// Continue the journal there; the folder's `study.json` must be this study's,
    /// byte for byte.
    Resume,
}

/// What a run produced.
pub struct StudyRun {
    /// The cases of the run (the whole plan, or the shard's), by id.
    pub cases: Vec<PlannedCase>,
    /// The records of every case of the run, by id (what `cases.csv` holds).
    pub records: Vec<CaseRecord>,
    /// The outcomes of the cases simulated by this call, by id; trajectories only for
    /// the kept ones ([`RunSettings::keep_trajectories`]).
    pub outcomes: Vec<CaseOutcome>,
    /// The ids of the cases taken from the journal of an earlier run.
    pub resumed: Vec<usize>,
    /// The sensitivity files of a complete `sobol` or `morris` study (not of a shard:
    /// `deasim merge` writes them).
    pub sensitivity: Option<SensitivityFiles>,
}

impl StudyRun {
    /// The outcomes of every case `keep` selects, by id: this call's, and those of
    /// the journaled cases simulated again (they have no trace in memory; the results
    /// are deterministic, so they are the journal's to the bit).
    pub fn kept_outcomes(
        self,
        threads: usize,
        keep: &(dyn Fn(&PlannedCase) -> bool + Sync),
    ) -> Result<Vec<CaseOutcome>> {
        let resumed: HashSet<usize> = self.resumed.into_iter().collect();
        let redo: Vec<PlannedCase> = self
            .cases
            .iter()
            .filter(|p| resumed.contains(&p.id) && keep(p))
            .cloned()
            .collect();
        let mut all = self.outcomes;
        all.extend(study::run(&redo, threads, keep, &|_| ())?);
        all.sort_by_key(|o| o.planned.id);
        Ok(all)
    }
}

/// Runs `study`, planned as `plan` (all its cases; a shard's are chosen from it),
/// into the folder `dir`, journaled in `dir/journal.jsonl`. See the module
/// documentation for what it writes. Errors: [`Error::Input`] for a resumed folder of
/// another study (or another shard), [`Error::Stopped`] when the stop request ends the
/// run early, I/O errors naming their file. The same as [`begin_run`] then
/// [`BegunRun::run`].
pub fn run_study(
    study: &Study,
    plan: &[PlannedCase],
    dir: &Path,
    start: Start,
    shard: Option<&ShardSpec>,
    settings: &RunSettings,
) -> Result<StudyRun> {
    begin_run(study, plan, dir, start, shard)?.run(settings)
}

/// A study run begun in its folder ([`begin_run`]): checked, `study.json` (and a
/// shard's `shard.json`) written, the journal started over with the records kept
/// from an earlier run. Cases simulated elsewhere (a Dask worker, another machine)
/// are added with [`BegunRun::append`]; [`BegunRun::run`] simulates the rest here
/// and writes `cases.csv`.
pub struct BegunRun {
    dir: std::path::PathBuf,
    plan: Vec<PlannedCase>,
    cases: Vec<PlannedCase>,
    done: Vec<CaseRecord>,
    journal: JsonlJournal,
    sampling: Option<Sampling>,
}

/// Refuses to resume the study in `dir` with `--save-trajectories` when cases it has
/// already run were run without it (a case journaled as simulated, without its
/// `cases/ID/trajectory.csv`): the folder would end with the trajectories of only
/// the cases run after the resume. Nothing is written.
pub fn check_saved_trajectories(dir: &Path) -> Result<()> {
    let journal = dir.join(crate::journal::JOURNAL);
    let records = crate::journal::read_records(&journal, |_| Ok(()))?;
    let unsaved: Vec<usize> = records
        .iter()
        .filter(|r| r.status != "invalid")
        .filter(|r| {
            !dir.join("cases")
                .join(r.case_id.to_string())
                .join("trajectory.csv")
                .is_file()
        })
        .map(|r| r.case_id)
        .collect();
    if let Some(first) = unsaved.first() {
        return Err(Error::Input(deasim::Error::invalid(
            "save_trajectories",
            "on a resume",
            &format!(
                "{} of the {} cases already run in {} (case {first} first) ran without --save-trajectories, so their trajectories were not kept: resume without --save-trajectories, or start over with --force --save-trajectories",
                unsaved.len(),
                records.len(),
                dir.display()
            ),
        )));
    }
    Ok(())
}

/// Begins a run of `study` (planned as `plan`, or its `shard`) in `dir`: the checks
/// and first writes of [`run_study`], before any case runs.
pub fn begin_run(
    study: &Study,
    plan: &[PlannedCase],
    dir: &Path,
    start: Start,
    shard: Option<&ShardSpec>,
) -> Result<BegunRun> {
    if deasim::base::interrupt::requested() {
        return Err(Error::Interrupted(
            "interrupted before the first case ran: nothing was saved".into(),
        ));
    }
    let json = study_json(study, plan)?;
    let mut journal = JsonlJournal::in_folder(dir);
    let this_shard = shard_file(shard, plan, &json);
    let done = match start {
        Start::Resume => resumed_records(dir, plan, &json, this_shard.as_ref(), &mut journal)?,
        Start::Fresh => Vec::new(),
    };
    let cases: Vec<PlannedCase> = match shard {
        Some(s) => s.shard.select(plan),
        None => plan.to_vec(),
    };
    // Checked: from here on the folder is being written. A resume of a complete
    // folder with every case done rewrites only the same bytes, each atomically: it
    // keeps its manifest (until the new one replaces it), so a write that fails
    // there (a full disk) leaves the folder complete.
    let complete = matches!(start, Start::Resume)
        && dir.join(crate::folder::MANIFEST).is_file()
        && cases.iter().all(|c| done.iter().any(|r| r.case_id == c.id));
    std::fs::create_dir_all(dir).map_err(crate::error::io("cannot create output folder", dir))?;
    if !complete {
        crate::folder::mark_incomplete(dir)?;
    }
    let shard_path = dir.join(SHARD_FILE);
    // The folder says from the start which shard it holds (so that a resume as
    // another split is refused); it is complete only with its manifest.
    match &this_shard {
        Some(file) => write_atomic(&shard_path, &file.to_bytes()?)?,
        None if shard_path.exists() => std::fs::remove_file(&shard_path)
            .map_err(crate::error::io("cannot remove", &shard_path))?,
        None => {}
    }
    write_atomic(&dir.join(STUDY_FILE), &json)?;
    // The records kept, without a torn tail.
    journal.restart(&done)?;
    Ok(BegunRun {
        dir: dir.to_path_buf(),
        plan: plan.to_vec(),
        cases,
        done,
        journal,
        // A shard holds only part of the design: its analysis is the merge's.
        sampling: study.sampling.clone().filter(|_| shard.is_none()),
    })
}

impl BegunRun {
    /// The ids of the run's cases not journaled yet, ascending.
    pub fn todo(&self) -> Vec<usize> {
        let done: HashSet<usize> = self.done.iter().map(|r| r.case_id).collect();
        self.cases
            .iter()
            .map(|p| p.id)
            .filter(|id| !done.contains(id))
            .collect()
    }

    /// Journals `records` of cases simulated elsewhere. Each must be one of
    /// [`BegunRun::todo`], with the plan's parameters (what a resumed journal is
    /// checked against); a record that is not is refused before anything of this
    /// call is written.
    pub fn append(&mut self, records: &[CaseRecord]) -> Result<()> {
        let mut seen = vec![false; self.plan.len()];
        for r in &self.done {
            seen[r.case_id] = true;
        }
        let in_run: HashSet<usize> = self.cases.iter().map(|p| p.id).collect();
        for r in records {
            let refuse = |why: String| {
                Error::Input(deasim::Error::File {
                    path: self.journal.path().to_path_buf(),
                    message: format!("a record from elsewhere is refused: {why}"),
                })
            };
            if !in_run.contains(&r.case_id) && r.case_id < self.plan.len() {
                return Err(refuse(format!("case {} is not in this run", r.case_id)));
            }
            crate::journal::check_against_plan(r, &self.plan, &mut seen).map_err(refuse)?;
        }
        for r in records {
            self.journal.append(r)?;
            self.done.push(r.clone());
        }
        Ok(())
    }

    /// Simulates the cases not journaled yet (none, when every one was appended),
    /// appending each to the journal as it completes, and writes `cases.csv`.
    pub fn run(mut self, settings: &RunSettings) -> Result<StudyRun> {
        let run = run_with_journal(
            &self.cases,
            std::mem::take(&mut self.done),
            &mut self.journal,
            settings.save_trajectories.then_some(self.dir.as_path()),
            settings,
        );
        let dir = self.dir;
        let (records, outcomes, resumed) = match run {
            Ok(r) => r,
            Err(Error::Stopped { saved, cases, .. }) => {
                return Err(Error::Stopped { saved, cases, dir })
            }
            Err(e) => return Err(e),
        };
        // Complete: the journal again, in case order (atomically: a kill leaves the
        // old or the new one, both whole), so that a finished folder is the same
        // bytes whatever the thread count, pairing or resume points.
        self.journal.restart(&records)?;
        write_atomic(&dir.join("cases.csv"), &records_csv(&records)?)?;
        let sensitivity = match &self.sampling {
            Some(s) => Some(write_sensitivity_files(&dir, s, &records)?),
            None => None,
        };
        Ok(StudyRun {
            cases: self.cases,
            records,
            outcomes,
            resumed,
            sensitivity,
        })
    }
}

/// The `shard.json` of `shard` of the study planned as `plan` with `study.json` bytes
/// `json`.
fn shard_file(shard: Option<&ShardSpec>, plan: &[PlannedCase], json: &[u8]) -> Option<ShardFile> {
    shard.map(|s| ShardFile {
        result_format: RESULT_FORMAT,
        plan_sha256: crate::folder::sha256_hex(json),
        k: s.shard.k(),
        n: s.shard.n(),
        cases: plan.len(),
        case_ids: s.shard.case_ids(plan.len()),
        source: s.source.clone(),
    })
}

/// Checks, reading only, that `dir` can be resumed as `study` planned as `plan` (or as
/// its `shard`): the same `study.json` (settings, cases, tool version), a journal of
/// this plan, and the same split. [`run_study`] makes these checks itself; a front
/// end that writes more than the study's folder (`reproduce`: two studies and a
/// report) calls this for each first, so that a refused resume changes nothing.
pub fn check_resume(
    study: &Study,
    plan: &[PlannedCase],
    dir: &Path,
    shard: Option<&ShardSpec>,
) -> Result<()> {
    if deasim::base::interrupt::requested() {
        return Err(Error::Interrupted(
            "interrupted before the first case ran: nothing was saved".into(),
        ));
    }
    let json = study_json(study, plan)?;
    let mut journal = JsonlJournal::in_folder(dir);
    resumed_records(
        dir,
        plan,
        &json,
        shard_file(shard, plan, &json).as_ref(),
        &mut journal,
    )
    .map(|_| ())
}

/// The journaled records of a folder to resume, checked (see [`check_resume`]).
fn resumed_records(
    dir: &Path,
    plan: &[PlannedCase],
    json: &[u8],
    this_shard: Option<&ShardFile>,
    journal: &mut JsonlJournal,
) -> Result<Vec<CaseRecord>> {
    let old = std::fs::read(dir.join(STUDY_FILE)).unwrap_or_default();
    // The same study (settings, cases, tool version) or nothing.
    if old != json {
        return Err(Error::Input(deasim::Error::invalid(
            "resume",
            &dir.display().to_string(),
            "its study.json differs from this study (different settings or tool version): use --force to start over",
        )));
    }
    let done = journal.read(plan)?;
    check_same_split(dir, &dir.join(SHARD_FILE), this_shard, !done.is_empty())?;
    if let Some(s) = this_shard {
        if let Some(r) = done.iter().find(|r| !s.case_ids.contains(&r.case_id)) {
            return Err(Error::Input(deasim::Error::File {
                path: journal.path().to_path_buf(),
                message: format!(
                    "case {} is not in shard {}/{}; the journal does not belong to this shard: use --force to start over",
                    r.case_id, s.k, s.n
                ),
            }));
        }
    }
    Ok(done)
}

/// Refuses to resume, as `this` split (`None`: the whole study), a folder of another
/// split: a shard folder (it has its `shard.json` from the start, journaled cases or
/// not) resumed as the whole study or as another shard, or a whole-study folder with
/// journaled cases resumed as a shard (its cases would silently become the new
/// split's).
fn check_same_split(
    dir: &Path,
    shard_file: &Path,
    this: Option<&ShardFile>,
    journaled: bool,
) -> Result<()> {
    let old: Option<ShardFile> = std::fs::read(shard_file)
        .ok()
        .and_then(|b| serde_json::from_slice(&b).ok());
    let key = |f: &ShardFile| (f.k, f.n, f.plan_sha256.clone());
    if old.as_ref().map(key) == this.map(key) || (old.is_none() && !journaled) {
        return Ok(());
    }
    let name = |f: Option<&ShardFile>| match f {
        Some(f) => format!("shard {}/{}", f.k, f.n),
        None => "the whole study".to_string(),
    };
    // The advice names the flags of the split the folder holds: a plain --force
    // would replace a shard's cases with this run's.
    let same = match old.as_ref() {
        Some(f) => format!("--shard {}/{} --resume", f.k, f.n),
        None => "--resume without --shard".to_string(),
    };
    Err(Error::Input(deasim::Error::invalid(
        "resume",
        &dir.display().to_string(),
        &format!(
            "it holds {} and this run is {}: continue it with {same}, or write this run to another --out (--force would replace what it holds)",
            name(old.as_ref()),
            name(this)
        ),
    )))
}

/// The records of every case of `cases` (by id), the outcomes simulated now, and the
/// ids taken from `done`.
type Ran = (Vec<CaseRecord>, Vec<CaseOutcome>, Vec<usize>);

/// Runs the cases of `cases` not in `done`, appending each record to `journal` as it
/// completes (after its files under `files_dir/cases/ID/`, when given).
pub fn run_with_journal(
    cases: &[PlannedCase],
    done: Vec<CaseRecord>,
    journal: &mut dyn Journal,
    files_dir: Option<&Path>,
    settings: &RunSettings,
) -> Result<Ran> {
    let finished: HashSet<usize> = done.iter().map(|r| r.case_id).collect();
    let todo: Vec<PlannedCase> = cases
        .iter()
        .filter(|p| !finished.contains(&p.id))
        .cloned()
        .collect();
    let stop = settings.stop;
    let journal = Mutex::new(journal);
    let write_error: Mutex<Option<Error>> = Mutex::new(None);
    let saved = AtomicUsize::new(done.len());
    (settings.progress)(Progress::Started {
        cases: cases.len(),
        saved: done.len(),
    });
    let on_done = |o: &CaseOutcome| {
        let fail = |e: Error| {
            write_error.lock().expect("lock").get_or_insert(e);
            // A journal that cannot be written: stop, nothing more would be saved.
            stop.store(true, Ordering::SeqCst);
        };
        // A case's files before its journal line: a journaled case is complete.
        if let Some(dir) = files_dir {
            if let (Some(sim), Ok(case)) = (&o.simulation, &o.planned.case) {
                let d = dir.join("cases").join(o.planned.id.to_string());
                if let Err(e) = crate::records::write_simulation(&d, case, sim) {
                    return fail(e);
                }
            }
        }
        let rec = record(o);
        match journal.lock().expect("journal lock").append(&rec) {
            Ok(()) => {
                saved.fetch_add(1, Ordering::SeqCst);
            }
            Err(e) => return fail(e),
        }
        (settings.progress)(Progress::CaseDone(&rec));
    };
    let outcomes = study::run_until(
        &todo,
        settings.threads,
        settings.keep_trajectories,
        &on_done,
        stop,
    )?;
    if let Some(e) = write_error.into_inner().expect("lock") {
        return Err(e);
    }
    if stop.load(Ordering::SeqCst) {
        return Err(Error::Stopped {
            saved: saved.load(Ordering::SeqCst),
            cases: cases.len(),
            dir: Default::default(),
        });
    }
    let resumed: Vec<usize> = done.iter().map(|r| r.case_id).collect();
    let mut records = done;
    records.extend(outcomes.iter().map(record));
    records.sort_by_key(|r| r.case_id);
    Ok((records, outcomes, resumed))
}
