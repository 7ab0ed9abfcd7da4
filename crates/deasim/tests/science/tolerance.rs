//! The studies' default tolerances (rtol = `STUDY_RTOL`, atol = `STUDY_ATOL`) keep
//! every indicator within 0.1 % of the same case at rtol = 1e-12, atol = 1e-14 (what
//! `deasim study FILE --rtol 1e-12 --atol 1e-14` runs), with Ts identical: checked
//! here on a subset of Table A1's corners and of the released paper study that spans
//! square and sine drives, 0.2–30 Hz, thin and thick films, L₀ = 5 and 40 mm, both
//! materials and both preloads, and a small ring bound by rounding (the whole studies:
//! benchmark report, "Sweeps").
//!
//! The studies' cases run by `solver = auto` (DPRKN12 for these undamped films); the
//! reference is DOP853 at rtol = 1e-12, another method, so the check is also one of
//! the automatic choice against an independent solver.
//!
//! The overshoot Mp is a percentage that is often near 0: it is compared to 0.1 % of
//! max(Mp, 1 percentage point), i.e. to 1e-3 percentage points below 1 %.

use deasim::design::study::{STUDY_ATOL, STUDY_RTOL};
use deasim::numerics::solver::Method;
use deasim::run::case::Case;
use deasim::run::case::{CaseBuilder, RawValue};
use deasim::run::simulate::simulate;

fn case(pairs: &[(&str, &str)]) -> Case {
    let mut b = CaseBuilder::new();
    for (k, v) in pairs {
        b.set(k, &RawValue::Text(v.to_string()), None).unwrap();
    }
    b.build().unwrap()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn study_tolerances_keep_every_indicator_within_a_tenth_of_a_percent() {
    let corner = |l: &str, h: &str, v: &str, w: &str, f: &str, m: &str, p: &str| {
        case(&[
            ("preload", "dead-load"),
            ("length", l),
            ("thickness", h),
            ("voltage", v),
            ("waveform", w),
            ("frequency", f),
            ("material", m),
            ("prestretch", p),
        ])
    };
    let released = |h: &str, w: &str, p: &str| {
        case(&[
            ("preload", "released"),
            ("thickness", h),
            ("waveform", w),
            ("prestretch", p),
        ])
    };
    let cases = [
        corner("40mm", "1mm", "10kV", "square", "30Hz", "PDMS-SC2", "1.2"),
        corner("40mm", "1mm", "1kV", "sine", "0.2Hz", "PDMS-SC2", "2.0"),
        corner("40mm", "0.2mm", "10kV", "sine", "30Hz", "PDMS-SC2", "2.0"),
        corner("5mm", "0.2mm", "1kV", "sine", "30Hz", "PDMS-SC2", "1.2"),
        // A small ring whose error estimates sit at rounding noise: before the rounding
        // floor its DOP853 reference cost 440 M evaluations (the benchmark report, "The rounding floor").
        corner("5mm", "1mm", "1kV", "sine", "0.2Hz", "VHB4910", "2.0"),
        released("1mm", "sine", "1.0"),
        released("0.2mm", "sine", "1.4"),
        released("1mm", "square", "1.6"),
    ];
    for base in cases {
        let mut loose = base.clone();
        (loose.solver.rtol, loose.solver.atol) = (STUDY_RTOL, STUDY_ATOL);
        assert_eq!(loose.method(), Method::Dprkn12, "auto chooses DPRKN12");
        let mut tight = base.clone();
        (tight.solver.rtol, tight.solver.atol) = (1e-12, 1e-14);
        tight.solver.method = Method::Dop853;
        let (a, b) = (simulate(&loose).unwrap(), simulate(&tight).unwrap());
        let (ia, ib) = (a.indicators.unwrap(), b.indicators.unwrap());
        let what = format!(
            "L0 {} H0 {} V0 {} {} {} Hz {} λp {} {}",
            base.geometry.half_length(),
            base.geometry.half_thickness(),
            base.drive.amplitude(),
            base.drive.waveform(),
            base.drive.frequency(),
            base.material.name(),
            base.prestretch,
            base.preload
        );
        for (name, x, y) in [
            ("As", ia.steady_amplitude, ib.steady_amplitude),
            ("λmax", ia.lambda_max, ib.lambda_max),
            ("λmin", ia.lambda_min, ib.lambda_min),
        ] {
            assert!(relative(x, y) <= 1e-3, "{what}: {name} {x} vs {y}");
        }
        let (ma, mb) = (ia.overshoot_percent.unwrap(), ib.overshoot_percent.unwrap());
        assert!(
            (ma - mb).abs() <= 1e-3 * mb.abs().max(1.0),
            "{what}: Mp {ma} vs {mb}"
        );
        assert_eq!(ia.settling_time, ib.settling_time, "{what}: Ts");
        let (fa, fb) = (
            a.dominant.unwrap().frequency_hz,
            b.dominant.unwrap().frequency_hz,
        );
        assert!(
            relative(fa, fb) <= 1e-3,
            "{what}: dominant frequency {fa} vs {fb}"
        );
    }
}
