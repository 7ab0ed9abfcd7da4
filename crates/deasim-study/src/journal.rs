//! The journal of a study: one [`CaseRecord`] per finished case, appended and made
//! durable as each case completes, so that an interrupted study loses nothing it
//! finished and `--resume` runs only the cases missing from it.
//!
//! [`Journal`] is the small trait a study run needs (in the spirit of argmin's
//! checkpointing trait: the engine does not care where the records go);
//! [`JsonlJournal`] is the file implementation, `journal.jsonl` — one JSON object a
//! line, in completion order, each line flushed and `fsync`ed before the next case is
//! reported done.

use crate::cases::{planned_record, CaseRecord, RESULT_COLUMNS};
use crate::error::{io, Error, Result};
use crate::folder::write_atomic;
use deasim::design::study::PlannedCase;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The file name of a study's journal.
pub const JOURNAL: &str = "journal.jsonl";

/// Where a study keeps the records of its finished cases.
///
/// A run calls [`Journal::read`] once (resume), [`Journal::restart`] with what it
/// keeps, then [`Journal::append`] for each case as it completes.
///
/// ```
/// use deasim_study::cases::CaseRecord;
/// use deasim_study::journal::Journal;
/// use deasim::design::study::PlannedCase;
///
/// /// A journal in memory (a test double, or a front end that keeps nothing).
/// struct InMemory(Vec<CaseRecord>);
///
/// impl Journal for InMemory {
///     fn read(&mut self, _plan: &[PlannedCase]) -> deasim_study::Result<Vec<CaseRecord>> {
///         Ok(self.0.clone())
///     }
///     fn restart(&mut self, kept: &[CaseRecord]) -> deasim_study::Result<()> {
///         self.0 = kept.to_vec();
///         Ok(())
///     }
///     fn append(&mut self, record: &CaseRecord) -> deasim_study::Result<()> {
///         self.0.push(record.clone());
///         Ok(())
///     }
/// }
/// ```
pub trait Journal: Send {
    /// The records saved so far, each checked against `plan`: a case of the plan,
    /// seen once, run with the plan's parameters. A record cut short by a crash (the
    /// last one) is dropped; anything else wrong is an error.
    fn read(&mut self, plan: &[PlannedCase]) -> Result<Vec<CaseRecord>>;
    /// Starts the journal over with exactly `kept` (what [`Journal::read`] returned).
    fn restart(&mut self, kept: &[CaseRecord]) -> Result<()>;
    /// Appends one record; saved durably when this returns.
    fn append(&mut self, record: &CaseRecord) -> Result<()>;
}

/// `journal.jsonl`: the records as JSON lines (see the module documentation).
pub struct JsonlJournal {
    path: PathBuf,
    file: Option<std::fs::File>,
}

impl JsonlJournal {
    /// The journal at `path` (nothing is opened yet).
    pub fn new(path: &Path) -> JsonlJournal {
        JsonlJournal {
            path: path.to_path_buf(),
            file: None,
        }
    }

    /// The journal of the study folder `dir` (`dir/journal.jsonl`).
    pub fn in_folder(dir: &Path) -> JsonlJournal {
        JsonlJournal::new(&dir.join(JOURNAL))
    }

    /// Its file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// One journal line of `record` (JSON and a newline).
pub fn journal_line(record: &CaseRecord) -> Result<Vec<u8>> {
    let mut line = serde_json::to_vec(record).map_err(|e| Error::encode("a journal record", e))?;
    line.push(b'\n');
    Ok(line)
}

/// The records of a journal file, each checked by `check` (`Err(why)`); an absent
/// file holds none. A torn last line is dropped; any other bad line is an error
/// naming the file and the line, and saying that the journal does not belong to the
/// study.
pub fn read_records(
    path: &Path,
    mut check: impl FnMut(&CaseRecord) -> std::result::Result<(), String>,
) -> Result<Vec<CaseRecord>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(Error::io("cannot read", path, e)),
    };
    let bad = |line: usize, message: String| -> Error {
        Error::Input(deasim::Error::File {
            path: path.to_path_buf(),
            message: format!(
                "line {line}: {message}; the journal does not belong to this study: use --force to start over"
            ),
        })
    };
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let n = i + 1;
        let rec = match serde_json::from_str::<CaseRecord>(line.trim_end_matches('\n')) {
            Ok(r) => r,
            // A torn write at the end.
            Err(_) if n == lines.len() => break,
            // A record of an older deasim lacks the columns added since (the regime
            // analysis): its results are not those this version computes.
            Err(e) if e.to_string().starts_with("missing field") => {
                return Err(bad(
                    n,
                    format!("a case record of an older deasim ({e}): this version adds results (such as the regime analysis) that its records lack, so they cannot be resumed")
                ))
            }
            Err(e) => return Err(bad(n, format!("not a case record ({e})"))),
        };
        check(&rec).map_err(|why| bad(n, why))?;
        out.push(rec);
    }
    Ok(out)
}

/// Checks a journal record against the plan: a case of the plan, not `seen` before,
/// with the plan's parameters (every column but the [`RESULT_COLUMNS`]).
pub fn check_against_plan(
    rec: &CaseRecord,
    plan: &[PlannedCase],
    seen: &mut [bool],
) -> std::result::Result<(), String> {
    let id = rec.case_id;
    let Some(planned) = plan.get(id) else {
        return Err(format!(
            "case {id} is not in this study of {} cases",
            plan.len()
        ));
    };
    if std::mem::replace(&mut seen[id], true) {
        return Err(format!("case {id} appears twice"));
    }
    let as_value = |r: &CaseRecord| serde_json::to_value(r).map_err(|e| e.to_string());
    let expected = as_value(&planned_record(planned))?;
    let got = as_value(rec)?;
    if let (Some(e), Some(g)) = (expected.as_object(), got.as_object()) {
        for (k, v) in e {
            if RESULT_COLUMNS.contains(&k.as_str()) {
                continue;
            }
            if g.get(k) != Some(v) {
                return Err(format!(
                    "case {id} was run with {k} = {} but this study has {v}",
                    g.get(k).unwrap_or(&serde_json::Value::Null)
                ));
            }
        }
    }
    Ok(())
}

impl Journal for JsonlJournal {
    fn read(&mut self, plan: &[PlannedCase]) -> Result<Vec<CaseRecord>> {
        let mut seen = vec![false; plan.len()];
        read_records(&self.path, |r| check_against_plan(r, plan, &mut seen))
    }

    fn restart(&mut self, kept: &[CaseRecord]) -> Result<()> {
        let mut bytes = Vec::new();
        for r in kept {
            bytes.extend(journal_line(r)?);
        }
        write_atomic(&self.path, &bytes)?;
        self.file = Some(
            std::fs::OpenOptions::new()
                .append(true)
                .open(&self.path)
                .map_err(io("cannot open", &self.path))?,
        );
        Ok(())
    }

    fn append(&mut self, record: &CaseRecord) -> Result<()> {
        let line = journal_line(record)?;
        let path = &self.path;
        let f = match &mut self.file {
            Some(f) => f,
            None => self.file.insert(
                std::fs::OpenOptions::new()
                    .create(true)
                    .append(true)
                    .open(path)
                    .map_err(io("cannot open", path))?,
            ),
        };
        f.write_all(&line)
            .and_then(|_| f.sync_data())
            .map_err(io("cannot append to the journal", path))
    }
}
