//! Lyapunov exponents and regimes against systems with known answers: Lorenz
//! (λ₁ = 0.9056, Sprott, *Chaos and Time-Series Analysis*, 2003), Ueda's forced
//! Duffing oscillator (λ₁ = 0.0999, ibid.), a linear oscillator (0), a damped one
//! (−ζωₙ); the DEA's analytic Jacobians against finite differences; and the
//! regimes of DEA cases, stable across tolerances.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::numerics::lyapunov::{
    finite_difference_tangent, largest_exponent, Linearised, LyapunovSettings,
};
use deasim::numerics::solver::{FailureKind, OdeSystem};
use deasim::run::case::{Case, CaseBuilder, RawValue};
use deasim::run::regime::{analyse, LyapunovMode, Regime, RegimeSettings};
use deasim::run::simulate::{regime_settings, simulate};
use std::f64::consts::PI;

/// Lorenz (σ = 10, ρ = 28, β = 8/3).
struct Lorenz;
impl OdeSystem<3> for Lorenz {
    type Piece = ();
    fn piece(&self, _t: f64) {}
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn rhs(&self, _t: f64, y: &[f64; 3], _p: ()) -> [f64; 3] {
        [
            10.0 * (y[1] - y[0]),
            y[0] * (28.0 - y[2]) - y[1],
            y[0] * y[1] - 8.0 / 3.0 * y[2],
        ]
    }
    fn check(&self, y: &[f64; 3]) -> Option<FailureKind> {
        y.iter()
            .any(|x| !x.is_finite())
            .then_some(FailureKind::NonFinite)
    }
}
impl Linearised<3> for Lorenz {
    fn tangent(&self, _t: f64, y: &[f64; 3], _p: (), _w: f64, v: &[f64; 3]) -> [f64; 3] {
        [
            10.0 * (v[1] - v[0]),
            (28.0 - y[2]) * v[0] - v[1] - y[0] * v[2],
            y[1] * v[0] + y[0] * v[1] - 8.0 / 3.0 * v[2],
        ]
    }
}

/// x″ + k x′ + x³ = B cos t (Ueda 1979).
struct Ueda {
    k: f64,
    b: f64,
}
impl OdeSystem<2> for Ueda {
    type Piece = ();
    fn piece(&self, _t: f64) {}
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn rhs(&self, t: f64, y: &[f64; 2], _p: ()) -> [f64; 2] {
        [y[1], -self.k * y[1] - y[0].powi(3) + self.b * t.cos()]
    }
    fn check(&self, y: &[f64; 2]) -> Option<FailureKind> {
        y.iter()
            .any(|x| !x.is_finite())
            .then_some(FailureKind::NonFinite)
    }
}
impl Linearised<2> for Ueda {
    fn tangent(&self, _t: f64, y: &[f64; 2], _p: (), _w: f64, v: &[f64; 2]) -> [f64; 2] {
        [v[1], -3.0 * y[0] * y[0] * v[0] - self.k * v[1]]
    }
}

/// x″ + 2ζω x′ + ω² x = 0.
struct Oscillator {
    omega: f64,
    zeta: f64,
}
impl OdeSystem<2> for Oscillator {
    type Piece = ();
    fn piece(&self, _t: f64) {}
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn rhs(&self, _t: f64, y: &[f64; 2], _p: ()) -> [f64; 2] {
        [
            y[1],
            -2.0 * self.zeta * self.omega * y[1] - self.omega * self.omega * y[0],
        ]
    }
    fn check(&self, y: &[f64; 2]) -> Option<FailureKind> {
        y.iter()
            .any(|x| !x.is_finite())
            .then_some(FailureKind::NonFinite)
    }
}
impl Linearised<2> for Oscillator {
    fn tangent(&self, t: f64, _y: &[f64; 2], p: (), w: f64, v: &[f64; 2]) -> [f64; 2] {
        self.rhs_forced(t, v, p, w)
    }
    fn separation_weights(&self) -> [f64; 2] {
        [1.0, 1.0 / self.omega]
    }
}

#[test]
fn lorenz_has_its_published_exponent() {
    let (e, _) = largest_exponent(
        &Lorenz,
        [1.0, 1.0, 1.0],
        1000.0,
        1.0,
        &LyapunovSettings::default(),
    )
    .unwrap();
    let e = e.unwrap();
    assert!((e.exponent - 0.9056).abs() < 0.02, "{e:?}");
    // The interval covers the published value and is a few per cent wide.
    assert!(
        (e.exponent - 0.9056).abs() < e.half_width && e.half_width < 0.05,
        "{e:?}"
    );
}

#[test]
fn uedas_duffing_oscillator_has_its_published_exponent() {
    let p = 2.0 * PI;
    let ueda = Ueda { k: 0.05, b: 7.5 };
    let s = LyapunovSettings::default();
    let (e, _) = largest_exponent(&ueda, [2.5, 0.0], 2000.0 * p, p, &s).unwrap();
    let e = e.unwrap();
    assert!((e.exponent - 0.0999).abs() < 0.01, "{e:?}");
    assert!((e.exponent - 0.0999).abs() < e.half_width, "{e:?}");
    // And the regime says so, at two tolerances.
    for rtol in [1e-6, 1e-9] {
        let mut rs = RegimeSettings::estimate();
        rs.lyapunov.solver.rtol = rtol;
        rs.lyapunov.solver.atol = rtol * 1e-2;
        let a = analyse(&ueda, [2.5, 0.0], 500.0 * p, Some(p), 1.0, &rs).unwrap();
        assert_eq!(a.regime, Regime::Chaotic, "rtol {rtol}: {a:?}");
    }
}

#[test]
fn a_linear_oscillator_has_exponent_zero_and_a_damped_one_minus_zeta_omega() {
    let s = LyapunovSettings::default();
    let free = Oscillator {
        omega: 2.0 * PI * 50.0,
        zeta: 0.0,
    };
    let (e, _) = largest_exponent(&free, [1.0, 0.0], 2.0, 0.01, &s).unwrap();
    let e = e.unwrap();
    // |λ₁| ≪ ω: the separation of an isochronous oscillator only rotates.
    assert!(e.exponent.abs() < 1e-3 * free.omega, "{e:?}");
    for zeta in [0.01, 0.1, 0.5] {
        let damped = Oscillator {
            omega: 2.0 * PI * 50.0,
            zeta,
        };
        let (e, _) = largest_exponent(&damped, [1.0, 0.0], 2.0, 0.01, &s).unwrap();
        let e = e.unwrap();
        let exact = -zeta * damped.omega;
        assert!(
            (e.exponent - exact).abs() < 0.01 * exact.abs(),
            "ζ = {zeta}: {e:?} vs {exact}"
        );
    }
}

fn case(text: &str) -> Case {
    let mut b = CaseBuilder::new();
    for item in text.split_whitespace() {
        let (k, v) = item.split_once('=').unwrap();
        b.set(k, &RawValue::Text(v.to_string()), None).unwrap();
    }
    b.build().unwrap()
}

/// The chaotic corner of Table A1 named in the manual (docs/chaos.md).
const CHAOTIC: &str =
    "length=40mm thickness=0.2mm voltage=10kV frequency=30Hz material=PDMS-SC2 prestretch=1.2";

#[test]
fn the_dea_jacobians_match_finite_differences() {
    let mut states = Vec::new();
    for text in [
        CHAOTIC,
        "preload=released",
        "damping_ratio=0.05 material=PDMS-SC1",
        "prestretch=3 voltage=1kV",
    ] {
        let m = case(text).model().unwrap();
        for y in [[0.39, 0.0], [0.7, 120.0], [1.3, -2500.0], [0.2, 40.0]] {
            for w in [0.0, 0.6, 1.0] {
                for v in [[1.0, 0.0], [0.0, 1.0], [0.6, -0.8]] {
                    let exact = m.tangent(0.0, &y, m.piece(0.0), w, &v);
                    let fd = finite_difference_tangent(&m, 0.0, &y, m.piece(0.0), w, &v);
                    states.push((text, y, exact, fd));
                }
            }
        }
    }
    for (text, y, exact, fd) in states {
        for j in 0..2 {
            let scale = exact[j].abs().max(fd[j].abs()).max(1.0);
            assert!(
                (exact[j] - fd[j]).abs() < 1e-6 * scale,
                "{text} at {y:?}: {exact:?} vs {fd:?}"
            );
        }
    }
}

#[test]
fn the_viscoelastic_jacobian_matches_finite_differences() {
    use deasim::physics::material::{ConstitutiveLaw, InvariantModel, Material, MaxwellBranch};
    use deasim::physics::viscoelastic::Viscoelastic;
    let nh = |mu| InvariantModel::NeoHookean { shear_modulus: mu };
    let gent = InvariantModel::Gent {
        shear_modulus: 3e4,
        jlim: 90.0,
    };
    let mut c = Case::paper_baseline();
    c.material = Material::new(
        "ve",
        1000.0,
        4.7,
        8.85e-12,
        ConstitutiveLaw::Invariant(nh(2e4)),
    )
    .unwrap()
    .with_maxwell(vec![
        MaxwellBranch::new(nh(1e4), 0.01).unwrap(),
        MaxwellBranch::new(gent, 0.3).unwrap(),
    ])
    .unwrap();
    c.damping_ratio = 0.02;
    let m = Viscoelastic::<5>::new(&c.model().unwrap()).unwrap();
    let y = [0.5, 80.0, 0.45, 0.62, 1e-3];
    for v in [
        [1.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0],
        [0.3, -0.2, 0.5, 0.7, 0.0],
    ] {
        let exact = m.tangent(0.0, &y, m.piece(0.0), 0.7, &v);
        let fd = finite_difference_tangent(&m, 0.0, &y, m.piece(0.0), 0.7, &v);
        for j in 0..4 {
            let scale = exact[j].abs().max(fd[j].abs()).max(1.0);
            assert!(
                (exact[j] - fd[j]).abs() < 1e-6 * scale,
                "{v:?}: {exact:?} vs {fd:?}"
            );
        }
        // 𝒟 is left out of the separation.
        assert_eq!(exact[4], 0.0);
    }
}

/// The regime of `text` with the estimate and at rtol 1e-10.
fn regimes(text: &str) -> [deasim::run::regime::RegimeAnalysis; 2] {
    let mut c = case(text);
    let estimate = simulate(&c).unwrap().regime.unwrap();
    c.lyapunov = LyapunovMode::Precise;
    c.solver.rtol = 1e-10;
    c.solver.atol = 1e-12;
    let precise = simulate(&c).unwrap().regime.unwrap();
    [estimate, precise]
}

#[test]
fn the_chaotic_corner_is_chaotic_at_every_tolerance() {
    let [a, b] = regimes(CHAOTIC);
    for r in [&a, &b] {
        assert_eq!(r.regime, Regime::Chaotic, "{r:?}");
        let l = r.lyapunov.unwrap();
        // A 1e-10 difference e-folds every ~30 ms.
        assert!(l.exponent - l.half_width > 10.0, "{l:?}");
    }
    // The two estimates agree within their intervals.
    let (la, lb) = (a.lyapunov.unwrap(), b.lyapunov.unwrap());
    assert!((la.exponent - lb.exponent).abs() < la.half_width + lb.half_width);
    // The attractor's statistics, unlike one period's As, are reproducible.
    let (sa, sb) = (a.attractor.unwrap(), b.attractor.unwrap());
    assert!((sa.lambda_max.max - sb.lambda_max.max).abs() < 0.02 * sb.lambda_max.max);
    // The run says its indicators are not reproducible.
    let sim = simulate(&case(CHAOTIC)).unwrap();
    assert!(
        sim.warnings.iter().any(|w| w.contains("chaotic")),
        "{:?}",
        sim.warnings
    );
}

#[test]
fn regular_cases_keep_their_regime_at_every_tolerance() {
    let expect = [
        // Damped: locked to the drive after the transient.
        ("damping_ratio=0.05", Regime::Periodic { multiple: 1 }),
        // The paper's undamped baseline: the free ring beside the forced response.
        ("length=40mm", Regime::QuasiPeriodic),
        ("preload=released", Regime::QuasiPeriodic),
        // A DC step: an undamped film rings forever, a damped one settles.
        ("waveform=dc", Regime::Periodic { multiple: 1 }),
        ("waveform=dc damping_ratio=0.1", Regime::Steady),
    ];
    for (text, regime) in expect {
        for r in regimes(text) {
            assert_eq!(r.regime, regime, "{text}: {r:?}");
        }
    }
}

#[test]
fn the_analysis_leaves_the_run_itself_unchanged() {
    let mut c = case(CHAOTIC);
    let with = simulate(&c).unwrap();
    c.lyapunov = LyapunovMode::Off;
    let without = simulate(&c).unwrap();
    assert!(without.regime.is_none());
    assert_eq!(with.trajectory, without.trajectory);
    assert_eq!(with.indicators, without.indicators);
    assert_eq!(with.stats, without.stats);
    // An undamped film solved by DPRKN12 carries its separation along the run: the
    // analysis is at the run's own solver and tolerances in either mode.
    for mode in [LyapunovMode::Estimate, LyapunovMode::Precise] {
        c.lyapunov = mode;
        assert_eq!(regime_settings(&c).lyapunov.solver, c.solver_settings());
        assert_eq!(c.method(), deasim::numerics::solver::Method::Dprkn12);
    }
    // Forced to DOP853, precise mode solves the tangent run at the case's tolerances.
    c.solver.method = deasim::numerics::solver::Method::Dop853;
    assert_eq!(regime_settings(&c).lyapunov.solver, c.solver);
    c.lyapunov = LyapunovMode::Estimate;
    assert_eq!(
        regime_settings(&c).lyapunov.solver,
        deasim::run::regime::RegimeSettings::estimate()
            .lyapunov
            .solver
    );
}

/// The separation carried along a DPRKN12 run (in ξ, a passenger of the run's own
/// steps) against an independent tangent run: DOP853 in λ, segment by segment, at
/// the same tolerances. Both estimate one exponent and one attractor.
#[test]
fn the_carried_separation_agrees_with_a_dop853_tangent_run() {
    for text in [
        CHAOTIC,
        // Quasi-periodic: a free ring beside the forced response.
        "length=5mm preload=released",
        // A square drive: steps end at its jumps, and so do segments.
        "waveform=square frequency=2Hz duration=2s",
    ] {
        let mut c = case(text);
        c.lyapunov = LyapunovMode::Precise;
        c.solver.rtol = 1e-10;
        c.solver.atol = 1e-12;
        let carried = deasim::run::simulate::analyse_regime(&c).unwrap();
        c.solver.method = deasim::numerics::solver::Method::Dop853;
        let second = deasim::run::simulate::analyse_regime(&c).unwrap();
        assert_eq!(
            carried.regime, second.regime,
            "{text}: {carried:?} {second:?}"
        );
        let (a, b) = (carried.lyapunov.unwrap(), second.lyapunov.unwrap());
        assert_eq!(a.window, b.window, "{text}");
        assert_eq!(a.segments, b.segments, "{text}");
        // A chaotic run's two estimates are two draws of a finite-time statistic:
        // their 95 % intervals overlap. A regular run's agree far closer.
        let margin = if carried.regime == Regime::Chaotic {
            1.0
        } else {
            0.25
        };
        assert!(
            (a.exponent - b.exponent).abs() < margin * (a.half_width + b.half_width),
            "{text}: {a:?} {b:?}"
        );
        let (sa, sb) = (carried.attractor.unwrap(), second.attractor.unwrap());
        assert_eq!(sa.periods, sb.periods, "{text}");
        if carried.regime != Regime::Chaotic {
            // The same orbit, so the same extremes period by period (to the
            // tolerance); a chaotic one only has the same statistics.
            let close = |x: f64, y: f64| (x - y).abs() < 1e-7 * y.abs();
            assert!(close(sa.lambda_max.max, sb.lambda_max.max), "{text}");
            assert!(close(sa.lambda_min.min, sb.lambda_min.min), "{text}");
            assert!(
                close(sa.steady_amplitude.mean, sb.steady_amplitude.mean),
                "{text}"
            );
            // The first stroboscopic sample (the last one differs by the runs'
            // phase errors, grown over thousands of ring periods).
            let (ka, kb) = (carried.strobes[0], second.strobes[0]);
            assert!(
                (ka.lambda - kb.lambda).abs() < 1e-6 * kb.lambda,
                "{text}: {ka:?} {kb:?}"
            );
            assert!(
                (ka.rate - kb.rate).abs() < 1e-6 * kb.rate.abs().max(1.0),
                "{text}"
            );
        }
    }
}

#[test]
fn the_regime_alone_is_the_regime_of_the_run() {
    for text in [
        CHAOTIC,
        "damping_ratio=0.05",
        "prestretch_y=1.4 duration=1s",
        "waveform=dc damping_ratio=0.1",
    ] {
        let c = case(text);
        let alone = deasim::run::simulate::analyse_regime(&c).unwrap();
        assert_eq!(Some(alone), simulate(&c).unwrap().regime, "{text}");
    }
}

#[test]
fn non_smooth_drives_are_analysed_through_their_breakpoints() {
    // Segments end on drive periods, which are breakpoints of a square wave: the
    // tangent run must step onto them without a sliver step (it once underflowed).
    for w in ["square", "sawtooth", "triangle"] {
        for extra in ["", " damping_ratio=0.05"] {
            let r = simulate(&case(&format!("waveform={w}{extra}")))
                .unwrap()
                .regime
                .unwrap();
            assert!(
                r.note.is_none() && r.lyapunov.is_some(),
                "{w}{extra}: {r:?}"
            );
            assert_eq!(r.strobes.len(), 50, "{w}{extra}");
            if !extra.is_empty() {
                assert_eq!(
                    r.regime,
                    Regime::Periodic { multiple: 1 },
                    "{w}{extra}: {r:?}"
                );
            }
        }
    }
}

#[test]
fn the_combined_evaluation_is_the_right_hand_side_and_the_law_slope_its_derivative() {
    use deasim::physics::material::{ConstitutiveLaw, Hyperelastic, InvariantModel, Material};
    let mut laws: Vec<ConstitutiveLaw> = [
        Material::vhb4910(),
        Material::pdms_sc1(),
        Material::pdms_sc2(),
    ]
    .iter()
    .map(|m| m.law().clone())
    .collect();
    laws.push(ConstitutiveLaw::Invariant(InvariantModel::NeoHookean {
        shear_modulus: 2e4,
    }));
    laws.push(ConstitutiveLaw::Invariant(InvariantModel::Gent {
        shear_modulus: 2e4,
        jlim: 80.0,
    }));
    for law in &laws {
        for l in [0.2, 0.39, 0.8, 1.0, 1.7] {
            let (g, dg) = law.thickness_force_times_stretch_and_slope(l);
            assert!((g - law.thickness_force_times_stretch(l)).abs() <= 1e-13 * g.abs().max(1.0));
            let h = 1e-6 * l;
            let fd = (law.thickness_force_times_stretch(l + h)
                - law.thickness_force_times_stretch(l - h))
                / (2.0 * h);
            assert!(
                (dg - fd).abs() < 1e-6 * dg.abs().max(fd.abs()).max(1.0),
                "{law:?} at {l}: {dg} vs {fd}"
            );
        }
    }
    for text in [CHAOTIC, "preload=released damping_ratio=0.02"] {
        let m = case(text).model().unwrap();
        for y in [[0.39, 0.0], [0.7, 120.0], [1.3, -2500.0]] {
            let (f, _) = m.rhs_and_tangent(0.0, &y, m.piece(0.0), 0.8, &[1.0, 0.0]);
            let exact = m.rhs_forced(0.0, &y, m.piece(0.0), 0.8);
            for j in 0..2 {
                assert!(
                    (f[j] - exact[j]).abs() <= 1e-13 * exact[j].abs().max(1.0),
                    "{f:?} vs {exact:?}"
                );
            }
        }
    }
}

#[test]
fn solver_drift_is_not_called_chaos() {
    // A 1.3 kHz ring followed over 20,000 periods: at rtol 1e-6 the tangent run's own
    // error makes its separation grow at 0.6 /s; at rtol 1e-9 it grows as a linear
    // shear does (ln 4 over the window).
    let text = "length=5mm thickness=0.2mm voltage=10kV waveform=square frequency=0.2Hz material=VHB4910 prestretch=1.2 duration=10s";
    let mut c = case(text);
    let estimate = deasim::run::simulate::analyse_regime(&c).unwrap();
    assert_ne!(estimate.regime, Regime::Chaotic, "{estimate:?}");
    c.lyapunov = LyapunovMode::Precise;
    c.solver.rtol = 1e-9;
    c.solver.atol = 1e-11;
    let precise = deasim::run::simulate::analyse_regime(&c).unwrap();
    assert_ne!(precise.regime, Regime::Chaotic, "{precise:?}");
    let l = precise.lyapunov.unwrap();
    assert!(l.e_folds() < 3.0, "{l:?}");
}

#[test]
fn the_regime_alone_refuses_lyapunov_off_and_a_short_growth_is_noted() {
    let mut c = case(CHAOTIC);
    c.lyapunov = LyapunovMode::Off;
    let err = deasim::run::simulate::analyse_regime(&c)
        .unwrap_err()
        .to_string();
    assert!(err.contains("lyapunov"), "{err}");
    // A thin film at 28 Hz: the separation grows for a while, by under 6 e-folds; the
    // run stays regular and says to run longer.
    let r = deasim::run::simulate::analyse_regime(&case(
        "length=40mm thickness=0.2mm voltage=10kV frequency=28Hz material=PDMS-SC2 prestretch=1.2 duration=2s",
    ))
    .unwrap();
    let l = r.lyapunov.unwrap();
    if r.regime != Regime::Chaotic && l.exponent - l.half_width > 0.0 {
        assert!(
            r.note.as_deref().is_some_and(|n| n.contains("run longer")),
            "{r:?}"
        );
    }
}
