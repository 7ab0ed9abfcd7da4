//! Accuracy of the default solver settings against independent references.
//!
//! For every case, over 0.5 s: the reference is DOP853 at rtol 1e-13, itself checked
//! against DOPRI5 at rtol 1e-13 (a different method and error estimator: agreement
//! shows both are converged); the default settings must then stay within 1e-6 of it.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use deasim::numerics::solver::{Method, SolverSettings};
use deasim::physics::drive::{Drive, Waveform};
use deasim::physics::material::Material;
use deasim::physics::model::{Geometry, Preload};
use deasim::run::case::Case;
use deasim::run::simulate::{simulate, Simulation};

fn case(f: impl FnOnce(&mut Case)) -> Case {
    let mut c = Case::paper_baseline();
    c.duration = 0.5;
    f(&mut c);
    c
}

fn with_solver(c: &Case, method: Method, rtol: f64) -> Simulation {
    let mut c = c.clone();
    c.solver = SolverSettings {
        method,
        rtol,
        atol: rtol * 1e-2,
        ..SolverSettings::default()
    };
    simulate(&c).unwrap()
}

fn max_diff(a: &Simulation, b: &Simulation) -> f64 {
    assert_eq!(a.trajectory.time.len(), b.trajectory.time.len());
    a.trajectory
        .lambda
        .iter()
        .zip(&b.trajectory.lambda)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn cases() -> Vec<(&'static str, Case)> {
    let drive = |w| Drive::new(w, 1e4, 10.0).unwrap();
    let mut out = vec![];
    for w in Waveform::ALL {
        out.push((w.name(), case(|c| c.drive = drive(w))));
    }
    out.push(("released", case(|c| c.preload = Preload::Released)));
    out.push((
        "released square",
        case(|c| {
            c.preload = Preload::Released;
            c.drive = drive(Waveform::Square)
        }),
    ));
    out.push((
        "released 1.2",
        case(|c| {
            c.preload = Preload::Released;
            c.prestretch = 1.2
        }),
    ));
    out.push(("prestretch 2.0", case(|c| c.prestretch = 2.0)));
    out.push((
        "released 2.0",
        case(|c| {
            c.preload = Preload::Released;
            c.prestretch = 2.0
        }),
    ));
    out.push((
        "length 5mm",
        case(|c| c.geometry = Geometry::new(0.005, 0.001).unwrap()),
    ));
    out.push((
        "thickness 0.2mm",
        case(|c| c.geometry = Geometry::new(0.04, 0.0002).unwrap()),
    ));
    out.push((
        "PDMS-SC1 released",
        case(|c| {
            c.material = Material::pdms_sc1();
            c.preload = Preload::Released
        }),
    ));
    out.push((
        "PDMS-SC2 released",
        case(|c| {
            c.material = Material::pdms_sc2();
            c.preload = Preload::Released
        }),
    ));
    out
}

#[test]
fn default_settings_are_within_1e6_of_the_reference() {
    let mut report = Vec::new();
    for (name, c) in cases() {
        let reference = with_solver(&c, Method::Dop853, 1e-13);
        assert!(reference.status.is_ok(), "{name}: {:?}", reference.status);
        let default = simulate(&c).unwrap();
        let err = max_diff(&default, &reference);
        report.push(format!("{name}: {err:.2e}"));
        assert!(
            err <= 1e-6,
            "{name}: default settings off by {err:e}\n{report:?}"
        );
    }
    eprintln!("max |λ − λ_ref| per case: {report:?}");
}

#[test]
fn references_agree_across_methods() {
    for (name, c) in cases().into_iter().filter(|(n, _)| {
        [
            "sine",
            "sawtooth",
            "released",
            "released 2.0",
            "thickness 0.2mm",
        ]
        .contains(n)
    }) {
        let a = with_solver(&c, Method::Dop853, 1e-13);
        let b = with_solver(&c, Method::Dopri5, 1e-13);
        let d = max_diff(&a, &b);
        assert!(
            d <= 2e-8,
            "{name}: DOP853 and DOPRI5 references differ by {d:e}"
        );
    }
}

#[test]
fn fixed_step_rk4_is_not_accurate_enough_for_the_released_film() {
    // The reason the default solver is adaptive: at the paper's Δt = 1e-5 s, RK4
    // is fine for the dead-load film but not for the released one (|dλ/dt| ~ 2,500 /s).
    let released = &cases()[5].1;
    let reference = with_solver(released, Method::Dop853, 1e-13);
    let rk4 = with_solver(released, Method::Rk4, 1e-10);
    let err = max_diff(&rk4, &reference);
    assert!(err > 1e-4 && err < 1e-2, "{err:e}");
    let vmax = reference
        .trajectory
        .dlambda_dt
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(vmax > 2000.0 && vmax < 3000.0, "{vmax}");
    let dead = &cases()[0].1;
    let reference = with_solver(dead, Method::Dop853, 1e-13);
    let rk4 = with_solver(dead, Method::Rk4, 1e-10);
    assert!(max_diff(&rk4, &reference) < 1e-9);
}

#[test]
fn rk4_converges_at_fourth_order_on_the_dea() {
    let order = |c: &Case, dt: f64| {
        let reference = with_solver(c, Method::Dop853, 1e-13);
        let err = |dt: f64| {
            let mut c = c.clone();
            c.solver = SolverSettings {
                method: Method::Rk4,
                dt,
                ..SolverSettings::default()
            };
            max_diff(&simulate(&c).unwrap(), &reference)
        };
        let (e1, e2) = (err(2.0 * dt), err(dt));
        ((e1 / e2).log2(), e1, e2)
    };
    // Dead load, square wave (jumps every 50 ms, stepped onto): clean O(Δt⁴).
    let dead = case(|c| c.drive = Drive::new(Waveform::Square, 1e4, 10.0).unwrap());
    let (p, e1, e2) = order(&dead, 5e-5);
    assert!(
        (p - 4.0).abs() < 0.15,
        "dead load: observed order {p} ({e1:e} → {e2:e})"
    );
    // Released: large-amplitude, strongly nonlinear; the O(Δt⁵) term is still visible
    // at these steps, so the observed order approaches 4 from above.
    let released = case(|c| {
        c.preload = Preload::Released;
        c.duration = 0.05;
    });
    let (p, e1, e2) = order(&released, 2.5e-6);
    assert!(
        p > 3.9 && p < 4.6,
        "released: observed order {p} ({e1:e} → {e2:e})"
    );
}
