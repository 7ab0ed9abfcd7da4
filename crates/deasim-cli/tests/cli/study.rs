//! End-to-end tests of `deasim study` and `deasim rank`.

use crate::common::*;
use std::path::Path;
use std::process::Command;

fn rows(path: &Path) -> Vec<csv::StringRecord> {
    csv::Reader::from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap())
        .collect()
}

#[test]
fn oat_study_with_modulator_writes_cases_and_study_json() {
    let dir = scratch("oat");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut rdr = csv::Reader::from_path(dir.join("r/cases.csv")).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    for col in [
        "case_id",
        "group",
        "value",
        "voltage_v",
        "length_m",
        "steady_amplitude",
        "overshoot_percent",
        "settling_time",
        "lambda_max",
        "lambda_min",
        "dominant_frequency_hz",
        "status",
    ] {
        assert!(header.contains(&col.to_string()), "missing {col}");
    }
    let r = rows(&dir.join("r/cases.csv"));
    assert_eq!(r.len(), 4 + 2 * 4);
    assert!(r
        .iter()
        .all(|row| &row[header.iter().position(|h| h == "status").unwrap()] == "ok"));
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("r/study.json")).unwrap()).unwrap();
    assert_eq!(study["cases"].as_array().unwrap().len(), 12);
    assert_eq!(study["kind"], "oat");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let dir = scratch("threads");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    for (t, out) in [("1", "one"), ("2", "two")] {
        let o = deasim(
            &["study", "s.toml", "--out", out, "--threads", t, "--quiet"],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let a = std::fs::read(dir.join("one/cases.csv")).unwrap();
    let b = std::fs::read(dir.join("two/cases.csv")).unwrap();
    assert_eq!(a, b, "cases.csv differs between 1 and 2 threads");
}

#[test]
fn factorial_and_list_studies() {
    let dir = scratch("kinds");
    std::fs::write(
        dir.join("f.toml"),
        "[baseline]\nduration = \"0.1s\"\n[vary]\nmode = \"factorial\"\nvoltage = [\"1kV\", \"3kV\"]\nwaveform = [\"sine\", \"square\", \"dc\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "f.toml", "--out", "f", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(rows(&dir.join("f/cases.csv")).len(), 6);
    // A list with a case the model refuses: refused before any case runs, naming
    // the case and its line; without it the list runs.
    let list = "[baseline]\nduration = \"0.1s\"\n[vary]\nmode = \"list\"\n[[cases]]\nvoltage = \"2kV\"\n[[cases]]\nthickness = \"-1mm\"\n[[cases]]\nprestretch = 1.2\n";
    std::fs::write(dir.join("l.toml"), list).unwrap();
    let o = deasim(&["study", "l.toml", "--out", "l", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("[[cases]] number 2") && e.contains("line 8"),
        "{e}"
    );
    assert!(!dir.join("l").exists());
    std::fs::write(
        dir.join("l.toml"),
        list.replace("[[cases]]\nthickness = \"-1mm\"\n", ""),
    )
    .unwrap();
    let o = deasim(&["study", "l.toml", "--out", "l", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("l/cases.csv")).unwrap();
    assert_eq!(rows(&dir.join("l/cases.csv")).len(), 2);
    assert_eq!(text.matches(",ok,").count(), 2, "{text}");
}

#[test]
fn collapsing_case_is_recorded_with_its_status() {
    let dir = scratch("collapse");
    std::fs::write(dir.join("soft.toml"), "model = \"ogden\"\ndensity = 1000\nrelative_permittivity = 4.7\nmu = [2.0e4]\nalpha = [2.0]\n").unwrap();
    std::fs::write(
        dir.join("s.toml"),
        "[baseline]\nmaterial = \"soft.toml\"\nprestretch = 1.0\nwaveform = \"dc\"\nduration = \"0.2s\"\n[vary]\nmode = \"oat\"\nvoltage = [\"1kV\", \"30kV\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("r/cases.csv")).unwrap();
    assert!(
        text.contains(",ok,") && text.contains(",collapsed,"),
        "{text}"
    );
}

#[test]
fn rank_writes_the_design_files_in_order() {
    let dir = scratch("rank");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    assert!(deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir)
        .status
        .success());
    let o = deasim(
        &["rank", "r/cases.csv", "--out", "k", "--weights", "As=2"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "ranking.csv",
        "radar.csv",
        "comprehensive.csv",
        "parameter_influence.csv",
    ] {
        assert!(dir.join("k").join(f).exists(), "missing {f}");
    }
    let ranking = rows(&dir.join("k/ranking.csv"));
    assert_eq!(ranking.len(), 4, "main OAT rows only");
    let scores: Vec<f64> = ranking.iter().map(|r| r[9].parse().unwrap()).collect();
    assert!(scores.windows(2).all(|w| w[0] >= w[1]), "{scores:?}");
    let infl = rows(&dir.join("k/parameter_influence.csv"));
    assert_eq!(infl.len(), 2);
    // The modulator repeat at λp = 2.0 is ranked on request.
    let o = deasim(
        &["rank", "r/cases.csv", "--out", "m", "--modulator", "2.0"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(rows(&dir.join("m/ranking.csv")).len(), 4);
    // Bad weights: exit 2, one line.
    let o = deasim(
        &[
            "rank",
            "r/cases.csv",
            "--out",
            "x",
            "--weights",
            "As=0,Mp=0,Ts=0,lambda_max=0,lambda_min=0",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("weight"));
}

#[test]
fn bad_study_files_exit_2() {
    let dir = scratch("bad");
    std::fs::write(
        dir.join("typo.toml"),
        "[vary]\nmode = \"oat\"\nvoltag = [\"1kV\"]\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("mode.toml"),
        "[vary]\nmode = \"random\"\nvoltage = [\"1kV\"]\n",
    )
    .unwrap();
    std::fs::write(dir.join("empty.toml"), "[vary]\nmode = \"oat\"\n").unwrap();
    for (f, needle) in [
        ("typo.toml", "did you mean 'voltage'"),
        ("mode.toml", "factorial"),
        ("empty.toml", "no parameter"),
    ] {
        let o = deasim(&["study", f, "--out", "r", "--quiet"], &dir);
        assert_eq!(o.status.code(), Some(2), "{f}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{f}: {}", stderr(&o));
        assert!(!dir.join("r").exists());
    }
}

#[test]
fn killed_study_resumes_to_a_byte_identical_cases_csv() {
    let dir = scratch("resume");
    std::fs::write(dir.join("s.toml"), SLOW_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "full", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));

    let mut child = Command::new(env!("CARGO_BIN_EXE_deasim"))
        .args([
            "study",
            "s.toml",
            "--out",
            "part",
            "--quiet",
            "--threads",
            "1",
        ])
        .current_dir(&dir)
        .spawn()
        .unwrap();
    let journal = dir.join("part/journal.jsonl");
    let start = std::time::Instant::now();
    while journal_lines(&journal) < 5 {
        assert!(start.elapsed().as_secs() < 60, "the study made no progress");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL: no chance to clean up
    child.wait().unwrap();
    let done = journal_lines(&journal);
    assert!(
        done < 48,
        "the study finished before it could be killed ({done} cases)"
    );
    assert!(
        !dir.join("part/cases.csv").exists(),
        "cases.csv is written only at the end"
    );

    // A plain second run into the same folder is refused …
    let o = deasim(&["study", "s.toml", "--out", "part", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--resume"), "{}", stderr(&o));
    // … and --resume computes only the missing cases.
    let o = deasim(
        &[
            "study",
            "s.toml",
            "--out",
            "part",
            "--quiet",
            "--resume",
            "--threads",
            "2",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // It says how much came from the journal.
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("taken from the journal") && out.contains("run now"),
        "{out}"
    );
    assert_eq!(journal_lines(&journal), 48, "each case exactly once");
    assert_eq!(
        std::fs::read(dir.join("part/cases.csv")).unwrap(),
        std::fs::read(dir.join("full/cases.csv")).unwrap(),
        "resumed cases.csv differs from the uninterrupted one"
    );
}

#[test]
fn torn_journal_line_is_recomputed() {
    let dir = scratch("torn");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    assert!(deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir)
        .status
        .success());
    let reference = std::fs::read(dir.join("r/cases.csv")).unwrap();
    // Simulate a crash: keep 3 records and half of the 4th, drop cases.csv.
    let journal = std::fs::read_to_string(dir.join("r/journal.jsonl")).unwrap();
    let lines: Vec<&str> = journal.lines().collect();
    let torn = format!(
        "{}\n{}",
        lines[..3].join("\n"),
        &lines[3][..lines[3].len() / 2]
    );
    std::fs::write(dir.join("r/journal.jsonl"), torn).unwrap();
    std::fs::remove_file(dir.join("r/cases.csv")).unwrap();
    // A crashed run leaves no manifest (it is written last).
    std::fs::remove_file(dir.join("r/manifest.json")).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--resume"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(dir.join("r/cases.csv")).unwrap(), reference);
}

#[test]
fn resume_refuses_a_changed_study_and_force_starts_over() {
    let dir = scratch("changed");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    assert!(deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir)
        .status
        .success());
    std::fs::write(dir.join("s.toml"), SMALL_STUDY.replace("5kV", "6kV")).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--resume"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("differs"), "{}", stderr(&o));
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--force"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(dir.join("r/cases.csv"))
        .unwrap()
        .contains("6kV"));
}

#[test]
fn damping_ratio_is_a_study_key() {
    let dir = scratch("damped-study");
    std::fs::write(
        dir.join("s.toml"),
        "[baseline]\ndamping_ratio = 0.05\nduration = \"0.5s\"\n[vary]\nmode = \"oat\"\nvoltage = [\"1kV\", \"10kV\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("r/study.json")).unwrap()).unwrap();
    assert_eq!(study["cases"][0]["case"]["damping_ratio"], 0.05);
}

/// A refused `--resume` changes nothing: the complete folder keeps its manifest (a
/// shard stays mergeable), and `reproduce --resume` refuses a study's folder before
/// writing into it.
#[test]
fn a_refused_resume_leaves_the_folder_as_it_was() {
    let dir = scratch("refused-resume");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = digest(&dir.join("r"));
    let manifest = std::fs::read(dir.join("r/manifest.json")).unwrap();
    let o = deasim(
        &[
            "study",
            "s.toml",
            "--out",
            "r",
            "--resume",
            "--damping-ratio",
            "0.05",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("its study.json differs"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read(dir.join("r/manifest.json")).unwrap(),
        manifest
    );
    assert_eq!(digest(&dir.join("r")), before);
    let o = deasim(&["reproduce", "--out", "r", "--resume", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("holds the results of `deasim study`, not of `deasim reproduce`"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read(dir.join("r/manifest.json")).unwrap(),
        manifest
    );
    assert_eq!(digest(&dir.join("r")), before);
    assert!(!dir.join("r/dead-load").exists());
    // The right command still resumes (nothing to do) and completes the folder.
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--resume", "--quiet"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(digest(&dir.join("r")), before);
}

/// Table A1's thin-film corner over thickness × frequency at 10 kV.
const CORNER: &str = r#"name = "thin-film corner"
[baseline]
length = "40mm"
voltage = "10kV"
material = "PDMS-SC2"
prestretch = 1.2
duration = "2s"
[vary]
mode = "factorial"
thickness = ["0.2mm", "1mm"]
frequency = ["20Hz", "30Hz"]
"#;

#[test]
fn a_two_key_factorial_study_reports_its_regimes_and_their_map() {
    let dir = scratch("regime-map-study");
    std::fs::write(dir.join("s.toml"), CORNER).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--report"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("regimes:") && out.contains("chaotic"), "{out}");
    // The thin, fast corner is chaotic; the thick film is not.
    let cases = rows(&dir.join("r/cases.csv"));
    let header = csv::Reader::from_path(dir.join("r/cases.csv"))
        .unwrap()
        .headers()
        .unwrap()
        .clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let regime = |t: &str, f: &str| {
        cases
            .iter()
            .find(|r| r[col("thickness_m")] == *t && r[col("frequency_hz")] == *f)
            .map(|r| r[col("regime")].to_string())
            .unwrap()
    };
    assert_eq!(regime("0.0002", "30.0"), "chaotic");
    assert_ne!(regime("0.001", "30.0"), "chaotic");
    // The map of the two keys, its data, and the report's regime section.
    let map = rows(&dir.join("r/figures/regime_map.csv"));
    assert_eq!(map.len(), 4);
    assert!(dir.join("r/figures/regime_map.svg").is_file());
    let html = std::fs::read_to_string(dir.join("r/report/index.html")).unwrap();
    assert!(
        html.contains("<h3>Regimes</h3>") && html.contains("Chaotic cases"),
        "report"
    );
    assert!(
        html.contains("over the study's two varied parameters"),
        "report figure"
    );
    // Not analysed: no map (not a map of "failed" cells), and the report says so.
    std::fs::write(
        dir.join("off.toml"),
        CORNER.replace("duration = \"2s\"", "duration = \"2s\"\nlyapunov = \"off\""),
    )
    .unwrap();
    let o = deasim(
        &["study", "off.toml", "--out", "off", "--quiet", "--report"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("regimes: not analysed"),
        "{}",
        stdout(&o)
    );
    assert!(!dir.join("off/figures/regime_map.csv").exists());
    // A one-at-a-time study has no map.
    std::fs::write(dir.join("o.toml"), SMALL_STUDY).unwrap();
    let o = deasim(
        &["study", "o.toml", "--out", "o", "--quiet", "--plot"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.join("o/figures/regime_map.csv").exists());
}

#[test]
fn an_interrupted_study_of_an_older_deasim_is_refused_with_the_reason() {
    let dir = scratch("older-journal");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    // As an older version left it when interrupted: no manifest, records without the
    // regime columns.
    std::fs::remove_file(dir.join("r/manifest.json")).unwrap();
    let journal = std::fs::read_to_string(dir.join("r/journal.jsonl")).unwrap();
    let old: String = journal
        .lines()
        .take(2)
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            let obj = v.as_object_mut().unwrap();
            for k in [
                "lyapunov",
                "regime",
                "regime_period_multiple",
                "largest_lyapunov_exponent_per_s",
            ] {
                obj.remove(k);
            }
            format!("{v}\n")
        })
        .collect();
    std::fs::write(dir.join("r/journal.jsonl"), old).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--resume"], &dir);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("older deasim") && err.contains("--force"),
        "{err}"
    );
}
