//! `deasim rank --weight-samples`: the acceptability analysis (SMAA) of a small
//! study's cases.csv: its files, their identities, determinism, and the refusals.

use crate::common::*;
use std::path::{Path, PathBuf};

/// Three values of each of two parameters (six cases of a few ms).
const STUDY: &str = r#"
name = "smaa"
[baseline]
duration = "0.2s"
output_step = "0.2ms"
[vary]
mode = "oat"
voltage = ["1kV", "5kV", "10kV"]
frequency = ["5Hz", "10Hz", "30Hz"]
"#;

/// A folder with the study's results in `s/`.
fn study(name: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "s", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    dir
}

/// The rows of a CSV file (header first).
fn csv(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

#[test]
fn rank_writes_acceptabilities_that_add_up() {
    let dir = study("smaa-files");
    let o = deasim(
        &[
            "rank",
            "s/cases.csv",
            "--out",
            "k",
            "--weight-samples",
            "4000",
            "--seed",
            "7",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("acceptability over 4000 weight draws (seed 7)"),
        "{out}"
    );
    assert!(out.contains("P(first)") && out.contains("voltage") && out.contains("frequency"));
    assert!(out.contains("k/acceptability.csv") && out.contains("k/rank_acceptability.csv"));
    let a = csv(&dir.join("k/acceptability.csv"));
    assert_eq!(
        a[0][..7],
        [
            "scope",
            "group",
            "case_id",
            "value",
            "rank_given_weights",
            "p_first",
            "mean_rank"
        ]
    );
    // Two groups of three and the global scope of six.
    assert_eq!(a.len(), 1 + 3 + 3 + 6);
    for (scope, group, n) in [
        ("parameter", "voltage", 3),
        ("parameter", "frequency", 3),
        ("global", "", 6),
    ] {
        let rows: Vec<&Vec<String>> = a[1..]
            .iter()
            .filter(|r| r[0] == scope && (group.is_empty() || r[1] == group))
            .collect();
        assert_eq!(rows.len(), n);
        let p: f64 = rows.iter().map(|r| r[5].parse::<f64>().unwrap()).sum();
        assert!((p - 1.0).abs() < 1e-12, "{scope} {group}: Σ P(first) = {p}");
        let mut given: Vec<usize> = rows.iter().map(|r| r[4].parse().unwrap()).collect();
        given.sort();
        assert_eq!(given, (1..=n).collect::<Vec<_>>());
        // Central weights sum to 1 where the value is ever first, are empty where not.
        for r in rows {
            let w: Vec<&String> = r[7..12].iter().collect();
            if r[5] == "0" {
                assert!(w.iter().all(|c| c.is_empty()));
            } else {
                let s: f64 = w.iter().map(|c| c.parse::<f64>().unwrap()).sum();
                assert!((s - 1.0).abs() < 1e-9, "{r:?}");
            }
            assert!(r[12].is_empty(), "no confidence without noise");
        }
    }
    // The global ranking's given-weights ranks are ranking.csv's.
    let ranking = csv(&dir.join("k/ranking.csv"));
    for r in &ranking[1..] {
        let g = a[1..]
            .iter()
            .find(|x| x[0] == "global" && x[2] == r[1])
            .unwrap();
        assert_eq!(g[4], r[0], "case {}", r[1]);
    }
    // The rank distribution: each row's shares, and each rank's, sum to 1.
    let b = csv(&dir.join("k/rank_acceptability.csv"));
    assert_eq!(
        b[0],
        [
            "scope",
            "group",
            "case_id",
            "value",
            "rank",
            "acceptability"
        ]
    );
    assert_eq!(b.len(), 1 + 9 + 9 + 36);
    for rank in 1..=3 {
        let s: f64 = b[1..]
            .iter()
            .filter(|r| r[0] == "parameter" && r[1] == "voltage" && r[4] == rank.to_string())
            .map(|r| r[5].parse::<f64>().unwrap())
            .sum();
        assert!((s - 1.0).abs() < 1e-12);
    }
    let info = std::fs::read_to_string(dir.join("k/acceptability.json")).unwrap();
    assert!(
        info.contains("\"samples\": 4000") && info.contains("\"seed\": 7"),
        "{info}"
    );
    // The same seed gives the same bytes; another seed other numbers.
    let o = deasim(
        &[
            "rank",
            "s/cases.csv",
            "--out",
            "k2",
            "--weight-samples",
            "4000",
            "--seed",
            "7",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "acceptability.csv",
        "rank_acceptability.csv",
        "acceptability.json",
    ] {
        assert_eq!(
            std::fs::read(dir.join("k").join(f)).unwrap(),
            std::fs::read(dir.join("k2").join(f)).unwrap(),
            "{f}"
        );
    }
    let o = deasim(
        &[
            "rank",
            "s/cases.csv",
            "--out",
            "k3",
            "--weight-samples",
            "4000",
            "--seed",
            "8",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(
        std::fs::read(dir.join("k/acceptability.csv")).unwrap(),
        std::fs::read(dir.join("k3/acceptability.csv")).unwrap()
    );
}

#[test]
fn without_smaa_flags_rank_writes_what_it_wrote_before() {
    let dir = study("smaa-none");
    let o = deasim(&["rank", "s/cases.csv", "--out", "k"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stdout(&o).contains("P(first)"));
    for f in [
        "acceptability.csv",
        "rank_acceptability.csv",
        "acceptability.json",
    ] {
        assert!(!dir.join("k").join(f).exists(), "{f}");
    }
    // --force replaces a folder that holds acceptability files.
    let o = deasim(
        &[
            "rank",
            "s/cases.csv",
            "--out",
            "j",
            "--weight-samples",
            "10",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = deasim(&["rank", "s/cases.csv", "--out", "j", "--force"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.join("j/acceptability.csv").exists());
}

#[test]
fn bounds_and_noise_reach_the_draws_and_the_figure_is_drawn() {
    let dir = study("smaa-bounds");
    let o = deasim(
        &[
            "rank",
            "s/cases.csv",
            "--out",
            "k",
            "--weight-bounds",
            "As=0.3..0.6",
            "--weight-bounds",
            "Mp=..0.2,Ts=0.05..",
            "--indicator-noise",
            "0.05",
            "--plot",
            "--format",
            "both",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains(
        "acceptability over 10000 weight draws (seed 1, relative indicator noise σ = 0.05)"
    ));
    assert!(stdout(&o).contains("confidence"));
    let a = csv(&dir.join("k/acceptability.csv"));
    for r in &a[1..] {
        if !r[7].is_empty() {
            let (w_as, w_mp, w_ts): (f64, f64, f64) = (
                r[7].parse().unwrap(),
                r[8].parse().unwrap(),
                r[9].parse().unwrap(),
            );
            // Means of weights within the bounds lie within them.
            assert!(
                (0.3..=0.6).contains(&w_as) && w_mp <= 0.2 && w_ts >= 0.05,
                "{r:?}"
            );
            assert!(!r[12].is_empty(), "a confidence factor under noise");
        }
    }
    let info = std::fs::read_to_string(dir.join("k/acceptability.json")).unwrap();
    assert!(info.contains("\"indicator_noise\": 0.05"), "{info}");
    for f in ["acceptability.svg", "acceptability.png"] {
        assert!(dir.join("k/figures").join(f).is_file(), "{f}");
    }
}

#[test]
fn bad_smaa_input_is_refused_in_one_line() {
    let dir = study("smaa-bad");
    for (flags, want) in [
        (
            &["--weight-samples", "0"][..],
            "weight_samples = 0 is out of range",
        ),
        (
            &["--indicator-noise", "-0.1"][..],
            "indicator_noise = -0.1 is out of range",
        ),
        (
            &["--indicator-noise", "NaN"][..],
            "indicator_noise = NaN is out of range",
        ),
        (
            &["--weight-bounds", "As=0.5..0.2"][..],
            "the lower bound 0.5 exceeds the upper bound 0.2",
        ),
        (&["--weight-bounds", "As=0.1"][..], "expected NAME=LO..HI"),
        (&["--weight-bounds", "Ass=0.1..0.2"][..], "did you mean As?"),
        (
            &["--weight-bounds", "As=0.6..", "--weight-bounds", "Mp=0.6.."][..],
            "lower bounds sum to 1.2 > 1",
        ),
        (
            &[
                "--weight-bounds",
                "As=0.1..0.2",
                "--weight-bounds",
                "As=0.3..0.4",
            ][..],
            "As is given twice",
        ),
    ] {
        let mut args = vec!["rank", "s/cases.csv", "--out", "k"];
        args.extend(flags);
        let o = deasim(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(want), "{flags:?}: {e}");
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(!dir.join("k").exists(), "nothing written for {flags:?}");
    }
}
