//! What a front end should tell the user before a study runs: a cost [`estimate`] of
//! a big plan, and the [`plausibility_warnings`] of its cases (a value that is
//! probably in the wrong unit). The library returns the texts; the front end prints
//! them (the CLI on standard error, `warning: ` before each warning).

use deasim::design::study::{PlannedCase, Study};

/// Right-hand-side evaluations per simulated second of a case: the most over the
/// paper study (dead load ≈ 9.2e4, released ≈ 3.1e5, dop853 at the study tolerances;
/// from the `rhs_evaluations` and `duration_s` columns of its cases.csv). `solver =
/// auto` runs undamped films by DPRKN12 with about half as many, so the estimate is
/// an upper bound for them.
const RHS_PER_SIMULATED_SECOND: f64 = 3.1e5;
/// Seconds of one right-hand-side evaluation on one thread (the paper study: 75e6
/// evaluations in 2.5 s, 256e6 in 8 s, on 2 threads).
const SECONDS_PER_RHS: f64 = 6.5e-8;
/// Seconds of the fixed work of one case on one thread (set-up, output grid,
/// spectrum, indicators): 1200 cases of 50 ms simulated took 0.66 s on 2 threads for
/// 4.5e6 evaluations.
const SECONDS_PER_CASE: f64 = 1e-3;
/// Studies of more cases than this print an estimate of their cost first.
pub const ESTIMATE_ABOVE: usize = 1000;

/// The cost estimate of a big plan ("1200 cases, 2.4 s simulated in all …"), or
/// `None` for a plan of at most [`ESTIMATE_ABOVE`] cases.
pub fn estimate(plan: &[PlannedCase], threads: usize) -> Option<String> {
    if plan.len() <= ESTIMATE_ABOVE {
        return None;
    }
    let simulated: f64 = plan
        .iter()
        .filter_map(|p| p.case.as_ref().ok())
        .map(|c| c.duration)
        .sum();
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    };
    let rhs = simulated * RHS_PER_SIMULATED_SECOND;
    let seconds = (rhs * SECONDS_PER_RHS + plan.len() as f64 * SECONDS_PER_CASE) / threads as f64;
    let wall = if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.0} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    };
    // Five significant digits, no trailing zeros: "126000 s", "7 s", "0.05 s".
    let g = |x: f64| format!("{x:.4e}").parse::<f64>().unwrap_or(x).to_string();
    Some(format!(
        "estimate: {} cases, {} s simulated in all (mean {} s) ≈ up to {rhs:.2e} right-hand-side evaluations, at most about {wall} on {threads} thread{}",
        plan.len(),
        g(simulated),
        g(simulated / plan.len() as f64),
        if threads == 1 { "" } else { "s" },
    ))
}

/// Bytes a study case holds per output point while it runs: its trajectory (time,
/// λ, dλ/dt, voltage), the solver's output states and the spectrum's share
/// (measured: 145 bytes a point for `simulate`, whose folder also hashes its CSV;
/// a study case without `--save-trajectories` keeps about half of that).
pub const BYTES_PER_POINT: f64 = 80.0;
/// Cases a worker thread runs at once (the DOP853 cases go four in lockstep).
pub const CASES_PER_THREAD: f64 = 4.0;

/// The memory of this machine, bytes (`MemTotal` of /proc/meminfo), if known.
pub fn machine_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Refuses a plan whose running cases could not fit in this machine's memory: the
/// largest case's output points × [`BYTES_PER_POINT`], times the cases running at
/// once (`threads` × [`CASES_PER_THREAD`], at most the plan's size), against 80 % of
/// [`machine_memory`]. The bound of one case is its output grid: at most
/// [`deasim::numerics::solver::MAX_OUTPUT_POINTS`] points, about 1.6 GB.
pub fn check_memory(plan: &[PlannedCase], threads: usize) -> crate::Result<()> {
    let Some(memory) = machine_memory() else {
        return Ok(());
    };
    let (points, id) = plan
        .iter()
        .filter_map(|p| {
            let c = p.case.as_ref().ok()?;
            Some(((c.duration / c.output_step).floor() + 1.0, p.id))
        })
        .fold((0.0, 0), |best, x| if x.0 > best.0 { x } else { best });
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    };
    let at_once = (threads as f64 * CASES_PER_THREAD).min(plan.len() as f64);
    let need = points * BYTES_PER_POINT * at_once;
    if need > 0.8 * memory {
        let gb = |b: f64| format!("{:.1} GB", b / 1e9);
        return Err(crate::Error::Input(deasim::Error::invalid(
            "output_step",
            &format!("case {id}'s {points:.3e} output points"),
            &format!(
                "with {} cases running at once ({threads} threads × {CASES_PER_THREAD}), the study would hold about {} of trajectories, more than this machine's {} allows: use fewer --threads, a larger output_step or a shorter duration",
                at_once,
                gb(need),
                gb(memory)
            ),
        )));
    }
    Ok(())
}

/// Cases whose bound T·f*·k ([`deasim::run::work::bound`]) exceeds this many steps are
/// measured by a probe ([`deasim::run::simulate::estimate_work`]) before a study runs.
pub const PROBE_CASES_ABOVE: f64 = 1e8;

/// The cases of a plan that will run long (over [`deasim::run::work::ANNOUNCE_SECONDS`]
/// on one thread), each with its estimate: "case 3 (voltage = 1GV) needs about
/// 1.6e7 solver steps (about 3 min on one thread)". Only cases whose cheap bound is
/// above [`PROBE_CASES_ABOVE`] steps are measured, so an ordinary plan costs no
/// probe; a case past its step budget is not listed (its run refuses it).
pub fn long_cases(plan: &[PlannedCase]) -> Vec<String> {
    plan.iter()
        .take_while(|_| !deasim::base::interrupt::requested())
        .filter_map(|p| {
            let case = p.case.as_ref().ok()?;
            let ring = deasim::run::work::bound(case).ok()?.err()?;
            if case.duration * ring * deasim::run::work::STEPS_PER_RING <= PROBE_CASES_ABOVE {
                return None;
            }
            let w = deasim::run::simulate::estimate_work(case).ok()?;
            (w.worth_announcing() && w.steps <= case.solver.max_steps as f64)
                .then(|| format!("case {} needs {}", p.id, w.describe()))
        })
        .collect()
}

/// The plausibility warnings of a study's cases ([`deasim::run::case::plausibility`]),
/// each once with the cases it concerns; the unit suggestion only for a value the
/// study gives as a plain number.
pub fn plausibility_warnings(study: &Study, plan: &[PlannedCase]) -> Vec<String> {
    use deasim::run::case::{canonical_key, RawValue};
    let mut seen: Vec<(String, Vec<usize>)> = Vec::new();
    for p in plan
        .iter()
        .take_while(|_| !deasim::base::interrupt::requested())
    {
        let Ok(case) = &p.case else { continue };
        for w in deasim::run::case::plausibility(case) {
            let given = |key: &str| {
                p.overrides
                    .iter()
                    .chain(&study.baseline)
                    .find(|(k, _)| canonical_key(k) == key)
                    .cloned()
            };
            // Told in the terms the study gave the value in.
            let mut w = match deasim::run::case::keys::film_key(w.key) {
                Some(film) if given(film).is_some() => w.in_film_terms(),
                _ => w,
            };
            let plain = given(w.key).is_some_and(|(_, v)| matches!(v, RawValue::Number(_)));
            if !plain {
                w.suggestion = None;
            }
            let text = w.to_string();
            match seen.iter_mut().find(|(t, _)| *t == text) {
                Some((_, ids)) => ids.push(p.id),
                None => seen.push((text, vec![p.id])),
            }
        }
    }
    seen.into_iter()
        .map(|(text, ids)| {
            let shown: Vec<String> = ids.iter().take(8).map(|i| i.to_string()).collect();
            let more = if ids.len() > 8 {
                format!(" and {} more", ids.len() - 8)
            } else {
                String::new()
            };
            format!(
                "{text} (case{} {}{more})",
                if ids.len() == 1 { "" } else { "s" },
                shown.join(", ")
            )
        })
        .collect()
}
