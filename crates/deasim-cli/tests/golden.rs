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
