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

/// Masks the wall times a summary states (`in 8.1 s;`, `Total wall time: 12.0 s.`),
/// the only bytes of a result folder that differ between two runs.
fn mask_times(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(|c: char| c.is_ascii_digit()) {
        let (head, tail) = rest.split_at(i);
        let n = tail
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(tail.len());
        let timed = (head.ends_with(") in ") && tail[n..].starts_with(" s;"))
            || (head.ends_with("Total wall time: ") && tail[n..].starts_with(" s."));
        out.push_str(head);
        out.push_str(if timed { "T" } else { &tail[..n] });
        rest = &tail[n..];
    }
    out.push_str(rest);
    out
}

/// `sha256  path` of every file under `root`, sorted by path. Left out: the
/// manifest (derived from the others), the folder lock and the journal (written in completion order,
/// which depends on the threads; its records reach `cases.csv`, which is compared).
fn digest(root: &Path) -> String {
    use sha2::{Digest, Sha256};
    fn walk(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(root, &mut files);
    let mut lines: Vec<String> = files
        .iter()
        .filter_map(|p| {
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            let name = p.file_name().unwrap().to_string_lossy();
            if name == "manifest.json" || name == "journal.jsonl" || name.starts_with('.') {
                return None;
            }
            let mut bytes = std::fs::read(p).unwrap();
            if rel.ends_with("summary.md") || rel.ends_with(".html") {
                bytes = mask_times(&String::from_utf8(bytes).unwrap()).into_bytes();
            }
            let hex: String = Sha256::digest(&bytes)
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect();
            Some(format!("{hex}  {rel}"))
        })
        .collect();
    lines.sort_by(|a, b| a[66..].cmp(&b[66..]));
    lines.join("\n") + "\n"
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
