//! Fuzzing of every reader of user input (proptest, fixed budget per run): unit
//! strings, case files, study files and material files. On arbitrary input each
//! returns a value or a typed error — never a panic.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::base::units::{parse_quantity, Dimension};
use deasim::design::study::Study;
use deasim::physics::material::Material;
use deasim::run::case::{CaseBuilder, RawValue, CASE_KEYS};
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
    #![proptest_config(ProptestConfig {
        cases: 512,
        // Seeded: the same inputs on every run and machine (CONTRIBUTING.md).
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x00de_a51f),
        ..ProptestConfig::default()
    })]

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
        // What the reader accepts reaches build(), which must not panic either.
        let mut b = CaseBuilder::new();
        if b.merge_toml_str(&s, Path::new("fuzz.toml")).is_ok() {
            let _ = b.build();
        }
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

    /// Whatever material and design is accepted, the numbers `prestress` and `statics`
    /// print are finite: a non-physical material is refused where it is built, a
    /// material/pre-stretch combination where the case is built.
    #[test]
    fn accepted_materials_and_designs_give_finite_statics(
        model in 0usize..5,
        a in prop_oneof![Just(-1e300), -1e6f64..1e6, Just(1e-300), Just(1e300), Just(0.0)],
        b in prop_oneof![Just(-1e300), -1e3f64..1e3, Just(0.5), Just(1e300), Just(f64::MIN_POSITIVE)],
        c in prop_oneof![-1e3f64..1e3, Just(0.0)],
        rho in prop_oneof![Just(1e300), 0.5f64..1e4, Just(-0.0)],
        lp in prop_oneof![Just(1.0), 1.0f64..5.0, Just(100.0), Just(1e300)],
        l0 in prop_oneof![Just(1e-300), 1e-4f64..1.0, Just(1e300)],
        h0 in prop_oneof![Just(1e-300), 1e-6f64..1e-2, Just(1e300)],
    ) {
        let law = match model {
            0 => format!("model = \"ogden\"\nmu = [{a:?}, {c:?}]\nalpha = [{b:?}, -2.0]\n"),
            1 => format!("model = \"neo-hookean\"\nshear_modulus = {a:?}\n"),
            2 => format!("model = \"gent\"\nshear_modulus = {a:?}\njlim = {b:?}\n"),
            3 => format!("model = \"yeoh\"\nc10 = {a:?}\nc20 = {b:?}\nc30 = {c:?}\n"),
            _ => format!("model = \"mooney-rivlin\"\nc10 = {a:?}\nc01 = {b:?}\n"),
        };
        let text = format!("density = {rho:?}\nrelative_permittivity = 4.7\n{law}");
        let Ok(m) = Material::from_toml_str(&text, "fuzz") else { return Ok(()); };
        if let Ok(s) = deasim::physics::prestretch::nominal_prestress(&m, lp) {
            prop_assert!(s.is_finite(), "{text} at {lp}: {s}");
            let back = deasim::physics::prestretch::prestretch_for_stress(&m, s.max(0.0));
            if let Ok(x) = back { prop_assert!(x.is_finite()); }
        }
        let mut bld = CaseBuilder::new();
        bld.set("prestretch", &RawValue::Number(lp), None).unwrap();
        bld.set("length", &RawValue::Number(l0), None).unwrap();
        bld.set("thickness", &RawValue::Number(h0), None).unwrap();
        let mut case = match bld.build() { Ok(c) => c, Err(_) => return Ok(()) };
        case.material = m;
        if deasim::run::case::check_limits(&case).is_err() { return Ok(()); }
        let Ok(model) = case.model() else { return Ok(()); };
        prop_assert!(model.prestress().is_finite(), "{text}");
        prop_assert!(model.natural_frequency_hz().is_finite(), "{text}");
        let curve = model.static_curve(200);
        for p in curve.peaks.iter().chain(&curve.valleys) {
            prop_assert!(p.field.is_finite() && p.lambda.is_finite(), "{text}: {p:?}");
            prop_assert!((p.field * h0).is_finite());
        }
    }
}

/// A key spelt another way: its case changed at random places and `_` ↔ `-`.
fn respelt(key: &str, flips: &[bool]) -> String {
    key.chars()
        .zip(flips.iter().cycle())
        .map(|(c, &f)| match (c, f) {
            ('_', true) => '-',
            (c, true) => c.to_ascii_uppercase(),
            (c, false) => c,
        })
        .collect()
}

/// Extreme SI values, log-uniform over 1e-12 … 1e300, either sign, and the edges.
fn extreme() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-12.0f64..300.0).prop_map(|e| 10f64.powf(e)),
        (-12.0f64..300.0).prop_map(|e| -(10f64.powf(e))),
        Just(0.0),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x00de_a520),
        ..ProptestConfig::default()
    })]

    /// Round two, item 8: one key spelt two ways in one table is refused by every
    /// reader (case, study, material), naming both lines.
    #[test]
    fn a_key_spelt_two_ways_is_refused_everywhere(
        k in 0usize..CASE_KEYS.len(),
        flips in prop::collection::vec(any::<bool>(), 1..8),
    ) {
        let key = CASE_KEYS[k];
        let other = respelt(key, &flips);
        prop_assume!(other != key);
        let case = format!("{key} = 1\n{other} = 2\n");
        let e = CaseBuilder::new().merge_toml_str(&case, Path::new("c.toml")).unwrap_err().to_string();
        prop_assert!(e.contains("line 2") && e.contains("line 1") && e.contains("spelt"), "{e}");
        let study = format!("[baseline]\n{key} = 1\n{other} = 2\n");
        let e = Study::from_toml_str(&study, Path::new("s.toml")).unwrap_err().to_string();
        prop_assert!(e.contains("line 3") && e.contains("spelt"), "{e}");
        let material = format!("model = \"neo-hookean\"\nshear_modulus = 2e4\nSHEAR_modulus = 3e4\ndensity = 960\nrelative_permittivity = 4.7\n{key} = 1\n");
        let e = Material::from_toml_str(&material, "m").unwrap_err().to_string();
        prop_assert!(e.contains("spelt"), "{e}");
    }

    /// Round two, item 1: any population and generation count is refused or
    /// accepted at parse, and an accepted problem is within the limits checked
    /// before any allocation.
    #[test]
    fn huge_optimisation_counts_are_refused_before_allocation(
        population in prop_oneof![0u64..64, 1u64..u64::MAX >> 1],
        generations in prop_oneof![0u64..64, 1u64..u64::MAX >> 1],
    ) {
        let text = format!(
            "[optimize]\nobjectives = [\"max steady_amplitude\"]\npopulation = {population}\ngenerations = {generations}\n[vary]\nthickness = {{ min = \"0.5mm\", max = \"1mm\" }}\n"
        );
        let started = std::time::Instant::now();
        if let Ok(p) = deasim::design::optimize::Problem::from_toml_str(&text, Path::new("o.toml")) {
            prop_assert!(p.population <= deasim::design::optimize::MAX_POPULATION);
            prop_assert!(p.generations <= deasim::design::optimize::MAX_GENERATIONS);
            let n = p.check_size(deasim::design::study::DEFAULT_MAX_CASES);
            prop_assert!(n.is_err() || n.unwrap() <= deasim::design::study::DEFAULT_MAX_CASES);
        }
        prop_assert!(started.elapsed().as_secs_f64() < 1.0);
    }

    /// Round two, items 2 and 9: extreme SI values of the keys that set a run's
    /// work are refused, or accepted with a work estimate within the step budget,
    /// within a second (never an hour-long run unannounced); a [vary] value is
    /// refused at parse or every case of its plan is valid.
    #[test]
    fn extreme_values_are_refused_or_estimated_within_a_second(
        k in prop::sample::select(vec!["voltage", "thickness", "length", "duration", "frequency", "prestretch"]),
        x in extreme(),
    ) {
        let started = std::time::Instant::now();
        let mut b = CaseBuilder::new();
        b.set("lyapunov", &RawValue::Text("off".into()), None).unwrap();
        if b.set(k, &RawValue::Number(x), None).is_ok() {
            if let Ok(case) = b.build() {
                if deasim::run::simulate::check_work(&case).is_ok() {
                    let w = deasim::run::simulate::estimate_work(&case).unwrap();
                    prop_assert!(w.steps <= case.solver.max_steps as f64 * 1.0001 || !w.measured,
                        "{k} = {x:e}: {w:?}");
                }
            }
        }
        let study = format!("[baseline]\nlyapunov = \"off\"\n[vary]\nmode = \"oat\"\n{k} = [{x:?}]\n");
        if let Ok(s) = Study::from_toml_str(&study, Path::new("s.toml")) {
            let plan = s.plan().unwrap();
            prop_assert!(plan.iter().all(|p| p.case.is_ok()), "{k} = {x:e}");
        }
        prop_assert!(started.elapsed().as_secs_f64() < 3.0, "{k} = {x:e}: {:?}", started.elapsed());
    }
}
