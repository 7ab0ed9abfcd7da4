//! The design method under hostile weights and indicator values: scores are always
//! finite and in [0, 1], and the best case is ranked first.

use deasim::design::ranking::{rank, DesignSettings, Row, AXES};
use proptest::prelude::*;

fn row(id: usize, group: &str, values: [Option<f64>; AXES]) -> Row {
    Row {
        id,
        group: group.into(),
        label: format!("v{id}"),
        ok: true,
        values,
    }
}

fn in_unit(x: f64) -> bool {
    (0.0..=1.0).contains(&x)
}

#[test]
fn huge_weights_rank_the_best_case_first() {
    // Row 0 is better on As and Mp, row 1 on nothing.
    let rows = [
        row(0, "g", [Some(2.0), Some(1.0), None, Some(1.0), Some(1.0)]),
        row(1, "g", [Some(1.0), Some(2.0), None, Some(1.0), Some(1.0)]),
    ];
    let mut s = DesignSettings::default();
    s.set_weights("As=1e308,Mp=1e308").unwrap();
    let r = rank(&rows, &s).unwrap();
    assert_eq!(r.global[0].id, 0, "{:?}", r.global);
    for x in r.global.iter().chain(&r.per_group).chain(&r.comprehensive) {
        assert!(in_unit(x.score) && in_unit(x.area), "{x:?}");
    }
    // By hand: weights (1e308, 1e308, 1, 1, 1) → S of row 0 = (1e308 + 1e308 + 0 + 1 + 1)/(2e308 + 3) ≈ 1.
    assert!(
        (r.global[0].score - 1.0).abs() < 1e-12,
        "{}",
        r.global[0].score
    );
}

#[test]
fn bad_weight_specs_are_refused() {
    for spec in [
        "As=inf",
        "As=nan",
        "As=-1",
        "As=1e400",
        "As=0,Mp=0,Ts=0,lambda_max=0,lambda_min=0",
        "",
        ",",
        "As=1,As=2",
        "As",
        "As=",
        "Q=1",
    ] {
        assert!(
            DesignSettings::default().set_weights(spec).is_err(),
            "{spec:?} accepted"
        );
    }
    // -0 is a zero weight, not a negative one.
    DesignSettings::default().set_weights("As=-0").unwrap();
}

#[test]
fn non_finite_and_extreme_indicator_values_score_in_range() {
    let rows = [
        row(
            0,
            "g",
            [
                Some(f64::NAN),
                Some(1.0),
                Some(0.1),
                Some(1e308),
                Some(-1e308),
            ],
        ),
        row(
            1,
            "g",
            [
                Some(f64::INFINITY),
                Some(2.0),
                Some(0.2),
                Some(-1e308),
                Some(1e308),
            ],
        ),
        row(
            2,
            "g",
            [
                Some(1.0),
                Some(f64::NEG_INFINITY),
                None,
                Some(0.0),
                Some(0.0),
            ],
        ),
    ];
    let r = rank(&rows, &DesignSettings::default()).unwrap();
    for x in r.global.iter().chain(&r.per_group) {
        assert!(x.normalized.iter().all(|v| in_unit(*v)), "{x:?}");
        assert!(in_unit(x.score) && in_unit(x.area), "{x:?}");
    }
    // λmax 1e308 vs −1e308 (larger better): row 0 gets 1, row 1 gets 0, row 2 0.5.
    let n = |id: usize| r.per_group.iter().find(|s| s.id == id).unwrap().normalized;
    assert_eq!(n(0)[3], 1.0);
    assert_eq!(n(1)[3], 0.0);
    assert_eq!(n(2)[3], 0.5);
}

#[test]
fn a_group_where_every_case_failed_scores_zero() {
    let mut bad = vec![
        row(0, "dead", [Some(1.0); AXES]),
        row(1, "dead", [Some(2.0); AXES]),
    ];
    for b in &mut bad {
        b.ok = false;
    }
    bad.push(row(2, "alive", [Some(1.0); AXES]));
    let r = rank(&bad, &DesignSettings::default()).unwrap();
    for x in r.global.iter().chain(&r.per_group).chain(&r.comprehensive) {
        assert!(x.score.is_finite() && x.area.is_finite(), "{x:?}");
    }
    let dead = r.influence.iter().find(|i| i.group == "dead").unwrap();
    assert_eq!(dead.spread, 0.0);
    assert_eq!(r.global[0].id, 2);
}

fn value() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        6 => (-1e6f64..1e6).prop_map(Some),
        1 => Just(None),
        1 => prop_oneof![
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            Just(f64::MAX),
            Just(-f64::MAX),
            Just(0.0),
            Just(-0.0)
        ]
        .prop_map(Some),
    ]
}

fn weight() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        0.0f64..10.0,
        Just(f64::MAX),
        Just(1e308),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        // Seeded: the same inputs on every run and machine (CONTRIBUTING.md).
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x00de_a521),
        ..ProptestConfig::default()
    })]

    #[test]
    fn scores_are_finite_in_range_and_the_dominant_case_is_first(
        weights in prop::array::uniform5(weight()),
        rows in prop::collection::vec(
            (0usize..3, prop::array::uniform5(value()), prop::bool::weighted(0.8)),
            0..12,
        ),
    ) {
        let settings = DesignSettings { weights, ..DesignSettings::default() };
        prop_assume!(settings.validate().is_ok());
        // Case 0 is at least as good as every other on every axis (larger As, λmax;
        // smaller Mp, Ts, λmin), so it ranks first (ties go to the lower id).
        let (m, n) = (Some(f64::MAX), Some(-f64::MAX));
        let mut all = vec![row(0, "g0", [m, n, n, m, n])];
        for (i, (g, values, ok)) in rows.into_iter().enumerate() {
            let mut r = row(i + 1, &format!("g{g}"), values);
            r.ok = ok;
            all.push(r);
        }
        let r = rank(&all, &settings).unwrap();
        for x in r.global.iter().chain(&r.per_group).chain(&r.comprehensive).chain(&r.best_per_group) {
            prop_assert!(x.normalized.iter().all(|v| in_unit(*v)), "{:?}", x);
            prop_assert!(in_unit(x.score) && in_unit(x.area), "{:?}", x);
        }
        for i in &r.influence {
            prop_assert!(in_unit(i.spread) && in_unit(i.comprehensive_score), "{:?}", i);
        }
        prop_assert!(r.global.windows(2).all(|w| w[0].score >= w[1].score));
        prop_assert_eq!(r.global[0].id, 0);
        prop_assert!((r.global[0].score - 1.0).abs() < 1e-12);
    }
}
