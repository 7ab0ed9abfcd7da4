//! The whole film's physical outputs ([`deasim::run::physical`]) against independent
//! references: the parallel-plate capacitor, the true Maxwell stress on the edge, the
//! static curve, charge conservation, the circuit model as R → 0, the trajectory
//! itself and the quasi-static limit.

use deasim::physics::material::Permittivity;
use deasim::run::case::{Case, CaseBuilder, RawValue};
use deasim::run::simulate::simulate;

fn case(settings: &[(&str, &str)]) -> Case {
    let mut b = CaseBuilder::new();
    for (k, v) in settings {
        b.set(k, &RawValue::Text(v.to_string()), None).unwrap();
    }
    b.build().unwrap()
}

#[test]
fn the_capacitance_is_the_parallel_plate_capacitors_of_the_deformed_film() {
    for beta in ["0", "0.5"] {
        let c = case(&[("permittivity_exponent", beta)]);
        let (l0, h0) = (c.geometry.half_length(), c.geometry.half_thickness());
        for lambda in [1.0, 0.390625, 0.2] {
            let side = 2.0 * l0 / f64::sqrt(lambda);
            let thick = 2.0 * h0 * lambda;
            let eps = c.material.dielectric().energy(lambda);
            let want = eps * side * side / thick;
            let got = deasim::run::physical::capacitance(&c, lambda);
            assert!(
                (got / want - 1.0).abs() < 1e-14,
                "{beta} {lambda}: {got} {want}"
            );
        }
    }
}

#[test]
fn the_blocked_force_is_the_true_maxwell_stress_on_the_edge_and_balances_the_static_curve() {
    let c = case(&[("film_voltage", "6kV"), ("film_thickness", "1mm")]);
    let (l0, h0, lp) = (
        c.geometry.half_length(),
        c.geometry.half_thickness(),
        c.prestretch,
    );
    let rest = 1.0 / (lp * lp);
    let v0 = c.drive.amplitude();
    let f = deasim::run::physical::blocked_force(&c, v0);
    // The true field V0/(H0 λ0) and the current edge area (2L0 λp)(2H0 λ0).
    let eps = c.material.permittivity();
    let true_field = v0 / (h0 * rest);
    let maxwell = eps * true_field * true_field * (2.0 * l0 * lp) * (2.0 * h0 * rest);
    assert!((f / maxwell - 1.0).abs() < 1e-13, "{f} {maxwell}");
    // Lowering the edges' nominal stress by F/(4 L0 H0) keeps the film at its rest
    // size under the field: the static curve through λ0 passes through E there.
    let q = deasim::physics::prestretch::nominal_prestress(&c.material, lp).unwrap();
    let e2 = deasim::physics::statics::field_squared(
        c.material.law(),
        c.material.dielectric(),
        q - f / (4.0 * l0 * h0),
        rest,
    );
    let e = v0 / h0;
    assert!((e2 / (e * e) - 1.0).abs() < 1e-9, "{e2} {}", e * e);
}

#[test]
fn the_free_stroke_lies_on_the_static_curve() {
    let c = case(&[("film_voltage", "8kV"), ("film_thickness", "1mm")]);
    let (l0, h0, lp) = (
        c.geometry.half_length(),
        c.geometry.half_thickness(),
        c.prestretch,
    );
    let u = deasim::run::physical::free_stroke(&c, c.drive.amplitude()).unwrap();
    let e = c.drive.amplitude() / h0;
    // Interpolate the sampled static curve (its own equilibria) at the field.
    let curve = deasim::physics::model::DeaModel::new(
        &c.material,
        c.geometry,
        lp,
        deasim::physics::model::Preload::DeadLoad,
        c.drive,
    )
    .unwrap()
    .static_curve(200_000);
    let k = curve.points.iter().position(|p| p.field >= e).unwrap();
    let (a, b) = (&curve.points[k - 1], &curve.points[k]);
    let lambda = a.lambda + (e - a.field) * (b.lambda - a.lambda) / (b.field - a.field);
    let want = l0 * (1.0 / lambda.sqrt() - lp);
    // The stroke is a small difference (λ^(−1/2) − λp ≈ 0.005): λ to 3e-8 of the
    // interpolation is the stroke to about 1e-5.
    assert!((u / want - 1.0).abs() < 1e-5, "{u} {want}");
    assert!(u > 0.0, "a voltage spreads the film: {u}");
}

#[test]
fn a_runs_outputs_agree_with_its_trajectory_and_conserve_charge() {
    let c = case(&[
        ("film_voltage", "10kV"),
        ("film_thickness", "1mm"),
        ("frequency", "20Hz"),
        ("duration", "0.5s"),
        ("damping_ratio", "0.05"),
        ("output_step", "2e-5"),
    ]);
    let sim = simulate(&c).unwrap();
    let p = sim.physical.unwrap();
    let tr = &sim.trajectory;
    let l0 = c.geometry.half_length();
    let (t0, t1) = sim.indicators.as_ref().unwrap().steady_window;
    let edge: Vec<f64> = tr
        .time
        .iter()
        .zip(&tr.lambda)
        .filter(|(t, _)| **t >= t0 && **t <= t1)
        .map(|(_, l)| l0 / l.sqrt())
        .collect();
    let span = edge.iter().cloned().fold(f64::MIN, f64::max)
        - edge.iter().cloned().fold(f64::MAX, f64::min);
    assert!(
        (p.stroke_m / span - 1.0).abs() < 1e-4,
        "{} {span}",
        p.stroke_m
    );
    // ∫ i dt over the run is the change of charge C·2V.
    let q = |k: usize| deasim::run::physical::capacitance(&c, tr.lambda[k]) * 2.0 * tr.voltage[k];
    let n = tr.time.len();
    let beta = 0.0;
    let current: Vec<f64> = (0..n)
        .map(|k| {
            let cap = deasim::run::physical::capacitance(&c, tr.lambda[k]);
            let dv = 2.0 * c.drive.amplitude() * c.drive.shape_derivatives(tr.time[k])[1];
            (beta - 2.0) * cap / tr.lambda[k] * tr.dlambda_dt[k] * 2.0 * tr.voltage[k] + cap * dv
        })
        .collect();
    let integral: f64 = (1..n)
        .map(|k| 0.5 * (current[k] + current[k - 1]) * (tr.time[k] - tr.time[k - 1]))
        .sum();
    let peak = current.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!((p.current_peak_a.unwrap() / peak - 1.0).abs() < 1e-12);
    let dq = q(n - 1) - q(0);
    assert!(
        (integral - dq).abs() < 1e-5 * p.charge_peak_c,
        "{integral} {dq}"
    );
}

#[test]
fn behind_a_small_resistance_the_current_is_the_ideal_sources() {
    let base = [
        ("film_voltage", "10kV"),
        ("duration", "0.1s"),
        ("damping_ratio", "0.1"),
    ];
    let ideal = simulate(&case(&base)).unwrap().physical.unwrap();
    let mut through = base.to_vec();
    // τ = RC ≈ 9 µs against a 100 ms period.
    through.push(("source_resistance", "10kOhm"));
    let r = simulate(&case(&through)).unwrap().physical.unwrap();
    let (a, b) = (ideal.current_peak_a.unwrap(), r.current_peak_a.unwrap());
    assert!((a / b - 1.0).abs() < 2e-3, "{a} {b}");
}

#[test]
fn a_slow_drive_strokes_through_the_free_stroke() {
    // Far below resonance (1 Hz against about 300 Hz), damped: quasi-static. A sine's
    // Maxwell stress goes from 0 to its peak, so the edge swings from rest to the
    // free stroke and back.
    let c = case(&[
        ("film_voltage", "10kV"),
        ("frequency", "1Hz"),
        ("duration", "3s"),
        ("damping_ratio", "0.2"),
    ]);
    let p = simulate(&c).unwrap().physical.unwrap();
    let free = p.free_stroke_m.unwrap();
    assert!(
        (p.stroke_m / free - 1.0).abs() < 1e-3,
        "{} {free}",
        p.stroke_m
    );
}

/// The series of `case`'s run ([`deasim::run::physical::series`]).
fn columns(
    c: &Case,
) -> (
    deasim::run::simulate::Simulation,
    deasim::run::physical::Columns,
) {
    let sim = simulate(c).unwrap();
    let tr = &sim.trajectory;
    let series = deasim::run::physical::Series {
        time: &tr.time,
        lambda: &tr.lambda,
        dlambda_dt: &tr.dlambda_dt,
        voltage: &tr.voltage,
        electrical: tr.electrical.as_ref().map(|[p, i]| (&p[..], &i[..])),
    };
    let cols = deasim::run::physical::series(c, &series).expect("an equi-biaxial run");
    (sim, cols)
}

/// The time series keep the film's volume (side² × thickness = 8L₀²H₀, from the
/// edge displacement and the thickness alone), are the parallel-plate capacitor of
/// that side and thickness at every sample, carry the charge C·2V, and their current
/// integrates (trapezoid) to the change of that charge, their power being 2V·i.
#[test]
fn the_time_series_keep_the_volume_and_integrate_their_current_to_the_charge() {
    for settings in [
        &[("duration", "0.3"), ("film_voltage", "5kV")][..],
        &[
            ("duration", "0.3"),
            ("load_mass", "5g"),
            ("permittivity_exponent", "0.3"),
        ][..],
        &[
            ("duration", "0.05"),
            ("source_resistance", "1MOhm"),
            ("lyapunov", "off"),
        ][..],
    ] {
        let c = case(settings);
        let (sim, s) = columns(&c);
        let tr = &sim.trajectory;
        let (l0, h0, lp) = (
            c.geometry.half_length(),
            c.geometry.half_thickness(),
            c.prestretch,
        );
        let volume = 8.0 * l0 * l0 * h0;
        let current = s.current_a.as_ref().unwrap();
        let power = s.power_w.as_ref().unwrap();
        let mut flowed = 0.0;
        for k in 0..tr.time.len() {
            let side = 2.0 * (l0 * lp + s.edge_displacement_m[k]);
            let thick = s.film_thickness_m[k];
            assert!(
                (side * side * thick / volume - 1.0).abs() < 1e-12,
                "{settings:?} {k}"
            );
            let lambda = thick / (2.0 * h0);
            let eps = c.material.dielectric().energy(lambda);
            let plate = eps * side * side / thick;
            assert!(
                (s.capacitance_f[k] / plate - 1.0).abs() < 1e-12,
                "{settings:?} {k}"
            );
            let across = 2.0 * tr.electrical.as_ref().map_or(tr.voltage[k], |[p, _]| p[k]);
            assert!(
                (s.charge_c[k] - plate * across).abs() <= 1e-12 * plate * 2.0 * c.drive.amplitude()
            );
            assert_eq!(power[k], 2.0 * tr.voltage[k] * current[k]);
            let strain = 100.0 * (1.0 / (lp * lp * lambda) - 1.0);
            assert!(
                (s.area_strain_percent[k] - strain).abs() < 1e-9,
                "{settings:?} {k}"
            );
            if k > 0 {
                flowed += 0.5 * (current[k] + current[k - 1]) * (tr.time[k] - tr.time[k - 1]);
            }
        }
        let dq = s.charge_c.last().unwrap() - s.charge_c[0];
        let peak = s.charge_c.iter().fold(0.0_f64, |m, q| m.max(q.abs()));
        assert!(
            (flowed - dq).abs() < 2e-4 * peak,
            "{settings:?}: ∫i dt = {flowed}, ΔQ = {dq}, peak {peak}"
        );
    }
}

/// A square wave behind an ideal source moves its charge in jumps: no current or
/// power column (rather than a finite number that means nothing).
#[test]
fn a_square_wave_behind_an_ideal_source_has_no_current_series() {
    let c = case(&[("duration", "0.05"), ("waveform", "square")]);
    let (_, s) = columns(&c);
    assert!(s.current_a.is_none() && s.power_w.is_none());
    let names: Vec<_> = s.named().into_iter().map(|(n, _)| n).collect();
    assert_eq!(
        names,
        [
            "edge_displacement_m",
            "film_thickness_m",
            "area_strain_percent",
            "capacitance_f",
            "charge_c"
        ]
    );
}
