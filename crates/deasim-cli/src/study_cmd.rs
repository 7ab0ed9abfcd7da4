//! `deasim study`, `deasim rank` and the shared file formats (cases.csv, study.json,
//! ranking files).

use crate::figures::{write_group_data, write_index, FigureIndex, PlotOptions, MAX_OVERLAY};
use crate::output::{case_json, write_atomic};
use anyhow::{Context, Result};
use deasim::design::{self, DesignSettings, Ranking, Row, AXES};
use deasim::study::{self, CaseOutcome, PlannedCase, Study};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// How to run a study.
pub struct RunOptions {
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// No progress bar.
    pub quiet: bool,
}

/// Plans and runs `study`, with a progress bar on stderr when it is a terminal.
pub fn execute(
    study: &Study,
    opts: &RunOptions,
    keep: &(dyn Fn(&PlannedCase) -> bool + Sync),
) -> Result<(Vec<PlannedCase>, Vec<CaseOutcome>)> {
    let plan = study.plan()?;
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

/// Reads the journal; a torn last line (the process died while writing it) is ignored.
pub fn read_journal(path: &Path) -> Result<Vec<CaseRecord>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    let mut out = Vec::new();
    for line in text.lines() {
        match serde_json::from_str::<CaseRecord>(line) {
            Ok(r) => out.push(r),
            Err(_) => break, // torn write at the end
        }
    }
    Ok(out)
}

/// How `deasim study` treats an existing output folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Existing {
    /// Refuse a non-empty folder.
    Refuse,
    /// Continue an interrupted study in it.
    Resume,
    /// Start over in it.
    Force,
}

/// `deasim study`: journaled, resumable run into `dir`.
pub fn run_study(
    study: &Study,
    dir: &Path,
    opts: &RunOptions,
    existing: Existing,
    save_trajectories: bool,
    plot: Option<(&PlotOptions, &DesignSettings)>,
) -> Result<Vec<CaseRecord>> {
    let plan = study.plan()?;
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
    let non_empty = dir.is_dir() && std::fs::read_dir(dir)?.next().is_some();
    if dir.exists() && !dir.is_dir() {
        anyhow::bail!(deasim::Error::invalid(
            "out",
            &dir.display().to_string(),
            "exists and is not a folder"
        ));
    }
    let journal_path = dir.join(JOURNAL);
    let mut done: Vec<CaseRecord> = Vec::new();
    match existing {
        Existing::Refuse if non_empty => anyhow::bail!(deasim::Error::invalid(
            "out",
            &dir.display().to_string(),
            "the folder is not empty: use --resume to continue the study there, --force to start over, or another --out"
        )),
        Existing::Resume if non_empty => {
            let old = std::fs::read_to_string(dir.join("study.json")).unwrap_or_default();
            // The same study (settings, cases, tool version) or nothing.
            if old != json {
                anyhow::bail!(deasim::Error::invalid(
                    "resume",
                    &dir.display().to_string(),
                    "its study.json differs from this study (different settings or tool version): use --force to start over"
                ));
            }
            done = read_journal(&journal_path)?;
            done.retain(|r| r.case_id < plan.len());
        }
        Existing::Force if non_empty => {
            for f in ["cases.csv", "study.json", JOURNAL] {
                let _ = std::fs::remove_file(dir.join(f));
            }
            let _ = std::fs::remove_dir_all(dir.join("cases"));
        }
        _ => {}
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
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
    let bar = progress_bar(plan.len(), &study.name, opts.quiet);
    bar.inc(done.len() as u64);
    let on_done = |o: &CaseOutcome| {
        use std::io::Write;
        let mut line = serde_json::to_vec(&record(o)).expect("records serialise");
        line.push(b'\n');
        let mut f = journal.lock().expect("journal lock");
        if let Err(e) = f.write_all(&line).and_then(|_| f.sync_data()) {
            write_error
                .lock()
                .expect("lock")
                .get_or_insert(anyhow::Error::new(e).context("cannot append to the journal"));
        }
        bar.inc(1);
    };
    let outcomes = study::run(&todo, opts.threads, &keep, &on_done)?;
    bar.finish_and_clear();
    if let Some(e) = write_error.into_inner().expect("lock") {
        return Err(e);
    }
    if save_trajectories {
        for o in &outcomes {
            if let (Some(sim), Ok(case)) = (&o.simulation, &o.planned.case) {
                crate::output::write_simulation(
                    &dir.join("cases").join(o.planned.id.to_string()),
                    case,
                    sim,
                )?;
            }
        }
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
    Ok(records)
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
    let ranking = design::rank(&design_rows(records, None), settings)?;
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

/// One row of cases.csv.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CaseRecord {
    pub case_id: usize,
    pub group: String,
    pub parameter: String,
    pub value: String,
    pub modulator_prestretch: Option<f64>,
    pub material: String,
    pub prestretch: Option<f64>,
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
    pub steady_amplitude: Option<f64>,
    pub overshoot_percent: Option<f64>,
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
        prestretch: case.map(|c| c.prestretch),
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
        steady_amplitude: ind.map(|i| i.steady_amplitude),
        overshoot_percent: ind.and_then(|i| i.overshoot_percent),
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

/// Reads cases.csv.
pub fn read_cases(path: &Path) -> Result<Vec<CaseRecord>> {
    let mut rdr = csv::Reader::from_path(path).map_err(|e| deasim::Error::File {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut out = Vec::new();
    for (i, r) in rdr.deserialize().enumerate() {
        let rec: CaseRecord = r.map_err(|e| deasim::Error::File {
            path: path.to_path_buf(),
            message: format!("row {}: {e}", i + 2),
        })?;
        out.push(rec);
    }
    Ok(out)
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

fn scored_csv(rows: &[(usize, &design::Scored)], with_rank: bool) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = Vec::new();
    if with_rank {
        header.push("rank".into());
    }
    header.extend(["case_id", "group", "value"].map(String::from));
    header.extend(
        design::Indicator::ALL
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
    let numbered = |v: &[design::Scored]| -> Vec<(usize, design::Scored)> {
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
    let r: Vec<(usize, &design::Scored)> = ranking.per_group.iter().map(|s| (0, s)).collect();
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

    const HEADER: &str = "case_id,group,parameter,value,modulator_prestretch,material,prestretch,length_m,thickness_m,voltage_v,frequency_hz,waveform,preload,duration_s,solver,rtol,atol,steady_amplitude,overshoot_percent,settling_time,lambda_max,lambda_min,dominant_frequency_hz,natural_frequency_hz,prestress_pa,status,reason,rhs_evaluations";

    #[test]
    fn bad_cell_names_file_and_row() {
        let row_ok = "0,voltage,voltage,1kV,,VHB4910,1.6,0.04,0.001,1000.0,10.0,sine,dead-load,5.0,dop853,1e-10,1e-12,0.1,1.0,,0.4,0.3,20.0,313.0,558000.0,ok,,100";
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
        let row = "7,length,length,5mm,1.2,VHB4910,1.2,0.005,0.001,10000.0,10.0,sine,released,5.0,dop853,1e-10,1e-12,0.341787,0.017,,1.36859,0.684948,191.2,178.9,105800.0,ok,,123456";
        let p = temp("rt", format!("{HEADER}\n{row}\n").as_bytes());
        let recs = read_cases(&p).unwrap();
        let again = records_csv(&recs).unwrap();
        assert_eq!(
            String::from_utf8(again).unwrap(),
            format!("{HEADER}\n{row}\n")
        );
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
