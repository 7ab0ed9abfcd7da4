//! End-to-end tests of the `deasim` binary.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use serde_json::Value;

use crate::common::*;

#[test]
fn simulate_writes_the_three_files() {
    let dir = scratch("files");
    let o = deasim(&["simulate", "--duration", "0.3s", "--out", "run"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let traj = std::fs::read_to_string(dir.join("run/trajectory.csv")).unwrap();
    let mut lines = traj.lines();
    assert_eq!(
        lines.next(),
        Some("t,lambda,dlambda_dt,voltage,edge_displacement_m,film_thickness_m,area_strain_percent,capacitance_f,charge_c,current_a,power_w")
    );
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

/// Runs `args` in `dir`, expecting bad input: exit 2, one line on stderr naming
/// `needle`, nothing on stdout and no output folder.
fn refused(dir: &std::path::Path, args: &[&str], needle: &str) {
    let o = deasim(args, dir);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert!(
        err.starts_with("error: ") && err.contains(needle),
        "{args:?}: {err}"
    );
    assert!(stdout(&o).is_empty(), "{args:?}: {}", stdout(&o));
    assert!(
        !dir.join("out").exists() && !dir.join("o").exists(),
        "{args:?} wrote"
    );
}

#[test]
fn non_physical_materials_and_values_are_refused_naming_the_parameter() {
    let dir = scratch("nonphysical");
    let base = "density = 1000\nrelative_permittivity = 4.7\n";
    for (file, text) in [
        ("gent.toml", "model = \"gent\"\nshear_modulus = 2e4\njlim = 0.5\n"),
        ("yeoh.toml", "model = \"yeoh\"\nc10 = -1e4\n"),
        ("mr.toml", "model = \"mooney-rivlin\"\nc10 = 1e4\nc01 = -2e4\n"),
        ("both.toml", "model = \"neo-hookean\"\nshear_modulus = 2e4\nmu = [1e4]\nalpha = [2]\n"),
        ("mx.toml", "model = \"neo-hookean\"\nshear_modulus = 2e4\n[[maxwell]]\nmodel = \"neo-hookean\"\nshear_modulus = -4e4\nrelaxation_time = 0.1\n"),
        ("ogden.toml", "model = \"ogden\"\nmu = [1e4, -9e3]\nalpha = [2, 2.1]\n"),
    ] {
        std::fs::write(dir.join(file), format!("{base}{text}")).unwrap();
    }
    std::fs::write(
        dir.join("heavy.toml"),
        "density = 1e300\nrelative_permittivity = 4.7\nmodel = \"neo-hookean\"\nshear_modulus = 2e4\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("eps.toml"),
        "density = 1000\nrelative_permittivity = 0.5\nmodel = \"neo-hookean\"\nshear_modulus = 2e4\n",
    )
    .unwrap();
    let m = |f: &'static str| ["--material", f];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            [
                &["prestress"][..],
                &m("gent.toml"),
                &["--prestretch", "1.6"],
            ]
            .concat(),
            "jlim",
        ),
        ([&["simulate"][..], &m("gent.toml")].concat(), "jlim"),
        (
            [
                &["prestress"][..],
                &m("yeoh.toml"),
                &["--prestretch", "1.6"],
            ]
            .concat(),
            "c10",
        ),
        (
            [&["prestress"][..], &m("mr.toml"), &["--prestretch", "1.6"]].concat(),
            "c10 + c01",
        ),
        (
            [
                &["prestress"][..],
                &m("both.toml"),
                &["--prestretch", "1.6"],
            ]
            .concat(),
            "does not use `mu`",
        ),
        ([&["simulate"][..], &m("mx.toml")].concat(), "shear_modulus"),
        (
            [&["statics"][..], &m("ogden.toml")].concat(),
            "not stable along the equi-biaxial path",
        ),
        ([&["statics"][..], &m("heavy.toml")].concat(), "density"),
        (
            [&["statics"][..], &m("eps.toml")].concat(),
            "relative_permittivity",
        ),
        (vec!["prestress", "--prestretch", "1e300"], "prestretch"),
        (vec!["prestress", "--stress", "1e300"], "stress"),
        (vec!["prestress", "--stress", "inf"], "stress"),
        (vec!["statics", "--prestretch", "1e10"], "prestretch"),
        (vec!["statics", "--thickness", "1e300"], "thickness"),
        (vec!["statics", "--length", "1e-300"], "length"),
        (vec!["simulate", "--voltage", "1e300"], "voltage"),
        (vec!["simulate", "--frequency", "1e300"], "frequency"),
        (vec!["simulate", "--prestretch-y", "1e300"], "prestretch_y"),
        (vec!["rank", "cases.csv", "--weights", "As=inf"], "weights"),
        (
            vec!["rank", "cases.csv", "--weights", "As=1,As=2"],
            "given twice",
        ),
    ];
    for (args, needle) in cases {
        refused(&dir, &args, needle);
    }
}

#[test]
fn a_missing_material_file_is_not_found_and_a_typo_gets_a_suggestion() {
    let dir = scratch("missing-material");
    refused(
        &dir,
        &["simulate", "--material", "films/nh.toml"],
        "file not found",
    );
    refused(
        &dir,
        &["statics", "--material", "nh.toml"],
        "file not found",
    );
    refused(
        &dir,
        &["simulate", "--material", "VHB4901"],
        "did you mean 'VHB4910'?",
    );
}

#[test]
fn endless_config_and_material_files_are_refused_quickly() {
    let dir = scratch("dev-zero");
    for args in [
        &["simulate", "--config", "/dev/zero"][..],
        &["simulate", "--material", "/dev/zero"],
        &["frequency-response", "--config", "/dev/zero"],
        &["statics", "--material", "/dev/zero"],
    ] {
        let started = std::time::Instant::now();
        refused(&dir, args, "/dev/zero");
        assert!(
            started.elapsed().as_secs_f64() < 10.0,
            "{args:?} took {:?}",
            started.elapsed()
        );
    }
}

#[test]
fn frequency_response_refuses_what_it_cannot_honour_and_sizes_first() {
    let dir = scratch("fr-refuse");
    std::fs::write(dir.join("case.toml"), "duration = \"1s\"\n").unwrap();
    let fr = |extra: &[&'static str]| [&["frequency-response", "--out", "o"][..], extra].concat();
    for (args, needle) in [
        (fr(&["--frequency", "5Hz"]), "sweeps the drive frequency"),
        (fr(&["--duration", "1s"]), "--periods"),
        (fr(&["--config", "case.toml"]), "duration"),
        (fr(&["--spectrum-window", "hann"]), "no spectrum"),
        (fr(&["--waveform", "dc"]), "periodic drive"),
        (fr(&["--points", "1000000000"]), "points"),
        (fr(&["--points", "1e9"]), "1e9"),
        (fr(&["--points", "1"]), "points"),
        (fr(&["--periods", "NaN"]), "periods"),
        (fr(&["--periods", "0"]), "periods"),
        (fr(&["--periods", "1e12"]), "periods"),
        (fr(&["--periods", "-inf"]), "periods"),
        (fr(&["--output-step", "1ms"]), "output_step"),
        (fr(&["--from", "0Hz"]), "from"),
        (fr(&["--to", "nan"]), "to"),
    ] {
        let o = deasim(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!dir.join("o").exists(), "{args:?} wrote");
    }
}

#[test]
fn frequency_response_marks_failed_points_and_honours_the_solver() {
    let dir = scratch("fr-status");
    std::fs::write(
        dir.join("soft.toml"),
        "model = \"neo-hookean\"\nshear_modulus = 2e4\ndensity = 1000\nrelative_permittivity = 4.7\n",
    )
    .unwrap();
    // A soft film without pre-stretch under a 30 kV sine pulls in at every frequency.
    let o = deasim(
        &[
            "frequency-response",
            "--material",
            "soft.toml",
            "--prestretch",
            "1",
            "--voltage",
            "30kV",
            "--from",
            "50Hz",
            "--to",
            "60Hz",
            "--points",
            "3",
            "--periods",
            "4",
            "--out",
            "f",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("up-sweep: 3 of 3 points failed (collapsed at f = 50, 55, 60 Hz)"),
        "{out}"
    );
    let csv = std::fs::read_to_string(dir.join("f/frequency_response.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (i, line) in lines.enumerate() {
        let row: Vec<&str> = line.split(',').collect();
        assert_eq!(row[col("up_status")], "collapsed", "{line}");
        assert_eq!(row[col("down_status")], "collapsed", "{line}");
        assert_eq!(
            row[col("up_restarted")],
            if i > 0 { "true" } else { "false" }
        );
        assert_eq!(row[col("up_amplitude")], "NaN");
    }
    // rk4 and an output step are honoured (and recorded).
    let o = deasim(
        &[
            "frequency-response",
            "--solver",
            "rk4",
            "--output-step",
            "2e-5",
            "--from",
            "130Hz",
            "--to",
            "140Hz",
            "--points",
            "2",
            "--periods",
            "4",
            "--json",
            "--out",
            "r",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["case"]["solver"], "rk4", "{}", v["case"]);
    assert_eq!(v["output_step_s"].as_f64(), Some(2e-5));
    assert_eq!(v["case"]["output_step_s"].as_f64(), Some(2e-5));
    assert!(v["case"]["frequency_hz"].is_null() && v["case"]["duration_s"].is_null());
    assert_eq!(v["failed_points"]["up"], 0);
    let o = deasim(
        &[
            "frequency-response",
            "--points",
            "2",
            "--periods",
            "4",
            "--out",
            "t",
        ],
        &dir,
    );
    assert!(
        stdout(&o).contains("all 2 points completed in both sweeps"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn implausible_plain_numbers_are_warned_about_with_the_unit_meant() {
    let dir = scratch("plausible");
    let o = deasim(
        &[
            "simulate",
            "--length",
            "40",
            "--voltage",
            "10",
            "--duration",
            "0.01",
            "--out",
            "a",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("warning: length = 40 m is outside the plausible range of a DEA film's half-length L0 (0.1 mm – 1 m): plain numbers are SI; did you mean 40mm?"), "{err}");
    assert!(
        err.contains("warning: voltage = 10 V") && err.contains("did you mean 10kV?"),
        "{err}"
    );
    // Typed with a unit: still warned, but no suggestion.
    let o = deasim(&["statics", "--length", "40m"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning: length = 40 m") && !err.contains("did you mean"),
        "{err}"
    );
    let o = deasim(&["statics", "--thickness", "1"], &dir);
    assert!(stderr(&o).contains("did you mean 1mm?"), "{}", stderr(&o));
    let o = deasim(
        &[
            "frequency-response",
            "--thickness",
            "1",
            "--points",
            "2",
            "--periods",
            "2",
            "--out",
            "f",
        ],
        &dir,
    );
    assert!(stderr(&o).contains("did you mean 1mm?"), "{}", stderr(&o));
    // The baseline draws no warning.
    let o = deasim(&["statics"], &dir);
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
}

#[test]
fn simulate_header_shows_damping() {
    let dir = scratch("header-damping");
    let o = deasim(
        &[
            "simulate",
            "--damping-ratio",
            "0.05",
            "--duration",
            "0.01",
            "--out",
            "a",
        ],
        &dir,
    );
    assert!(
        stdout(&o)
            .lines()
            .next()
            .unwrap()
            .contains("| damping ζ = 0.05 |"),
        "{}",
        stdout(&o)
    );
    let o = deasim(
        &[
            "simulate",
            "--damping-coefficient",
            "30",
            "--duration",
            "0.01",
            "--out",
            "b",
        ],
        &dir,
    );
    assert!(
        stdout(&o)
            .lines()
            .next()
            .unwrap()
            .contains("| damping c = 30 1/s |"),
        "{}",
        stdout(&o)
    );
    let o = deasim(&["simulate", "--duration", "0.01", "--out", "c"], &dir);
    assert!(
        !stdout(&o).lines().next().unwrap().contains("damping"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn the_readme_statics_example_material_ships_and_gives_its_numbers() {
    let dir = scratch("nh-example");
    let nh = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/nh.toml");
    let o = deasim(
        &[
            "statics",
            "--material",
            nh.to_str().unwrap(),
            "--prestretch",
            "1",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // Independent references. Neo-Hookean, no pre-stretch: E² = (μ/ε)(λ − λ⁴), peak at
    // λ = 4^(−1/3), E_c = √((μ/ε)·(3/4)·4^(−1/3)); V0 = E_c·H0 with H0 = 1 mm.
    let (mu, eps, h0, l0, rho) = (
        2.0e4f64,
        8.854_187_812_8e-12 * 4.7,
        1e-3f64,
        0.04f64,
        1000.0,
    );
    let vc = (mu / eps * 0.75 * 4f64.powf(-1.0 / 3.0)).sqrt() * h0;
    // Linearised about λ = 1: ω² = (6/(ρL0²))·3μ/(1 + 2H0²/L0²).
    let f = (18.0 * mu / (rho * l0 * l0 * (1.0 + 2.0 * h0 * h0 / (l0 * l0)))).sqrt()
        / (2.0 * std::f64::consts::PI);
    let out = stdout(&o);
    assert!(
        out.contains(&format!("V0 = {:.4} kV", vc / 1e3)),
        "{out} vs {vc}"
    );
    assert!(
        out.contains(&format!("natural frequency at 0 V {f:.2} Hz")),
        "{out} vs {f}"
    );
    assert!(
        out.contains("V0 = 15.0688 kV") && out.contains("75.45 Hz"),
        "{out}"
    );
}

#[test]
fn help_says_what_deasim_is() {
    let o = deasim(&["--help"], &scratch("help"));
    let out = stdout(&o);
    assert!(
        out.contains("simulator for pre-stretched dielectric elastomer actuators"),
        "{out}"
    );
    assert!(
        out.contains("Wu, Cole & Wongratanaphisan") && out.contains("VHB4910"),
        "{out}"
    );
}

#[test]
fn study_help_gives_the_tolerances_a_study_plans_at() {
    let o = deasim(&["study", "--help"], &scratch("study-help"));
    let out = stdout(&o);
    assert!(
        out.contains("[default in a study: 1e-10, unless its [baseline] sets it]")
            && out.contains("[default in a study: 1e-12, unless its [baseline] sets it]"),
        "{out}"
    );
    assert!(!out.contains("[default: 1e-11]"), "{out}");
    // A single run's defaults are unchanged.
    let o = deasim(&["simulate", "--help"], &scratch("simulate-help"));
    assert!(stdout(&o).contains("[default: 1e-11]"));
}

#[test]
fn a_study_warns_about_implausible_values_once_with_its_cases() {
    let dir = scratch("plausible-study");
    std::fs::write(
        dir.join("s.toml"),
        "name = \"plain\"\n[baseline]\nduration = \"0.05s\"\n[vary]\nmode = \"oat\"\nlength = [40, \"41m\", \"40mm\"]\nvoltage = [\"50V\", \"10kV\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    // A plain number gets the unit it probably meant; "41m" (a unit given) does not.
    assert!(
        err.contains("warning: length = 40 m is outside")
            && err.contains("did you mean 40mm? (case 0)"),
        "{err}"
    );
    assert!(
        err.contains("(case 1)") && err.matches("did you mean").count() == 1,
        "{err}"
    );
    assert!(err.contains("warning: voltage = 50 V"), "{err}");
}
