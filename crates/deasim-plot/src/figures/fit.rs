//! The fit of a hyperelastic law by `deasim fit`, drawn from its two files:
//! `NAME.fit.csv` (each measured point with the fitted law's stress there and the
//! relative residual) and `NAME.fit_curve.csv` (the fitted law in every loading mode,
//! measured or not). One column per mode: nominal stress against stretch λ above
//! (data as markers, the law as a line, dashed where it is a prediction without
//! data), the relative residual in % below.

use super::read::{read_fit_curve, read_fit_points, FitCurvePoint, FitPoint, FIT_MODES};
use crate::plot::{Figure, Format, Lines, Panel, Series, Style, Table};
use crate::Result;
use std::path::{Path, PathBuf};

/// Palette index of the measured points.
const DATA_COLOR: usize = 0;
/// Palette index of the fitted law.
const FIT_COLOR: usize = 1;
/// Palette index of the zero line of the residuals (grey).
const ZERO_COLOR: usize = 7;

/// The fit of `deasim fit` as NAME.fit.svg (and/or .png) next to `points`
/// (NAME.fit.csv), from `points` and `curve` (NAME.fit_curve.csv): one column per
/// loading mode found in either file, nominal stress against λ above (data as
/// markers, the fitted law as a line, dashed and noted "prediction (no data)" in a
/// mode it was not fitted to), the relative residual model/data − 1 in % below.
/// Stresses are in kPa, or in MPa when any exceeds 1 MPa. The law is named by
/// `title`.
pub fn fit_figure(
    points: &Path,
    curve: &Path,
    title: &str,
    format: Format,
) -> Result<Vec<PathBuf>> {
    let pts = read_fit_points(points)?;
    let law = read_fit_curve(curve)?;
    let modes: Vec<&str> = FIT_MODES
        .into_iter()
        .filter(|m| pts.iter().any(|p| p.mode == *m) || law.iter().any(|c| c.mode == *m))
        .collect();
    if modes.is_empty() {
        return Err(deasim::Error::invalid(
            "fit figure",
            &points.display().to_string(),
            &format!(
                "neither it nor {} has a row: nothing to draw",
                curve.display()
            ),
        )
        .into());
    }
    // Fitted to data: points of the mode, or the curve file says so.
    let measured =
        |m: &str| pts.iter().any(|p| p.mode == m) || law.iter().any(|c| c.mode == m && c.has_data);
    let peak = pts
        .iter()
        .flat_map(|p| [p.data_pa, p.model_pa])
        .chain(law.iter().map(|c| c.model_pa))
        .filter(|v| v.is_finite())
        .fold(0.0, |a: f64, v| a.max(v.abs()));
    let (scale, unit) = if peak >= 1e6 {
        (1e-6, "MPa")
    } else {
        (1e-3, "kPa")
    };
    let stretches = pts
        .iter()
        .map(|p| p.stretch)
        .chain(law.iter().map(|c| c.stretch))
        .filter(|v| v.is_finite());
    let (lo, hi) = stretches.fold((1.0f64, 1.0f64), |(a, b), v| (a.min(v), b.max(v)));
    // A little room left of the first stretch, so that its marker clears the axis.
    let x_range = (hi > lo).then_some((lo - 0.02 * (hi - lo), hi));
    // The one legend: in the first measured mode's stress panel.
    let legend_mode = modes.iter().copied().find(|m| measured(m));
    let any_prediction = modes.iter().any(|m| !measured(m));

    let mut top = Vec::new();
    let mut bottom = Vec::new();
    for &mode in &modes {
        let with_data = measured(mode);
        let legend = legend_mode == Some(mode);
        let name = mode.replace('-', " ");
        let mode_pts: Vec<&FitPoint> = pts.iter().filter(|p| p.mode == mode).collect();
        let mode_law: Vec<&FitCurvePoint> = law.iter().filter(|c| c.mode == mode).collect();
        let label = |text: &str| {
            if legend {
                text.to_string()
            } else {
                String::new()
            }
        };
        // Legend order: data, fit, prediction; markers are drawn over the lines.
        let mut stress = Vec::new();
        if !mode_pts.is_empty() {
            stress.push(Series {
                label: label("data"),
                color: DATA_COLOR,
                x: mode_pts.iter().map(|p| p.stretch).collect(),
                y: mode_pts.iter().map(|p| p.data_pa * scale).collect(),
                style: Style::Markers,
            });
        }
        stress.push(Series {
            label: label("fit"),
            color: FIT_COLOR,
            x: mode_law.iter().map(|c| c.stretch).collect(),
            y: mode_law.iter().map(|c| c.model_pa * scale).collect(),
            style: if with_data {
                Style::Solid
            } else {
                Style::Dashed
            },
        });
        if legend && any_prediction {
            // Names the dashed style of the other columns; draws nothing here.
            stress.push(Series {
                label: "fit, prediction (no data)".into(),
                color: FIT_COLOR,
                x: Vec::new(),
                y: Vec::new(),
                style: Style::Dashed,
            });
        }
        top.push(Panel::Lines(Lines {
            caption: if with_data {
                name.clone()
            } else {
                format!("{name}: prediction (no data)")
            },
            x_label: "stretch λ".into(),
            y_label: format!("nominal stress ({unit})"),
            series: stress,
            x_range,
            ordered_x: true,
            ..Default::default()
        }));
        if !with_data {
            // No axes for residuals that do not exist: a note in their place.
            bottom.push(Panel::Table(Table {
                caption: format!("{name}: residual"),
                header: vec!["no data: the curve above is a prediction".into()],
                rows: Vec::new(),
            }));
            continue;
        }
        let (zx, zy) = match x_range {
            Some((a, b)) => (vec![a, b], vec![0.0, 0.0]),
            None => (vec![lo], vec![0.0]),
        };
        let residual = vec![
            Series {
                label: String::new(),
                color: ZERO_COLOR,
                x: zx,
                y: zy,
                style: Style::Solid,
            },
            Series {
                label: String::new(),
                color: DATA_COLOR,
                x: mode_pts.iter().map(|p| p.stretch).collect(),
                y: mode_pts
                    .iter()
                    .map(|p| p.relative_residual.map_or(f64::NAN, |r| 100.0 * r))
                    .collect(),
                style: Style::Markers,
            },
        ];
        bottom.push(Panel::Lines(Lines {
            caption: format!("{name}: residual"),
            x_label: "stretch λ".into(),
            y_label: "model/data − 1 (%)".into(),
            series: residual,
            x_range,
            ordered_x: true,
            ..Default::default()
        }));
    }
    let columns = top.len();
    top.extend(bottom);
    Figure::grid(title, top, columns).save(&stem(points), format)
}

/// The stem [`Figure::save`] takes to write NAME.fit.svg/.png next to NAME.fit.csv:
/// NAME.fit.csv itself (save replaces only the last extension), or NAME.fit.csv for
/// any other NAME.csv, so that the figure is always told a fit's.
fn stem(points: &Path) -> PathBuf {
    let base = points.with_extension("");
    if base.extension().is_some_and(|e| e == "fit") {
        points.to_path_buf()
    } else {
        let mut s = base.into_os_string();
        s.push(".fit.csv");
        PathBuf::from(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("deasim-fitfig-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A neo-Hookean law (μ = 0.4 MPa) fitted to uniaxial points only: sample files.
    fn sample(dir: &Path) -> (PathBuf, PathBuf) {
        let mu = 4e5;
        let p_uni = |l: f64| mu * (l - l.powi(-2));
        let p_bi = |l: f64| mu * (l - l.powi(-5));
        let p_ps = |l: f64| mu * (l - l.powi(-3));
        let mut fit = String::from("mode,stretch,data_pa,model_pa,relative_residual\n");
        for (l, d) in [(1.0, 0.0), (1.5, 4.0e5), (2.0, 7.2e5), (3.0, 1.1e6)] {
            let m = p_uni(l);
            let r = if d == 0.0 {
                String::new()
            } else {
                (m / d - 1.0).to_string()
            };
            fit.push_str(&format!("uniaxial,{l},{d},{m},{r}\n"));
        }
        let mut curve = String::from("mode,stretch,model_pa,has_data\n");
        for (mode, f, has) in [
            ("uniaxial", &p_uni as &dyn Fn(f64) -> f64, true),
            ("equibiaxial", &p_bi, false),
            ("pure-shear", &p_ps, false),
        ] {
            for k in 0..200 {
                let l = 1.0 + 2.3 * f64::from(k) / 199.0;
                curve.push_str(&format!("{mode},{l},{},{has}\n", f(l)));
            }
        }
        let (a, b) = (dir.join("s.fit.csv"), dir.join("s.fit_curve.csv"));
        std::fs::write(&a, fit).unwrap();
        std::fs::write(&b, curve).unwrap();
        (a, b)
    }

    #[test]
    fn draws_every_mode_and_notes_the_predictions() {
        let dir = scratch("draw");
        let (points, curve) = sample(&dir);
        let files = fit_figure(
            &points,
            &curve,
            "neo-Hookean fitted to uniaxial",
            Format::Both,
        )
        .unwrap();
        assert_eq!(files, [dir.join("s.fit.svg"), dir.join("s.fit.png")]);
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        roxmltree::Document::parse(&svg).unwrap();
        for text in [
            "uniaxial",
            "equibiaxial: prediction (no data)",
            "pure shear: prediction (no data)",
            "nominal stress (MPa)",
            "model/data − 1 (%)",
            "\ndata\n",
            "\nfit\n",
        ] {
            assert!(svg.contains(text), "no '{text}' in the figure");
        }
        assert!(std::fs::metadata(&files[1]).unwrap().len() > 1000);
    }

    #[test]
    fn a_wrong_header_is_refused_naming_the_file() {
        let dir = scratch("header");
        let (points, curve) = sample(&dir);
        let bad = dir.join("bad.fit.csv");
        std::fs::write(&bad, "mode,lambda,stress\nuniaxial,1,0\n").unwrap();
        let e = fit_figure(&bad, &curve, "", Format::Svg)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.fit.csv") && e.contains("no column 'stretch'"),
            "{e}"
        );
        let bad = dir.join("bad.fit_curve.csv");
        std::fs::write(&bad, "mode,stretch,model_pa\nuniaxial,1,0\n").unwrap();
        let e = fit_figure(&points, &bad, "", Format::Svg)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.fit_curve.csv") && e.contains("no column 'has_data'"),
            "{e}"
        );
        assert!(!dir.join("bad.fit.svg").exists() && !dir.join("s.fit.svg").exists());
    }

    #[test]
    fn the_figure_is_named_after_the_points_file() {
        for (points, svg) in [("d/x.fit.csv", "d/x.fit.svg"), ("d/x.csv", "d/x.fit.svg")] {
            assert_eq!(
                stem(Path::new(points)).with_extension("svg"),
                Path::new(svg)
            );
        }
    }
}
