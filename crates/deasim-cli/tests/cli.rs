//! End-to-end tests of the `deasim` binary.

use serde_json::Value;
mod common;

use common::*;

#[test]
fn simulate_writes_the_three_files() {
    let dir = scratch("files");
    let o = deasim(&["simulate", "--duration", "0.3s", "--out", "run"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let traj = std::fs::read_to_string(dir.join("run/trajectory.csv")).unwrap();
    let mut lines = traj.lines();
    assert_eq!(lines.next(), Some("t,lambda,dlambda_dt,voltage"));
    assert_eq!(traj.lines().count(), 1 + 3001);
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(first[0], 0.0);
    assert!((first[1] - 0.390625).abs() < 1e-15);
    let spec = std::fs::read_to_string(dir.join("run/spectrum.csv")).unwrap();
    assert_eq!(spec.lines().next(), Some("frequency_hz,amplitude"));
    let ind: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run/indicators.json")).unwrap())
            .unwrap();
    for key in [
        "steady_amplitude",
        "overshoot_percent",
        "settling_time",
        "lambda_max",
        "lambda_min",
        "dominant_frequency_hz",
        "prestress_pa",
        "status",
    ] {
        assert!(ind.get(key).is_some(), "missing {key}");
    }
    assert_eq!(ind["status"], "ok");
    assert!((ind["prestress_pa"].as_f64().unwrap() / 1e3 - 558.32).abs() < 0.005);
    assert!(stdout(&o).contains("steady amplitude As"));
}

#[test]
fn json_flag_prints_indicators() {
    let dir = scratch("json");
    let o = deasim(
        &[
            "simulate",
            "--duration",
            "0.2",
            "--preload",
            "released",
            "--json",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["lambda_max"].as_f64().unwrap() > 2.0);
    // The released film's spectrum: fundamental first, then its harmonics.
    let peaks = v["spectrum_peaks"].as_array().unwrap();
    let f0 = peaks[0]["frequency_hz"].as_f64().unwrap();
    assert_eq!(f0, v["dominant_frequency_hz"].as_f64().unwrap());
    assert!(peaks
        .iter()
        .any(|p| (p["frequency_hz"].as_f64().unwrap() / f0 - 2.0).abs() < 0.05));
    assert_eq!(v["case"]["preload"], "released");
}

#[test]
fn config_file_and_flag_override() {
    let dir = scratch("config");
    std::fs::write(
        dir.join("case.toml"),
        "prestretch = 1.2\nvoltage = \"5kV\"\nduration = \"0.2s\"\nwaveform = \"square\"\n",
    )
    .unwrap();
    let o = deasim(
        &[
            "simulate",
            "--config",
            "case.toml",
            "--voltage",
            "3kV",
            "--json",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["case"]["prestretch"], 1.2);
    assert_eq!(v["case"]["voltage_v"], 3000.0);
    assert_eq!(v["case"]["waveform"], "square");
}

#[test]
fn user_material_file() {
    let dir = scratch("material");
    std::fs::write(
        dir.join("film.toml"),
        "name = \"my-film\"\nmodel = \"ogden\"\ndensity = 960.0\nrelative_permittivity = 4.7\nvacuum_permittivity = 8.85e-12\nmu = [3.0e4, -1.5e4]\nalpha = [5.3, -3.8]\n",
    )
    .unwrap();
    let o = deasim(
        &[
            "prestress",
            "--material",
            "film.toml",
            "--prestretch",
            "1.6",
            "--json",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["material"], "my-film");
    assert!((v["prestress_pa"].as_f64().unwrap() / 1e3 - 558.32).abs() < 0.005);
}

#[test]
fn bad_input_exits_2_with_one_line_and_writes_nothing() {
    let dir = scratch("bad");
    std::fs::write(dir.join("typo.toml"), "thicknes = \"1mm\"\n").unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["simulate", "--material", "unobtainium"],
            "unknown material",
        ),
        (&["simulate", "--thickness", "0"], "thickness"),
        (&["simulate", "--thickness", "-1mm"], "thickness"),
        (&["simulate", "--prestretch", "0.8"], "prestretch"),
        (&["simulate", "--solver", "rk4", "--dt", "0"], "dt"),
        (
            &["simulate", "--solver", "rk4", "--output-step", "1e-6"],
            "output_step",
        ),
        (&["simulate", "--length", "10kV"], "voltage"),
        (&["simulate", "--waveform", "sinus"], "waveform"),
        (
            &["simulate", "--config", "typo.toml"],
            "did you mean 'thickness'",
        ),
        (&["simulate", "--config", "missing.toml"], "missing.toml"),
        (&["prestress", "--stress", "-5kPa"], "stress"),
    ];
    for (args, needle) in cases {
        let mut full = args.to_vec();
        full.extend(
            ["--out", "should-not-exist"]
                .iter()
                .filter(|_| args[0] == "simulate"),
        );
        let o = deasim(&full, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: not one line: {err}"
        );
        assert!(
            !dir.join("should-not-exist").exists(),
            "{args:?} wrote files"
        );
    }
}

#[test]
fn prestress_needs_exactly_one_of_its_inputs() {
    let dir = scratch("prestress-usage");
    for args in [
        &["prestress"][..],
        &["prestress", "--prestretch", "1.2", "--stress", "1kPa"],
    ] {
        let o = deasim(args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains("--prestretch"), "{}", stderr(&o));
    }
}

#[test]
fn materials_lists_presets() {
    let dir = scratch("materials");
    let o = deasim(&["materials", "--json"], &dir);
    assert!(o.status.success());
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["VHB4910", "PDMS-SC1", "PDMS-SC2"]);
    assert_eq!(v[0]["shear_modulus_pa"], 108000.0);
    let o = deasim(&["materials"], &dir);
    assert!(stdout(&o).contains("PDMS-SC2"));
}

#[test]
fn prestress_inverse_round_trips() {
    let dir = scratch("prestress");
    let o = deasim(
        &[
            "prestress",
            "--material",
            "PDMS-SC2",
            "--stress",
            "192.82kPa",
            "--json",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!((v["prestretch"].as_f64().unwrap() - 1.6).abs() < 1e-4);
}

#[test]
fn collapse_is_reported_as_an_outcome() {
    // A soft single-term film (no strain stiffening) under a high voltage pulls in.
    let dir = scratch("collapse");
    std::fs::write(
        dir.join("soft.toml"),
        "model = \"ogden\"\ndensity = 1000\nrelative_permittivity = 4.7\nmu = [2.0e4]\nalpha = [2.0]\n",
    )
    .unwrap();
    let o = deasim(
        &[
            "simulate",
            "--material",
            "soft.toml",
            "--prestretch",
            "1",
            "--waveform",
            "dc",
            "--voltage",
            "30kV",
            "--duration",
            "0.2",
            "--json",
            "--out",
            "r",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["status"], "collapsed", "{v}");
    // Reported as an electromechanical instability, with the static limit: a
    // neo-Hookean film pulls in at E_c = 0.687·√(μ/ε) (Zhao & Suo 2007).
    assert_eq!(v["exceeds_critical_voltage"], true);
    let vc = v["critical_voltage_v"].as_f64().unwrap();
    let expected = 0.687 * (2.0e4f64 / (8.854_187_812_8e-12 * 4.7)).sqrt() * 1e-3;
    assert!((vc / expected - 1.0).abs() < 1e-3, "{vc} vs {expected}");
    assert!(v["status_detail"]
        .as_str()
        .unwrap()
        .contains("electromechanical instability"));
    assert!(v["failure"]["time"].as_f64().unwrap() < 0.2);
    let traj = std::fs::read_to_string(dir.join("r/trajectory.csv")).unwrap();
    assert!(traj.lines().count() < 2001, "outputs stop at the collapse");
}

#[test]
fn invariant_material_files_and_their_pull_in() {
    let dir = scratch("gent");
    let base = "density = 1000\nrelative_permittivity = 4.7\n";
    std::fs::write(
        dir.join("nh.toml"),
        format!("{base}model = \"neo-hookean\"\nshear_modulus = 2.0e4\n"),
    )
    .unwrap();
    std::fs::write(
        dir.join("gent.toml"),
        format!("{base}model = \"gent\"\nshear_modulus = 2.0e4\njlim = 5\n"),
    )
    .unwrap();
    let run = |file: &str| -> Value {
        let o = deasim(
            &[
                "simulate",
                "--material",
                file,
                "--prestretch",
                "1",
                "--duration",
                "0.05",
                "--json",
                "--out",
                "o",
                "--force",
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_str(&stdout(&o)).unwrap()
    };
    // Neo-Hookean pulls in at 0.687·√(μ/ε)·H0; a strongly stiffening Gent film does not.
    let nh = run("nh.toml");
    let expected = 0.687 * (2.0e4f64 / (8.854_187_812_8e-12 * 4.7)).sqrt() * 1e-3;
    assert!((nh["critical_voltage_v"].as_f64().unwrap() / expected - 1.0).abs() < 1e-3);
    assert_eq!(nh["case"]["material"]["law"]["model"], "neo-hookean");
    let gent = run("gent.toml");
    assert!(gent["critical_voltage_v"].is_null(), "{gent}");
    assert_eq!(gent["case"]["material"]["law"]["jlim"], 5.0);
}

#[test]
fn statics_reports_pull_in_and_writes_the_curve() {
    let dir = scratch("statics");
    std::fs::write(dir.join("nh.toml"), "density = 1000\nrelative_permittivity = 4.7\nmodel = \"neo-hookean\"\nshear_modulus = 2.0e4\n").unwrap();
    let o = deasim(
        &[
            "statics",
            "--material",
            "nh.toml",
            "--prestretch",
            "1",
            "--json",
            "--curve",
            "c.csv",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "has_instability",
        "critical_nominal_field_v_per_m",
        "critical_voltage_v",
        "critical_lambda",
        "critical_in_plane_stretch",
        "natural_frequency_hz",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["has_instability"], true);
    assert!((v["critical_in_plane_stretch"].as_f64().unwrap() - 2f64.powf(1.0 / 3.0)).abs() < 1e-6);
    assert!(
        (v["critical_voltage_v"].as_f64().unwrap()
            - v["critical_nominal_field_v_per_m"].as_f64().unwrap() * 1e-3)
            .abs()
            < 1e-6
    );
    let curve = std::fs::read_to_string(dir.join("c.csv")).unwrap();
    assert_eq!(
        curve.lines().next(),
        Some("lambda,in_plane_stretch,nominal_field_v_per_m,voltage_v,stable")
    );
    assert!(curve.contains(",true") && curve.contains(",false"));
    let o = deasim(&["statics", "--json"], &dir);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(
        v["has_instability"], false,
        "VHB4910 stiffens: no static pull-in"
    );
    let o = deasim(&["statics", "--thickness", "0"], &dir);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn frequency_response_peaks_at_half_the_natural_frequency() {
    let dir = scratch("fr");
    let o = deasim(
        &[
            "frequency-response",
            "--damping-ratio",
            "0.05",
            "--voltage",
            "1kV",
            "--from",
            "120Hz",
            "--to",
            "190Hz",
            "--points",
            "36",
            "--json",
            "--out",
            "fr",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let expected = v["expected_peak_drive_frequency_hz"].as_f64().unwrap();
    let up = v["up_peak"]["drive_frequency_hz"].as_f64().unwrap();
    assert!((up - expected).abs() <= 2.0, "{up} vs {expected}");
    let csv = std::fs::read_to_string(dir.join("fr/frequency_response.csv")).unwrap();
    assert!(csv.starts_with("drive_frequency_hz,response_frequency_hz,up_amplitude,down_amplitude"));
    assert_eq!(csv.lines().count(), 37);
    let o = deasim(
        &["frequency-response", "--from", "200Hz", "--to", "100Hz"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn viscoelastic_material_file_settles_and_reports_dissipation() {
    let dir = scratch("viscoelastic");
    let ve = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/vhb-viscoelastic.toml");
    let o = deasim(
        &[
            "simulate",
            "--material",
            ve.to_str().unwrap(),
            "--duration",
            "1s",
            "--json",
            "--out",
            "r",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["dissipated_energy_j"].as_f64().unwrap() > 0.0);
    // The undamped paper baseline never settles; with a Maxwell branch it does.
    assert!(v["settling_time"].as_f64().is_some(), "{v}");
    let branches = v["case"]["material"]["maxwell"].as_array().unwrap();
    assert_eq!(branches.len(), 1);
    assert_eq!(branches[0]["relaxation_time_s"].as_f64(), Some(0.05));
    // The frequency response carries the branch states from one frequency to the next.
    let o = deasim(
        &[
            "frequency-response",
            "--material",
            ve.to_str().unwrap(),
            "--points",
            "2",
            "--periods",
            "4",
            "--json",
            "--out",
            "f",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn general_biaxial_prestretch_from_flags_and_studies() {
    let dir = scratch("biaxial");
    let o = deasim(
        &[
            "simulate",
            "--prestretch",
            "2",
            "--prestretch-y",
            "1",
            "--duration",
            "0.2s",
            "--out",
            "r",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("λ0x = 2, λ0y = 1"), "{}", stdout(&o));
    let text = std::fs::read_to_string(dir.join("r/trajectory.csv")).unwrap();
    assert!(text.starts_with("t,lambda,dlambda_dt,voltage,lambda_1,lambda_2\n"));
    std::fs::write(
        dir.join("s.toml"),
        "[baseline]\nprestretch = 1.6\nduration = \"0.2s\"\n[vary]\nmode = \"oat\"\nprestretch_y = [1.0, 1.6]\n",
    )
    .unwrap();
    let o = deasim(&["study", "s.toml", "--out", "st", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let cases = std::fs::read_to_string(dir.join("st/cases.csv")).unwrap();
    assert_eq!(cases.lines().count(), 3, "{cases}");
    assert!(!cases.contains("invalid"), "{cases}");
    let o = deasim(
        &[
            "simulate",
            "--prestretch-y",
            "1.2",
            "--damping-ratio",
            "0.1",
            "--out",
            "x",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("equi-biaxial pre-stretch only"),
        "{}",
        stderr(&o)
    );
}
