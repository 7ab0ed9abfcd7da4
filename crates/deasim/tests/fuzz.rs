//! Fuzzing of every reader of user input (proptest, fixed budget per run): unit
//! strings, case files, study files and material files. On arbitrary input each
//! returns a value or a typed error — never a panic.

use deasim::case::{CaseBuilder, RawValue, CASE_KEYS};
use deasim::material::Material;
use deasim::study::Study;
use deasim::units::{parse_quantity, Dimension};
use proptest::prelude::*;
use std::path::Path;

const DIMS: [Dimension; 6] = [
    Dimension::Length,
    Dimension::Voltage,
    Dimension::Frequency,
    Dimension::Time,
    Dimension::Stress,
    Dimension::Dimensionless,
];

/// Strings that look like quantities: a number-ish prefix and a unit-ish suffix.
fn quantity_like() -> impl Strategy<Value = String> {
    (
        prop::sample::select(vec![
            "", "-", "+", "1", "0.", "1e", "1e-5", "40", "nan", "inf", "1e999", ".5", "3.2.1",
        ]),
        prop::sample::select(vec![
            "", " ", "m", "mm", "kV", "Hz", "ms", "us", "µs", "kPa", "MPa", "cm", "x", "mmm", "k",
        ]),
    )
        .prop_map(|(a, b)| format!("{a}{b}"))
}

/// TOML-like text assembled from the real vocabulary, with random values.
fn toml_like() -> impl Strategy<Value = String> {
    let key = prop::sample::select(
        CASE_KEYS
            .to_vec()
            .into_iter()
            .chain(["mode", "name", "vary", "cases", "x"])
            .collect::<Vec<_>>(),
    );
    let value = prop_oneof![
        any::<f64>().prop_map(|x| format!("{x:?}")),
        quantity_like().prop_map(|s| format!("{s:?}")),
        Just("[1, 2]".to_string()),
        Just("[\"1kV\", \"nonsense\"]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("true".to_string()),
        Just("".to_string()),
    ];
    let header = prop::sample::select(vec![
        "",
        "[baseline]\n",
        "[vary]\n",
        "[modulate]\n",
        "[[cases]]\n",
        "[vary]\nmode = \"factorial\"\n",
    ]);
    prop::collection::vec((header, key, value), 0..8).prop_map(|lines| {
        lines
            .into_iter()
            .map(|(h, k, v)| format!("{h}{k} = {v}\n"))
            .collect::<String>()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn unit_parser_never_panics(s in "\\PC{0,24}", d in 0usize..6) {
        let _ = parse_quantity("x", &s, DIMS[d]);
    }

    #[test]
    fn unit_parser_on_quantity_like_strings(s in quantity_like(), d in 0usize..6) {
        if let Ok(v) = parse_quantity("x", &s, DIMS[d]) {
            prop_assert!(v.is_finite());
        }
    }

    #[test]
    fn case_file_reader_never_panics(s in "\\PC{0,200}") {
        let _ = CaseBuilder::new().merge_toml_str(&s, Path::new("fuzz.toml")).and_then(|_| CaseBuilder::new().build());
    }

    #[test]
    fn case_and_study_readers_on_structured_input(s in toml_like()) {
        let mut b = CaseBuilder::new();
        if b.merge_toml_str(&s, Path::new("fuzz.toml")).is_ok() {
            let _ = b.build();
        }
        if let Ok(study) = Study::from_toml_str(&s, Path::new("fuzz.toml")) {
            prop_assert!(study.plan().is_ok());
        }
    }

    #[test]
    fn study_reader_never_panics(s in "\\PC{0,200}") {
        let _ = Study::from_toml_str(&s, Path::new("fuzz.toml"));
    }

    #[test]
    fn material_reader_never_panics(s in "\\PC{0,200}") {
        let _ = Material::from_toml_str(&s, "fuzz");
    }

    #[test]
    fn material_reader_on_structured_input(
        rho in any::<f64>(), er in any::<f64>(),
        mu in prop::collection::vec(any::<f64>(), 0..4),
        alpha in prop::collection::vec(any::<f64>(), 0..4),
    ) {
        let list = |v: &[f64]| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", ");
        let text = format!(
            "model = \"ogden\"\ndensity = {rho:?}\nrelative_permittivity = {er:?}\nmu = [{}]\nalpha = [{}]\n",
            list(&mu), list(&alpha)
        );
        if let Ok(m) = Material::from_toml_str(&text, "fuzz") {
            prop_assert!(m.density() > 0.0 && m.shear_modulus() > 0.0);
        }
    }

    #[test]
    fn builder_accepts_or_rejects_any_value(k in 0usize..CASE_KEYS.len(), v in quantity_like()) {
        let mut b = CaseBuilder::new();
        if b.set(CASE_KEYS[k], &RawValue::Text(v), None).is_ok() {
            let _ = b.build();
        }
    }
}
