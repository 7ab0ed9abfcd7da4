//! Sweep benchmarks (issue 13), each reported as a ratio to the C reference loop
//! measured in the same run, since machines are noisy.
//!
//! `cargo bench -p deasim --bench sweep`. The reference is `benches/c/rk4.c`: the
//! paper's baseline run by classical RK4 at Δt = 1e-5 s (2,000,000 evaluations of
//! Eq. (19), one log and one exp per Ogden term), built here with `$CC` (default `cc`)
//! at -O3. The benchmarks:
//!
//! - `c_rk4_baseline`: that loop;
//! - `released_case`: one costly case of the released paper study (L₀ = 5 mm,
//!   λₚ = 2, 10 kV, 10 Hz, 5 s, at the studies' tolerances, `solver = auto`: DPRKN12);
//! - `released_case_pair`: the same case and its λₚ = 1.9 neighbour, both forced to
//!   DOP853, in lockstep on one thread (`simulate_pair`);
//! - `released_case_dop853`, `released_case_dprkn12_xi`: that case's integration alone
//!   (no indicators, 11 output points), DOP853 in λ at the studies' tolerances
//!   against DPRKN12 in the constant-mass coordinate ξ ([`deasim::physics::constant_mass`],
//!   both interpolated) at rtol 1e-9, which is at least as accurate there (checked
//!   and printed before the measurements, against DOP853 at rtol 1e-13);
//! - `paper_released_study`: the 151 cases of `deasim study paper --preload released`;
//! - `table_a1_corners`: the 2⁷ = 128 corners of Table A1 (dead load);
//! - `paper_released_study_dop853`, `table_a1_corners_dop853`: the same with every
//!   case forced to DOP853 (the default before `solver = auto`), for the share of the
//!   Nyström method;
//! - `paper_released_study_regime`, `table_a1_corners_regime`: the same studies with
//!   the regime analysis every study makes by default (`lyapunov = estimate`: for
//!   these undamped films the separation carried along each DPRKN12 run, at its
//!   tolerances; their evaluations add only the probes'); the others run with
//!   `lyapunov = off`, to measure the integrations alone as issue 13 defines them.
//!
//! Studies run on all cores through [`deasim::design::study::run`], as the CLI runs them.
//! After the measurements a table lists each one's mean time, its ratio to the C
//! loop and its right-hand-side evaluations.

use criterion::Criterion;
use deasim::design::study::{self, PlannedCase, Study};
use deasim::numerics::solver::nystrom::{
    solve_second_order, DenseOutput, NystromMethod, NystromSettings,
};
use deasim::numerics::solver::{solve, Method, OutputGrid, SolverSettings};
use deasim::physics::constant_mass::NystromForm;
use deasim::physics::model::{DeaModel, Geometry, Preload};
use deasim::run::case::Case;
use deasim::run::dynamics::DynamicModel;
use deasim::run::regime::LyapunovMode;
use deasim::run::simulate::{simulate, simulate_pair};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

/// The corners of Table A1 (the study file of issue 13).
const CORNERS: &str = r#"
name = "Table A1 corners"
[baseline]
preload = "dead-load"
[vary]
mode = "factorial"
length = ["5mm", "40mm"]
thickness = ["0.2mm", "1.0mm"]
voltage = ["1kV", "10kV"]
waveform = ["sine", "square"]
frequency = ["0.2Hz", "30Hz"]
material = ["VHB4910", "PDMS-SC2"]
prestretch = [1.2, 2.0]
"#;

/// Builds the C reference loop into the target directory; `None` (with a note) when
/// no C compiler is found.
fn c_reference() -> Option<PathBuf> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/c/rk4.c");
    let out_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    let bin = out_dir.join("rk4-reference");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(&cc)
        .args(["-O3", "-o"])
        .arg(&bin)
        .arg(&src)
        .arg("-lm")
        .status();
    match built {
        Ok(s) if s.success() => Some(bin),
        other => {
            eprintln!(
                "no C reference: `{cc} -O3 {}` failed ({other:?})",
                src.display()
            );
            None
        }
    }
}

/// Runs the C loop `repeats` times; the total of its own timings.
fn run_c(bin: &Path, repeats: u64) -> Duration {
    let out = Command::new(bin)
        .arg(repeats.to_string())
        .output()
        .expect("the C reference runs");
    let text = String::from_utf8_lossy(&out.stdout);
    let total: f64 = text
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("the C reference prints its times");
    Duration::from_secs_f64(total)
}

fn released_case(prestretch: f64) -> Case {
    let mut case = Case::paper_baseline();
    case.preload = Preload::Released;
    case.prestretch = prestretch;
    case.geometry = Geometry::new(0.005, 0.001).expect("valid geometry");
    case.solver.rtol = study::STUDY_RTOL;
    case.solver.atol = study::STUDY_ATOL;
    case.lyapunov = LyapunovMode::Off;
    case
}

fn plan(study: &Study) -> Vec<PlannedCase> {
    study.plan().expect("the study plans")
}

/// `cases` with every case forced to `method`.
fn forced(mut cases: Vec<PlannedCase>, method: Method) -> Vec<PlannedCase> {
    for p in &mut cases {
        if let Ok(c) = &mut p.case {
            c.solver.method = method;
        }
    }
    cases
}

/// `cases` with the regime analysis off.
fn without_regime(mut cases: Vec<PlannedCase>) -> Vec<PlannedCase> {
    for p in &mut cases {
        if let Ok(c) = &mut p.case {
            c.lyapunov = LyapunovMode::Off;
        }
    }
    cases
}

/// The evaluations of the regime analyses of `outcomes`.
fn regime_evaluations(outcomes: &[study::CaseOutcome]) -> u64 {
    outcomes
        .iter()
        .filter_map(|o| o.simulation.as_ref()?.regime.as_ref())
        .map(|r| r.stats.rhs_evaluations)
        .sum()
}

fn run_study(cases: &[PlannedCase]) -> Vec<study::CaseOutcome> {
    study::run(cases, 0, &|_| false, &|_| ()).expect("the study runs")
}

fn evaluations(outcomes: &[study::CaseOutcome]) -> u64 {
    outcomes
        .iter()
        .filter_map(|o| o.simulation.as_ref())
        .map(|s| s.stats.rhs_evaluations)
        .sum()
}

fn main() {
    let mut c = Criterion::default()
        .configure_from_args()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    let reference = c_reference();
    let released_regime = plan(&Study::paper(Preload::Released));
    let corners_regime =
        plan(&Study::from_toml_str(CORNERS, Path::new("corners.toml")).expect("the corners parse"));
    let released = without_regime(released_regime.clone());
    let corners = without_regime(corners_regime.clone());
    let released_dop853 = forced(released.clone(), Method::Dop853);
    let corners_dop853 = forced(corners.clone(), Method::Dop853);
    let (one, two) = (released_case(2.0), released_case(1.9));
    let dop853_case = |c: &Case| Case {
        solver: SolverSettings {
            method: Method::Dop853,
            ..c.solver
        },
        ..c.clone()
    };
    let (one_dop853, two_dop853) = (dop853_case(&one), dop853_case(&two));
    let mut evals: Vec<(&str, u64)> = vec![("c_rk4_baseline", 2_000_000)];
    let evaluations_of = |c: &Case| simulate(c).expect("runs").stats.rhs_evaluations;
    evals.push(("released_case", evaluations_of(&one)));
    evals.push((
        "released_case_pair",
        evaluations_of(&one_dop853) + evaluations_of(&two_dop853),
    ));

    // One case's integration alone, in λ and in ξ, at equal or better error.
    let model = <DeaModel as DynamicModel<2>>::from_case(&one)
        .expect("the case builds")
        .tabulated();
    let form = NystromForm::new(&model)
        .expect("undamped elastic")
        .tabulated();
    let grid = OutputGrid::covering(one.duration, one.duration / 10.0).expect("grid");
    let rkn = NystromSettings {
        dense: DenseOutput::Restep,
        ..NystromSettings::adaptive(NystromMethod::Dprkn12, 1e-9, 1e-11)
    };
    let run_dop853 = |settings: &SolverSettings| {
        solve(&model, model.initial_state(), one.duration, grid, settings).expect("runs")
    };
    let run_dprkn12 = || {
        let [q0, v0] = form.initial_state();
        solve_second_order(&form, [q0], [v0], one.duration, grid, &rkn).expect("runs")
    };
    {
        let reference = run_dop853(&SolverSettings {
            rtol: 1e-13,
            atol: 1e-15,
            ..one.solver
        });
        let (a, b) = (run_dop853(&one_dop853.solver), run_dprkn12());
        let error_a = a
            .states
            .iter()
            .zip(&reference.states)
            .map(|(x, r)| (x[0] - r[0]).abs())
            .fold(0.0, f64::max);
        let error_b = b
            .positions
            .iter()
            .zip(&reference.states)
            .map(|(x, r)| (form.stretch(x[0]) - r[0]).abs())
            .fold(0.0, f64::max);
        println!("released case over {} s, max |λ − λ(rtol 1e-13)| on 11 points: DOP853 {error_a:.1e} ({} evaluations), DPRKN12 in ξ {error_b:.1e} ({} evaluations)", one.duration, a.stats.rhs_evaluations, b.stats.rhs_evaluations);
        evals.push(("released_case_dop853", a.stats.rhs_evaluations));
        evals.push(("released_case_dprkn12_xi", b.stats.rhs_evaluations));
    }

    let mut g = c.benchmark_group("sweep");
    if let Some(bin) = &reference {
        g.bench_function("c_rk4_baseline", |b| b.iter_custom(|n| run_c(bin, n)));
    }
    g.bench_function("released_case", |b| {
        b.iter(|| simulate(black_box(&one)).expect("runs"))
    });
    g.bench_function("released_case_pair", |b| {
        b.iter(|| simulate_pair(black_box(&one_dop853), black_box(&two_dop853)))
    });
    g.bench_function("released_case_dop853", |b| {
        b.iter(|| run_dop853(black_box(&one_dop853.solver)))
    });
    g.bench_function("released_case_dprkn12_xi", |b| b.iter(run_dprkn12));
    for (id, cases) in [
        ("paper_released_study", &released),
        ("paper_released_study_dop853", &released_dop853),
        ("table_a1_corners", &corners),
        ("table_a1_corners_dop853", &corners_dop853),
    ] {
        let mut counts = Vec::new();
        g.bench_function(id, |b| {
            b.iter(|| counts.push(evaluations(&run_study(black_box(cases)))))
        });
        evals.push((id, counts[0]));
    }
    for (id, cases) in [
        ("paper_released_study_regime", &released_regime),
        ("table_a1_corners_regime", &corners_regime),
    ] {
        let mut counts = Vec::new();
        g.bench_function(id, |b| {
            b.iter(|| {
                let out = run_study(black_box(cases));
                counts.push(evaluations(&out) + regime_evaluations(&out));
            })
        });
        evals.push((id, counts[0]));
    }
    g.finish();
    c.final_summary();
    report(&evals, reference.is_some());
}

/// Criterion's mean of a benchmark of the group `sweep`, s.
fn mean_seconds(id: &str) -> Option<f64> {
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    let text =
        std::fs::read_to_string(dir.join(format!("criterion/sweep/{id}/new/estimates.json")))
            .ok()?;
    // {"mean":{"confidence_interval":{...},"point_estimate":<ns>,...
    let mean = text.split("\"mean\"").nth(1)?;
    let value = mean.split("\"point_estimate\":").nth(1)?;
    let end = value.find([',', '}'])?;
    value[..end].trim().parse::<f64>().ok().map(|ns| ns * 1e-9)
}

fn report(evals: &[(&str, u64)], with_reference: bool) {
    let c = if with_reference {
        mean_seconds("c_rk4_baseline")
    } else {
        None
    };
    println!(
        "\n{:<28} {:>12} {:>14} {:>16} {:>10}",
        "benchmark", "mean (s)", "evaluations", "ns/evaluation", "× C loop"
    );
    for (id, n) in evals {
        let Some(t) = mean_seconds(id) else { continue };
        let ratio = c.map_or("—".to_string(), |c| format!("{:.1}", t / c));
        println!(
            "{id:<28} {t:>12.4} {n:>14} {:>16.1} {ratio:>10}",
            t * 1e9 / *n as f64
        );
    }
    println!(
        "(studies run on {} threads; ns/evaluation is wall time per evaluation; the _regime rows count the regime analysis' evaluations too: carried along a DPRKN12 run, only its probes')",
        rayon::current_num_threads()
    );
}
