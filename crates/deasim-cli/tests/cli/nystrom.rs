//! `--solver dprkn12` end to end: the film integrated in its constant-mass coordinate
//! reports what DOP853 reports (indicators.json), and the refusals name the reason;
//! the default `--solver auto` runs it where it applies and says so.

use serde_json::Value;

use crate::common::*;

fn indicators(dir: &std::path::Path, out: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join(out).join("indicators.json")).unwrap())
        .unwrap()
}

#[test]
fn dprkn12_reports_what_dop853_reports() {
    let dir = scratch("nystrom");
    for (solver, out) in [("dop853", "a"), ("dprkn12", "b")] {
        let o = deasim(
            &[
                "simulate",
                "--duration",
                "1",
                "--solver",
                solver,
                "--out",
                out,
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stdout(&o).contains(solver), "{}", stdout(&o));
    }
    let (a, b) = (indicators(&dir, "a"), indicators(&dir, "b"));
    for key in ["steady_amplitude", "lambda_max", "lambda_min"] {
        let (x, y) = (a[key].as_f64().unwrap(), b[key].as_f64().unwrap());
        assert!((x - y).abs() <= 1e-8 * x.abs(), "{key}: {x} {y}");
    }
    assert_eq!(
        a["indicators"]["settling_time"],
        b["indicators"]["settling_time"]
    );
}

#[test]
fn dprkn12_is_refused_for_a_damped_film_and_dprkn8_is_not_a_dea_solver() {
    let dir = scratch("nystrom-refused");
    let o = deasim(
        &[
            "simulate",
            "--solver",
            "dprkn12",
            "--damping-ratio",
            "0.05",
            "--out",
            "x",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("damping: use dop853, or auto"),
        "{}",
        stderr(&o)
    );
    let o = deasim(&["simulate", "--solver", "dprkn8", "--out", "x"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("dprkn12"), "{}", stderr(&o));
}

#[test]
fn auto_is_the_default_and_names_the_method_it_chose() {
    let dir = scratch("nystrom-auto");
    let run = |args: &[&str], out: &str| {
        let mut all = vec![
            "simulate",
            "--duration",
            "0.5",
            "--lyapunov",
            "off",
            "--out",
            out,
        ];
        all.extend_from_slice(args);
        let o = deasim(&all, &dir);
        assert!(o.status.success(), "{}", stderr(&o));
        (stdout(&o), indicators(&dir, out))
    };
    let (text, ind) = run(&[], "default");
    assert!(
        text.contains("dprkn12 (rtol 1e-11, atol 1e-13, chosen automatically)"),
        "{text}"
    );
    assert_eq!(
        ind["case"]["solver"], "dprkn12",
        "indicators.json names the method that ran"
    );
    let (text, forced) = run(&["--solver", "dprkn12"], "forced");
    assert!(text.contains("dprkn12 (rtol 1e-11, atol 1e-13)"), "{text}");
    assert_eq!(
        ind["steady_amplitude"], forced["steady_amplitude"],
        "the same run"
    );
    assert_eq!(ind["solver_stats"], forced["solver_stats"]);
    let (text, ind) = run(&["--solver", "auto", "--damping-ratio", "0.05"], "damped");
    assert!(
        text.contains("dop853 (rtol 1e-11, atol 1e-13, chosen automatically)"),
        "{text}"
    );
    assert_eq!(ind["case"]["solver"], "dop853");
    let o = deasim(&["simulate", "--solver", "fast", "--out", "x"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("expected one of auto, rk4"),
        "{}",
        stderr(&o)
    );
}
