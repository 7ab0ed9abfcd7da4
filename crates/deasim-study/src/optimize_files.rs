//! `deasim optimize`: a design problem ([`deasim::design::optimize::Problem`]) solved by
//! NSGA-II ([`deasim::design::pareto::Nsga2`]) generation by generation, each generation's
//! designs run as the planned cases of a study, journaled, into a result folder.
//!
//! The folder after a complete run:
//!
//! | file | content |
//! |---|---|
//! | `optimize.json` | the resolved problem (objectives, constraints, factors, the baseline and its resolved case, the optimiser's settings and seed): written first; a `--resume` must find it byte for byte |
//! | `journal.jsonl` | one `cases.csv` record per evaluated case (id = generation · N + design), appended as each case completes, rewritten by id at the end |
//! | `cases.csv` | every evaluated case, by id (the columns of a study's `cases.csv`) |
//! | `evaluations.csv` | one row per evaluation: `generation`, `design`, `case_id`, each factor (SI, or a list's value as written), each objective in its natural sign, each constraint's gᵢ (≤ 0: satisfied; normalised, see [`deasim::design::optimize`]), `violation` CV = Σ max(0, gᵢ) (`inf`: failed), `feasible`, `status`, `regime` |
//! | `pareto.csv` | the feasible non-dominated designs of the whole run ([`deasim::design::pareto::Nsga2::front`]), by the first objective, best first: `generation`, `case_id`, the factors, the objectives (natural sign), the gᵢ |
//!
//! **Exact replay.** Generation g's designs depend only on the seed and on the
//! evaluations of generations 0 … g − 1, and each evaluation only on its case's
//! record (plus the case itself, for case keys and the static pull-in voltage, which
//! is recomputed). A resumed run re-tells the journaled records (each checked against
//! the case the replay plans for it, as a study's journal is) and simulates only the
//! missing cases: the files are those of an uninterrupted run, byte for byte, whatever
//! `threads`.

use crate::cases::{records_csv, CaseRecord};
use crate::error::{Error, Result};
use crate::folder::write_atomic;
use crate::journal::{check_against_plan, read_records, Journal, JsonlJournal};
use crate::run::{run_with_journal, Progress, RunSettings, Start};
use deasim::design::optimize::{Problem, Scored};
use deasim::design::pareto::Nsga2;
use deasim::design::sensitivity::Factor;
use deasim::design::study::PlannedCase;
use deasim::run::case::RawValue;
use serde_json::{json, Value};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// The resolved problem.
pub const OPTIMIZE_FILE: &str = "optimize.json";
/// Every evaluation.
pub const EVALUATIONS_FILE: &str = "evaluations.csv";
/// The front.
pub const PARETO_FILE: &str = "pareto.csv";

/// One evaluated design.
#[derive(Debug, Clone, PartialEq)]
pub struct EvaluatedDesign {
    /// Its generation, from 0.
    pub generation: usize,
    /// Its place in the generation, from 0.
    pub design: usize,
    /// Its case id (generation · N + design).
    pub case_id: usize,
    /// The optimiser's coordinates (SI, or level indices).
    pub x: Vec<f64>,
    /// The factor values as set on the case.
    pub values: Vec<RawValue>,
    /// Objectives (natural sign), constraints and the evaluation told.
    pub scored: Scored,
    /// The run's status (`ok`, `collapsed`, …, `invalid`).
    pub status: String,
    /// The run's regime (`periodic`, `chaotic`, …; empty when it did not run).
    pub regime: String,
}

/// What [`run_optimize`] did.
#[derive(Debug, Clone)]
pub struct OptimizeRun {
    /// Every evaluation, by case id.
    pub evaluations: Vec<EvaluatedDesign>,
    /// The front: indices into `evaluations`, by the first objective, best first.
    pub front: Vec<usize>,
    /// Evaluations taken from the journal rather than simulated.
    pub resumed: usize,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// How to run.
pub struct OptimizeSettings<'a> {
    /// Worker threads (0: all cores). Results do not depend on it.
    pub threads: usize,
    /// The stop request: no new case starts once set; the run ends with
    /// [`Error::Stopped`] after journaling the running ones.
    pub stop: &'a AtomicBool,
    /// Called with each generation's [`Progress`] (`Started` once per generation).
    pub progress: &'a (dyn Fn(Progress) + Sync),
    /// The most evaluations (population × generations) to run: a larger problem is
    /// refused before anything is allocated or written
    /// ([`deasim::design::study::DEFAULT_MAX_CASES`] unless raised).
    pub max_cases: usize,
}

fn raw_json(v: &RawValue) -> Value {
    match v {
        RawValue::Number(x) => json!(x),
        RawValue::Text(s) => json!(s),
    }
}

fn raw_cell(v: &RawValue) -> String {
    match v {
        RawValue::Number(x) => cell(*x),
        RawValue::Text(s) => s.clone(),
    }
}

/// A number cell: shortest round trip, `inf`/`-inf`, empty for NaN.
fn cell(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x}")
    }
}

/// The column of a factor: the key's `cases.csv` column (`length_m`).
pub fn factor_column(key: &str) -> String {
    deasim::run::case::keys::find(key).map_or_else(|| key.to_string(), |k| k.csv_column.to_string())
}

/// `optimize.json` of `problem`.
pub fn problem_json(problem: &Problem) -> Result<Vec<u8>> {
    let s = problem.settings();
    let factors: Vec<Value> = problem
        .factors
        .iter()
        .map(|f| match f {
            Factor::Range {
                key,
                min,
                max,
                scale,
            } => json!({"key": key, "column": factor_column(key), "kind": "range", "min": min, "max": max, "scale": scale.name()}),
            Factor::Levels { key, values } => json!({"key": key, "column": factor_column(key), "kind": "levels", "values": values.iter().map(raw_json).collect::<Vec<_>>()}),
        })
        .collect();
    let baseline: Vec<Value> = problem
        .study
        .baseline
        .iter()
        .map(|(k, v)| json!([k, raw_json(v)]))
        .collect();
    let case = problem.study.baseline_case()?;
    let doc = json!({
        "deasim_version": env!("CARGO_PKG_VERSION"),
        "name": problem.study.name,
        "objectives": problem.objectives.iter().map(|o| json!({"text": o.text(), "name": o.name, "sense": o.sense.name()})).collect::<Vec<_>>(),
        "constraints": problem.constraints.iter().map(|c| json!(c.text)).collect::<Vec<_>>(),
        "constraint_value": "g = (lhs - rhs)/|rhs| for <=, (rhs - lhs)/|rhs| for >= (no division when rhs = 0); g <= 0 satisfied; violation = sum of max(0, g)",
        "factors": factors,
        "baseline": baseline,
        "baseline_case": crate::records::case_json(&case),
        "settings": {
            "algorithm": "NSGA-II",
            "population": s.population,
            "generations": s.generations,
            "evaluations": s.population * s.generations,
            "seed": s.seed,
            "crossover_probability": s.crossover_probability,
            "crossover_eta": s.crossover_eta,
            "mutation_probability": s.mutation_probability(),
            "mutation_eta": s.mutation_eta,
        },
    });
    let mut text =
        serde_json::to_string_pretty(&doc).map_err(|e| Error::encode(OPTIMIZE_FILE, e))?;
    text.push('\n');
    Ok(text.into_bytes())
}

/// Scores a journaled record of a planned case.
fn score(problem: &Problem, planned: &PlannedCase, rec: &CaseRecord) -> Scored {
    let json = serde_json::to_value(rec).unwrap_or(Value::Null);
    let ok = rec.status == "ok" && rec.regime != "chaotic";
    problem.score(ok, planned.case.as_ref().ok(), &|name| {
        json.get(name).and_then(Value::as_f64)
    })
}

fn refuse(dir: &Path, message: String) -> Error {
    Error::Input(deasim::Error::File {
        path: dir.join(OPTIMIZE_FILE),
        message,
    })
}

/// Sets the case `pairs` (key, value as a flag would carry it) on top of the
/// problem's `[baseline]` for every design, as they override a study's; a key the
/// problem varies is refused (the file is where it changes).
pub fn apply_case_settings(problem: &mut Problem, pairs: &[(&str, &str)]) -> Result<()> {
    use deasim::run::case::keys::quantity;
    for (key, value) in pairs {
        // One quantity, however spelt: `film_voltage` sets what `voltage` varies.
        if let Some(f) = problem
            .factors
            .iter()
            .find(|f| quantity(f.key()) == quantity(key))
        {
            return Err(Error::Input(deasim::Error::invalid(
                key,
                value,
                &format!(
                    "the problem varies {}: a setting may give only keys it does not vary (change the problem instead)",
                    f.key()
                ),
            )));
        }
    }
    crate::source::apply_case_settings(&mut problem.study, pairs, false)
}

/// Runs `problem` into `dir` (see the module documentation); the caller holds the
/// folder's lock and writes its manifest after. With [`Start::Resume`] the folder's
/// `optimize.json` must be this problem's and its journal records are re-told; a
/// refused resume writes nothing.
pub fn run_optimize(
    problem: &Problem,
    dir: &Path,
    start: Start,
    settings: &OptimizeSettings,
) -> Result<OptimizeRun> {
    let total = problem.check_size(settings.max_cases)?;
    let json = problem_json(problem)?;
    let n = problem.population;
    let journal_path = dir.join(crate::journal::JOURNAL);
    let mut kept: Vec<CaseRecord> = Vec::new();
    if let Start::Resume = start {
        match std::fs::read(dir.join(OPTIMIZE_FILE)) {
            Ok(old) if old == json => {}
            Ok(_) => return Err(refuse(dir, "describes another problem (or was written by another deasim): use --force to start over, or another --out".into())),
            Err(_) if !journal_path.exists() => {}
            Err(_) => return Err(refuse(dir, "is missing beside a journal: the folder is not an optimisation's; use --force to start over".into())),
        }
        kept = read_records(&journal_path, |r| {
            if r.case_id < total {
                Ok(())
            } else {
                Err(format!(
                    "case {} is not in this optimisation of {total} evaluations",
                    r.case_id
                ))
            }
        })?;
    }
    let mut by_id: HashMap<usize, CaseRecord> = HashMap::new();
    for r in &kept {
        by_id.insert(r.case_id, r.clone());
    }
    let mut journal = JsonlJournal::in_folder(dir);
    let mut begun = false;
    let begin = |journal: &mut JsonlJournal| -> Result<()> {
        std::fs::create_dir_all(dir)
            .map_err(crate::error::io("cannot create output folder", dir))?;
        crate::folder::mark_incomplete(dir)?;
        write_atomic(&dir.join(OPTIMIZE_FILE), &json)?;
        journal.restart(&kept)
    };
    let mut nsga = Nsga2::new(problem.settings())?;
    let mut plan: Vec<PlannedCase> = Vec::with_capacity(total);
    let mut seen = vec![false; total];
    let mut all: Vec<CaseRecord> = Vec::with_capacity(total);
    let mut evaluations: Vec<EvaluatedDesign> = Vec::with_capacity(total);
    let mut resumed = 0;
    while !nsga.finished() {
        let g = nsga.generation();
        let xs = nsga.ask();
        let planned: Vec<PlannedCase> = xs
            .iter()
            .enumerate()
            .map(|(i, x)| problem.planned(g, i, x))
            .collect();
        plan.extend(planned.iter().cloned());
        let journal_err = |why: String| {
            Error::Input(deasim::Error::File {
                path: journal_path.clone(),
                message: format!(
                    "{why}; the journal does not belong to this optimisation: use --force to start over"
                ),
            })
        };
        let mut done = Vec::new();
        for p in &planned {
            if let Some(r) = by_id.remove(&p.id) {
                check_against_plan(&r, &plan, &mut seen).map_err(journal_err)?;
                done.push(r);
            }
        }
        resumed += done.len();
        let records = if done.len() == planned.len() {
            let mut d = done;
            d.sort_by_key(|r| r.case_id);
            (settings.progress)(Progress::Started { cases: n, saved: n });
            d
        } else {
            if !begun {
                begin(&mut journal)?;
                begun = true;
            }
            let run = run_with_journal(
                &planned,
                done,
                &mut journal,
                None,
                &RunSettings {
                    threads: settings.threads,
                    save_trajectories: false,
                    keep_trajectories: &|_| false,
                    stop: settings.stop,
                    progress: settings.progress,
                },
            );
            match run {
                Ok((records, _, _)) => records,
                Err(Error::Stopped { saved, .. }) => {
                    return Err(Error::Stopped {
                        saved: all.len() + saved,
                        cases: total,
                        dir: dir.to_path_buf(),
                    })
                }
                Err(e) => return Err(e),
            }
        };
        let mut told = Vec::with_capacity(n);
        for ((p, rec), x) in planned.iter().zip(&records).zip(&xs) {
            let scored = score(problem, p, rec);
            told.push(scored.evaluation.clone());
            evaluations.push(EvaluatedDesign {
                generation: g,
                design: p.id - g * n,
                case_id: p.id,
                x: x.clone(),
                values: p.overrides.iter().map(|(_, v)| v.clone()).collect(),
                scored,
                status: rec.status.clone(),
                regime: rec.regime.clone(),
            });
        }
        all.extend(records);
        nsga.tell(told)?;
    }
    if !begun {
        begin(&mut journal)?;
    }
    // Complete: the journal by id, so the folder's bytes do not depend on the
    // thread count or the resume points.
    journal.restart(&all)?;
    let mut front: Vec<usize> = nsga
        .front()
        .iter()
        .filter_map(|d| {
            evaluations.iter().position(|e| {
                e.generation == d.generation
                    && e.x.len() == d.x.len()
                    && e.x
                        .iter()
                        .zip(&d.x)
                        .all(|(a, b)| a.to_bits() == b.to_bits())
            })
        })
        .collect();
    front.sort_by(|&a, &b| {
        let (ea, eb) = (
            &evaluations[a].scored.evaluation,
            &evaluations[b].scored.evaluation,
        );
        ea.objectives
            .iter()
            .zip(&eb.objectives)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    front.dedup();
    let mut files = vec![dir.join(OPTIMIZE_FILE), journal_path];
    let out = |name: &str, bytes: &[u8], files: &mut Vec<PathBuf>| -> Result<()> {
        let p = dir.join(name);
        write_atomic(&p, bytes)?;
        files.push(p);
        Ok(())
    };
    out("cases.csv", &records_csv(&all)?, &mut files)?;
    out(
        EVALUATIONS_FILE,
        evaluations_csv(problem, &evaluations).as_bytes(),
        &mut files,
    )?;
    out(
        PARETO_FILE,
        pareto_csv(problem, &evaluations, &front).as_bytes(),
        &mut files,
    )?;
    Ok(OptimizeRun {
        evaluations,
        front,
        resumed,
        files,
    })
}

/// A CSV field, quoted when it holds a comma, a quote or a newline.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn header(problem: &Problem, lead: &[&str], tail: &[&str]) -> String {
    let mut h: Vec<String> = lead.iter().map(|s| s.to_string()).collect();
    h.extend(problem.factors.iter().map(|f| factor_column(f.key())));
    h.extend(problem.objectives.iter().map(|o| o.name.clone()));
    h.extend(problem.constraints.iter().map(|c| field(&c.text)));
    h.extend(tail.iter().map(|s| s.to_string()));
    h.join(",") + "\n"
}

fn design_cells(e: &EvaluatedDesign) -> Vec<String> {
    let mut row: Vec<String> = e.values.iter().map(raw_cell).map(|s| field(&s)).collect();
    row.extend(e.scored.objectives.iter().map(|&y| cell(y)));
    row.extend(e.scored.constraints.iter().map(|&g| cell(g)));
    row
}

/// `evaluations.csv` (see the module documentation).
pub fn evaluations_csv(problem: &Problem, evaluations: &[EvaluatedDesign]) -> String {
    let mut s = header(
        problem,
        &["generation", "design", "case_id"],
        &["violation", "feasible", "status", "regime"],
    );
    for e in evaluations {
        let mut row = vec![
            e.generation.to_string(),
            e.design.to_string(),
            e.case_id.to_string(),
        ];
        row.extend(design_cells(e));
        row.push(cell(e.scored.evaluation.violation));
        row.push(e.scored.evaluation.is_feasible().to_string());
        row.push(field(&e.status));
        row.push(field(&e.regime));
        s.push_str(&(row.join(",") + "\n"));
    }
    s
}

/// `pareto.csv` (see the module documentation).
pub fn pareto_csv(problem: &Problem, evaluations: &[EvaluatedDesign], front: &[usize]) -> String {
    let mut s = header(problem, &["generation", "case_id"], &[]);
    for &i in front {
        let e = &evaluations[i];
        let mut row = vec![e.generation.to_string(), e.case_id.to_string()];
        row.extend(design_cells(e));
        s.push_str(&(row.join(",") + "\n"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every indicator an objective may name is a numeric column of a record.
    #[test]
    fn indicators_are_numeric_record_columns() {
        let columns = crate::cases::case_columns();
        for (name, _, _) in deasim::design::optimize::INDICATORS {
            assert!(columns.iter().any(|c| c == name), "{name}");
            assert!(crate::cases::RESULT_COLUMNS.contains(&name), "{name}");
        }
        for name in crate::cases::RESULT_COLUMNS {
            assert!(
                deasim::design::optimize::indicator(name).is_some()
                    || deasim::design::optimize::TEXT_COLUMNS.contains(&name),
                "{name} is neither an indicator nor a text column"
            );
        }
    }

    #[test]
    fn a_tiny_problem_runs_and_replays_exactly() {
        let text = "[baseline]\nduration = \"0.02s\"\n[optimize]\nobjectives = [\"max steady_amplitude\", \"min overshoot_percent\"]\nconstraints = [\"lambda_min >= 0.25\"]\npopulation = 4\ngenerations = 2\n[vary]\nthickness = { min = \"0.2mm\", max = \"1mm\" }\n";
        let problem = Problem::from_toml_str(text, Path::new("t.toml")).unwrap();
        let stop = AtomicBool::new(false);
        let settings = OptimizeSettings {
            max_cases: deasim::design::study::DEFAULT_MAX_CASES,
            threads: 1,
            stop: &stop,
            progress: &|_| {},
        };
        let dir = tempfile::tempdir().unwrap();
        let a = run_optimize(&problem, dir.path(), Start::Fresh, &settings).unwrap();
        assert_eq!(a.evaluations.len(), 8);
        let bytes = |n: &str| std::fs::read(dir.path().join(n)).unwrap();
        let (ev, pa) = (bytes(EVALUATIONS_FILE), bytes(PARETO_FILE));
        // Resumed from the whole journal: nothing simulated, the same files.
        let b = run_optimize(&problem, dir.path(), Start::Resume, &settings).unwrap();
        assert_eq!(b.resumed, 8);
        assert_eq!(bytes(EVALUATIONS_FILE), ev);
        assert_eq!(bytes(PARETO_FILE), pa);
        // Another problem is refused.
        let other = Problem::from_toml_str(
            &text
                .replace("seed", "x")
                .replace("generations = 2", "generations = 3"),
            Path::new("t.toml"),
        )
        .unwrap();
        let e = run_optimize(&other, dir.path(), Start::Resume, &settings).unwrap_err();
        assert!(e.to_string().contains("another problem"), "{e}");
    }
}
