//! `deasim optimize`: the Pareto front of a design problem (the library's
//! [`deasim::design::optimize`]) by NSGA-II, run generation by generation through the study
//! engine ([`deasim_study::optimize_files`]), with its figure.

use crate::terminal::{interrupted, on_bar, progress_bar, si, stop_flag};
use anyhow::Result;
use clap::Args;
use deasim::design::optimize::Problem;
use deasim::design::sensitivity::Factor;
use deasim_study::folder::{IfExists, ResultDir};
use deasim_study::optimize_files::{run_optimize, EvaluatedDesign, OptimizeRun, OptimizeSettings};
use deasim_study::run::Start;
use std::fmt::Write;
use std::path::PathBuf;

/// `deasim optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// The optimisation file (TOML: [baseline], [optimize] objectives, constraints,
    /// population, generations, seed; [vary] ranges and lists).
    file: PathBuf,
    /// Case flags: set on top of the file's `[baseline]` for every design (as they
    /// override a study's); a flag for a key the problem varies is refused.
    #[command(flatten)]
    case: crate::args::CaseFlags,
    /// Output folder for optimize.json, evaluations.csv, pareto.csv, cases.csv.
    #[arg(long, default_value = "out/optimize")]
    out: PathBuf,
    /// Worker threads (0: all cores). Results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Continue an interrupted optimisation in --out: the journaled generations are
    /// re-told (exact replay) and only the missing cases run.
    #[arg(long, conflicts_with = "force")]
    resume: bool,
    /// Start over in a non-empty --out (removes only files deasim wrote).
    #[arg(long)]
    force: bool,
    /// Also draw figures/pareto (2 objectives: every evaluation and the front; 3 or
    /// more: the front in parallel coordinates).
    #[arg(long)]
    plot: bool,
    /// Also write --out/report/index.html: the problem, the front's figure and
    /// pareto.csv (implies --plot).
    #[arg(long)]
    report: bool,
    /// The most evaluations (population × generations) to run: a larger problem is
    /// refused before it starts.
    #[arg(long, default_value_t = deasim::design::study::DEFAULT_MAX_CASES)]
    max_cases: usize,
    /// Image format of the figure: svg, png or both (SVG is always written).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    format: deasim_plot::plot::Format,
}

/// Checks the problem, runs it into its folder, prints the front.
pub fn run(args: &OptimizeArgs) -> Result<()> {
    deasim_study::source::check_threads(args.threads)?;
    let mut problem = Problem::from_toml_file(&args.file)?;
    deasim_study::optimize_files::apply_case_settings(&mut problem, &args.case.pairs())?;
    problem.check_size(args.max_cases)?;
    let rd = ResultDir::open(
        &args.out,
        IfExists::from_flags(args.resume, args.force),
        deasim_study::folder::Writer::Optimize,
    )?;
    let start = if args.resume && rd.had_files() {
        Start::Resume
    } else {
        Start::Fresh
    };
    let total = problem.population * problem.generations;
    let bar = progress_bar(
        total,
        &format!("optimize '{}'", problem.study.name),
        args.quiet,
    );
    let progress = on_bar(&bar);
    let started = std::time::Instant::now();
    let run = run_optimize(
        &problem,
        &args.out,
        start,
        &OptimizeSettings {
            threads: args.threads,
            stop: stop_flag(),
            progress: &progress,
            max_cases: args.max_cases,
        },
    );
    bar.finish_and_clear();
    let mut run = run.map_err(interrupted)?;
    if args.plot || args.report {
        run.files.extend(deasim_plot::figures::pareto_figure(
            &args.out,
            args.format.with_svg(),
        )?);
    }
    if args.report {
        let (path, _) = deasim_plot::report::write_report(
            &args.out,
            &format!("deasim optimize — {}", problem.study.name),
            None,
            &[deasim_plot::report::ReportStudy {
                heading: problem.study.name.clone(),
                dir: args.out.clone(),
            }],
        )?;
        run.files.push(path);
    }
    rd.finish()?;
    print!(
        "{}",
        report(&problem, &run, started.elapsed().as_secs_f64())
    );
    for f in &run.files {
        println!("  wrote {}", f.display());
    }
    Ok(())
}

/// A number for the table: six significant digits, in exponent form when small
/// or large.
fn num(x: f64) -> String {
    if !x.is_finite() {
        "—".into()
    } else if x == 0.0 || (1e-3..1e5).contains(&x.abs()) {
        format!("{:.6}", x)
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        format!("{x:.4e}")
    }
}

/// A factor's value for the table, with its unit.
fn value(problem: &Problem, i: usize, e: &EvaluatedDesign) -> String {
    match &problem.factors[i] {
        Factor::Range { key, .. } => {
            let unit = deasim::run::case::keys::find(key).map_or("—", |k| k.unit);
            if unit == "—" {
                num(e.x[i])
            } else {
                si(e.x[i], unit)
            }
        }
        Factor::Levels { values, .. } => match &values[e.x[i] as usize] {
            deasim::run::case::RawValue::Number(x) => num(*x),
            deasim::run::case::RawValue::Text(s) => s.clone(),
        },
    }
}

/// The summary: counts, then the front's best few by each objective.
fn report(problem: &Problem, run: &OptimizeRun, seconds: f64) -> String {
    let mut s = String::new();
    let n = run.evaluations.len();
    let feasible = run
        .evaluations
        .iter()
        .filter(|e| e.scored.evaluation.is_feasible())
        .count();
    let failed = run
        .evaluations
        .iter()
        .filter(|e| e.scored.evaluation.is_failed())
        .count();
    let _ = writeln!(
        s,
        "optimize '{}': {} × {} = {n} evaluations{} in {seconds:.1} s; {feasible} feasible, {failed} failed (invalid, not ok or chaotic)",
        problem.study.name,
        problem.generations,
        problem.population,
        if run.resumed > 0 {
            format!(" ({} from the journal)", run.resumed)
        } else {
            String::new()
        },
    );
    let objectives: Vec<String> = problem.objectives.iter().map(|o| o.text()).collect();
    let _ = writeln!(
        s,
        "  Pareto front: {} non-dominated feasible design{} of {}",
        run.front.len(),
        if run.front.len() == 1 { "" } else { "s" },
        objectives.join(", ")
    );
    if run.front.is_empty() {
        let _ = writeln!(
            s,
            "  no feasible design: loosen the constraints or widen the ranges (see evaluations.csv)"
        );
        return s;
    }
    // The best few by each objective, best first, objective by objective.
    const BEST: usize = 3;
    let mut rows: Vec<usize> = Vec::new();
    for (k, o) in problem.objectives.iter().enumerate() {
        let mut by: Vec<usize> = run.front.clone();
        by.sort_by(|&a, &b| {
            let f = |i: usize| o.minimised(run.evaluations[i].scored.objectives[k]);
            f(a).total_cmp(&f(b)).then(a.cmp(&b))
        });
        for i in by.into_iter().take(BEST) {
            if !rows.contains(&i) {
                rows.push(i);
            }
        }
    }
    let mut head: Vec<String> = vec!["gen".into()];
    head.extend(problem.factors.iter().map(|f| f.key().to_string()));
    head.extend(problem.objectives.iter().map(|o| o.name.clone()));
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|&i| {
            let e = &run.evaluations[i];
            let mut r = vec![e.generation.to_string()];
            r.extend((0..problem.factors.len()).map(|j| value(problem, j, e)));
            r.extend(e.scored.objectives.iter().map(|&y| num(y)));
            r
        })
        .collect();
    let widths: Vec<usize> = (0..head.len())
        .map(|c| {
            cells
                .iter()
                .map(|r| r[c].chars().count())
                .chain([head[c].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |r: &[String]| -> String {
        let parts: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:>w$}", w = *w))
            .collect();
        format!("  {}", parts.join("  "))
    };
    if run.front.len() == 1 {
        let _ = writeln!(s, "  the front's one design:");
    } else {
        let _ = writeln!(
            s,
            "  the best {} by each objective, best first{}:",
            BEST.min(run.front.len()),
            if rows.len() < run.front.len() {
                format!(" ({} of the front; all in pareto.csv)", rows.len())
            } else {
                String::new()
            }
        );
    }
    let _ = writeln!(s, "{}", line(&head));
    for r in &cells {
        let _ = writeln!(s, "{}", line(r));
    }
    s
}
