//! Golden files: the bytes a small study and a simulation write today. They guard
//! refactors (the engine moving into the library, new front ends): a change that
//! should not change results must leave these files byte-identical. A change that
//! deliberately changes results regenerates them with `DEASIM_BLESS=1 cargo test -p
//! deasim-cli --test cli golden::` and says why in its commit.
//!
//! Bytes are this platform's (Linux x86_64, where the goldens were blessed): the
//! engine's elementary functions are portable (`deasim::base::math`), but the FFT's
//! twiddles and the fits' linear algebra come from other crates and the platform. On
//! every platform the files are also compared **by value**: every number within
//! 1e-6 relative, plus an absolute floor for the quantities that are rounding noise
//! about zero ([`floor`]), and every text, count and flag equal; solver counters
//! (steps, evaluations) are not compared. A result from another C library's `sin`
//! and `pow` (the engine before it used `deasim::base::math`) differed from these
//! goldens by at most 8e-9 relative outside those floors (a peak power), and by
//! 5e-16 in a spectrum's noise floor.

use crate::common::*;
use std::path::Path;

/// Whether this is the platform the byte goldens were blessed on.
const BYTE_PLATFORM: bool = cfg!(all(target_os = "linux", target_arch = "x86_64"));

/// The relative tolerance of the value comparison.
const VALUE_RTOL: f64 = 1e-6;

/// The absolute floor of the value comparison for the field `name`: quantities whose
/// golden value is rounding noise about zero (a net power over a period, the overshoot
/// of a film that barely overshoots, a Lyapunov exponent of a periodic response, a
/// spectrum's noise floor), in their own units.
fn floor(name: &str) -> f64 {
    if name.contains("lyapunov") || name.contains("e_folds") {
        1e-3 // 1/s
    } else if name.contains("percent") {
        1e-5 // percentage points
    } else if name.ends_with("amplitude") && !name.contains("steady") {
        1e-12 // λ: the spectrum's floor of rounding noise
    } else if [
        "power_mean_w",
        "energy_per_period_j",
        "load_work_per_period_j",
        "efficiency",
    ]
    .iter()
    .any(|n| name.ends_with(n))
    {
        1e-9 // W, J, —
    } else {
        0.0
    }
}

/// Solver counters, which a different rounding changes without changing a result.
fn is_counter(name: &str) -> bool {
    [
        "rhs_evaluations",
        "rejected_steps",
        "accepted_steps",
        "steps",
    ]
    .iter()
    .any(|n| name.ends_with(n))
}

/// The differences of two values (CSV cells or JSON leaves) named `name` beyond the
/// tolerance, as lines.
fn value_differences(name: &str, got: &str, want: &str, out: &mut Vec<String>) {
    if got == want || is_counter(name) {
        return;
    }
    match (got.parse::<f64>(), want.parse::<f64>()) {
        (Ok(a), Ok(b)) if !(a.fract() == 0.0 && b.fract() == 0.0 && !got.contains(['.', 'e'])) => {
            let tol = VALUE_RTOL * a.abs().max(b.abs()) + floor(name);
            if (a - b).abs() > tol {
                out.push(format!(
                    "{name}: {got} against {want} (tolerance {tol:.1e})"
                ));
            }
        }
        _ => out.push(format!("{name}: {got:?} against {want:?}")),
    }
}

/// The leaves of a JSON document, by path.
fn json_leaves(prefix: &str, value: &serde_json::Value, out: &mut Vec<(String, String)>) {
    match value {
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                json_leaves(&format!("{prefix}.{k}"), v, out);
            }
        }
        serde_json::Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                json_leaves(&format!("{prefix}[{i}]"), v, out);
            }
        }
        leaf => out.push((prefix.to_string(), leaf.to_string())),
    }
}

/// Where `got` and `want` (the text of a CSV or JSON file) differ by value.
fn values_differ(got: &str, want: &str, json: bool) -> Vec<String> {
    let mut out = Vec::new();
    if json {
        let parse = |t: &str| serde_json::from_str::<serde_json::Value>(t).unwrap();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        json_leaves("", &parse(got), &mut a);
        json_leaves("", &parse(want), &mut b);
        if a.iter().map(|l| &l.0).ne(b.iter().map(|l| &l.0)) {
            return vec!["the fields differ".into()];
        }
        for ((name, x), (_, y)) in a.iter().zip(&b) {
            value_differences(name, x.trim_matches('"'), y.trim_matches('"'), &mut out);
        }
    } else {
        let (a, b): (Vec<&str>, Vec<&str>) = (got.lines().collect(), want.lines().collect());
        if a.len() != b.len() || a.first() != b.first() {
            return vec!["the header or the number of rows differs".into()];
        }
        let header: Vec<&str> = a[0].split(',').collect();
        for (row, (x, y)) in a.iter().zip(&b).enumerate().skip(1) {
            for ((h, u), v) in header.iter().zip(x.split(',')).zip(y.split(',')) {
                value_differences(&format!("row {row} {h}"), u, v, &mut out);
            }
        }
    }
    out
}

fn check(produced: &Path, golden: &str) {
    let want = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(golden);
    let got = std::fs::read(produced).unwrap();
    if std::env::var_os("DEASIM_BLESS").is_some() {
        std::fs::write(&want, &got).unwrap();
        return;
    }
    let expected = std::fs::read(&want).unwrap();
    let differ = values_differ(
        std::str::from_utf8(&got).unwrap(),
        std::str::from_utf8(&expected).unwrap(),
        golden.ends_with(".json"),
    );
    assert!(
        differ.is_empty(),
        "{} differs from tests/golden/{golden} by value:\n{}",
        produced.display(),
        differ.join("\n")
    );
    assert!(
        !BYTE_PLATFORM || got == expected,
        "{} differs from tests/golden/{golden}: results changed (bless with DEASIM_BLESS=1 if deliberate)",
        produced.display()
    );
}

#[test]
fn the_value_comparison_allows_rounding_and_catches_a_change() {
    let want = "case_id,status,steady_amplitude,overshoot_percent,rhs_evaluations\n\
                0,ok,0.34178232667906,2.2e-8,4195\n";
    let same = "case_id,status,steady_amplitude,overshoot_percent,rhs_evaluations\n\
                0,ok,0.3417823266771154,0.0,4339\n";
    assert!(values_differ(same, want, false).is_empty());
    for changed in [
        "0,ok,0.3417850,2.2e-8,4195",
        "0,collapsed,0.34178232667906,2.2e-8,4195",
        "1,ok,0.34178232667906,2.2e-8,4195",
        "0,ok,0.34178232667906,0.01,4195",
    ] {
        let got = format!(
            "case_id,status,steady_amplitude,overshoot_percent,rhs_evaluations\n{changed}\n"
        );
        assert_eq!(values_differ(&got, want, false).len(), 1, "{changed}");
    }
    let j = r#"{"a": 1.0, "regime": "periodic", "solver_stats": {"rhs_evaluations": 3}}"#;
    let k = r#"{"a": 1.0000000001, "regime": "periodic", "solver_stats": {"rhs_evaluations": 4}}"#;
    assert!(values_differ(k, j, true).is_empty());
    let c = r#"{"a": 1.0, "regime": "chaotic", "solver_stats": {"rhs_evaluations": 3}}"#;
    assert_eq!(values_differ(c, j, true).len(), 1);
}

#[test]
fn a_small_study_writes_the_golden_cases_csv() {
    let dir = scratch("golden-study");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--threads", "2"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    check(&dir.join("r/cases.csv"), "small_cases.csv");
}

#[test]
fn a_released_simulation_writes_the_golden_indicators() {
    let dir = scratch("golden-sim");
    let o = deasim(
        &[
            "simulate",
            "--preload",
            "released",
            "--prestretch",
            "1.2",
            "--duration",
            "0.3s",
            "--out",
            "s",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    check(&dir.join("s/indicators.json"), "released_indicators.json");
    check(&dir.join("s/spectrum.csv"), "released_spectrum.csv");
}

/// The digests of every file under `root` against a golden list: bytes, so only on
/// [`BYTE_PLATFORM`] (elsewhere the files of [`check`] stand for their values).
fn check_digest(root: &Path, golden: &str) {
    if !BYTE_PLATFORM && std::env::var_os("DEASIM_BLESS").is_none() {
        return;
    }
    let got = digest(root);
    let want = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(golden);
    if std::env::var_os("DEASIM_BLESS").is_some() {
        std::fs::write(&want, &got).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&want).unwrap();
    let differ: Vec<&str> = got
        .lines()
        .filter(|l| !expected.lines().any(|e| e == *l))
        .chain(expected.lines().filter(|e| !got.lines().any(|l| l == *e)))
        .collect();
    assert!(
        differ.is_empty(),
        "{} differs from tests/golden/{golden} (results changed; bless with DEASIM_BLESS=1 if deliberate):\n{}",
        root.display(),
        differ.join("\n")
    );
}

#[test]
fn mask_times_masks_only_wall_times() {
    assert_eq!(
        mask_times(
            "151 cases (151 ok) in 8.1 s; 0 of them\nTotal wall time: 12.0 s.\nλ 1.6 s; in 2 s."
        ),
        "151 cases (151 ok) in T s; 0 of them\nTotal wall time: T s.\nλ 1.6 s; in 2 s."
    );
}

/// Every file `reproduce` writes (both modes' cases, rankings, figure data and
/// figures, the summary and the HTML report), byte for byte.
#[test]
fn reproduce_writes_the_golden_folder() {
    let dir = scratch("golden-reproduce");
    let o = deasim(&["reproduce", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    check_digest(&dir.join("r"), "reproduce.sha256");
}

/// `study paper` and `simulate` on the built-in defaults, byte for byte.
#[test]
fn the_paper_study_and_the_default_simulation_write_the_golden_folders() {
    let dir = scratch("golden-defaults");
    let o = deasim(&["study", "paper", "--out", "p", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    check_digest(&dir.join("p"), "study_paper.sha256");
    let o = deasim(&["simulate", "--out", "s"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    check_digest(&dir.join("s"), "simulate.sha256");
}

/// A frequency sweep's files (`frequency_response.csv`, `.json`, the figure), byte
/// for byte.
#[test]
fn a_frequency_sweep_writes_the_golden_folder() {
    let dir = scratch("golden-sweep");
    let o = deasim(
        &[
            "frequency-response",
            "--points",
            "5",
            "--periods",
            "20",
            "--preload",
            "released",
            "--plot",
            "--out",
            "f",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    check_digest(&dir.join("f"), "frequency_response.sha256");
}

/// `statics --json` and its curve file, and `prestress --json`, byte for byte.
#[test]
fn statics_and_prestress_print_the_golden_records() {
    let dir = scratch("golden-statics");
    let nh = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/nh.toml");
    let o = deasim(
        &[
            "statics",
            "--material",
            nh.to_str().unwrap(),
            "--prestretch",
            "1",
            "--json",
            "--curve",
            "c.csv",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(dir.join("statics.json"), &o.stdout).unwrap();
    check(&dir.join("statics.json"), "statics_nh.json");
    check(&dir.join("c.csv"), "statics_nh_curve.csv");
    let o = deasim(&["prestress", "--prestretch", "1.6", "--json"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(dir.join("prestress.json"), &o.stdout).unwrap();
    check(&dir.join("prestress.json"), "prestress_vhb.json");
}
