//! Benchmarks of the paper's baseline run (VHB4910, λp = 1.6, 10 kV, 10 Hz sine,
//! dead load, 5 s) and of one right-hand-side evaluation.
//!
//! `cargo bench -p deasim --bench baseline`. Targets (issue 2): RK4 at Δt = 1e-5
//! (500,000 steps, 2,000,000 evaluations) at ≤ 40 ns per evaluation, and DOP853 at
//! rtol 1e-8 under 10 ms.

use criterion::{criterion_group, criterion_main, Criterion};
use deasim::numerics::solver::{solve, Method, OdeSystem, OutputGrid, SolverSettings};
use deasim::run::case::Case;
use deasim::run::simulate::simulate;
use std::hint::black_box;

fn settings(method: Method) -> SolverSettings {
    SolverSettings {
        method,
        dt: 1e-5,
        rtol: 1e-8,
        atol: 1e-10,
        ..SolverSettings::default()
    }
}

fn bench(c: &mut Criterion) {
    let case = Case::paper_baseline();
    let model = case.model().unwrap();
    let grid = OutputGrid::covering(case.duration, case.output_step).unwrap();

    let mut g = c.benchmark_group("baseline_5s");
    g.sample_size(20);
    for method in [Method::Rk4, Method::Dop853, Method::Dopri5] {
        let s = settings(method);
        g.bench_function(format!("solve_{method}"), |b| {
            b.iter(|| {
                solve(
                    black_box(&model),
                    model.initial_state(),
                    case.duration,
                    grid,
                    &s,
                )
                .unwrap()
            })
        });
    }
    let mut full = case.clone();
    full.solver = settings(Method::Dop853);
    g.bench_function("simulate_dop853_with_indicators_and_spectrum", |b| {
        b.iter(|| simulate(black_box(&full)).unwrap())
    });
    g.finish();

    let piece = model.piece(0.01);
    c.bench_function("rhs_evaluation", |b| {
        let mut y = [0.39, 0.1];
        b.iter(|| {
            y[0] = black_box(y[0]);
            model.rhs(black_box(0.0123), &y, piece)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
