//! Eq. (19) in the constant-mass coordinate ξ (`deasim::physics::constant_mass`) against
//! independent references: ξ(λ) against a quadrature in λ written here (composite
//! Simpson with Richardson extrapolation), its inverse, the interpolated form against
//! the exact one, and the Nyström pairs' trajectories mapped back to λ against DOP853
//! integrating Eq. (19) itself in λ, with its velocity term, at rtol 1e-13; the energy
//! of Eq. (19) along them.
//!
//! `cargo test --release -p deasim --test science constant_mass:: -- --nocapture` prints the
//! evaluation counts at equal error that the benchmark report quotes.

use approx::assert_relative_eq;
use deasim::numerics::solver::nystrom::{
    solve_second_order, DenseOutput, NystromMethod, NystromSettings, SecondOrderSolution,
    SecondOrderSystem,
};
use deasim::numerics::solver::{solve, Method, OutputGrid, Solution, SolverSettings, Termination};
use deasim::physics::constant_mass::NystromForm;
use deasim::physics::drive::{Drive, Waveform};
use deasim::physics::material::{ConstitutiveLaw, InvariantModel, Material, MaxwellBranch};
use deasim::physics::model::{DeaModel, Geometry, Preload};
use deasim::run::case::Case;
use deasim::run::regime::LyapunovMode;
use deasim::run::simulate::simulate;

fn model(
    length: f64,
    thickness: f64,
    volts: f64,
    waveform: Waveform,
    prestretch: f64,
    preload: Preload,
) -> DeaModel {
    let material = Material::preset("VHB4910").unwrap();
    let drive = Drive::new(waveform, volts, 10.0).unwrap();
    DeaModel::new(
        &material,
        Geometry::new(length, thickness).unwrap(),
        prestretch,
        preload,
        drive,
    )
    .unwrap()
}

/// ∫_{a}^{b} m(x) dx by composite Simpson on 2¹⁴ and 2¹⁵ panels in λ, extrapolated.
fn simpson_coordinate(a_coeff: f64, a: f64, b: f64) -> f64 {
    let m = |x: f64| (1.0 / (x * x * x) + 2.0 * a_coeff).sqrt();
    let simpson = |n: usize| {
        let h = (b - a) / n as f64;
        let mut s = m(a) + m(b);
        for i in 1..n {
            s += if i % 2 == 1 { 4.0 } else { 2.0 } * m(a + i as f64 * h);
        }
        s * h / 3.0
    };
    let (coarse, fine) = (simpson(1 << 14), simpson(1 << 15));
    fine + (fine - coarse) / 15.0
}

#[test]
fn the_coordinate_is_the_integral_of_the_mass_factor() {
    // A = (H0/L0)² from 6.25e-4 (the paper's film) to 0.04 (L0 = 5 mm, H0 = 1 mm).
    for (length, thickness) in [(0.04, 0.001), (0.005, 0.001), (0.005, 0.0002)] {
        let form = NystromForm::new(&model(
            length,
            thickness,
            0.0,
            Waveform::Dc,
            1.6,
            Preload::DeadLoad,
        ))
        .unwrap();
        let a = (thickness / length) * (thickness / length);
        let l0 = form.model().initial_state()[0];
        for lambda in [0.06, 0.2, 0.3, 0.39, 0.390625, 0.5, 1.0, 2.5, 7.9] {
            let xi = form.coordinate(lambda);
            let reference = 1.6 - 0.5 * simpson_coordinate(a, l0, lambda);
            assert!(
                (xi - reference).abs() <= 2e-13 * reference.abs() + 1e-15,
                "A = {a}, λ = {lambda}: ξ = {xi:e}, Simpson {reference:e}"
            );
            // dξ/dλ = −m(λ)/2.
            let h = 1e-5 * lambda;
            let slope = (form.coordinate(lambda + h) - form.coordinate(lambda - h)) / (2.0 * h);
            assert!((-2.0 * slope / form.mass_factor(lambda) - 1.0).abs() < 1e-8);
        }
        assert_eq!(form.coordinate(l0), 1.6);
        assert_eq!(form.initial_state(), [1.6, 0.0]);
    }
}

#[test]
fn the_stretch_inverts_the_coordinate_to_rounding() {
    for (length, thickness) in [(0.04, 0.001), (0.005, 0.001)] {
        let exact = NystromForm::new(&model(
            length,
            thickness,
            0.0,
            Waveform::Dc,
            2.0,
            Preload::Released,
        ))
        .unwrap();
        let table = exact.clone().tabulated();
        for form in [&exact, &table] {
            let mut lambda = 0.01;
            while lambda < 900.0 {
                let back = form.stretch(form.coordinate(lambda));
                assert!(
                    (back / lambda - 1.0).abs() <= 24.0 * f64::EPSILON,
                    "tabulated {}, λ = {lambda}: {back}",
                    form.is_tabulated()
                );
                lambda *= 1.07;
            }
            // ξ maps onto ℝ: far targets still invert, non-finite ones give NaN.
            assert!(form.stretch(1e3) > 0.0 && form.stretch(1e3) < 1e-5);
            assert!(form.stretch(-1e3) > 1e3);
            assert!(form.stretch(f64::NAN).is_nan());
            assert!(form.stretch(f64::INFINITY).is_nan());
            let state = [0.3, -12.5];
            let [xi, xi_dot] = form.to_coordinate(state);
            let back = form.to_stretch(xi, xi_dot);
            assert!((back[0] / state[0] - 1.0).abs() < 1e-14);
            assert!((back[1] / state[1] - 1.0).abs() < 1e-14);
        }
    }
}

#[test]
fn the_interpolated_acceleration_is_the_exact_one_to_rounding() {
    for (_, m, _) in films() {
        let exact = NystromForm::new(&m).unwrap();
        let table = exact.clone().tabulated();
        let mut xi = 0.05;
        let mut worst = 0.0f64;
        while xi < 7.9 {
            for t in [0.0, 0.013, 0.025] {
                let e = exact.acceleration(t, &[xi])[0];
                let i = table.acceleration(t, &[xi])[0];
                // Against the size of the terms: the elastic part at rest, the field.
                let lambda = exact.stretch(xi);
                let scale = 0.5
                    * exact.mass_factor(lambda)
                    * (m.acceleration_at(lambda, 0.0, 0.0).abs()
                        + (m.acceleration_at(lambda, 0.0, 1.0)
                            - m.acceleration_at(lambda, 0.0, 0.0))
                        .abs()
                        + 1e-300);
                worst = worst.max((e - i).abs() / scale);
            }
            xi *= 1.0093;
        }
        println!("interpolated ξ̈: worst {worst:.1e} of the terms' size");
        assert!(worst < 1e-12, "{worst:e}");
    }
}

#[test]
fn the_separation_obeys_the_slope_of_the_acceleration() {
    use deasim::physics::constant_mass::SeparationForm;
    for (name, m, _) in films() {
        for form in [
            NystromForm::new(&m).unwrap(),
            NystromForm::new(&m).unwrap().tabulated(),
        ] {
            let carried = SeparationForm(&form);
            let mut xi = 0.3;
            let mut worst = 0.0f64;
            while xi < 3.0 {
                for t in [0.0, 0.013, 0.025] {
                    // ξ itself, to the bit; its separation's acceleration is f_ξ·δξ,
                    // against the central difference of f (δξ = 1).
                    let [f, slope] = carried.acceleration(t, &[xi, 1.0]);
                    assert_eq!(f, form.acceleration(t, &[xi])[0], "{name}");
                    let h = 1e-5 * xi;
                    let fd = (form.acceleration(t, &[xi + h])[0]
                        - form.acceleration(t, &[xi - h])[0])
                        / (2.0 * h);
                    let scale = fd.abs() + (f / xi).abs() + 1e-300;
                    worst = worst.max((slope - fd).abs() / scale);
                    assert_eq!(carried.acceleration(t, &[xi, -2.5])[1], -2.5 * slope);
                }
                xi *= 1.031;
            }
            println!(
                "{name} (table {}): f_ξ within {worst:.1e} of the difference",
                form.is_tabulated()
            );
            assert!(worst < 1e-6, "{name}: {worst:e}");
        }
    }
}

#[test]
fn the_separation_maps_between_xi_and_lambda_as_the_coordinate_does() {
    // δλ = (dλ/dξ)·δξ, and δλ̇ from λ̇ = −2ξ̇/m(λ(ξ)): against differences of the maps.
    for (name, m, _) in films() {
        let form = NystromForm::new(&m).unwrap();
        for (lambda, rate) in [(0.3, 0.0), (0.39, 12.0), (0.7, -250.0)] {
            let d = [1e-3, 0.7];
            let coordinate = form.separation_to_coordinate([lambda, rate], d);
            let back = form.to_coordinate([lambda, rate]);
            let eps = 1e-6;
            let plus = form.to_coordinate([lambda + eps * d[0], rate + eps * d[1]]);
            let minus = form.to_coordinate([lambda - eps * d[0], rate - eps * d[1]]);
            for j in 0..2 {
                let fd = (plus[j] - minus[j]) / (2.0 * eps);
                assert!(
                    (coordinate[j] - fd).abs() < 1e-6 * (fd.abs() + back[j].abs() * 1e-3),
                    "{name} λ = {lambda}: {coordinate:?} vs {fd}"
                );
            }
            let round = form.separation_to_stretch(back[0], back[1], coordinate[0], coordinate[1]);
            for j in 0..2 {
                assert_relative_eq!(round[j], d[j], max_relative = 1e-9, epsilon = 1e-12);
            }
        }
    }
}

/// A neo-Hookean film with one Maxwell branch.
fn viscoelastic() -> Material {
    let nh = |mu| InvariantModel::NeoHookean { shear_modulus: mu };
    Material::new(
        "ve",
        1000.0,
        3.0,
        8.854e-12,
        ConstitutiveLaw::Invariant(nh(1e5)),
    )
    .unwrap()
    .with_maxwell(vec![MaxwellBranch::new(nh(5e4), 0.1).unwrap()])
    .unwrap()
}

#[test]
fn damped_and_viscoelastic_models_are_refused() {
    let m = model(0.04, 0.001, 1e4, Waveform::Sine, 1.6, Preload::DeadLoad);
    let damped = m.clone().with_damping_ratio(0.05).unwrap();
    assert!(NystromForm::new(&damped)
        .unwrap_err()
        .to_string()
        .contains("velocity"));
    let ve = DeaModel::new(
        &viscoelastic(),
        Geometry::new(0.04, 0.001).unwrap(),
        1.6,
        Preload::DeadLoad,
        Drive::new(Waveform::Sine, 1e3, 10.0).unwrap(),
    )
    .unwrap();
    assert!(NystromForm::new(&ve)
        .unwrap_err()
        .to_string()
        .contains("Maxwell"));
}

/// The largest |λ − λ_ref| over the grid, λ of the ξ-run mapped back.
fn stretch_error(form: &NystromForm, run: &SecondOrderSolution<1>, reference: &Solution<2>) -> f64 {
    assert_eq!(run.times.len(), reference.times.len());
    run.positions
        .iter()
        .zip(&reference.states)
        .map(|(p, r)| (form.stretch(p[0]) - r[0]).abs())
        .fold(0.0, f64::max)
}

fn dop853(m: &DeaModel, end: f64, grid: OutputGrid, rtol: f64) -> Solution<2> {
    let settings = SolverSettings {
        rtol,
        atol: rtol * 1e-2,
        ..Default::default()
    };
    solve(m, m.initial_state(), end, grid, &settings).unwrap()
}

fn nystrom(
    form: &NystromForm,
    end: f64,
    grid: OutputGrid,
    method: NystromMethod,
    rtol: f64,
    dense: DenseOutput,
) -> SecondOrderSolution<1> {
    let settings = NystromSettings {
        dense,
        ..NystromSettings::adaptive(method, rtol, rtol * 1e-2)
    };
    let [q0, v0] = form.initial_state();
    let run = solve_second_order(form, [q0], [v0], end, grid, &settings).unwrap();
    assert!(
        matches!(run.termination, Termination::Completed),
        "{:?}",
        run.termination
    );
    run
}

/// The films of the measurement: (name, model, duration).
fn films() -> Vec<(&'static str, DeaModel, f64)> {
    vec![
        (
            "dead load, 10 kV 10 Hz sine, L0 40 mm",
            model(0.04, 0.001, 1e4, Waveform::Sine, 1.6, Preload::DeadLoad),
            1.0,
        ),
        (
            "dead load, 10 kV step, L0 40 mm",
            model(0.04, 0.001, 1e4, Waveform::Dc, 1.6, Preload::DeadLoad),
            0.5,
        ),
        (
            "released, no voltage, L0 40 mm",
            model(0.04, 0.001, 0.0, Waveform::Dc, 1.6, Preload::Released),
            0.2,
        ),
        (
            "released, 10 kV 10 Hz sine, L0 5 mm, λp 2",
            model(0.005, 0.001, 1e4, Waveform::Sine, 2.0, Preload::Released),
            0.1,
        ),
    ]
}

#[test]
fn nystrom_runs_in_xi_are_eq_19_integrated_in_lambda() {
    for (name, m, end) in films() {
        let grid = OutputGrid::covering(end, end / 100.0).unwrap();
        let reference = dop853(&m, end, grid, 1e-13);
        let exact = NystromForm::new(&m).unwrap();
        let table = exact.clone().tabulated();
        for (form, method) in NystromMethod::ALL
            .map(|method| (&exact, method))
            .into_iter()
            .chain([(&table, NystromMethod::Dprkn12)])
        {
            let run = nystrom(form, end, grid, method, 1e-12, DenseOutput::Restep);
            let error = stretch_error(form, &run, &reference);
            // The released films swing over [0.26, 1.9]; their references are good to
            // ~1e-10 (DOP853 at rtol 1e-12 against 1e-13).
            assert!(error < 2e-9, "{name}, {}: {error:e}", method.name());
            // The velocity maps back too.
            let last = form.to_stretch(run.last.position[0], run.last.velocity[0]);
            let r = reference.states.last().unwrap();
            assert!((last[1] - r[1]).abs() < 1e-6 * (1.0 + r[1].abs()), "{name}");
        }
    }
}

#[test]
fn the_energy_of_eq_19_is_conserved_along_a_run_in_xi() {
    // A constant field: H = T + U of Eq. (19) is a constant of its motion.
    let m = model(0.04, 0.001, 1e4, Waveform::Dc, 1.6, Preload::Released);
    let form = NystromForm::new(&m).unwrap();
    let end = 0.2;
    let grid = OutputGrid::covering(end, end / 50.0).unwrap();
    let run = nystrom(
        &form,
        end,
        grid,
        NystromMethod::Dprkn12,
        1e-12,
        DenseOutput::Restep,
    );
    let [l0, v0] = m.initial_state();
    let h0 = m.total_energy(l0, v0, 1.0);
    let scale = m.kinetic_energy(0.5, 2000.0);
    for (p, v) in run.positions.iter().zip(&run.velocities) {
        let [l, ld] = form.to_stretch(p[0], v[0]);
        let h = m.total_energy(l, ld, 1.0);
        assert!(
            (h - h0).abs() < 1e-11 * scale,
            "drift {:e} of {scale:e}",
            h - h0
        );
    }
}

#[test]
fn dprkn12_in_xi_needs_fewer_evaluations_than_dop853_in_lambda() {
    // For each film: DOP853's error at the studies' rtol 1e-10 against its rtol 1e-13
    // reference, then the loosest DPRKN12 tolerance with an error at most that, and the
    // evaluations each took (DPRKN12's include the fresh steps that fill in its 11
    // output points).
    println!("| film | DOP853 rtol 1e-10: evaluations, error | DPRKN12 in ξ: rtol, evaluations, error | ratio | on a 1e-4 s grid: DOP853, DPRKN12 quintic, degree-9 Hermite |");
    println!("|---|---|---|---|---|");
    for (name, m, end) in films() {
        let grid = OutputGrid::covering(end, end / 10.0).unwrap();
        let reference = dop853(&m, end, grid, 1e-13);
        let studies = dop853(&m, end, grid, 1e-10);
        let target = studies
            .states
            .iter()
            .zip(&reference.states)
            .map(|(a, b)| (a[0] - b[0]).abs())
            .fold(0.0, f64::max);
        let form = NystromForm::new(&m).unwrap().tabulated();
        let (rtol, run, error) = [1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
            .into_iter()
            .map(|rtol| {
                let run = nystrom(
                    &form,
                    end,
                    grid,
                    NystromMethod::Dprkn12,
                    rtol,
                    DenseOutput::Restep,
                );
                let error = stretch_error(&form, &run, &reference);
                (rtol, run, error)
            })
            .find(|(_, _, e)| *e <= target)
            .expect("some tolerance reaches DOP853's error");
        let ratio = run.stats.rhs_evaluations as f64 / studies.stats.rhs_evaluations as f64;
        // Wall time, both interpolated (printed only: the bench measures it properly).
        let time = |f: &dyn Fn()| {
            let t = std::time::Instant::now();
            for _ in 0..5 {
                f();
            }
            t.elapsed().as_secs_f64() / 5.0
        };
        let lambda_table = m.clone().tabulated();
        let t_dop = time(&|| {
            dop853(&lambda_table, end, grid, 1e-10);
        });
        let t_rkn = time(&|| {
            nystrom(
                &form,
                end,
                grid,
                NystromMethod::Dprkn12,
                rtol,
                DenseOutput::Restep,
            );
        });
        let t_build = time(&|| {
            NystromForm::new(&m).unwrap().tabulated();
        });
        println!(
            "  wall: DOP853 {:.2} ms, DPRKN12 {:.2} ms ({:.2}), table {:.2} ms",
            1e3 * t_dop,
            1e3 * t_rkn,
            t_rkn / t_dop,
            1e3 * t_build
        );
        // The free interpolant between step ends, on a grid of 1e-4 s (the studies').
        let fine = OutputGrid::covering(end, 1e-4).unwrap();
        let fine_reference = dop853(&m, end, fine, 1e-13);
        let quintic = nystrom(
            &form,
            end,
            fine,
            NystromMethod::Dprkn12,
            rtol,
            DenseOutput::Interpolant,
        );
        let quintic_error = stretch_error(&form, &quintic, &fine_reference);
        let hermite = nystrom(
            &form,
            end,
            fine,
            NystromMethod::Dprkn12,
            rtol,
            DenseOutput::Hermite,
        );
        let hermite_error = stretch_error(&form, &hermite, &fine_reference);
        // The interpolants cost no evaluations.
        assert_eq!(hermite.stats.rhs_evaluations, quintic.stats.rhs_evaluations);
        // DOP853 (with its own 7th-order interpolant) on the same grid, for comparison.
        let fine_studies = dop853(&m, end, fine, 1e-10);
        let dop_fine_error = fine_studies
            .states
            .iter()
            .zip(&fine_reference.states)
            .map(|(a, b)| (a[0] - b[0]).abs())
            .fold(0.0, f64::max);
        println!(
            "| {name} | {}, {target:.1e} | {rtol:e}, {}, {error:.1e} | {ratio:.2} | {dop_fine_error:.1e}, {quintic_error:.1e}, {hermite_error:.1e} |",
            studies.stats.rhs_evaluations, run.stats.rhs_evaluations
        );
        assert!(ratio < 0.6, "{name}: {ratio}");
    }
}

/// DPRKN12 in ξ with the degree-9 interpolant (the form tabulated), through
/// `NystromForm::solve`, in λ.
fn marked_run(m: &DeaModel, end: f64, grid: OutputGrid, rtol: f64, marks: &[f64]) -> Solution<2> {
    let form = NystromForm::new(m).unwrap().tabulated();
    let settings = NystromSettings {
        dense: DenseOutput::Hermite,
        ..NystromSettings::adaptive(NystromMethod::Dprkn12, rtol, rtol * 1e-2)
    };
    form.solve(end, grid, &settings, marks).unwrap()
}

#[test]
fn turning_points_marks_and_square_drives_in_xi_match_dop853_in_lambda() {
    let mut cases = films();
    let square = |preload, length| {
        let mut m = model(length, 0.001, 1e4, Waveform::Square, 1.6, preload);
        // 30 Hz: six jumps in 0.1 s.
        m = DeaModel::new(
            &Material::preset("VHB4910").unwrap(),
            *m.geometry(),
            1.6,
            preload,
            Drive::new(Waveform::Square, 1e4, 30.0).unwrap(),
        )
        .unwrap();
        m
    };
    cases.push((
        "dead load, 10 kV 30 Hz square, L0 40 mm",
        square(Preload::DeadLoad, 0.04),
        0.1,
    ));
    cases.push((
        "released, 10 kV 30 Hz square, L0 5 mm",
        square(Preload::Released, 0.005),
        0.05,
    ));
    for (name, m, end) in cases {
        let grid = OutputGrid::covering(end, 1e-4).unwrap();
        let marks = [0.0, 0.3 * end, 0.5 * end, end];
        let settings = SolverSettings {
            rtol: 1e-13,
            atol: 1e-15,
            ..Default::default()
        };
        let reference = deasim::numerics::solver::solve_marked(
            &m,
            m.initial_state(),
            end,
            grid,
            &settings,
            &marks,
        )
        .unwrap();
        let run = marked_run(&m, end, grid, 1e-11, &marks);
        assert!(matches!(run.termination, Termination::Completed), "{name}");
        // A scale for errors: the swing of λ.
        let swing = reference
            .states
            .iter()
            .map(|s| s[0])
            .fold(f64::MIN, f64::max)
            - reference
                .states
                .iter()
                .map(|s| s[0])
                .fold(f64::MAX, f64::min);
        let grid_error = run
            .states
            .iter()
            .zip(&reference.states)
            .map(|(a, b)| (a[0] - b[0]).abs())
            .fold(0.0, f64::max);
        assert_eq!(
            run.turning_points.len(),
            reference.turning_points.len(),
            "{name}"
        );
        let (mut dt, mut dv) = (0.0f64, 0.0f64);
        for (a, b) in run.turning_points.iter().zip(&reference.turning_points) {
            dt = dt.max((a.time - b.time).abs());
            dv = dv.max((a.value - b.value).abs());
        }
        let dm = run
            .marks
            .iter()
            .zip(&reference.marks)
            .map(|(a, b)| {
                assert_eq!(a.time, b.time);
                (a.value - b.value).abs()
            })
            .fold(0.0, f64::max);
        assert_eq!(run.marks.len(), marks.len());
        println!(
            "{name}: {} turning points, times within {dt:.1e} s, λ within {dv:.1e}; marks {dm:.1e}; grid {grid_error:.1e} (swing {swing:.2e}); {} evaluations against DOP853's {}",
            run.turning_points.len(),
            run.stats.rhs_evaluations,
            reference.stats.rhs_evaluations
        );
        let tolerance = 1e-8 * (1.0 + swing);
        assert!(
            dv < tolerance && dm < tolerance && grid_error < tolerance,
            "{name}"
        );
    }
}

/// A paper-baseline case with `f` applied, at the studies' tolerances.
fn case(f: impl Fn(&mut Case)) -> Case {
    let mut c = Case::paper_baseline();
    c.duration = 1.0;
    c.lyapunov = LyapunovMode::Off;
    f(&mut c);
    c
}

#[test]
fn simulate_with_dprkn12_meets_the_indicator_rule_against_dop853_at_rtol_1e_12() {
    // As, λmax, λmin and the dominant frequency within 0.1 % relative, Ts identical,
    // Mp within 0.1 % of max(Mp, 1 %) (the benchmark report), for DPRKN12 at rtol 1e-9
    // against DOP853 at rtol 1e-12, over both preloads, sine and square, two lengths.
    let variants: Vec<(&str, Case)> = vec![
        ("baseline", case(|_| {})),
        ("released", case(|c| c.preload = Preload::Released)),
        (
            "square 30 Hz, L0 5 mm",
            case(|c| {
                c.drive = Drive::new(Waveform::Square, 1e4, 30.0).unwrap();
                c.geometry = Geometry::new(0.005, 0.001).unwrap();
            }),
        ),
        (
            "released square 30 Hz, λp 2",
            case(|c| {
                c.preload = Preload::Released;
                c.prestretch = 2.0;
                c.drive = Drive::new(Waveform::Square, 1e4, 30.0).unwrap();
            }),
        ),
    ];
    for (name, base) in variants {
        let mut reference = base.clone();
        reference.solver.method = Method::Dop853;
        reference.solver.rtol = 1e-12;
        reference.solver.atol = 1e-14;
        let mut test = base.clone();
        test.solver.method = Method::Dprkn12;
        test.solver.rtol = 1e-9;
        test.solver.atol = 1e-11;
        let (r, t) = (simulate(&reference).unwrap(), simulate(&test).unwrap());
        assert!(t.status.is_ok(), "{name}: {:?}", t.status);
        let (ri, ti) = (r.indicators.unwrap(), t.indicators.unwrap());
        let rel = |a: f64, b: f64| (a - b).abs() / a.abs();
        assert!(
            rel(ri.steady_amplitude, ti.steady_amplitude) < 1e-3,
            "{name}: As"
        );
        assert!(rel(ri.lambda_max, ti.lambda_max) < 1e-3, "{name}");
        assert!(rel(ri.lambda_min, ti.lambda_min) < 1e-3, "{name}");
        assert_eq!(ri.settling_time, ti.settling_time, "{name}: Ts");
        if let (Some(a), Some(b)) = (ri.overshoot_percent, ti.overshoot_percent) {
            assert!(
                (a - b).abs() <= 1e-3 * a.abs().max(1.0),
                "{name}: Mp {a} {b}"
            );
        }
        assert_eq!(
            r.dominant.map(|d| d.frequency_hz),
            t.dominant.map(|d| d.frequency_hz),
            "{name}"
        );
        println!(
            "{name}: As {:.2e}, λmax {:.2e} relative; {} evaluations against DOP853's {} at rtol {:e}",
            rel(ri.steady_amplitude, ti.steady_amplitude),
            rel(ri.lambda_max, ti.lambda_max),
            t.stats.rhs_evaluations,
            simulate(&Case {
                solver: SolverSettings {
                    method: Method::Dop853,
                    ..base.solver
                },
                ..base.clone()
            })
            .unwrap()
            .stats
            .rhs_evaluations,
            base.solver.rtol
        );
    }
}

#[test]
fn dprkn12_is_refused_where_the_acceleration_depends_on_the_velocity() {
    let dprkn12 = |f: &dyn Fn(&mut Case)| {
        let mut c = case(|c| c.solver.method = Method::Dprkn12);
        f(&mut c);
        simulate(&c).unwrap_err().to_string()
    };
    assert!(dprkn12(&|c| c.damping_ratio = 0.05).contains("damping"));
    assert!(dprkn12(&|c| c.prestretch_y = Some(1.2)).contains("prestretch_y"));
    assert!(dprkn12(&|c| c.circuit.source_resistance = 1e6).contains("circuit"));
    assert!(dprkn12(&|c| c.material = viscoelastic()).contains("Maxwell"));
}

#[test]
fn auto_runs_dprkn12_where_it_applies_and_dop853_elsewhere_bit_for_bit() {
    // The choice (Case::method) and that the run is the chosen method's, to the bit.
    let forced = |c: &Case, m: Method| Case {
        solver: SolverSettings {
            method: m,
            ..c.solver
        },
        ..c.clone()
    };
    let undamped = [
        case(|_| {}),
        case(|c| c.preload = Preload::Released),
        case(|c| c.drive = Drive::new(Waveform::Square, 1e4, 30.0).unwrap()),
        case(|c| c.lyapunov = LyapunovMode::Estimate),
    ];
    for c in &undamped {
        // The first sample is the initial state itself, as DOP853 reports it.
        let first = |s: &deasim::run::simulate::Simulation| {
            (s.trajectory.lambda[0], s.trajectory.dlambda_dt[0])
        };
        let dop853 = simulate(&forced(c, Method::Dop853)).unwrap();
        assert_eq!(first(&simulate(c).unwrap()), first(&dop853));
        assert_eq!(
            c.solver.method,
            Method::Auto,
            "the baseline's default is auto"
        );
        assert_eq!(c.method(), Method::Dprkn12);
        let (a, b) = (
            simulate(c).unwrap(),
            simulate(&forced(c, Method::Dprkn12)).unwrap(),
        );
        assert_eq!(a.trajectory, b.trajectory);
        assert_eq!(a.indicators, b.indicators);
        assert_eq!(a.stats, b.stats);
        assert_eq!(a.regime, b.regime);
    }
    let others: [(&str, Case); 4] = [
        ("damping", case(|c| c.damping_ratio = 0.05)),
        ("prestretch_y", case(|c| c.prestretch_y = Some(1.2))),
        ("circuit", case(|c| c.circuit.source_resistance = 1e6)),
        ("Maxwell", case(|c| c.material = viscoelastic())),
    ];
    for (name, c) in &others {
        assert_eq!(c.method(), Method::Dop853, "{name}");
        assert!(c.nystrom_obstacle().unwrap().contains(name), "{name}");
        let (a, b) = (
            simulate(c).unwrap(),
            simulate(&forced(c, Method::Dop853)).unwrap(),
        );
        assert_eq!(a.trajectory, b.trajectory, "{name}");
        assert_eq!(a.indicators, b.indicators, "{name}");
        assert_eq!(a.stats, b.stats, "{name}");
    }
    // A forced method is the method, whatever the case.
    for m in [Method::Rk4, Method::Dopri5, Method::Dop853, Method::Dprkn12] {
        assert_eq!(forced(&undamped[0], m).method(), m);
    }
    assert_eq!("auto".parse::<Method>().unwrap(), Method::Auto);
    assert_eq!(" Auto ".parse::<Method>().unwrap(), Method::Auto);
}

#[test]
fn an_absolute_tolerance_means_in_xi_what_it_means_in_lambda() {
    // A small ring (L0 = 5 mm, λp = 2, 1 kV at 0.2 Hz: As ≈ 7e-6) was atol-bound before
    // the rounding floor: its velocity error estimate sits at the noise of the
    // acceleration, and the cost went as 1/atol. ξ̇ = −½m·λ̇ with ½m(λ₀) = ½√(λp⁶ + 2A)
    // ≈ 4 here, so ξ's own atol would be four times tighter than λ's (measured then:
    // 21.7 M evaluations against DOP853's 4.1 M over 15 s); carried over, it costs
    // about DOP853's, and the indicators stay within the rule of DOP853 at rtol 1e-12.
    let base = case(|c| {
        c.geometry = Geometry::new(0.005, 0.001).unwrap();
        c.prestretch = 2.0;
        c.drive = Drive::new(Waveform::Sine, 1e3, 0.2).unwrap();
        c.duration = 2.0;
        c.solver.rtol = 1e-10;
        c.solver.atol = 1e-12;
    });
    let model = base.model().unwrap();
    let form = NystromForm::new(&model).unwrap();
    let a = (0.001f64 / 0.005).powi(2);
    assert_relative_eq!(
        form.absolute_tolerance_scale(),
        0.5 * (2f64.powi(6) + 2.0 * a).sqrt(),
        max_relative = 1e-14
    );
    let with = |m: Method, rtol: f64, atol: f64| {
        let mut c = base.clone();
        (c.solver.method, c.solver.rtol, c.solver.atol) = (m, rtol, atol);
        simulate(&c).unwrap()
    };
    let (rkn, dop) = (
        with(Method::Dprkn12, 1e-10, 1e-12),
        with(Method::Dop853, 1e-10, 1e-12),
    );
    let ratio = rkn.stats.rhs_evaluations as f64 / dop.stats.rhs_evaluations as f64;
    assert!(
        ratio < 2.0,
        "DPRKN12 {} against DOP853 {}",
        rkn.stats.rhs_evaluations,
        dop.stats.rhs_evaluations
    );
    let reference = with(Method::Dop853, 1e-12, 1e-14).indicators.unwrap();
    let got = rkn.indicators.unwrap();
    for (x, r) in [
        (got.steady_amplitude, reference.steady_amplitude),
        (got.lambda_max, reference.lambda_max),
        (got.lambda_min, reference.lambda_min),
    ] {
        assert!((x - r).abs() <= 1e-3 * r.abs(), "{x} against {r}");
    }
    println!(
        "small ring over 2 s: DPRKN12 {} evaluations, DOP853 {} ({ratio:.2}); As {:.2e} relative to DOP853 at rtol 1e-12",
        rkn.stats.rhs_evaluations,
        dop.stats.rhs_evaluations,
        (got.steady_amplitude - reference.steady_amplitude).abs() / reference.steady_amplitude
    );
}

#[test]
fn the_rounding_floor_is_the_films_stiffness_and_makes_a_tiny_atol_cost_nothing() {
    // The floor's δf = ωₙ²·ε·ξ₀ is |f_ξ|·ε·ξ at the start: checked against the slope of
    // the film's own ξ̈ there, by a secant over ±1e-7·ξ₀ (dead load: the start is the rest
    // state ωₙ is computed about).
    let base = case(|c| {
        c.geometry = Geometry::new(0.005, 0.0002).unwrap();
        c.prestretch = 2.0;
        c.drive = Drive::new(Waveform::Sine, 1e3, 0.2).unwrap();
        c.duration = 2.0;
        c.solver.method = Method::Dprkn12;
        c.solver.rtol = 1e-12;
    });
    let model = base.model().unwrap();
    let form = NystromForm::new(&model).unwrap().tabulated();
    let xi0 = 2.0;
    let step = 1e-7 * xi0;
    let slope = (form.acceleration(0.0, &[xi0 + step])[0]
        - form.acceleration(0.0, &[xi0 - step])[0])
        / (2.0 * step);
    assert_relative_eq!(
        form.acceleration_rounding(),
        slope.abs() * f64::EPSILON * xi0,
        max_relative = 1e-3
    );
    // A small ring (1 kV at 0.2 Hz on a 5 mm film: 4.4 kHz, As ≈ 2e-4) is noise-bound: at
    // rtol 1e-12 the velocity's error estimate is rounding, and before the floor atol
    // 1e-14 cost 87 times the evaluations of 1e-12 over 15 s, and drifted by 4e-8 in As.
    // Now the two cost the same within a fifth and agree to 1e-9 in every indicator, and
    // with DOP853 at rtol 1e-12 to the 0.1 % rule.
    let with = |m: Method, atol: f64| {
        let mut c = base.clone();
        (c.solver.method, c.solver.atol) = (m, atol);
        simulate(&c).unwrap()
    };
    let (loose, tight) = (with(Method::Dprkn12, 1e-12), with(Method::Dprkn12, 1e-14));
    let (n12, n14) = (loose.stats.rhs_evaluations, tight.stats.rhs_evaluations);
    assert!(5 * n14 <= 6 * n12, "{n14} against {n12}");
    let reference = with(Method::Dop853, 1e-12);
    let (a, b, r) = (
        loose.indicators.unwrap(),
        tight.indicators.unwrap(),
        reference.indicators.unwrap(),
    );
    for (name, x, y, z) in [
        (
            "As",
            a.steady_amplitude,
            b.steady_amplitude,
            r.steady_amplitude,
        ),
        ("λmax", a.lambda_max, b.lambda_max, r.lambda_max),
        ("λmin", a.lambda_min, b.lambda_min, r.lambda_min),
    ] {
        assert!((x - y).abs() <= 1e-9 * y.abs(), "{name}: {x} against {y}");
        assert!(
            (x - z).abs() <= 1e-3 * z.abs(),
            "{name}: {x} against DOP853's {z}"
        );
    }
    println!(
        "small ring over 2 s at rtol 1e-12: {n12} evaluations at atol 1e-12, {n14} at 1e-14 (DOP853 at 1e-12: {}); As {:.2e} apart",
        reference.stats.rhs_evaluations,
        (a.steady_amplitude - b.steady_amplitude).abs() / b.steady_amplitude
    );
}
