//! Sensitivity studies through the CLI: `[vary] mode = "sobol"` and `"morris"` run as
//! any study (threads, shards and merge, resume give the same bytes), write
//! `sensitivity.csv`, refuse what they cannot sample, and give indices that a
//! factor with no effect on an output must have: a total index of exactly 0.

use crate::common::*;
use std::path::Path;

const SOBOL: &str = r#"
name = "sobol"
[baseline]
duration = "0.05s"
[vary]
mode = "sobol"
samples = 8
seed = 3
voltage = { min = "1kV", max = "8kV" }
prestretch = { min = 1.2, max = 2.0 }
spectrum_window = ["rect", "hann"]
"#;

const MORRIS: &str = r#"
name = "morris"
[baseline]
duration = "0.05s"
[vary]
mode = "morris"
trajectories = 4
voltage = { min = "1kV", max = "8kV", scale = "log" }
thickness = { min = "0.2mm", max = "1mm" }
material = ["VHB4910", "PDMS-SC2"]
"#;

fn study(dir: &Path, name: &str, text: &str, out: &str, extra: &[&str]) -> String {
    std::fs::write(dir.join(name), text).unwrap();
    let mut args = vec!["study", name, "--out", out, "--quiet"];
    args.extend_from_slice(extra);
    let o = deasim(&args, dir);
    assert!(o.status.success(), "{}", stderr(&o));
    stdout(&o)
}

fn read(dir: &Path, path: &str) -> String {
    std::fs::read_to_string(dir.join(path)).unwrap()
}

/// The rows of `sensitivity.csv` as (indicator, parameter) → cells by column name.
fn rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .map(|h| h.to_string())
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

#[test]
fn sobol_study_writes_indices_for_every_output_and_factor() {
    let dir = scratch("sa-sobol");
    let out = study(&dir, "s.toml", SOBOL, "one", &["--threads", "1"]);
    // N (D + 2) runs.
    assert!(out.contains("40 cases (0 not ok"), "{out}");
    assert!(out.contains("Sobol' indices"), "{out}");
    let csv = read(&dir, "one/sensitivity.csv");
    assert!(csv.starts_with("indicator,parameter,S1,S1_conf,ST,ST_conf,samples_used,samples\n"));
    let r = rows(&csv);
    assert_eq!(r.len(), 8 * 3, "{csv}");
    // The spectrum window changes only the spectrum: As, Mp, Ts, λmax and λmin of
    // AB⁽window⁾ are those of A to the bit, so Jansen's total index is exactly 0.
    for ind in [
        "steady_amplitude",
        "overshoot_percent",
        "lambda_max",
        "lambda_min",
    ] {
        let row = r
            .iter()
            .find(|x| x["indicator"] == ind && x["parameter"] == "spectrum_window")
            .unwrap();
        assert_eq!(row["ST"], "0", "{ind}: {row:?}");
    }
    // The same bytes on two threads, and the design is in study.json.
    study(&dir, "s.toml", SOBOL, "two", &["--threads", "2"]);
    for f in ["cases.csv", "sensitivity.csv", "study.json"] {
        assert_eq!(
            read(&dir, &format!("one/{f}")),
            read(&dir, &format!("two/{f}")),
            "{f}"
        );
    }
    let json = read(&dir, "one/study.json");
    assert!(json.contains("\"kind\": \"sobol\"") && json.contains("\"samples\": 8"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn shards_merge_and_resume_give_the_same_sensitivity_bytes() {
    let dir = scratch("sa-shards");
    study(&dir, "s.toml", SOBOL, "whole", &["--threads", "1"]);
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let out = study(
            &dir,
            "s.toml",
            SOBOL,
            &format!("part{k}"),
            &["--shard", &shard],
        );
        assert!(
            !out.contains("Sobol' indices"),
            "a shard has no indices: {out}"
        );
        assert!(!dir.join(format!("part{k}/sensitivity.csv")).exists());
    }
    let o = deasim(&["merge", "merged", "part1", "part2", "part3"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("Sobol' indices"), "{}", stdout(&o));
    assert_eq!(
        read(&dir, "whole/sensitivity.csv"),
        read(&dir, "merged/sensitivity.csv")
    );
    // Resume: the journal cut to half, the run completed again.
    let journal = read(&dir, "whole/journal.jsonl");
    let half: String = journal.lines().take(20).map(|l| format!("{l}\n")).collect();
    std::fs::remove_file(dir.join("whole/manifest.json")).unwrap();
    std::fs::write(dir.join("whole/journal.jsonl"), half).unwrap();
    std::fs::remove_file(dir.join("whole/sensitivity.csv")).unwrap();
    let out = study(&dir, "s.toml", SOBOL, "whole", &["--resume"]);
    assert!(out.contains("20 taken from the journal"), "{out}");
    assert_eq!(
        read(&dir, "whole/sensitivity.csv"),
        read(&dir, "merged/sensitivity.csv")
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn morris_study_writes_elementary_effects_and_its_figure() {
    let dir = scratch("sa-morris");
    let out = study(&dir, "m.toml", MORRIS, "m", &["--plot", "--format", "both"]);
    // r (D + 1) runs.
    assert!(out.contains("16 cases"), "{out}");
    assert!(out.contains("Morris μ*"), "{out}");
    let csv = read(&dir, "m/sensitivity.csv");
    assert!(csv.starts_with(
        "indicator,parameter,mu,mu_star,sigma,mu_star_conf,effects_used,trajectories\n"
    ));
    let r = rows(&csv);
    assert_eq!(r.len(), 8 * 3);
    for row in &r {
        // μ* ≥ |μ| wherever defined.
        if let (Ok(mu), Ok(ms)) = (row["mu"].parse::<f64>(), row["mu_star"].parse::<f64>()) {
            assert!(ms >= mu.abs() - 1e-12 * ms.abs(), "{row:?}");
        }
    }
    // Only the sensitivity figure: a design has no parameter groups to overlay.
    assert!(dir.join("m/figures/sensitivity.svg").is_file());
    assert!(dir.join("m/figures/sensitivity.png").is_file());
    assert!(!dir.join("m/figures/index.json").exists());
    // deasim plot redraws it from the folder.
    std::fs::remove_file(dir.join("m/figures/sensitivity.svg")).unwrap();
    let o = deasim(&["plot", "m"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("m/figures/sensitivity.svg").is_file());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn what_cannot_be_sampled_is_refused_with_the_place_and_the_fix() {
    let dir = scratch("sa-refused");
    let cases: &[(&str, &str)] = &[
        (
            "mode = \"sobol\"\nsamples = 100\nvoltage = { min = \"1kV\", max = \"8kV\" }\n",
            "a power of two",
        ),
        (
            "mode = \"sobol\"\nvoltage = { min = \"1kV\", max = \"8kV\" }\n",
            "needs samples = N",
        ),
        (
            "mode = \"sobol\"\nsamples = 8\nmaterial = { min = 1, max = 2 }\n",
            "a range needs a numeric key",
        ),
        (
            "mode = \"sobol\"\nsamples = 8\nvoltage = { min = \"1kV\", mx = \"8kV\" }\n",
            "did you mean 'max'",
        ),
        (
            "mode = \"sobol\"\nsamples = 8\nvoltage = { min = \"8kV\", max = \"1kV\" }\n",
            "min < max",
        ),
        (
            "mode = \"sobol\"\nsamples = 8\nvoltage = { min = \"1kV\", max = \"8mm\" }\n",
            "voltage",
        ),
        (
            "mode = \"sobol\"\nsamples = 8\nprestretch = { min = 0.5, max = 2.0 }\n",
            "range end 0.5 is refused",
        ),
        (
            "mode = \"sobol\"\nsamples = 8\nthickness = { min = 0, max = \"1mm\", scale = \"log\" }\n",
            "min > 0",
        ),
        (
            "mode = \"oat\"\nsamples = 8\nvoltage = [\"1kV\"]\n",
            "a setting of mode = \"sobol\"",
        ),
        (
            "mode = \"factorial\"\nvoltage = { min = \"1kV\", max = \"8kV\" }\n",
            "needs mode = \"sobol\" or \"morris\"",
        ),
        (
            "mode = \"morris\"\nlevels = 3\nvoltage = { min = \"1kV\", max = \"8kV\" }\n",
            "even number of grid levels",
        ),
        ("mode = \"sobal\"\nvoltage = [\"1kV\"]\n", "\"sobol\" or \"morris\""),
    ];
    for (vary, expected) in cases {
        std::fs::write(dir.join("bad.toml"), format!("[vary]\n{vary}")).unwrap();
        let o = deasim(&["study", "bad.toml", "--out", "o", "--quiet"], &dir);
        assert!(!o.status.success(), "accepted: {vary}");
        let e = stderr(&o);
        assert!(e.contains(expected), "{vary}\n→ {e}");
        assert!(e.contains("bad.toml"), "names the file: {e}");
    }
    // A flag for a sampled key is refused (it would be silently overridden).
    std::fs::write(dir.join("s.toml"), SOBOL).unwrap();
    let o = deasim(&["study", "s.toml", "--voltage", "5kV", "--out", "o"], &dir);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("varies voltage"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_example_designs_plan_the_runs_their_comments_state() {
    // Planned, not run: --max-cases 1 refuses the plan and says its size.
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    for (file, runs) in [("sensitivity.toml", 1792), ("screening.toml", 120)] {
        let o = deasim(
            &["study", file, "--max-cases", "1", "--out", "/nonexistent/x"],
            &examples,
        );
        assert!(!o.status.success());
        assert!(
            stderr(&o).contains(&format!("plans {runs}")),
            "{file}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn second_order_indices_come_in_their_own_file() {
    let dir = scratch("sa-second");
    let text = SOBOL.replace("samples = 8", "samples = 8\nsecond_order = true");
    let out = study(&dir, "s.toml", &text, "s", &[]);
    // N (2D + 2) runs.
    assert!(out.contains("64 cases"), "{out}");
    let csv = read(&dir, "s/sensitivity_second_order.csv");
    let r = rows(&csv);
    assert!(csv.starts_with("indicator,parameter_i,parameter_k,S2,S2_conf,samples_used\n"));
    // D (D − 1) / 2 pairs per output, i < k in factor order.
    assert_eq!(r.len(), 8 * 3);
    let pairs: Vec<(&str, &str)> = r[..3]
        .iter()
        .map(|x| (x["parameter_i"].as_str(), x["parameter_k"].as_str()))
        .collect();
    assert_eq!(
        pairs,
        [
            ("voltage", "prestretch"),
            ("voltage", "spectrum_window"),
            ("prestretch", "spectrum_window")
        ]
    );
    std::fs::remove_dir_all(&dir).ok();
}
