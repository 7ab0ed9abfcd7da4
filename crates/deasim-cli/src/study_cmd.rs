//! `deasim study`, `deasim rank` and the shared file formats (cases.csv, study.json,
//! ranking files).

use crate::figures::{write_group_data, write_index, FigureIndex, PlotOptions, MAX_OVERLAY};
pub use crate::output::Existing;
use crate::output::{case_json, write_atomic, Interrupted, ResultDir};
use anyhow::{Context, Result};
use deasim::ranking::{self, DesignSettings, Ranking, Row, AXES};
use deasim::study::{self, CaseOutcome, PlannedCase, Study};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// How to run a study.
pub struct RunOptions {
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// No progress bar.
    pub quiet: bool,
    /// Largest number of cases of a plan.
    pub max_cases: usize,
}

/// Largest `--threads`: this many times the cores (more only adds memory and
/// switching; results do not depend on it).
pub const THREADS_PER_CORE: usize = 4;

/// Refuses a thread count beyond [`THREADS_PER_CORE`] × the cores (at least 8).
pub fn check_threads(threads: usize) -> Result<()> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let max = (THREADS_PER_CORE * cores).max(8);
    if threads > max {
        anyhow::bail!(deasim::Error::out_of_range(
            "threads",
            threads as f64,
            &format!(
                "0 (all cores) to {max} ({THREADS_PER_CORE} × the {cores} cores of this machine)"
            )
        ));
    }
    Ok(())
}

/// Right-hand-side evaluations per simulated second of a case: the most over the
/// paper study (dead load ≈ 9.2e4, released ≈ 3.1e5, dop853 at the study tolerances;
/// from the `rhs_evaluations` and `duration_s` columns of its cases.csv).
const RHS_PER_SIMULATED_SECOND: f64 = 3.1e5;
/// Seconds of one right-hand-side evaluation on one thread (the paper study: 75e6
/// evaluations in 2.5 s, 256e6 in 8 s, on 2 threads).
const SECONDS_PER_RHS: f64 = 6.5e-8;
/// Seconds of the fixed work of one case on one thread (set-up, output grid,
/// spectrum, indicators): 1200 cases of 50 ms simulated took 0.66 s on 2 threads for
/// 4.5e6 evaluations.
const SECONDS_PER_CASE: f64 = 1e-3;
/// Studies of more cases than this print an estimate of their cost first.
pub const ESTIMATE_ABOVE: usize = 1000;

/// The cost estimate of a big plan ("1200 cases, 2.4 s simulated in all …"), or
/// `None` for a plan of at most [`ESTIMATE_ABOVE`] cases.
pub fn estimate(plan: &[PlannedCase], threads: usize) -> Option<String> {
    if plan.len() <= ESTIMATE_ABOVE {
        return None;
    }
    let simulated: f64 = plan
        .iter()
        .filter_map(|p| p.case.as_ref().ok())
        .map(|c| c.duration)
        .sum();
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    };
    let rhs = simulated * RHS_PER_SIMULATED_SECOND;
    let seconds = (rhs * SECONDS_PER_RHS + plan.len() as f64 * SECONDS_PER_CASE) / threads as f64;
    let wall = if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.0} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    };
    Some(format!(
        "estimate: {} cases, {simulated:.4} s simulated in all (mean {:.4} s) ≈ up to {rhs:.2e} right-hand-side evaluations, at most about {wall} on {threads} thread{}",
        plan.len(),
        simulated / plan.len() as f64,
        if threads == 1 { "" } else { "s" },
    ))
}

/// The flag set by SIGINT or SIGTERM (installed on first use; a second signal exits
/// at once with 130).
pub fn stop_flag() -> &'static AtomicBool {
    static STOP: AtomicBool = AtomicBool::new(false);
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if STOP.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        });
    });
    &STOP
}

/// Sets the case flags of the command line on top of the study's `[baseline]` for
/// every case. A flag for a key the study varies (a `[vary]` axis, a `[[cases]]`
/// key, `[modulate]`'s pre-stretch, an extra group's key) is refused: it would be
/// either ignored or silently win over the study. `--preload` of the `paper`
/// study has chosen its mode already.
pub fn apply_case_flags(study: &mut Study, pairs: &[(&str, &str)], paper: bool) -> Result<()> {
    use deasim::case::{CaseBuilder, RawValue};
    let mut set = Vec::new();
    for &(key, value) in pairs {
        if paper && key == "preload" {
            continue;
        }
        let varied = study.axes.iter().any(|a| a.key == key)
            || study.cases.iter().flatten().any(|(k, _)| k == key)
            || study
                .extra
                .iter()
                .flat_map(|g| g.cases.iter().flatten())
                .any(|(k, _)| k == key)
            || (key == "prestretch" && !study.modulator.is_empty());
        if varied {
            anyhow::bail!(deasim::Error::invalid(
                key,
                value,
                &format!(
                    "study '{}' varies {key}: a flag may set only keys the study does not vary (change the study file instead)",
                    study.name
                )
            ));
        }
        let raw = RawValue::Text(value.to_string());
        // The value on its own first: the error names the flag and the value.
        CaseBuilder::new().set(key, &raw, None)?;
        study.baseline.push((key.to_string(), raw));
        set.push(format!("{key}={value}"));
    }
    if !set.is_empty() {
        study.name = format!("{} with {}", study.name, set.join(", "));
        study.baseline_case()?;
    }
    Ok(())
}

/// Refuses an `--out` folder that holds the input file (`--force` would remove it).
pub fn check_input_outside(input: &Path, out: &Path) -> Result<()> {
    let (Ok(input), Ok(out)) = (input.canonicalize(), out.canonicalize()) else {
        return Ok(());
    };
    if input.starts_with(&out) {
        anyhow::bail!(deasim::Error::invalid(
            "out",
            &out.display().to_string(),
            "holds the input file: choose another --out"
        ));
    }
    Ok(())
}

/// The command line that continues an interrupted study: this one, with `--resume`
/// instead of `--force`.
fn resume_command() -> String {
    let mut args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--force")
        .collect();
    if !args.iter().any(|a| a == "--resume") {
        args.push("--resume".into());
    }
    let quoted: Vec<String> = args
        .iter()
        .map(|a| {
            if a.is_empty() || a.contains(|c: char| c.is_whitespace() || "'\"$\\`".contains(c)) {
                format!("'{}'", a.replace('\'', "'\\''"))
            } else {
                a.clone()
            }
        })
        .collect();
    format!("deasim {}", quoted.join(" "))
}

/// Plans and runs `study`, with a progress bar on stderr when it is a terminal.
pub fn execute(
    study: &Study,
    opts: &RunOptions,
    keep: &(dyn Fn(&PlannedCase) -> bool + Sync),
) -> Result<(Vec<PlannedCase>, Vec<CaseOutcome>)> {
    let plan = study.plan_limited(opts.max_cases)?;
    let bar = progress_bar(plan.len(), &study.name, opts.quiet);
    let outcomes = study::run(&plan, opts.threads, keep, &|_| bar.inc(1))?;
    bar.finish_and_clear();
    Ok((plan, outcomes))
}

fn progress_bar(len: usize, name: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} cases, {elapsed} (eta {eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    b.set_message(name.to_string());
    b
}

/// The journal of a study: one JSON record per finished case, appended and flushed
/// to disk as each case completes, so an interrupted study loses nothing it finished.
pub const JOURNAL: &str = "journal.jsonl";

/// The result columns of cases.csv: every other column is a parameter of the case.
const RESULT_COLUMNS: [&str; 12] = [
    "steady_amplitude",
    "overshoot_percent",
    "overshoot_signed_percent",
    "settling_time",
    "lambda_max",
    "lambda_min",
    "dominant_frequency_hz",
    "natural_frequency_hz",
    "prestress_pa",
    "status",
    "reason",
    "rhs_evaluations",
];

/// Reads the journal of a study and checks each record against the plan: a parsable
/// record whose id is in the plan, seen once, with the plan's parameters. A torn last
/// line (the process died while writing it) is dropped; anything else wrong is an
/// error naming the line.
pub fn read_journal(path: &Path, plan: &[PlannedCase]) -> Result<Vec<CaseRecord>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    let bad = |line: usize, message: String| -> anyhow::Error {
        anyhow::Error::new(deasim::Error::File {
            path: path.to_path_buf(),
            message: format!(
                "line {line}: {message}; the journal does not belong to this study: use --force to start over"
            ),
        })
    };
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut out = Vec::new();
    let mut seen = vec![false; plan.len()];
    for (i, line) in lines.iter().enumerate() {
        let n = i + 1;
        let rec = match serde_json::from_str::<CaseRecord>(line.trim_end_matches('\n')) {
            Ok(r) => r,
            // A torn write at the end.
            Err(_) if n == lines.len() => break,
            Err(e) => return Err(bad(n, format!("not a case record ({e})"))),
        };
        let id = rec.case_id;
        let Some(planned) = plan.get(id) else {
            return Err(bad(
                n,
                format!("case {id} is not in this study of {} cases", plan.len()),
            ));
        };
        if std::mem::replace(&mut seen[id], true) {
            return Err(bad(n, format!("case {id} appears twice")));
        }
        let expected = serde_json::to_value(planned_record(planned))?;
        let got = serde_json::to_value(&rec)?;
        if let (Some(e), Some(g)) = (expected.as_object(), got.as_object()) {
            for (k, v) in e {
                if RESULT_COLUMNS.contains(&k.as_str()) {
                    continue;
                }
                if g.get(k) != Some(v) {
                    return Err(bad(
                        n,
                        format!(
                            "case {id} was run with {k} = {} but this study has {v}",
                            g.get(k).unwrap_or(&serde_json::Value::Null)
                        ),
                    ));
                }
            }
        }
        out.push(rec);
    }
    Ok(out)
}

/// `deasim study`: journaled, resumable run into `dir`. Everything is validated
/// (plan size, every case) before the folder is touched; the folder is locked for the
/// whole run and returned unfinished (the caller may add a report, then
/// [`ResultDir::finish`]es it). SIGINT or SIGTERM stops scheduling cases: the running
/// ones finish and are journaled, and the error is an [`Interrupted`] that says how
/// many cases are saved and how to resume.
pub fn run_study(
    study: &Study,
    dir: &Path,
    opts: &RunOptions,
    existing: Existing,
    save_trajectories: bool,
    plot: Option<(&PlotOptions, &DesignSettings)>,
) -> Result<(Vec<CaseRecord>, ResultDir)> {
    let plan = study.plan_limited(opts.max_cases)?;
    // Group sizes once: `keep` runs for every case, and a factorial has thousands.
    let mut sizes: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for p in &plan {
        *sizes.entry(p.group.as_str()).or_default() += 1;
    }
    let group_size = |g: &str| sizes.get(g).copied().unwrap_or(0);
    let keep = |p: &PlannedCase| {
        save_trajectories
            || (plot.is_some() && p.modulator.is_none() && group_size(&p.group) <= MAX_OVERLAY)
    };
    let json = {
        let mut t = serde_json::to_string_pretty(&study_json(study, &plan))?;
        t.push('\n');
        t
    };
    let stop = stop_flag();
    let rd = ResultDir::open(dir, existing, true)?;
    if let Some(e) = estimate(&plan, opts.threads) {
        eprintln!("{e}");
    }
    for w in plausibility_warnings(study, &plan) {
        eprintln!("warning: {w}");
    }
    let journal_path = dir.join(JOURNAL);
    let mut done: Vec<CaseRecord> = Vec::new();
    if existing == Existing::Resume && rd.had_files() {
        let old = std::fs::read_to_string(dir.join("study.json")).unwrap_or_default();
        // The same study (settings, cases, tool version) or nothing.
        if old != json {
            anyhow::bail!(deasim::Error::invalid(
                "resume",
                &dir.display().to_string(),
                "its study.json differs from this study (different settings or tool version): use --force to start over"
            ));
        }
        done = read_journal(&journal_path, &plan)?;
    }
    write_atomic(&dir.join("study.json"), json.as_bytes())?;
    // Rewrite the journal with the records kept, dropping any torn tail.
    let mut kept = Vec::new();
    for r in &done {
        kept.extend(serde_json::to_vec(r)?);
        kept.push(b'\n');
    }
    write_atomic(&journal_path, &kept)?;
    let finished: std::collections::HashSet<usize> = done.iter().map(|r| r.case_id).collect();
    let todo: Vec<PlannedCase> = plan
        .iter()
        .filter(|p| !finished.contains(&p.id))
        .cloned()
        .collect();
    let journal = std::sync::Mutex::new(
        std::fs::OpenOptions::new()
            .append(true)
            .open(&journal_path)
            .with_context(|| format!("cannot open {}", journal_path.display()))?,
    );
    let write_error: std::sync::Mutex<Option<anyhow::Error>> = std::sync::Mutex::new(None);
    let saved = std::sync::atomic::AtomicUsize::new(done.len());
    let bar = progress_bar(plan.len(), &study.name, opts.quiet);
    bar.inc(done.len() as u64);
    let on_done = |o: &CaseOutcome| {
        use std::io::Write;
        let fail = |e: anyhow::Error| {
            write_error.lock().expect("lock").get_or_insert(e);
            // A journal that cannot be written: stop, nothing more would be saved.
            stop.store(true, Ordering::SeqCst);
        };
        // A case's files before its journal line: a journaled case is complete.
        if save_trajectories {
            if let (Some(sim), Ok(case)) = (&o.simulation, &o.planned.case) {
                let d = dir.join("cases").join(o.planned.id.to_string());
                if let Err(e) = crate::output::write_simulation(&d, case, sim) {
                    return fail(e);
                }
            }
        }
        let mut line = serde_json::to_vec(&record(o)).expect("records serialise");
        line.push(b'\n');
        let mut f = journal.lock().expect("journal lock");
        match f.write_all(&line).and_then(|_| f.sync_data()) {
            Ok(()) => {
                saved.fetch_add(1, Ordering::SeqCst);
            }
            Err(e) => fail(anyhow::Error::new(e).context("cannot append to the journal")),
        }
        bar.inc(1);
    };
    let outcomes = study::run_until(&todo, opts.threads, &keep, &on_done, stop)?;
    bar.finish_and_clear();
    if let Some(e) = write_error.into_inner().expect("lock") {
        return Err(e);
    }
    if stop.load(Ordering::SeqCst) {
        return Err(anyhow::Error::new(Interrupted(format!(
            "interrupted: {} of {} cases saved in {}; continue with: {}",
            saved.load(Ordering::SeqCst),
            plan.len(),
            dir.display(),
            resume_command()
        ))));
    }
    let mut records = done;
    records.extend(outcomes.iter().map(record));
    records.sort_by_key(|r| r.case_id);
    write_atomic(&dir.join("cases.csv"), &records_csv(&records)?)?;
    if let Some((plot, settings)) = plot {
        // Cases finished by an earlier, interrupted run have no trace in memory: run
        // the ones the figures need again (the results are deterministic, so they are
        // the journal's to the bit).
        let redo: Vec<PlannedCase> = plan
            .iter()
            .filter(|p| finished.contains(&p.id) && keep(p))
            .cloned()
            .collect();
        let mut all = outcomes;
        all.extend(study::run(&redo, opts.threads, &keep, &|_| ())?);
        all.sort_by_key(|o| o.planned.id);
        study_plots(dir, study, &all, &records, plot, settings)?;
    }
    Ok((records, rd))
}

/// Figure data, ranking files and figures of a study run with `--plot`: one panel
/// set per group of at most [`MAX_OVERLAY`] cases of the main space (traces only for
/// the cases simulated in this run), radars and the comprehensive radar.
pub fn study_plots(
    dir: &Path,
    study: &Study,
    outcomes: &[CaseOutcome],
    records: &[CaseRecord],
    plot: &PlotOptions,
    settings: &DesignSettings,
) -> Result<Vec<PathBuf>> {
    let ranking = ranking::rank(&design_rows(records, None), settings)?;
    write_ranking(dir, &ranking)?;
    let fig = dir.join("figures");
    let mut index = FigureIndex {
        study: study.name.clone(),
        paper_numbers: false,
        groups: Vec::new(),
        baseline: case_json(&study.baseline_case()?),
    };
    let mut groups: Vec<&str> = Vec::new();
    for o in outcomes.iter().filter(|o| o.planned.modulator.is_none()) {
        if !groups.contains(&o.planned.group.as_str()) {
            groups.push(&o.planned.group);
        }
    }
    for g in groups {
        let cases: Vec<&CaseOutcome> = outcomes.iter().filter(|o| o.planned.group == g).collect();
        // The group's size in the study, not in this run (a resumed run holds fewer).
        if records.iter().filter(|r| r.group == g).count() > MAX_OVERLAY {
            continue;
        }
        let prefix: String = g
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        index.groups.push(write_group_data(
            &fig,
            &prefix,
            g,
            &cases,
            false,
            plot.steady_window,
        )?);
    }
    std::fs::create_dir_all(&fig)?;
    write_index(&fig, &index)?;
    crate::figures::study_figures(dir, plot)
}

/// The plausibility warnings of a study's cases ([`deasim::case::plausibility`]),
/// each once with the cases it concerns; the unit suggestion only for a value the
/// study gives as a plain number.
pub fn plausibility_warnings(study: &Study, plan: &[PlannedCase]) -> Vec<String> {
    use deasim::case::{canonical_key, RawValue};
    let mut seen: Vec<(String, Vec<usize>)> = Vec::new();
    for p in plan {
        let Ok(case) = &p.case else { continue };
        for mut w in deasim::case::plausibility(case) {
            let plain = p
                .overrides
                .iter()
                .chain(&study.baseline)
                .find(|(k, _)| canonical_key(k) == w.key)
                .is_some_and(|(_, v)| matches!(v, RawValue::Number(_)));
            if !plain {
                w.suggestion = None;
            }
            let text = w.to_string();
            match seen.iter_mut().find(|(t, _)| *t == text) {
                Some((_, ids)) => ids.push(p.id),
                None => seen.push((text, vec![p.id])),
            }
        }
    }
    seen.into_iter()
        .map(|(text, ids)| {
            let shown: Vec<String> = ids.iter().take(8).map(|i| i.to_string()).collect();
            let more = if ids.len() > 8 {
                format!(" and {} more", ids.len() - 8)
            } else {
                String::new()
            };
            format!(
                "{text} (case{} {}{more})",
                if ids.len() == 1 { "" } else { "s" },
                shown.join(", ")
            )
        })
        .collect()
}

/// One row of cases.csv.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CaseRecord {
    pub case_id: usize,
    pub group: String,
    pub parameter: String,
    pub value: String,
    pub modulator_prestretch: Option<f64>,
    pub material: String,
    pub material_fingerprint: String,
    pub prestretch: Option<f64>,
    pub prestretch_y: Option<f64>,
    pub length_m: Option<f64>,
    pub thickness_m: Option<f64>,
    pub voltage_v: Option<f64>,
    pub frequency_hz: Option<f64>,
    pub waveform: String,
    pub preload: String,
    pub duration_s: Option<f64>,
    pub solver: String,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub dt_s: Option<f64>,
    pub max_steps: Option<u64>,
    pub output_step_s: Option<f64>,
    pub spectrum_window: String,
    pub spectrum_start_s: Option<f64>,
    pub damping_ratio: Option<f64>,
    pub damping_coefficient_per_s: Option<f64>,
    pub steady_amplitude: Option<f64>,
    pub overshoot_percent: Option<f64>,
    /// Mp before its clamp at 0 (negative: the first period's excursion is smaller
    /// than the steady amplitude); the ranking uses the clamped `overshoot_percent`.
    pub overshoot_signed_percent: Option<f64>,
    pub settling_time: Option<f64>,
    pub lambda_max: Option<f64>,
    pub lambda_min: Option<f64>,
    pub dominant_frequency_hz: Option<f64>,
    pub natural_frequency_hz: Option<f64>,
    pub prestress_pa: Option<f64>,
    pub status: String,
    pub reason: String,
    pub rhs_evaluations: Option<u64>,
}

/// The identity of a material's resolved parameters: the first 16 hex digits of the
/// SHA-256 of its canonical JSON ([`crate::output::material_json`]), so that two
/// different films of one name are told apart.
pub fn material_fingerprint(m: &deasim::material::Material) -> String {
    crate::output::fingerprint(crate::output::material_json(m).to_string().as_bytes())
}

/// The parameter columns of a planned case (its result columns empty).
pub fn planned_record(p: &PlannedCase) -> CaseRecord {
    record(&CaseOutcome {
        planned: p.clone(),
        status: String::new(),
        reason: None,
        simulation: None,
    })
}

/// The cases.csv row of an outcome.
pub fn record(o: &CaseOutcome) -> CaseRecord {
    let p = &o.planned;
    let case = p.case.as_ref().ok();
    let sim = o.simulation.as_ref();
    let ind = sim.and_then(|s| s.indicators.as_ref());
    CaseRecord {
        case_id: p.id,
        group: p.group.clone(),
        parameter: p.parameter.clone().unwrap_or_default(),
        value: p.label.clone(),
        modulator_prestretch: p.modulator,
        material: case
            .map(|c| c.material.name().to_string())
            .unwrap_or_default(),
        material_fingerprint: case
            .map(|c| material_fingerprint(&c.material))
            .unwrap_or_default(),
        prestretch: case.map(|c| c.prestretch),
        prestretch_y: case.and_then(|c| c.prestretch_y),
        length_m: case.map(|c| c.geometry.half_length()),
        thickness_m: case.map(|c| c.geometry.half_thickness()),
        voltage_v: case.map(|c| c.drive.amplitude()),
        frequency_hz: case.map(|c| c.drive.frequency()),
        waveform: case
            .map(|c| c.drive.waveform().name().to_string())
            .unwrap_or_default(),
        preload: case
            .map(|c| c.preload.name().to_string())
            .unwrap_or_default(),
        duration_s: case.map(|c| c.duration),
        solver: case
            .map(|c| c.solver.method.name().to_string())
            .unwrap_or_default(),
        rtol: case.map(|c| c.solver.rtol),
        atol: case.map(|c| c.solver.atol),
        dt_s: case.map(|c| c.solver.dt),
        max_steps: case.map(|c| c.solver.max_steps),
        output_step_s: case.map(|c| c.output_step),
        spectrum_window: case
            .map(|c| c.spectrum_window.name().to_string())
            .unwrap_or_default(),
        spectrum_start_s: case.map(|c| c.spectrum_start),
        damping_ratio: case.map(|c| c.damping_ratio),
        damping_coefficient_per_s: case.map(|c| c.damping_coefficient),
        steady_amplitude: ind.map(|i| i.steady_amplitude),
        overshoot_percent: ind.and_then(|i| i.overshoot_percent),
        overshoot_signed_percent: ind.and_then(|i| i.overshoot_signed_percent),
        settling_time: ind.and_then(|i| i.settling_time),
        lambda_max: ind.map(|i| i.lambda_max),
        lambda_min: ind.map(|i| i.lambda_min),
        dominant_frequency_hz: sim.and_then(|s| s.dominant).map(|p| p.frequency_hz),
        natural_frequency_hz: sim.map(|s| s.natural_frequency_hz),
        prestress_pa: sim.map(|s| s.prestress_pa),
        status: o.status.clone(),
        reason: sim
            .and_then(|s| {
                o.planned
                    .case
                    .as_ref()
                    .ok()
                    .and_then(|c| s.status_detail(c.drive.amplitude()))
            })
            .or_else(|| o.reason.clone())
            .or_else(|| {
                // A completed run's caveats (an unresolved RK4 step, an aliasing grid).
                sim.filter(|s| !s.warnings.is_empty())
                    .map(|s| format!("warning: {}", s.warnings.join("; warning: ")))
            })
            .unwrap_or_default(),
        rhs_evaluations: sim.map(|s| s.stats.rhs_evaluations),
    }
}

/// Serialises records as CSV.
pub fn records_csv(records: &[CaseRecord]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in records {
        w.serialize(r)?;
    }
    Ok(w.into_inner().map_err(|e| e.into_error())?)
}

/// The columns of cases.csv, in order.
pub fn case_columns() -> Vec<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.serialize(planned_record(&PlannedCase {
        id: 0,
        group: String::new(),
        parameter: None,
        label: String::new(),
        modulator: None,
        overrides: Vec::new(),
        case: Err(String::new()),
    }));
    let bytes = w.into_inner().unwrap_or_default();
    let text = String::from_utf8_lossy(&bytes);
    text.lines()
        .next()
        .unwrap_or_default()
        .split(',')
        .map(String::from)
        .collect()
}

/// Reads cases.csv (at most [`deasim::input::MAX_INPUT_BYTES`]); refuses a file that
/// lacks any column of the current format, naming the missing columns.
pub fn read_cases(path: &Path) -> Result<Vec<CaseRecord>> {
    let text = deasim::input::read_text(path, deasim::input::MAX_INPUT_BYTES)?;
    let file_err = |message: String| deasim::Error::File {
        path: path.to_path_buf(),
        message,
    };
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| file_err(e.to_string()))?
        .iter()
        .map(String::from)
        .collect();
    let missing: Vec<String> = case_columns()
        .into_iter()
        .filter(|c| !header.contains(c))
        .collect();
    if !missing.is_empty() {
        return Err(file_err(format!(
            "not a cases.csv of this deasim: missing column(s) {} (written by an older deasim or edited? run the study again)",
            missing.join(", ")
        ))
        .into());
    }
    let mut out: Vec<CaseRecord> = Vec::new();
    let mut ids = std::collections::HashSet::new();
    for (i, r) in rdr.deserialize().enumerate() {
        let row = i + 2;
        let rec: CaseRecord = r.map_err(|e| file_err(format!("row {row}: {e}")))?;
        check_record(&rec).map_err(|why| file_err(format!("row {row}: {why}")))?;
        if !ids.insert(rec.case_id) {
            return Err(file_err(format!("row {row}: case {} appears twice", rec.case_id)).into());
        }
        out.push(rec);
    }
    Ok(out)
}

/// The statuses a cases.csv row may carry.
const STATUSES: [&str; 8] = [
    "ok",
    "collapsed",
    "diverged",
    "non_finite",
    "step_underflow",
    "too_many_steps",
    "unstable",
    "invalid",
];

/// What a run can have written in a cases.csv row: a known status, finite
/// indicators in their ranges (As, Mp, Ts ≥ 0, 0 < λmin ≤ λmax), and an `ok` row
/// with As, λmax and λmin. Anything else was edited, and is not ranked.
fn check_record(r: &CaseRecord) -> std::result::Result<(), String> {
    if !STATUSES.contains(&r.status.as_str()) {
        return Err(format!(
            "status '{}' is not one deasim writes ({})",
            r.status,
            STATUSES.join(", ")
        ));
    }
    let cells = [
        ("steady_amplitude", r.steady_amplitude, 0.0),
        ("overshoot_percent", r.overshoot_percent, 0.0),
        ("settling_time", r.settling_time, 0.0),
        ("lambda_max", r.lambda_max, f64::MIN_POSITIVE),
        ("lambda_min", r.lambda_min, f64::MIN_POSITIVE),
    ];
    for (name, v, lo) in cells {
        if let Some(x) = v {
            if !(x.is_finite() && x >= lo) {
                return Err(format!(
                    "{name} = {x} is not a value a run writes (finite, {})",
                    if lo > 0.0 { "> 0" } else { ">= 0" }
                ));
            }
        }
    }
    if let (Some(lo), Some(hi)) = (r.lambda_min, r.lambda_max) {
        if lo > hi {
            return Err(format!("lambda_min = {lo} exceeds lambda_max = {hi}"));
        }
    }
    if r.status == "ok"
        && (r.steady_amplitude.is_none() || r.lambda_max.is_none() || r.lambda_min.is_none())
    {
        return Err("an ok case without steady_amplitude, lambda_max or lambda_min".to_string());
    }
    Ok(())
}

/// Refuses `--modulator lp` when no case of the study was run at that pre-stretch,
/// listing the pre-stretches that exist.
pub fn check_modulator(records: &[CaseRecord], modulator: Option<f64>) -> Result<()> {
    let Some(lp) = modulator else {
        return Ok(());
    };
    let mut present: Vec<f64> = Vec::new();
    for r in records {
        if let Some(m) = r.modulator_prestretch {
            if !present.contains(&m) {
                present.push(m);
            }
        }
    }
    if present.contains(&lp) {
        return Ok(());
    }
    present.sort_by(f64::total_cmp);
    let list: Vec<String> = present.iter().map(|m| m.to_string()).collect();
    anyhow::bail!(deasim::Error::invalid(
        "modulator",
        &lp.to_string(),
        &if list.is_empty() {
            "this study has no modulator repeat (no [modulate] pre-stretches)".to_string()
        } else {
            format!("one of the pre-stretches of the study: {}", list.join(", "))
        }
    ))
}

/// study.json: the resolved study, so that any result can be re-run exactly.
pub fn study_json(study: &Study, plan: &[PlannedCase]) -> serde_json::Value {
    let raw = |v: &deasim::case::RawValue| match v {
        deasim::case::RawValue::Number(x) => json!(x),
        deasim::case::RawValue::Text(s) => json!(s),
    };
    json!({
        "name": study.name,
        "deasim_version": env!("CARGO_PKG_VERSION"),
        "kind": study.kind.name(),
        "baseline": study.baseline.iter().map(|(k, v)| json!([k, raw(v)])).collect::<Vec<_>>(),
        "vary": study.axes.iter().map(|a| json!({"key": a.key, "values": a.values.iter().map(raw).collect::<Vec<_>>()})).collect::<Vec<_>>(),
        "modulate_prestretch": study.modulator,
        "default_rtol": study::STUDY_RTOL,
        "default_atol": study::STUDY_ATOL,
        "cases": plan.iter().map(|p| json!({
            "case_id": p.id,
            "group": p.group,
            "value": p.label,
            "overrides": p.overrides.iter().map(|(k, v)| json!([k, raw(v)])).collect::<Vec<_>>(),
            "case": p.case.as_ref().map(case_json).unwrap_or_else(|e| json!({"invalid": e})),
        })).collect::<Vec<_>>(),
    })
}

/// Writes cases.csv, study.json and (optionally) each case's trajectory and spectrum.
pub fn write_study(
    dir: &Path,
    study: &Study,
    plan: &[PlannedCase],
    outcomes: &[CaseOutcome],
    save_trajectories: bool,
) -> Result<Vec<CaseRecord>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let records: Vec<CaseRecord> = outcomes.iter().map(record).collect();
    write_atomic(&dir.join("cases.csv"), &records_csv(&records)?)?;
    let mut text = serde_json::to_string_pretty(&study_json(study, plan))?;
    text.push('\n');
    write_atomic(&dir.join("study.json"), text.as_bytes())?;
    if save_trajectories {
        for o in outcomes {
            if let (Some(sim), Ok(case)) = (&o.simulation, &o.planned.case) {
                crate::output::write_simulation(
                    &dir.join("cases").join(o.planned.id.to_string()),
                    case,
                    sim,
                )?;
            }
        }
    }
    Ok(records)
}

/// Design rows from cases.csv records: the OAT parameter rows (of the modulator
/// repeat at `modulator`, or of the main space when `None`); all rows when the study
/// has no OAT rows.
pub fn design_rows(records: &[CaseRecord], modulator: Option<f64>) -> Vec<Row> {
    let oat: Vec<&CaseRecord> = records
        .iter()
        .filter(|r| {
            !r.parameter.is_empty() && r.group != "fig2" && r.modulator_prestretch == modulator
        })
        .collect();
    let chosen: Vec<&CaseRecord> = if oat.is_empty() && modulator.is_none() {
        records.iter().collect()
    } else {
        oat
    };
    chosen
        .into_iter()
        .map(|r| Row {
            id: r.case_id,
            group: if r.parameter.is_empty() {
                r.group.clone()
            } else {
                r.parameter.clone()
            },
            label: r.value.clone(),
            ok: r.status == "ok",
            values: [
                r.steady_amplitude,
                r.overshoot_percent,
                r.settling_time,
                r.lambda_max,
                r.lambda_min,
            ],
        })
        .collect()
}

fn scored_csv(rows: &[(usize, &ranking::Scored)], with_rank: bool) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = Vec::new();
    if with_rank {
        header.push("rank".into());
    }
    header.extend(["case_id", "group", "value"].map(String::from));
    header.extend(
        ranking::Indicator::ALL
            .iter()
            .map(|i| format!("{}_norm", i.name())),
    );
    header.extend(["score", "area"].map(String::from));
    w.write_record(&header)?;
    for (rank, s) in rows {
        let mut rec: Vec<String> = Vec::new();
        if with_rank {
            rec.push(rank.to_string());
        }
        rec.extend([s.id.to_string(), s.group.clone(), s.label.clone()]);
        rec.extend((0..AXES).map(|j| format!("{}", s.normalized[j])));
        rec.extend([format!("{}", s.score), format!("{}", s.area)]);
        w.write_record(&rec)?;
    }
    Ok(w.into_inner().map_err(|e| e.into_error())?)
}

/// Writes ranking.csv, radar.csv, comprehensive.csv and parameter_influence.csv.
pub fn write_ranking(dir: &Path, ranking: &Ranking) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let numbered = |v: &[ranking::Scored]| -> Vec<(usize, ranking::Scored)> {
        v.iter()
            .cloned()
            .enumerate()
            .map(|(i, s)| (i + 1, s))
            .collect()
    };
    let mut files = Vec::new();
    let mut put = |name: &str, bytes: Vec<u8>| -> Result<()> {
        let p = dir.join(name);
        write_atomic(&p, &bytes)?;
        files.push(p);
        Ok(())
    };
    let g = numbered(&ranking.global);
    put(
        "ranking.csv",
        scored_csv(&g.iter().map(|(i, s)| (*i, s)).collect::<Vec<_>>(), true)?,
    )?;
    let r: Vec<(usize, &ranking::Scored)> = ranking.per_group.iter().map(|s| (0, s)).collect();
    put("radar.csv", scored_csv(&r, false)?)?;
    let c = numbered(&ranking.comprehensive);
    put(
        "comprehensive.csv",
        scored_csv(&c.iter().map(|(i, s)| (*i, s)).collect::<Vec<_>>(), true)?,
    )?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "rank",
        "parameter",
        "spread",
        "best_value",
        "comprehensive_score",
    ])?;
    for (i, inf) in ranking.influence.iter().enumerate() {
        w.write_record([
            (i + 1).to_string(),
            inf.group.clone(),
            format!("{}", inf.spread),
            inf.best_label.clone(),
            format!("{}", inf.comprehensive_score),
        ])?;
    }
    put(
        "parameter_influence.csv",
        w.into_inner().map_err(|e| e.into_error())?,
    )?;
    Ok(files)
}

/// Parses the design options of the CLI.
pub fn design_settings(weights: Option<&str>, directions: Option<&str>) -> Result<DesignSettings> {
    let mut s = DesignSettings::default();
    if let Some(w) = weights {
        s.set_weights(w)?;
    }
    if let Some(d) = directions {
        s.set_directions(d)?;
    }
    Ok(s)
}

/// A text table of a ranking (top `n`).
pub fn ranking_table(ranking: &Ranking, n: usize) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  {:>4}  {:<14} {:<12} {:>7} {:>7}",
        "rank", "parameter", "value", "score", "area"
    );
    for (i, r) in ranking.global.iter().take(n).enumerate() {
        let _ = writeln!(
            s,
            "  {:>4}  {:<14} {:<12} {:>7.4} {:>7.4}",
            i + 1,
            r.group,
            r.label,
            r.score,
            r.area
        );
    }
    let _ = writeln!(
        s,
        "  parameters by influence (spread of score across their values):"
    );
    for (i, inf) in ranking.influence.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:>4}  {:<14} spread {:.4}, best value {} (comprehensive score {:.4})",
            i + 1,
            inf.group,
            inf.spread,
            inf.best_label,
            inf.comprehensive_score
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn temp(name: &str, bytes: &[u8]) -> PathBuf {
        let p = std::env::temp_dir().join(format!("deasim-csv-{name}-{}", std::process::id()));
        std::fs::write(&p, bytes).unwrap();
        p
    }

    const HEADER: &str = "case_id,group,parameter,value,modulator_prestretch,material,material_fingerprint,prestretch,prestretch_y,length_m,thickness_m,voltage_v,frequency_hz,waveform,preload,duration_s,solver,rtol,atol,dt_s,max_steps,output_step_s,spectrum_window,spectrum_start_s,damping_ratio,damping_coefficient_per_s,steady_amplitude,overshoot_percent,overshoot_signed_percent,settling_time,lambda_max,lambda_min,dominant_frequency_hz,natural_frequency_hz,prestress_pa,status,reason,rhs_evaluations";

    #[test]
    fn bad_cell_names_file_and_row() {
        let row_ok = "0,voltage,voltage,1kV,,VHB4910,0123456789abcdef,1.6,,0.04,0.001,1000.0,10.0,sine,dead-load,5.0,dop853,1e-10,1e-12,1e-5,100000000,0.0001,rect,0.0,0.0,0.0,0.1,1.0,1.0,,0.4,0.3,20.0,313.0,558000.0,ok,,100";
        let row_bad = row_ok.replacen("0.1,1.0", "zero-point-one,1.0", 1);
        let p = temp("bad", format!("{HEADER}\n{row_ok}\n{row_bad}\n").as_bytes());
        let err = read_cases(&p).unwrap_err().to_string();
        assert!(
            err.contains("row 3") && err.contains(p.to_str().unwrap()),
            "{err}"
        );
        let p = temp("good", format!("{HEADER}\n{row_ok}\n").as_bytes());
        let recs = read_cases(&p).unwrap();
        assert_eq!(recs[0].settling_time, None);
        assert_eq!(recs[0].steady_amplitude, Some(0.1));
    }

    #[test]
    fn records_round_trip_through_csv() {
        let row = "7,length,length,5mm,1.2,VHB4910,0123456789abcdef,1.2,1.4,0.005,0.001,10000.0,10.0,sine,released,5.0,dop853,1e-10,1e-12,0.00001,100000000,0.0001,hann,0.5,0.05,0.0,0.341787,0.017,-0.5,,1.36859,0.684948,191.2,178.9,105800.0,ok,,123456";
        let p = temp("rt", format!("{HEADER}\n{row}\n").as_bytes());
        let recs = read_cases(&p).unwrap();
        let again = records_csv(&recs).unwrap();
        assert_eq!(
            String::from_utf8(again).unwrap(),
            format!("{HEADER}\n{row}\n")
        );
    }

    #[test]
    fn header_is_the_record_format() {
        assert_eq!(case_columns().join(","), HEADER);
    }

    #[test]
    fn journal_floats_round_trip_exactly() {
        // serde_json without `float_roundtrip` reads this back 1 ULP off.
        let x: f64 = 1082.6000000000001;
        let back: f64 = serde_json::from_str(&serde_json::to_string(&x).unwrap()).unwrap();
        assert_eq!(back.to_bits(), x.to_bits());
        for bits in [
            0x4090_EA66_6666_6667u64,
            0x3F1A_36E2_EB1C_432D,
            0x4123_8D4C_0000_0001,
        ] {
            let x = f64::from_bits(bits);
            let back: f64 = serde_json::from_str(&serde_json::to_string(&x).unwrap()).unwrap();
            assert_eq!(back.to_bits(), bits, "{x}");
        }
    }

    #[test]
    fn a_missing_column_is_named() {
        let row = "0,voltage,voltage,1kV,,VHB4910,0123456789abcdef,1.6,,0.04,0.001,1000.0,10.0,sine,dead-load,5.0,dop853,1e-10,1e-12,1e-5,100000000,0.0001,rect,0.0,0.0,0.0,0.1,1.0,1.0,,0.4,0.3,20.0,313.0,558000.0,ok,,100";
        let header = HEADER.replace("lambda_min", "lambda_low");
        let p = temp("renamed", format!("{header}\n{row}\n").as_bytes());
        let err = read_cases(&p).unwrap_err().to_string();
        assert!(err.contains("missing column(s) lambda_min"), "{err}");
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

        #[test]
        fn csv_reader_never_panics(body in prop::collection::vec(any::<u8>(), 0..400), with_header in any::<bool>()) {
            let mut bytes = Vec::new();
            if with_header {
                bytes.extend_from_slice(HEADER.as_bytes());
                bytes.push(b'\n');
            }
            bytes.extend(body);
            let p = temp("fuzz", &bytes);
            let _ = read_cases(&p);
        }
    }
}
