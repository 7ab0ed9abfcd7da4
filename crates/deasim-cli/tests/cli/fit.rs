//! `deasim fit`: a material file from measured curves that every command accepts.

use crate::common::{deasim, scratch, stderr, stdout};
use deasim::analysis::fitting::Mode;
use deasim::physics::material::{Hyperelastic, Material};
use serde_json::Value;
use std::path::Path;

/// The curves of the VHB4910 preset (Ogden, Table A2) in `mode`, as a CSV file.
fn preset_curve(dir: &Path, mode: Mode, file: &str) {
    let law = Material::vhb4910().law().clone();
    let mut text = String::from("stretch,nominal_stress_kpa\n");
    for k in 1..=30 {
        let l = 1.0 + 3.0 * k as f64 / 30.0;
        text.push_str(&format!("{l},{}\n", mode.nominal_stress(&law, l) / 1e3));
    }
    std::fs::write(dir.join(file), text).unwrap();
}

fn indicators(dir: &Path, material: &str, out: &str) -> Value {
    let o = deasim(
        &[
            "simulate",
            "--material",
            material,
            "--duration",
            "0.5",
            "--json",
            "--out",
            out,
        ],
        dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

#[test]
fn a_fit_of_the_presets_curves_simulates_as_the_preset() {
    let dir = scratch("fit-roundtrip");
    preset_curve(&dir, Mode::Uniaxial, "ut.csv");
    preset_curve(&dir, Mode::Equibiaxial, "et.csv");
    preset_curve(&dir, Mode::PureShear, "ps.csv");
    let o = deasim(
        &[
            "fit",
            "--uniaxial",
            "ut.csv",
            "--equibiaxial",
            "et.csv",
            "--pure-shear",
            "ps.csv",
            "--model",
            "ogden:2",
            "--density",
            "960",
            "--relative-permittivity",
            "4.7",
            "--vacuum-permittivity",
            "8.85e-12",
            "--out",
            "vhb-fit.toml",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    // μ0 = ½Σμᵢαᵢ = ½(3e4·5.3 + 1.5e4·3.8) Pa of Table A2.
    assert!(
        out.contains("small-strain shear modulus μ0 = 108.00 kPa"),
        "{out}"
    );
    for f in [
        "vhb-fit.toml",
        "vhb-fit.fit.json",
        "vhb-fit.fit.csv",
        "vhb-fit.fit_curve.csv",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    // The fitted film moves as the preset: every indicator within 1e-6.
    let a = indicators(&dir, "vhb-fit.toml", "a");
    let b = indicators(&dir, "VHB4910", "b");
    for k in [
        "steady_amplitude",
        "lambda_max",
        "lambda_min",
        "prestress_pa",
        "natural_frequency_hz",
    ] {
        let (x, y) = (a[k].as_f64().unwrap(), b[k].as_f64().unwrap());
        assert!((x - y).abs() <= 1e-6 * y.abs(), "{k}: {x} vs {y}");
    }
    // statics, prestress and materials take the file too.
    for args in [
        vec!["materials", "vhb-fit.toml", "VHB4910"],
        vec!["statics", "--material", "vhb-fit.toml", "--json"],
        vec![
            "prestress",
            "--material",
            "vhb-fit.toml",
            "--prestretch",
            "1.6",
            "--json",
        ],
    ] {
        let o = deasim(&args, &dir);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
    // A second fit onto the same files needs --force.
    let again = [
        "fit",
        "--uniaxial",
        "ut.csv",
        "--model",
        "neo-hookean",
        "--density",
        "960",
        "--relative-permittivity",
        "4.7",
        "--out",
        "vhb-fit.toml",
    ];
    let o = deasim(&again, &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let mut forced = again.to_vec();
    forced.push("--force");
    assert!(deasim(&forced, &dir).status.success());
}

#[test]
fn the_json_record_holds_parameters_intervals_and_modes() {
    let dir = scratch("fit-json");
    preset_curve(&dir, Mode::Uniaxial, "ut.csv");
    let o = deasim(
        &["fit", "--uniaxial", "ut.csv", "--model", "yeoh", "--json"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["model"], "yeoh");
    assert_eq!(v["parameters"].as_array().unwrap().len(), 3);
    assert!(v["parameters"][0]["ci95"].is_array());
    assert_eq!(v["modes"][0]["mode"], "uniaxial");
    assert!(v["material"].is_null());
    let w = v["warnings"].to_string();
    assert!(
        w.contains("one-mode fit") && w.contains("no equibiaxial data"),
        "{w}"
    );
}

#[test]
fn bad_data_and_missing_constants_are_refused_naming_the_problem() {
    let dir = scratch("fit-bad");
    std::fs::write(
        dir.join("down.csv"),
        "stretch,nominal_stress_pa\n1.1,10\n1.3,30\n1.2,40\n",
    )
    .unwrap();
    std::fs::write(dir.join("hdr.csv"), "lambda,stress\n1.1,10\n").unwrap();
    preset_curve(&dir, Mode::Uniaxial, "ut.csv");
    for (args, says) in [
        (vec!["fit"], "give at least one of --uniaxial"),
        (vec!["fit", "--uniaxial", "down.csv"], "point 3"),
        (
            vec!["fit", "--uniaxial", "hdr.csv"],
            "expected stretch,nominal_stress_pa",
        ),
        (
            vec!["fit", "--uniaxial", "ut.csv", "--out", "x.toml"],
            "needs --density and --relative-permittivity",
        ),
        (
            vec!["fit", "--uniaxial", "ut.csv", "--model", "ogden:7"],
            "1 to 4 terms",
        ),
        (
            vec!["fit", "--uniaxial", "ut.csv", "--weights", "biaxial=2"],
            "a mode is uniaxial",
        ),
        (vec!["fit", "--uniaxial", "missing.csv"], "missing.csv"),
        (
            vec!["fit", "--uniaxial", "ut.csv", "--weights", "uniaxial=0"],
            "weight > 0",
        ),
        (
            vec![
                "fit",
                "--uniaxial",
                "ut.csv",
                "--weights",
                "uniaxial=1,uniaxial=2",
            ],
            "weighted once",
        ),
        (
            vec!["fit", "--uniaxial", "ut.csv", "--weights", "pure-shear=2"],
            "no data of this mode",
        ),
        (
            vec!["fit", "--uniaxial", "ut.csv", "--weights", "equibiaxial=1"],
            "no data of this mode",
        ),
        (
            vec!["fit", "--uniaxial", "ut.csv", "--plot"],
            "give --out NAME.toml",
        ),
        (
            vec!["fit", "--uniaxial", "ut.csv", "--density", "960"],
            "--relative-permittivity too",
        ),
        // Mooney–Rivlin cannot follow the Ogden film's stiffening without losing stability.
        (
            vec!["fit", "--uniaxial", "ut.csv", "--model", "mooney-rivlin"],
            "the first optimum found has",
        ),
    ] {
        let o = deasim(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    }
    assert!(!dir.join("x.toml").exists());
}

#[test]
fn treloar_with_a_figure() {
    let dir = scratch("fit-treloar");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../deasim/tests/data/treloar");
    let arg = |f: &str| data.join(f).display().to_string();
    let (ut, et, ps) = (
        arg("uniaxial.csv"),
        arg("equibiaxial.csv"),
        arg("pure_shear.csv"),
    );
    let o = deasim(
        &[
            "fit",
            "--uniaxial",
            &ut,
            "--equibiaxial",
            &et,
            "--pure-shear",
            &ps,
            "--model",
            "ogden:3",
            "--density",
            "1000",
            "--relative-permittivity",
            "3",
            "--out",
            "rubber.toml",
            "--plot",
            "--format",
            "both",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("rubber.fit.svg").is_file() && dir.join("rubber.fit.png").is_file());
    let m = Material::from_toml_file(&dir.join("rubber.toml")).unwrap();
    assert!(
        (m.law().shear_modulus() - 410.0e3).abs() < 1e3,
        "{}",
        m.law().shear_modulus()
    );
}
