//! `deasim optimize`: a tiny problem runs; its files do not depend on the thread
//! count or on a resume; the front is feasible, mutually non-dominated, and each of
//! its designs simulated alone gives its objectives; bad input is refused.

use crate::common::{deasim, scratch, stderr, stdout};
use std::path::Path;

/// Two factors, eight designs, three generations, 50 ms runs of the released film.
const TINY: &str = r#"
name = "tiny"
[baseline]
duration = "0.05s"
preload = "released"
[optimize]
objectives = ["max steady_amplitude", "min overshoot_percent"]
constraints = ["lambda_min >= 0.25", "voltage <= 0.8 * pull_in_voltage"]
population = 8
generations = 3
seed = 1
[vary]
length = { min = "5mm", max = "40mm" }
prestretch = { min = 1.2, max = 2.0 }
"#;

const FILES: [&str; 6] = [
    "optimize.json",
    "journal.jsonl",
    "cases.csv",
    "evaluations.csv",
    "pareto.csv",
    "manifest.json",
];

fn run(dir: &Path, extra: &[&str]) -> String {
    let mut args = vec!["optimize", "tiny.toml", "--quiet"];
    args.extend_from_slice(extra);
    let o = deasim(&args, dir);
    assert!(o.status.success(), "{}", stderr(&o));
    stdout(&o)
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The rows of a CSV file as (header, rows of cells).
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (head, rows)
}

#[test]
fn a_tiny_problem_runs_the_same_whatever_the_threads_and_resumes_exactly() {
    let dir = scratch("optimize-tiny");
    std::fs::write(dir.join("tiny.toml"), TINY).unwrap();
    let text = run(&dir, &["--out", "one", "--threads", "1"]);
    assert!(text.contains("3 × 8 = 24 evaluations"), "{text}");
    assert!(text.contains("Pareto front:"), "{text}");
    run(&dir, &["--out", "two", "--threads", "2"]);
    for f in FILES {
        assert_eq!(
            read(&dir.join("one"), f),
            read(&dir.join("two"), f),
            "{f} differs between 1 and 2 threads"
        );
    }
    let (_, rows) = csv(&dir.join("one/evaluations.csv"));
    assert_eq!(rows.len(), 24);

    // An interrupted run: the last journal lines lost (generation 2 part done), a
    // torn line at the end, no manifest, no result files yet.
    let cut = dir.join("cut");
    std::fs::create_dir_all(&cut).unwrap();
    for f in ["optimize.json", ".deasim.lock"] {
        let from = dir.join("one").join(f);
        if from.exists() {
            std::fs::copy(&from, cut.join(f)).unwrap();
        }
    }
    let journal = String::from_utf8(read(&dir.join("one"), "journal.jsonl")).unwrap();
    let lines: Vec<&str> = journal.lines().collect();
    let mut kept: String = lines[..lines.len() - 3]
        .iter()
        .map(|l| format!("{l}\n"))
        .collect();
    kept.push_str(&lines[lines.len() - 3][..40]);
    std::fs::write(cut.join("journal.jsonl"), kept).unwrap();
    let text = run(&dir, &["--out", "cut", "--resume", "--threads", "2"]);
    assert!(text.contains("(21 from the journal)"), "{text}");
    for f in FILES {
        assert_eq!(
            read(&dir.join("one"), f),
            read(&cut, f),
            "{f} differs after a resume"
        );
    }
    // Resuming a complete folder re-tells everything and changes nothing.
    let text = run(&dir, &["--out", "cut", "--resume"]);
    assert!(text.contains("(24 from the journal)"), "{text}");
    assert_eq!(
        read(&dir.join("one"), "pareto.csv"),
        read(&cut, "pareto.csv")
    );

    // Another problem in the folder is refused.
    std::fs::write(dir.join("tiny.toml"), TINY.replace("seed = 1", "seed = 2")).unwrap();
    let o = deasim(&["optimize", "tiny.toml", "--out", "cut", "--resume"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("another problem"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_front_is_feasible_non_dominated_and_reproduced_by_simulate() {
    let dir = scratch("optimize-front");
    std::fs::write(dir.join("tiny.toml"), TINY).unwrap();
    run(&dir, &["--out", "o", "--plot", "--format", "both"]);
    assert!(dir.join("o/figures/pareto.svg").is_file());
    assert!(dir.join("o/figures/pareto.png").is_file());
    let (head, rows) = csv(&dir.join("o/pareto.csv"));
    assert!(!rows.is_empty());
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let num = |r: &[String], n: &str| r[col(n)].parse::<f64>().unwrap();
    for r in &rows {
        assert!(num(r, "lambda_min >= 0.25") <= 0.0);
        assert!(num(r, "voltage <= 0.8 * pull_in_voltage") <= 0.0);
    }
    // Mutually non-dominated (As maximised, Mp minimised).
    for a in &rows {
        for b in &rows {
            let (aa, am) = (num(a, "steady_amplitude"), num(a, "overshoot_percent"));
            let (ba, bm) = (num(b, "steady_amplitude"), num(b, "overshoot_percent"));
            let dominates = aa >= ba && am <= bm && (aa > ba || am < bm);
            assert!(!dominates, "{a:?} dominates {b:?}");
        }
    }
    // Each design alone, with the study tolerances, gives the same objectives.
    for (i, r) in rows.iter().enumerate() {
        let out = format!("sim{i}");
        let args = [
            "simulate",
            "--length",
            &r[col("length_m")],
            "--prestretch",
            &r[col("prestretch")],
            "--duration",
            "0.05s",
            "--preload",
            "released",
            "--rtol",
            "1e-10",
            "--atol",
            "1e-12",
            "--out",
            &out,
        ];
        let o = deasim(&args, &dir);
        assert!(o.status.success(), "{}", stderr(&o));
        let json: serde_json::Value =
            serde_json::from_slice(&read(&dir.join(&out), "indicators.json")).unwrap();
        for name in ["steady_amplitude", "overshoot_percent"] {
            assert_eq!(
                json[name].as_f64().unwrap(),
                num(r, name),
                "design {i}: {name}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_is_refused_clearly() {
    let dir = scratch("optimize-bad");
    let cases = [
        (
            "max steady_amplitude",
            "max steady_amplitud",
            "did you mean 'steady_amplitude'",
        ),
        ("max steady_amplitude", "max regime", "is text"),
        (
            "lambda_min >= 0.25",
            "0.1 <= lambda_min <= 0.25",
            "one comparison",
        ),
        ("lambda_min >= 0.25", "lambda_min 0.25", "no comparison"),
        (
            "lambda_min >= 0.25",
            "lambda_min >= 0.25 volts",
            "cannot read",
        ),
        (
            "population = 8",
            "population = 7",
            "must be even and at least 4",
        ),
        (
            "population = 8",
            "population = 2",
            "must be even and at least 4",
        ),
        (
            "prestretch = { min = 1.2, max = 2.0 }",
            "waveform = { min = 1, max = 2 }",
            "a range needs a numeric key",
        ),
    ];
    for (from, to, says) in cases {
        std::fs::write(dir.join("bad.toml"), TINY.replace(from, to)).unwrap();
        let o = deasim(&["optimize", "bad.toml", "--out", "o"], &dir);
        assert_eq!(o.status.code(), Some(2), "{to}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{to}: {}", stderr(&o));
        assert!(!dir.join("o").exists(), "{to}: wrote a folder");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn case_flags_set_the_baseline_and_plot_redraws_the_front() {
    let dir = scratch("opt-flags");
    std::fs::write(dir.join("tiny.toml"), TINY).unwrap();
    // A flag for a varied key is refused; another is set on every design.
    let o = deasim(
        &["optimize", "tiny.toml", "--length", "10mm", "--out", "x"],
        &dir,
    );
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("the problem varies length"),
        "{}",
        stderr(&o)
    );
    run(&dir, &["--thickness", "0.5mm", "--out", "t", "--plot"]);
    let cases = String::from_utf8(read(&dir.join("t"), "cases.csv")).unwrap();
    let (header, rows) = csv(&dir.join("t/cases.csv"));
    let col = header.iter().position(|h| h == "thickness_m").unwrap();
    assert!(rows.iter().all(|r| r[col] == "0.0005"), "{cases}");
    let json = String::from_utf8(read(&dir.join("t"), "optimize.json")).unwrap();
    assert!(json.contains("thickness=0.5mm"), "the name says so: {json}");
    // deasim plot redraws the figure from the folder alone.
    std::fs::remove_file(dir.join("t/figures/pareto.svg")).unwrap();
    let o = deasim(&["plot", "t"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("t/figures/pareto.svg").is_file());
    // --report: one page with the problem, the figure inline and the front's table.
    run(&dir, &["--out", "r", "--report"]);
    let page = std::fs::read_to_string(dir.join("r/report/index.html")).unwrap();
    assert!(
        page.contains("<svg") && page.contains("max steady_amplitude"),
        "{page}"
    );
    assert!(page.contains("The Pareto front (pareto.csv"));
    std::fs::remove_dir_all(&dir).ok();
}
