//! Figures and the report, checked as files a user receives: SVG that parses with
//! the expected series, axes and labels; PNG that decodes to the stated size; a
//! self-contained HTML page; `deasim plot` redrawing the same bytes.

// The platform's functions are this test's independent reference.
#![allow(clippy::disallowed_methods)]

use crate::common::{deasim, scratch, stderr, stdout, SMALL_STUDY};
use std::path::Path;

/// Palette colours 0..4 as plotters writes them.
const COLORS: [&str; 4] = ["#1F77B4", "#FF7F0E", "#2CA02C", "#D62728"];

fn svg_text(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every text node of an SVG, and its curves as (stroke colour, point count).
fn parse_svg(path: &Path) -> (Vec<String>, Vec<(String, usize)>, usize) {
    let text = svg_text(path);
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} does not parse: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    let lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            (
                n.attribute("stroke").unwrap_or("").to_uppercase(),
                n.attribute("points")
                    .unwrap_or("")
                    .split_whitespace()
                    .count(),
            )
        })
        .collect();
    let polygons = doc
        .descendants()
        .filter(|n| n.has_tag_name("polygon"))
        .count();
    (texts, lines, polygons)
}

/// Curves (more than the two points of a legend swatch) of colour `c`.
fn curves_of(lines: &[(String, usize)], c: &str) -> usize {
    lines.iter().filter(|(s, n)| s == c && *n > 2).count()
}

fn png_size(path: &Path) -> (u32, u32) {
    let f = std::fs::File::open(path).unwrap();
    let mut r = png::Decoder::new(std::io::BufReader::new(f))
        .read_info()
        .unwrap_or_else(|e| panic!("{} does not decode: {e}", path.display()));
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    (info.width, info.height)
}

#[test]
fn simulate_plot_writes_five_figures_in_both_formats() {
    let dir = scratch("fig-sim");
    let o = deasim(
        &[
            "simulate",
            "--duration",
            "0.5s",
            "--plot",
            "--format",
            "both",
            "--out",
            "r",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for name in ["time", "transient", "steady", "phase", "spectrum"] {
        let svg = dir.join("r").join(format!("{name}.svg"));
        let (texts, lines, _) = parse_svg(&svg);
        // One λ curve in the palette's first colour.
        assert_eq!(curves_of(&lines, COLORS[0]), 1, "{name}");
        // The title states the fixed parameters.
        assert!(
            texts
                .iter()
                .any(|t| t.contains("VHB4910") && t.contains("λp = 1.6")),
            "{name}: {texts:?}"
        );
        assert_eq!(png_size(&svg.with_extension("png")), (900, 574), "{name}");
    }
    let (texts, lines, _) = parse_svg(&dir.join("r/time.svg"));
    for label in ["t (s)", "thickness stretch λ", "V0·w(t) (kV)"] {
        assert!(
            texts.iter().any(|t| t == label),
            "time axis {label}: {texts:?}"
        );
    }
    // The voltage trace on the second axis (palette colour 7, drawn translucent).
    assert!(lines.iter().any(|(c, n)| c == "#7F7F7F" && *n > 2));
    let (texts, _, _) = parse_svg(&dir.join("r/spectrum.svg"));
    assert!(texts.iter().any(|t| t == "frequency (Hz)"));
    // The dominant response of the 10 Hz sine is at 2f = 20 Hz and is labelled.
    assert!(texts.iter().any(|t| t == "20 Hz"), "{texts:?}");
    let (texts, _, _) = parse_svg(&dir.join("r/phase.svg"));
    assert!(texts.iter().any(|t| t == "dλ/dt (1/s)"));
    // 20 ms asked, but two periods of the 20 Hz response are shown (0.1 s).
    let (texts, _, _) = parse_svg(&dir.join("r/steady.svg"));
    assert!(texts.iter().any(|t| t.contains("last 0.1 s")), "{texts:?}");
}

#[test]
fn steady_window_and_log_spectrum_options() {
    let dir = scratch("fig-options");
    let o = deasim(
        &[
            "simulate",
            "--duration",
            "0.5s",
            "--plot",
            "--steady-window",
            "300ms",
            "--log-spectrum",
            "--no-voltage-trace",
            "--out",
            "r",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (texts, lines, _) = parse_svg(&dir.join("r/time.svg"));
    assert!(!texts.iter().any(|t| t.contains("V0·w(t)")), "{texts:?}");
    assert!(!lines.iter().any(|(c, _)| c == "#7F7F7F"));
    let (texts, _, _) = parse_svg(&dir.join("r/steady.svg"));
    assert!(texts.iter().any(|t| t.contains("last 0.3 s")), "{texts:?}");
    let (texts, _, _) = parse_svg(&dir.join("r/spectrum.svg"));
    assert!(texts.iter().any(|t| t.starts_with("1e-")), "{texts:?}");
    assert!(!dir.join("r/steady.png").exists(), "svg is the default");
    // SVG always: --format png adds the PNG.
    let o = deasim(
        &[
            "simulate",
            "--duration",
            "0.2s",
            "--plot",
            "--format",
            "png",
            "--out",
            "p",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("p/phase.svg").is_file() && dir.join("p/phase.png").is_file());
}

#[test]
fn bad_figure_options_exit_2_before_running() {
    let dir = scratch("fig-bad");
    for (args, needle) in [
        // clap's own message for a value outside the `ValueEnum`.
        (
            vec!["simulate", "--plot", "--format", "jpeg"],
            "[possible values: svg, png, both]",
        ),
        (
            vec!["simulate", "--plot", "--steady-window", "-1s"],
            "steady_window",
        ),
        (vec!["plot", "nowhere"], "no such folder"),
    ] {
        let o = deasim(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
    std::fs::create_dir_all(dir.join("empty")).unwrap();
    let o = deasim(&["plot", "empty"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a deasim result"), "{}", stderr(&o));
    assert!(!dir.join("out").exists(), "nothing ran");
}

const STUDY: &str = r#"
name = "figure test"
[baseline]
duration = "0.4s"
[vary]
mode = "oat"
length = ["20mm", "40mm"]
waveform = ["sine", "square", "triangle"]
"#;

#[test]
fn study_plot_draws_panel_sets_radars_and_a_report_that_plot_redraws() {
    let dir = scratch("fig-study");
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    let o = deasim(
        &[
            "study", "s.toml", "--out", "r", "--quiet", "--report", "--format", "both",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("report (4 figures)"), "{}", stdout(&o));
    let fig = dir.join("r/figures");
    // Four panels per group: spectrum, steady state and phase carry one curve per
    // value; the bars are rectangles.
    for (group, values) in [("length", 2), ("waveform", 3)] {
        let (texts, lines, _) = parse_svg(&fig.join(format!("{group}.svg")));
        for (i, c) in COLORS.iter().enumerate() {
            let expected = if i < values { 3 } else { 0 };
            assert_eq!(curves_of(&lines, c), expected, "{group} colour {i}");
        }
        for t in [
            "Frequency spectrum",
            "Performance indicators",
            "Phase diagram",
            "frequency (Hz)",
            "dλ/dt (1/s)",
            "As",
            "Mp (%)",
            "λmax",
        ] {
            assert!(
                texts.iter().any(|x| x == t),
                "{group}: no '{t}' in {texts:?}"
            );
        }
        // The title names what is held fixed, not the varied parameter.
        let title = texts.iter().find(|t| t.starts_with("Effect of")).unwrap();
        assert!(title.contains("VHB4910"), "{title}");
        if group == "length" {
            assert!(!title.contains("L0 ="), "{title}");
        }
        let (w, h) = png_size(&fig.join(format!("{group}.png")));
        assert_eq!((w, h), (1400, 954));
    }
    // One radar polygon per parameter value, the comprehensive radar one per group.
    let (texts, _, polygons) = parse_svg(&fig.join("radar.svg"));
    assert_eq!(polygons, 5);
    for axis in ["As", "Mp", "Ts", "λmax", "λmin"] {
        assert!(texts.iter().any(|t| t == axis), "radar axis {axis}");
    }
    assert!(texts
        .iter()
        .any(|t| t.contains("ranking of parameter values")));
    let (_, _, polygons) = parse_svg(&fig.join("comprehensive.svg"));
    assert_eq!(polygons, 2);

    // The report: self-contained, every figure inline.
    let html = std::fs::read_to_string(dir.join("r/report/index.html")).unwrap();
    assert_eq!(html.matches("<figure class=\"plot\"").count(), 4);
    assert_eq!(html.matches("<svg").count(), 4);
    assert!(!html.contains("<script"));
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    assert!(html.contains("Resolved baseline parameters") && html.contains("Ranking (top 10)"));

    // `deasim plot` redraws the same bytes without simulating.
    let before = svg_text(&fig.join("waveform.svg"));
    std::fs::remove_file(fig.join("waveform.svg")).unwrap();
    let o = deasim(&["plot", "r"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(svg_text(&fig.join("waveform.svg")), before);
}

#[test]
fn groups_too_large_to_overlay_are_ranked_but_not_drawn() {
    let dir = scratch("fig-large");
    let values: Vec<String> = (1..=11).map(|i| format!("\"{}kV\"", i)).collect();
    std::fs::write(
        dir.join("s.toml"),
        format!(
            "[baseline]\nduration = \"0.2s\"\n[vary]\nmode = \"oat\"\nvoltage = [{}]\nwaveform = [\"sine\", \"square\"]\n",
            values.join(", ")
        ),
    )
    .unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--plot"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("r/figures/waveform.svg").is_file());
    assert!(!dir.join("r/figures/voltage.svg").exists());
    let (_, _, polygons) = parse_svg(&dir.join("r/figures/radar.svg"));
    assert_eq!(polygons, 13, "the radar still shows every value");
}

#[test]
fn frequency_response_and_statics_figures() {
    let dir = scratch("fig-fr");
    let o = deasim(
        &[
            "frequency-response",
            "--damping-ratio",
            "0.05",
            "--voltage",
            "2kV",
            "--from",
            "140Hz",
            "--to",
            "170Hz",
            "--points",
            "4",
            "--periods",
            "20",
            "--plot",
            "--out",
            "fr",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = dir.join("fr/frequency_response.svg");
    let (texts, lines, _) = parse_svg(&svg);
    assert_eq!(curves_of(&lines, COLORS[0]), 1, "up-sweep");
    assert_eq!(curves_of(&lines, COLORS[1]), 1, "down-sweep");
    for t in [
        "up-sweep",
        "down-sweep",
        "drive frequency f (Hz); response at 2f",
    ] {
        assert!(texts.iter().any(|x| x == t), "no '{t}' in {texts:?}");
    }
    assert!(
        texts.iter().any(|x| x.starts_with("fn/2 = 156.")),
        "{texts:?}"
    );
    // `deasim plot` recognises the folder and redraws the same figure.
    let before = svg_text(&svg);
    std::fs::remove_file(&svg).unwrap();
    let o = deasim(&["plot", "fr"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(svg_text(&svg), before);

    std::fs::write(
        dir.join("nh.toml"),
        "model = \"neo-hookean\"\nshear_modulus = 2e4\ndensity = 1000\nrelative_permittivity = 4.7\n",
    )
    .unwrap();
    let o = deasim(
        &[
            "statics",
            "--material",
            "nh.toml",
            "--prestretch",
            "1",
            "--curve",
            "c.csv",
            "--plot",
            "--format",
            "both",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (texts, lines, _) = parse_svg(&dir.join("c.svg"));
    assert!(curves_of(&lines, COLORS[0]) >= 1 && curves_of(&lines, COLORS[3]) >= 1);
    assert!(texts.iter().any(|t| t == "stable") && texts.iter().any(|t| t == "unstable"));
    // The pull-in point is labelled with its voltage (15.07 kV for μ = 20 kPa).
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("15.0") && t.ends_with("kV")),
        "{texts:?}"
    );
    assert_eq!(png_size(&dir.join("c.png")), (900, 574));
    let o = deasim(&["statics", "--plot"], &dir);
    assert_eq!(o.status.code(), Some(2), "--plot needs --curve");
}

#[test]
fn a_resumed_study_draws_the_same_figures() {
    let dir = scratch("fig-resume");
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "a", "--quiet", "--plot"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // Every case is in the journal of "b" already: the resumed run simulates none
    // for the cases.csv, and must still draw every trace.
    let o = deasim(&["study", "s.toml", "--out", "b", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = deasim(
        &[
            "study", "s.toml", "--out", "b", "--quiet", "--resume", "--plot",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "length.svg",
        "waveform.svg",
        "radar.svg",
        "comprehensive.svg",
    ] {
        assert_eq!(
            svg_text(&dir.join("a/figures").join(f)),
            svg_text(&dir.join("b/figures").join(f)),
            "{f}"
        );
    }
}

#[test]
fn a_factorial_radar_shows_its_best_values_only() {
    let dir = scratch("fig-factorial");
    std::fs::write(
        dir.join("s.toml"),
        "[baseline]\nduration = \"0.1s\"\n[vary]\nmode = \"factorial\"\nvoltage = [\"1kV\", \"3kV\", \"5kV\", \"10kV\"]\nwaveform = [\"sine\", \"square\", \"triangle\", \"sawtooth\"]\n",
    )
    .unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--report"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (texts, _, polygons) = parse_svg(&dir.join("r/figures/radar.svg"));
    assert_eq!(polygons, 12);
    assert!(
        texts.iter().any(|t| t.ends_with("best 12 of 16")),
        "{texts:?}"
    );
    let html = std::fs::read_to_string(dir.join("r/report/index.html")).unwrap();
    assert_eq!(
        html.matches("<figure class=\"plot\"").count(),
        2,
        "no overlay of 16 cases"
    );
    // `deasim rank --plot` draws the same radar from cases.csv alone.
    let o = deasim(&["rank", "r/cases.csv", "--out", "k", "--plot"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, _, polygons) = parse_svg(&dir.join("k/figures/radar.svg"));
    assert_eq!(polygons, 12);
    assert!(dir.join("k/figures/comprehensive.svg").is_file());
}

/// Text elements of an SVG with their font size (px).
fn svg_text_sizes(path: &Path) -> Vec<(String, f64)> {
    let text = svg_text(path);
    let doc = roxmltree::Document::parse(&text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            (
                n.text().unwrap_or("").trim().to_string(),
                n.attribute("font-size")
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(0.0),
            )
        })
        .collect()
}

const FACTORIAL: &str = r#"
name = "small factorial"
[baseline]
duration = "0.4s"
[vary]
mode = "factorial"
voltage = ["1kV", "3kV", "5kV"]
length = ["20mm", "40mm"]
"#;

#[test]
fn group_figures_name_parameters_merge_equal_peak_labels_and_cover_two_periods() {
    let dir = scratch("fig-names");
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    std::fs::write(dir.join("f.toml"), FACTORIAL).unwrap();
    for (toml, out) in [("s.toml", "s"), ("f.toml", "f")] {
        let o = deasim(&["study", toml, "--out", out, "--quiet", "--plot"], &dir);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    // Legends (the indicator panel's) and radar legends name the parameter.
    let (texts, _, _) = parse_svg(&dir.join("s/figures/length.svg"));
    for t in ["L0 = 20 mm", "L0 = 40 mm"] {
        assert!(texts.iter().any(|x| x == t), "no '{t}' in {texts:?}");
    }
    assert!(!texts.iter().any(|x| x == "20mm"), "bare value: {texts:?}");
    let (texts, _, _) = parse_svg(&dir.join("s/figures/waveform.svg"));
    assert!(texts.iter().any(|x| x == "waveform = square"), "{texts:?}");
    let (texts, _, _) = parse_svg(&dir.join("s/figures/radar.svg"));
    assert!(
        texts.iter().any(|x| x.starts_with("L0 = 20 mm (")),
        "{texts:?}"
    );
    let (texts, _, _) = parse_svg(&dir.join("s/figures/comprehensive.svg"));
    assert!(texts.iter().any(|x| x.starts_with("L0 = ")), "{texts:?}");

    // The factorial figure says what it is; its six cases all respond at 20 Hz
    // (10 Hz sine): one merged "20 Hz" label, not six stacked.
    let (texts, _, _) = parse_svg(&dir.join("f/figures/factorial.svg"));
    let title = &texts[0];
    assert!(
        title.starts_with("Factorial over voltage × length"),
        "{title}"
    );
    assert!(!texts.iter().any(|t| t.contains("Effect of factorial")));
    assert!(
        texts.iter().any(|x| x == "V0 = 1 kV, L0 = 20 mm"),
        "{texts:?}"
    );
    assert_eq!(
        texts.iter().filter(|t| *t == "20 Hz").count(),
        1,
        "{texts:?}"
    );

    // The steady-state detail covers two periods of the slowest response: the
    // 20 Hz response to the 10 Hz drive (50 ms), although 20 ms is the default window.
    let steady = std::fs::read_to_string(dir.join("f/figures/factorial_steady.csv")).unwrap();
    let earliest = steady
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').nth(2)?.parse::<f64>().ok())
        .fold(0.0, f64::min);
    assert!(earliest <= -0.1 + 1e-9, "window {earliest}");
    assert!(
        texts
            .iter()
            .any(|t| t == "Steady-state detail (last 0.1 s)"),
        "{texts:?}"
    );
}

#[test]
fn tick_labels_are_at_least_9_pt_on_a_single_column_panel() {
    // A panel printed 85 mm (241 pt) wide: a tick label of 9 pt has an em of
    // 9 · w/241 px, w the panel's width in pixels (700 in a grid, 900 alone).
    let dir = scratch("fig-ticks");
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "s", "--quiet", "--plot"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = deasim(
        &["simulate", "--duration", "0.3s", "--plot", "--out", "r"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for (path, panel_w) in [
        (dir.join("s/figures/length.svg"), 700.0),
        (dir.join("r/time.svg"), 900.0),
        (dir.join("r/spectrum.svg"), 900.0),
    ] {
        let min_em = 9.0 * panel_w / 241.0 - 0.5;
        let ticks: Vec<(String, f64)> = svg_text_sizes(&path)
            .into_iter()
            .filter(|(t, _)| t.parse::<f64>().is_ok())
            .collect();
        assert!(ticks.len() > 5, "{}: {ticks:?}", path.display());
        for (t, em) in &ticks {
            assert!(
                *em >= min_em,
                "{}: tick '{t}' at {em} px < {min_em}",
                path.display()
            );
        }
    }
}

/// Rewrites the manifest entry of `path` (relative to `dir`) for new `bytes`.
fn reseal(dir: &std::path::Path, path: &str, bytes: &[u8]) {
    let sum = std::process::Command::new("sha256sum")
        .arg(dir.join(path))
        .output()
        .unwrap();
    let sum = String::from_utf8(sum.stdout).unwrap();
    let sum = sum.split_whitespace().next().unwrap().to_string();
    let mpath = dir.join("manifest.json");
    let mut m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&mpath).unwrap()).unwrap();
    for f in m["files"].as_array_mut().unwrap() {
        if f["path"] == path {
            f["bytes"] = serde_json::json!(bytes.len());
            f["sha256"] = serde_json::json!(sum);
        }
    }
    std::fs::write(&mpath, serde_json::to_string_pretty(&m).unwrap()).unwrap();
}

#[test]
fn plot_refuses_a_prefix_that_is_not_a_plain_file_name() {
    let dir = scratch("fig-prefix");
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--plot"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let index_path = dir.join("r/figures/index.json");
    let index = std::fs::read_to_string(&index_path).unwrap();
    let outside = dir.join("outside");
    let abs = outside.to_str().unwrap().to_string();
    for (bad, shown) in [
        (abs.clone(), abs.clone()),
        ("../escape".to_string(), "../escape".to_string()),
        ("a/b".to_string(), "a/b".to_string()),
        ("a\\b".to_string(), "a\\\\b".to_string()),
        ("..".to_string(), "..".to_string()),
        ("".to_string(), "''".to_string()),
        ("x\u{0}y".to_string(), "x\\0y".to_string()),
    ] {
        let v: serde_json::Value = serde_json::from_str(&index).unwrap();
        let mut v = v;
        v["groups"][0]["prefix"] = serde_json::Value::String(bad.clone());
        let text = serde_json::to_string(&v).unwrap();
        std::fs::write(&index_path, &text).unwrap();
        // Keep the manifest consistent (as a deliberate attacker would), so that it is
        // the prefix check, not the manifest check, that refuses the folder.
        reseal(&dir.join("r"), "figures/index.json", text.as_bytes());
        for args in [vec!["plot", "r"], vec!["plot", "r", "--report"]] {
            let o = deasim(&args, &dir);
            assert_eq!(o.status.code(), Some(2), "{bad:?}: {}", stderr(&o));
            let e = stderr(&o);
            assert!(e.contains("prefix"), "{bad:?}: {e}");
            if !shown.starts_with('\'') {
                assert!(e.contains(&shown), "{bad:?} not named: {e}");
            }
            assert_eq!(e.lines().count(), 1, "{e}");
        }
        assert!(!outside.with_extension("svg").exists(), "wrote outside");
        assert!(!dir.join("r/escape.svg").exists() && !dir.join("escape.svg").exists());
    }
}

/// The legend box of an SVG figure (its translucent white background) and every
/// curve (polyline of more than two points) as pixel points.
type Curves = Vec<Vec<(f64, f64)>>;

fn legend_and_curves(path: &Path) -> (Option<[f64; 4]>, Curves) {
    let text = svg_text(path);
    let doc = roxmltree::Document::parse(&text).unwrap();
    let num = |n: &roxmltree::Node, a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
    let legend = doc
        .descendants()
        .find(|n| n.has_tag_name("rect") && n.attribute("opacity") == Some("0.9"))
        .map(|n| {
            let (x, y) = (num(&n, "x"), num(&n, "y"));
            [x, y, x + num(&n, "width"), y + num(&n, "height")]
        });
    let curves = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect::<Vec<(f64, f64)>>()
        })
        .filter(|c| c.len() > 2)
        .collect();
    (legend, curves)
}

#[test]
fn legends_do_not_cover_data() {
    // A free corner, or outside the plot area: no curve segment crosses the box.
    let dir = scratch("fig-legend");
    let o = deasim(
        &[
            "frequency-response",
            "--damping-ratio",
            "0.05",
            "--voltage",
            "2kV",
            "--from",
            "140Hz",
            "--to",
            "170Hz",
            "--points",
            "6",
            "--periods",
            "20",
            "--plot",
            "--out",
            "fr",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = deasim(
        &["simulate", "--duration", "0.3s", "--plot", "--out", "s"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for path in [
        dir.join("fr/frequency_response.svg"),
        dir.join("s/time.svg"),
    ] {
        let (legend, curves) = legend_and_curves(&path);
        let [x0, y0, x1, y1] = legend.unwrap_or_else(|| panic!("{}: no legend", path.display()));
        for c in &curves {
            for w in c.windows(2) {
                // Sample each segment every half pixel.
                let (a, b) = (w[0], w[1]);
                let n = ((b.0 - a.0).hypot(b.1 - a.1) * 2.0).ceil().max(1.0) as usize;
                for k in 0..=n {
                    let t = k as f64 / n as f64;
                    let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
                    assert!(
                        !(x > x0 && x < x1 && y > y0 && y < y1),
                        "{}: curve at ({x}, {y}) under the legend {legend:?}",
                        path.display()
                    );
                }
            }
        }
    }
}

#[test]
fn format_is_a_typed_flag_of_any_case() {
    let dir = scratch("fig-format-case");
    let o = deasim(
        &["statics", "--curve", "c.csv", "--plot", "--format", "PNG"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("c.svg").is_file() && dir.join("c.png").is_file());
    for cmd in [
        vec!["statics", "--curve", "d.csv", "--plot", "--format", "gif"],
        vec!["rank", "cases.csv", "--plot", "--format", "gif"],
        vec!["frequency-response", "--plot", "--format", "gif"],
    ] {
        let o = deasim(&cmd, &dir);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}");
        assert!(
            stderr(&o).contains("[possible values: svg, png, both]"),
            "{cmd:?}: {}",
            stderr(&o)
        );
    }
    assert!(!dir.join("d.csv").exists(), "refused before running");
}

#[test]
fn a_damaged_figure_file_names_its_row_and_column() {
    let dir = scratch("fig-damaged");
    std::fs::write(dir.join("s.toml"), STUDY).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--plot"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("r/figures/index.json")).unwrap())
            .unwrap();
    let prefix = index["groups"][0]["prefix"].as_str().unwrap().to_string();
    let rel = format!("figures/{prefix}_phase.csv");
    let text = std::fs::read_to_string(dir.join("r").join(&rel)).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = header.iter().position(|h| *h == "lambda").unwrap();
    let mut cells: Vec<String> = lines[2].split(',').map(str::to_string).collect();
    cells[col] = "oops".into();
    lines[2] = cells.join(",");
    let damaged = format!("{}\n", lines.join("\n"));
    std::fs::write(dir.join("r").join(&rel), &damaged).unwrap();
    reseal(&dir.join("r"), &rel, damaged.as_bytes());
    let o = deasim(&["plot", "r"], &dir);
    let e = stderr(&o);
    // A file deasim wrote that no longer parses is a damaged folder, not a usage
    // error: exit 1, with the file, row, column and cell named.
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains(&format!(
            "{prefix}_phase.csv: row 3, column 'lambda': 'oops' is not a number"
        )),
        "{e}"
    );
    assert_eq!(e.lines().count(), 1, "{e}");
}

#[test]
fn hostile_study_names_are_escaped_in_the_report() {
    let dir = scratch("fig-hostile");
    let hostile = "<script>alert('x')</script> & \\\"q\\\"";
    std::fs::write(dir.join("s.toml"), STUDY.replace("figure test", hostile)).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--report"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(dir.join("r/report/index.html")).unwrap();
    assert!(!html.contains("<script"), "{html}");
    assert!(
        html.contains("&lt;script&gt;alert('x')&lt;/script&gt; &amp; &quot;q&quot;"),
        "not escaped"
    );
}

#[test]
fn plot_of_a_study_without_figure_data_says_to_run_it_with_plot() {
    let dir = scratch("plot-no-figures");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = deasim(&["plot", "r"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("a study run without --plot has no figure data"),
        "{}",
        stderr(&o)
    );
}
