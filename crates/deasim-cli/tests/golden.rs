//! Golden files: the bytes a small study and a simulation write today. They guard
//! refactors (the engine moving into the library, new front ends): a change that
//! should not change results must leave these files byte-identical. A change that
//! deliberately changes results regenerates them with `DEASIM_BLESS=1 cargo test -p
//! deasim-cli --test golden` and says why in its commit.

mod common;

use common::*;
use std::path::Path;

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
    assert!(
        got == expected,
        "{} differs from tests/golden/{golden}: results changed (bless with DEASIM_BLESS=1 if deliberate)",
        produced.display()
    );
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

fn check_digest(root: &Path, golden: &str) {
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
