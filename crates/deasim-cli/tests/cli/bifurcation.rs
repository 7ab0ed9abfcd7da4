//! `deasim bifurcation` and `deasim regime-map`: their files, their determinism over
//! thread counts, their figures and their refusals of bad input.

use crate::common::{deasim, scratch, stderr, stdout};
use std::path::Path;
use std::process::Command;

/// The thin-film corner of Table A1 over 2–10 kV (chaotic at 10 kV), 2 s a point.
const CORNER: [&str; 12] = [
    "--thickness",
    "0.2mm",
    "--length",
    "40mm",
    "--frequency",
    "30Hz",
    "--material",
    "PDMS-SC2",
    "--prestretch",
    "1.2",
    "--duration",
    "2s",
];

fn bifurcation_args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "bifurcation",
        "--vary",
        "voltage",
        "--from",
        "2kV",
        "--to",
        "10kV",
        "--points",
        "5",
        "--out",
        out,
    ];
    v.extend(CORNER);
    v.extend(extra);
    v
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn a_small_bifurcation_writes_both_files_and_finds_the_chaotic_corner() {
    let dir = scratch("bifurcation-small");
    let out = dir.join("out");
    let o = deasim(
        &bifurcation_args(
            out.to_str().unwrap(),
            &["--periods", "20", "--plot", "--format", "both"],
        ),
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("5 points"), "{text}");
    assert!(text.contains("chaotic at voltage = "), "{text}");
    let points = read(&out.join("bifurcation_points.csv"));
    let rows: Vec<Vec<&str>> = points.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        [
            "voltage_v",
            "regime",
            "regime_period_multiple",
            "largest_lyapunov_exponent_per_s",
            "lyapunov_half_width_per_s",
            "attractor_amplitude_min",
            "attractor_amplitude_mean",
            "attractor_amplitude_max",
            "note"
        ]
    );
    assert_eq!(rows.len(), 6, "{points}");
    let values: Vec<&str> = rows[1..].iter().map(|r| r[0]).collect();
    assert_eq!(values, ["2000", "4000", "6000", "8000", "10000"]);
    assert_eq!(rows[5][1], "chaotic", "10 kV: {points}");
    assert_ne!(rows[1][1], "chaotic", "2 kV: {points}");
    assert!(
        rows[1..].iter().all(|r| !r[1].is_empty()),
        "no failed point"
    );
    let exponent: f64 = rows[5][3].parse().unwrap();
    assert!(exponent > 0.0);
    let strobes = read(&out.join("bifurcation.csv"));
    let mut lines = strobes.lines();
    assert_eq!(lines.next(), Some("voltage_v,time_s,lambda,dlambda_dt"));
    // 2 s at 30 Hz: 60 periods a point, the last 20 kept.
    let body: Vec<&str> = lines.collect();
    assert_eq!(body.len(), 5 * 20);
    let first: Vec<f64> = body[0].split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(first[0], 2000.0);
    assert!((first[1] - 41.0 / 30.0).abs() < 1e-9, "{first:?}");
    for f in [
        "bifurcation.json",
        "bifurcation.svg",
        "bifurcation.png",
        "manifest.json",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let svg = read(&out.join("bifurcation.svg"));
    assert!(svg.contains("chaotic") && svg.contains("voltage amplitude V0 (kV)"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn results_are_the_same_on_one_and_two_threads() {
    let dir = scratch("bifurcation-threads");
    let run = |threads: &str, name: &str| {
        let out = dir.join(name);
        let o = Command::new(env!("CARGO_BIN_EXE_deasim"))
            .args(bifurcation_args(out.to_str().unwrap(), &[]))
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        (
            read(&out.join("bifurcation.csv")),
            read(&out.join("bifurcation_points.csv")),
        )
    };
    let one = run("1", "one");
    let two = run("2", "two");
    assert!(one == two, "the files differ between 1 and 2 threads");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_is_refused_before_anything_is_written() {
    let dir = scratch("bifurcation-bad");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let cases: [(Vec<&str>, &str); 7] = [
        (
            vec![
                "bifurcation",
                "--vary",
                "voltage",
                "--from",
                "1kV",
                "--to",
                "2kV",
                "--points",
                "3",
                "--waveform",
                "dc",
                "--out",
                o,
            ],
            "a DC drive has no period",
        ),
        (
            vec![
                "bifurcation",
                "--vary",
                "voltag",
                "--from",
                "1kV",
                "--to",
                "2kV",
                "--points",
                "3",
                "--out",
                o,
            ],
            "did you mean voltage",
        ),
        (
            vec![
                "bifurcation",
                "--vary",
                "material",
                "--from",
                "1",
                "--to",
                "2",
                "--points",
                "3",
                "--out",
                o,
            ],
            "is not a number",
        ),
        (
            vec![
                "bifurcation",
                "--vary",
                "voltage",
                "--from",
                "1kV",
                "--to",
                "2kV",
                "--points",
                "1",
                "--out",
                o,
            ],
            "at least 2 points",
        ),
        (
            vec![
                "bifurcation",
                "--vary",
                "voltage",
                "--from",
                "1kV",
                "--to",
                "2kV",
                "--points",
                "3",
                "--voltage",
                "5kV",
                "--out",
                o,
            ],
            "remove --voltage 5kV",
        ),
        (
            vec![
                "bifurcation",
                "--vary",
                "voltage",
                "--from",
                "2kV",
                "--to",
                "2kV",
                "--points",
                "3",
                "--out",
                o,
            ],
            "equal",
        ),
        (
            vec![
                "regime-map",
                "--x",
                "voltage",
                "--x-from",
                "1kV",
                "--x-to",
                "2kV",
                "--x-points",
                "101",
                "--y",
                "frequency",
                "--y-from",
                "5Hz",
                "--y-to",
                "30Hz",
                "--y-points",
                "100",
                "--out",
                o,
            ],
            "at most 10000",
        ),
    ];
    for (args, expected) in cases {
        let r = deasim(&args, &dir);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {}", stderr(&r));
        assert!(stderr(&r).contains(expected), "{args:?}: {}", stderr(&r));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_regime_map_writes_its_grid() {
    let dir = scratch("regime-map");
    let out = dir.join("out");
    let o = deasim(
        &[
            "regime-map",
            "--x",
            "thickness",
            "--x-from",
            "0.2mm",
            "--x-to",
            "1mm",
            "--x-points",
            "3",
            "--y",
            "frequency",
            "--y-from",
            "5Hz",
            "--y-to",
            "30Hz",
            "--y-points",
            "3",
            "--material",
            "PDMS-SC2",
            "--prestretch",
            "1.2",
            "--length",
            "40mm",
            "--duration",
            "2s",
            "--out",
            out.to_str().unwrap(),
            "--plot",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = read(&out.join("regime_map.csv"));
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        [
            "thickness_m",
            "frequency_hz",
            "regime",
            "regime_period_multiple",
            "largest_lyapunov_exponent_per_s",
            "lyapunov_half_width_per_s",
            "attractor_amplitude_mean",
            "note"
        ]
    );
    assert_eq!(rows.len(), 10);
    let cells: Vec<(&str, &str)> = rows[1..].iter().map(|r| (r[0], r[1])).collect();
    assert_eq!(cells[0], ("0.0002", "5"));
    assert_eq!(cells[1], ("0.0002", "17.5"));
    assert_eq!(cells[3], ("0.0006", "5"));
    assert_eq!(cells[8], ("0.001", "30"));
    // The thin, fast corner is chaotic (as in the bifurcation above, at 10 kV).
    assert_eq!(rows[3][2], "chaotic", "{csv}");
    assert!(out.join("regime_map.svg").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plot_redraws_the_figures_of_bifurcation_and_regime_map_folders() {
    let dir = scratch("bifurcation-plot");
    let o = deasim(
        &[
            "bifurcation",
            "--vary",
            "voltage",
            "--from",
            "6kV",
            "--to",
            "10kV",
            "--points",
            "3",
            "--thickness",
            "0.2mm",
            "--frequency",
            "30Hz",
            "--material",
            "PDMS-SC2",
            "--prestretch",
            "1.2",
            "--duration",
            "1s",
            "--out",
            "b",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.join("b/bifurcation.svg").exists());
    let o = deasim(&["plot", "b", "--format", "both"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("b/bifurcation.svg").is_file() && dir.join("b/bifurcation.png").is_file());
    let o = deasim(
        &[
            "regime-map",
            "--x",
            "thickness",
            "--x-from",
            "0.2mm",
            "--x-to",
            "1mm",
            "--x-points",
            "2",
            "--y",
            "frequency",
            "--y-from",
            "20Hz",
            "--y-to",
            "30Hz",
            "--y-points",
            "2",
            "--voltage",
            "10kV",
            "--duration",
            "1s",
            "--out",
            "m",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = deasim(&["plot", "m"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("m/regime_map.svg").is_file());
}
