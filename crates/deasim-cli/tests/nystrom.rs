//! `--solver dprkn12` end to end: the film integrated in its constant-mass coordinate
//! reports what DOP853 reports (indicators.json), and the refusals name the reason.

use serde_json::Value;
mod common;

use common::*;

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
    assert!(stderr(&o).contains("damping: use dop853"), "{}", stderr(&o));
    let o = deasim(&["simulate", "--solver", "dprkn8", "--out", "x"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("dprkn12"), "{}", stderr(&o));
}
