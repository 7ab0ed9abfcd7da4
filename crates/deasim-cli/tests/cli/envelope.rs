//! `deasim envelope` and the failure limits of `simulate` and `statics`, end to end.

use serde_json::Value;

use crate::common::*;

const NH: &str = "model = \"neo-hookean\"\nshear_modulus = 2.0e4\ndensity = 1000.0\nrelative_permittivity = 4.7\n";

#[test]
fn envelope_writes_its_files_and_figure() {
    let dir = scratch("envelope");
    std::fs::write(dir.join("nh.toml"), format!("{NH}breakdown_field = 8e7\n")).unwrap();
    let o = deasim(
        &[
            "envelope",
            "--material",
            "nh.toml",
            "--points",
            "13",
            "--voltage-range",
            "0..20kV",
            "--rupture-stretch",
            "2.6",
            "--plot",
            "--out",
            "env",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("breakdown field 80 MV/m"), "{out}");
    let csv = std::fs::read_to_string(dir.join("env/envelope.csv")).unwrap();
    assert_eq!(
        csv.lines().next(),
        Some("prestretch,static_pull_in_v,static_breakdown_v,static_rupture_v,static_allowable_v,dynamic_pull_in_v,step_breakdown_v,step_rupture_v,step_tension_loss_v,step_allowable_v")
    );
    assert_eq!(csv.lines().count(), 14);
    // λp = 1: the static and the dynamic pull-in of a neo-Hookean film.
    let first: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let scale = (2.0e4f64 / (8.854_187_812_8e-12 * 4.7)).sqrt() * 1e-3;
    let vc: f64 = first[1].parse().unwrap();
    let vd: f64 = first[5].parse().unwrap();
    assert!((vc / scale - 0.68728).abs() < 1e-4, "{vc}");
    assert!((vd / scale - 0.64698).abs() < 1e-4, "{vd}");
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("env/envelope.json")).unwrap())
            .unwrap();
    assert_eq!(info["material"]["breakdown_field_v_per_m"], 8e7);
    assert_eq!(info["rupture_stretch"], 2.6);
    assert!(dir.join("env/envelope.svg").is_file());
    // JSON rows, and --force to replace.
    let o = deasim(
        &[
            "envelope",
            "--material",
            "nh.toml",
            "--points",
            "3",
            "--out",
            "env",
            "--json",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "a non-empty --out needs --force");
    let o = deasim(
        &[
            "envelope",
            "--material",
            "nh.toml",
            "--points",
            "3",
            "--out",
            "env",
            "--json",
            "--force",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(rows.as_array().unwrap().len(), 3);
}

#[test]
fn envelope_refuses_bad_ranges_and_limits() {
    let dir = scratch("envelope-bad");
    for (args, needle) in [
        (vec!["--prestretch-range", "4..1"], "TO must be larger"),
        (vec!["--prestretch-range", "0.5..2"], "prestretch"),
        (vec!["--prestretch-range", "1-4"], "FROM..TO"),
        (vec!["--voltage-range", "0..30kHz"], "is a frequency"),
        (vec!["--voltage-range", "-1kV..30kV"], "starts at 0 V"),
        (vec!["--points", "1"], "between 2 and 2000"),
        (vec!["--breakdown-field", "30MPa"], "is a stress"),
        (vec!["--breakdown-field", "nan"], "finite"),
        (vec!["--breakdown-field", "1e300"], "breakdown_field"),
        (vec!["--rupture-stretch", "0.9"], "rupture_stretch"),
        (
            vec!["--breakdown-field-exponent", "0.5"],
            "needs a breakdown_field",
        ),
    ] {
        let mut all = vec!["envelope", "--out", "never"];
        all.extend(args.iter());
        let o = deasim(&all, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!dir.join("never").exists(), "{args:?} wrote its folder");
    }
    // Units of a field: 30V/um = 30kV/mm = 30MV/m.
    for unit in ["30V/um", "30kV/mm", "30MV/m", "3e7"] {
        let o = deasim(
            &[
                "envelope",
                "--breakdown-field",
                unit,
                "--points",
                "2",
                "--json",
                "--force",
                "--out",
                "u",
            ],
            &dir,
        );
        assert!(o.status.success(), "{unit}: {}", stderr(&o));
    }
}

#[test]
fn statics_and_simulate_report_dynamic_pull_in_and_limits() {
    let dir = scratch("limits");
    std::fs::write(dir.join("nh.toml"), format!("{NH}breakdown_field = 6e6\n")).unwrap();
    let o = deasim(
        &[
            "statics",
            "--material",
            "nh.toml",
            "--prestretch",
            "1",
            "--json",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let ratio = v["dynamic_pull_in_voltage_v"].as_f64().unwrap()
        / v["critical_voltage_v"].as_f64().unwrap();
    assert!((ratio - 0.94125).abs() < 1e-4, "{ratio}");
    let o = deasim(&["statics", "--json"], &dir);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["dynamic_pull_in_voltage_v"].is_null(), "VHB4910 stiffens");
    let o = deasim(
        &["statics", "--material", "nh.toml", "--prestretch", "1"],
        &dir,
    );
    assert!(
        stdout(&o).contains("dynamic pull-in of a step"),
        "{}",
        stdout(&o)
    );
    // A 5 kV step on a 1 mm film pre-stretched to 1.2 swings to a true field of
    // 8.2 MV/m: it breaks down (E_B 6 MV/m).
    let o = deasim(
        &[
            "simulate",
            "--material",
            "nh.toml",
            "--prestretch",
            "1.2",
            "--waveform",
            "dc",
            "--voltage",
            "5kV",
            "--duration",
            "0.1s",
            "--out",
            "run",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let ind: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run/indicators.json")).unwrap())
            .unwrap();
    let limits = &ind["limits"];
    assert_eq!(limits["first_limit"], "breakdown", "{limits}");
    assert!(limits["breakdown_margin"].as_f64().unwrap() < 0.0);
    assert!(ind["dynamic_pull_in_voltage_v"].as_f64().unwrap() > 5e3);
    assert!(stdout(&o).contains("breakdown margin"), "{}", stdout(&o));
    assert!(
        ind["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("(breakdown)")),
        "{ind}"
    );
}

#[test]
fn simulate_finds_the_critical_amplitude_of_a_drive() {
    let dir = scratch("critical-amplitude");
    std::fs::write(dir.join("nh.toml"), NH).unwrap();
    let args = |waveform: &'static str, out: &'static str| {
        vec![
            "simulate",
            "--material",
            "nh.toml",
            "--prestretch",
            "1",
            "--waveform",
            waveform,
            "--voltage",
            "20kV",
            "--duration",
            "0.5",
            "--critical-amplitude",
            "--out",
            out,
        ]
    };
    let o = deasim(&args("dc", "step"), &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("step/critical_amplitude.json")).unwrap(),
    )
    .unwrap();
    // A step's critical amplitude is the energy method's dynamic pull-in.
    let (found, vd) = (
        v["critical_amplitude_v"].as_f64().unwrap(),
        v["dynamic_pull_in_voltage_v"].as_f64().unwrap(),
    );
    assert!((found / vd - 1.0).abs() < 1e-4, "{found} vs {vd}");
    assert_eq!(v["scan_amplitudes_v"].as_array().unwrap().len(), 16);
    assert!(
        stdout(&o).contains("critical amplitude    14.18"),
        "{}",
        stdout(&o)
    );
    // --plot draws one run: refused with the search.
    let mut a = args("sine", "sine");
    a.push("--plot");
    let o = deasim(&a, &dir);
    assert!(
        !o.status.success() && stderr(&o).contains("--critical-amplitude"),
        "{}",
        stderr(&o)
    );
    let o = deasim(&["simulate", "--scan-points", "4"], &dir);
    assert!(
        !o.status.success() && stderr(&o).contains("--critical-amplitude"),
        "{}",
        stderr(&o)
    );
}
