//! A run through a source resistance, end to end: the flags with units, the
//! trajectory's film voltage and current, the circuit's record and its refusals.

use serde_json::Value;

use crate::common::*;

#[test]
fn simulate_through_a_resistance_writes_the_electrode_voltage() {
    let dir = scratch("circuit");
    let o = deasim(
        &[
            "simulate",
            "--source-resistance",
            "1MOhm",
            "--leakage-conductivity",
            "1e-12S/m",
            "--duration",
            "0.2",
            "--out",
            "rc",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("τ = RC = 872.3104 µs"), "{out}");
    assert!(out.contains("lost in the resistance"), "{out}");
    let csv = std::fs::read_to_string(dir.join("rc/trajectory.csv")).unwrap();
    assert_eq!(
        csv.lines().next(),
        Some("t,lambda,dlambda_dt,voltage,electrode_voltage,edge_displacement_m,film_thickness_m,area_strain_percent,capacitance_f,charge_c,current_a,power_w")
    );
    // At t = 0 the film is uncharged; later it lags the source.
    let row: Vec<f64> = csv
        .lines()
        .nth(11)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(row[4] > 0.0 && row[4] < row[3], "{row:?}");
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("rc/indicators.json")).unwrap())
            .unwrap();
    let c = &v["circuit"];
    assert!((c["time_constant_s"].as_f64().unwrap() - 8.723103744e-4).abs() < 1e-12);
    let work = c["source_work_j"].as_f64().unwrap();
    let losses =
        c["resistive_loss_j"].as_f64().unwrap() + c["leakage_and_damping_loss_j"].as_f64().unwrap();
    assert!(losses > 0.9 * work && losses < work, "{c}");
    assert_eq!(v["case"]["source_resistance_ohm"].as_f64(), Some(1e6));
    assert_eq!(
        v["case"]["leakage_conductivity_s_per_m"].as_f64(),
        Some(1e-12)
    );

    // The ideal source's files have no circuit.
    let o = deasim(&["simulate", "--duration", "0.05", "--out", "ideal"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ideal/indicators.json")).unwrap())
            .unwrap();
    assert!(v.get("circuit").is_none());
}

#[test]
fn circuit_refusals_name_the_key() {
    let dir = scratch("circuit-refusals");
    for (args, want) in [
        (
            vec!["--source-resistance", "1MV"],
            "'MV' is a voltage, but source_resistance is a resistance",
        ),
        (vec!["--source-resistance", "-5"], "source_resistance"),
        (
            vec!["--leakage-conductivity", "1e-12"],
            "needs a source_resistance > 0",
        ),
        (
            vec!["--source-resistance", "1MOhm", "--prestretch-y", "1.4"],
            "equi-biaxial pre-stretch only",
        ),
        (
            vec!["--source-resistance", "1MOhm", "--leakage-field", "40MV/m"],
            "give leakage_conductivity too",
        ),
    ] {
        let mut a = vec!["simulate", "--duration", "0.05", "--out", "x"];
        a.extend(args.iter());
        let o = deasim(&a, &dir);
        assert!(!o.status.success(), "{args:?} was accepted");
        let e = stderr(&o);
        assert!(e.contains(want), "{args:?}: {e}");
    }
}

/// One convention for energies: the circuit record's source work is the whole
/// film's, the trapezoidal integral of trajectory.csv's `power_w` (2V·i, whole film)
/// over the run — an eighth of it would be the one-eighth model's. The trajectory
/// names its physical columns by their units, the circuit's current `current_a`.
#[test]
fn the_circuit_records_work_is_the_whole_films_integral_of_its_power() {
    let dir = scratch("circuit-work");
    let o = deasim(
        &[
            "simulate",
            "--source-resistance",
            "10MOhm",
            "--duration",
            "0.2",
            "--lyapunov",
            "off",
            "--out",
            "rc",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("rc/trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "t",
            "lambda",
            "dlambda_dt",
            "voltage",
            "electrode_voltage",
            "edge_displacement_m",
            "film_thickness_m",
            "area_strain_percent",
            "capacitance_f",
            "charge_c",
            "current_a",
            "power_w"
        ]
    );
    let (t, p) = (0, header.len() - 1);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let integral: f64 = rows
        .windows(2)
        .map(|w| 0.5 * (w[0][p] + w[1][p]) * (w[1][t] - w[0][t]))
        .sum();
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("rc/indicators.json")).unwrap())
            .unwrap();
    let work = v["circuit"]["source_work_j"].as_f64().unwrap();
    assert!(
        (integral / work - 1.0).abs() < 1e-3,
        "∫p dt = {integral} J against the record's {work} J"
    );
}
