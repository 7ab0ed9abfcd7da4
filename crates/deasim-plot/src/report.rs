//! `report/index.html`: one self-contained page (inline SVG and CSS, no scripts, no
//! network fetches) with every figure of one or more studies, their ranking tables,
//! resolved parameters, a comparison between the studies (dead load vs released)
//! and a Markdown summary (the paper comparison of `reproduce`).
//!
//! It is drawn from each study folder's `figures/index.json` (the study's name and
//! resolved baseline), `ranking.csv`, `parameter_influence.csv` and the figures'
//! SVG files, and from the summary's Markdown.
//!
//! The page is a [`maud`] template: every text spliced into it (study names, labels,
//! CSV cells, captions) is escaped (`&`, `<`, `>`, `"`), so a hostile study name
//! cannot inject markup; only the figures' SVG, the CSS and the HTML that
//! `pulldown-cmark` renders from the summary are spliced as they are.

use crate::error::{io, Error};
use crate::figures::read::read_influence;
use crate::Result;
use deasim_study::figure_data::{case_facts, read_index, FigureIndex};
use deasim_study::folder::write_atomic;
use maud::{html, Markup, PreEscaped, DOCTYPE};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// One study shown in a report.
#[derive(Debug, Clone)]
pub struct ReportStudy {
    /// Section heading (e.g. "Preload: dead-load").
    pub heading: String,
    /// The study folder (with figures/, ranking.csv, parameter_influence.csv).
    pub dir: PathBuf,
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1500px;margin:auto;padding:1em 2em;color:#222}\
h1{border-bottom:2px solid #1f77b4}h2{margin-top:2em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:0.6em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}\
th{background:#f0f4f8}figure.plot{margin:1em 0}figure.plot svg{max-width:100%;height:auto;border:1px solid #eee}\
figcaption{font-size:0.9em;color:#555}nav a{margin-right:1em}pre{background:#f6f6f6;padding:0.6em;overflow-x:auto}";

/// The figures of a study folder in reading order: each group's panel set, then
/// the radars and the comprehensive radar.
pub fn figure_files(dir: &Path, index: &FigureIndex) -> Vec<(PathBuf, String)> {
    let fig = dir.join("figures");
    let mut v: Vec<(PathBuf, String)> = index
        .groups
        .iter()
        .map(|g| (fig.join(format!("{}.svg", g.prefix)), g.title.clone()))
        .collect();
    let (radar, comp) = if index.paper_numbers {
        ("fig10_radar", "fig11_comprehensive")
    } else {
        ("radar", "comprehensive")
    };
    v.push((
        fig.join(format!("{radar}.svg")),
        "Radar chart of each parameter's values and the ranking (Fig. 10)".into(),
    ));
    v.push((
        fig.join(format!("{comp}.svg")),
        "Comprehensive radar of the best value of each parameter (Fig. 11)".into(),
    ));
    v.push((
        fig.join("regime_map.svg"),
        "Regime of every case (largest Lyapunov exponent, stroboscopic cycles) over the study's two varied parameters (on an uneven grid a dot marks each case run)".into(),
    ));
    let modulator = "modulator_influence";
    v.push((
        fig.join(format!("{modulator}.svg")),
        "Pre-stretch as a modulator: the influence of each parameter at each pre-stretch".into(),
    ));
    v.retain(|(p, _)| p.is_file());
    v
}

/// An SVG file as an inline element (its XML declaration dropped).
fn inline_svg(path: &Path) -> Result<PreEscaped<String>> {
    let text = std::fs::read_to_string(path).map_err(io("cannot read", path))?;
    let start = text.find("<svg").ok_or_else(|| Error::NotSvg {
        path: path.to_path_buf(),
    })?;
    Ok(PreEscaped(text[start..].to_string()))
}

/// The header and the first `max_rows` rows of a CSV file as a table; decimals
/// shown with 4 digits.
fn csv_table(path: &Path, max_rows: usize) -> Result<Markup> {
    let csv_err = |source| Error::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut r = csv::Reader::from_path(path).map_err(csv_err)?;
    let header = r.headers().map_err(csv_err)?.clone();
    let mut rows: Vec<Vec<String>> = Vec::new();
    for (k, rec) in r.records().take(max_rows).enumerate() {
        let rec = rec.map_err(|source| Error::BadRow {
            path: path.to_path_buf(),
            row: k as u64 + 2,
            source,
        })?;
        rows.push(
            rec.iter()
                .map(|c| match c.parse::<f64>() {
                    Ok(v) if c.contains('.') || c.contains('e') => format!("{v:.4}"),
                    _ => c.to_string(),
                })
                .collect(),
        );
    }
    Ok(html! {
        table {
            tr { @for h in &header { th { (h) } } } "\n"
            @for row in &rows {
                tr { @for c in row { td { (c) } } } "\n"
            }
        } "\n"
    })
}

/// The resolved baseline of a study: its case facts, the resolved material and the
/// run settings.
fn parameters_table(baseline: &Value) -> Markup {
    let mut rows: Vec<(String, String)> = case_facts(baseline)
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    if let Some(m) = baseline.get("material") {
        rows.push(("material (resolved)".into(), m.to_string()));
    }
    for k in [
        "duration_s",
        "output_step_s",
        "solver",
        "rtol",
        "atol",
        "spectrum_window",
        "spectrum_start_s",
    ] {
        if let Some(v) = baseline.get(k) {
            rows.push((k.into(), v.to_string().trim_matches('"').to_string()));
        }
    }
    html! {
        table {
            tr { th { "parameter" } th { "value" } } "\n"
            @for (k, v) in &rows {
                tr { td { (k) } td { (v) } } "\n"
            }
        } "\n"
    }
}

/// Best value and influence rank of each parameter, per study, side by side.
fn comparison(studies: &[ReportStudy]) -> Result<Markup> {
    // Per study: (parameter, influence rank, best value).
    let mut columns: Vec<Vec<(String, String, String)>> = Vec::new();
    for s in studies {
        let p = s.dir.join("parameter_influence.csv");
        let mut rows = Vec::new();
        if p.is_file() {
            for i in read_influence(&p)? {
                rows.push((i.parameter, i.rank, i.best_value));
            }
        }
        columns.push(rows);
    }
    let mut params: Vec<&String> = Vec::new();
    for c in &columns {
        for (p, _, _) in c {
            if !params.contains(&p) {
                params.push(p);
            }
        }
    }
    Ok(html! {
        table {
            tr {
                th { "parameter" }
                @for s in studies {
                    th { (s.heading) ": best value" } th { (s.heading) ": influence rank" }
                }
            } "\n"
            @for p in &params {
                tr {
                    td { (p) }
                    @for c in &columns {
                        @match c.iter().find(|r| &&r.0 == p) {
                            Some((_, rank, best)) => { td { (best) } td { (rank) } }
                            None => { td { "—" } td { "—" } }
                        }
                    }
                } "\n"
            }
        } "\n"
    })
}

/// One study's section: its name, resolved baseline, ranking tables and figures.
/// Returns the section and its number of figures.
/// The section of a sensitivity study (`sensitivity.csv`, `figures/sensitivity.svg`):
/// its design, its indices as a table and its figure.
fn sensitivity_section(i: usize, s: &ReportStudy) -> Result<(Markup, usize)> {
    let study = crate::figures::read::read_json(&s.dir.join("study.json"))?;
    let name = study
        .get("name")
        .and_then(Value::as_str)
        .unwrap_or_default();
    let design = study
        .get("sampling")
        .map(|d| {
            let n = |k: &str| d.get(k).and_then(Value::as_u64);
            let factors: Vec<String> = d
                .get("factors")
                .and_then(Value::as_array)
                .map(|f| {
                    f.iter()
                        .filter_map(|x| x.get("key").and_then(Value::as_str).map(str::to_string))
                        .collect()
                })
                .unwrap_or_default();
            match d.get("method").and_then(Value::as_str) {
                Some("sobol") => format!(
                    "Sobol' indices by Saltelli sampling: N = {} base samples over {} ({} runs), seed {}.",
                    n("samples").unwrap_or(0),
                    factors.join(", "),
                    study.get("cases").and_then(Value::as_array).map_or(0, Vec::len),
                    n("seed").unwrap_or(0)
                ),
                _ => format!(
                    "Morris elementary effects: r = {} trajectories on a {}-level grid over {} ({} runs), seed {}.",
                    n("trajectories").unwrap_or(0),
                    n("levels").unwrap_or(0),
                    factors.join(", "),
                    study.get("cases").and_then(Value::as_array).map_or(0, Vec::len),
                    n("seed").unwrap_or(0)
                ),
            }
        })
        .unwrap_or_default();
    let table = csv_table(&s.dir.join("sensitivity.csv"), 1000)?;
    let svg = s.dir.join("figures/sensitivity.svg");
    let figure = svg.is_file().then(|| inline_svg(&svg)).transpose()?;
    let markup = html! {
        section id={ "study" (i) } {
            h2 { (s.heading) } "\n"
            p { (name) } "\n"
            p { (design) " Failed, chaotic and (for Ts) unsettled runs are left out, never imputed: samples_used / effects_used say what each row rests on." } "\n"
            @if let Some(svg) = &figure {
                figure.plot id={ "s" (i) "-sensitivity" } {
                    (svg)
                    figcaption { "Global sensitivity of every output (sensitivity.csv)." }
                } "\n"
            }
            h3 { "Indices (sensitivity.csv)" } "\n"
            (table)
        } "\n"
    };
    Ok((markup, usize::from(figure.is_some())))
}

/// The section of an optimisation (`optimize.json`, `pareto.csv`,
/// `figures/pareto.svg`): its problem, its front as a figure and a table.
fn optimize_section(i: usize, s: &ReportStudy) -> Result<(Markup, usize)> {
    let info = crate::figures::read::read_json(&s.dir.join("optimize.json"))?;
    let list = |k: &str, field: &str| -> Vec<String> {
        info.get(k)
            .and_then(Value::as_array)
            .map(|a| {
                a.iter()
                    .filter_map(|x| {
                        x.get(field)
                            .and_then(Value::as_str)
                            .or_else(|| x.as_str())
                            .map(str::to_string)
                    })
                    .collect()
            })
            .unwrap_or_default()
    };
    let objectives = list("objectives", "text");
    let constraints = list("constraints", "text");
    let factors = list("factors", "key");
    let table = csv_table(&s.dir.join("pareto.csv"), 50)?;
    let svg = s.dir.join("figures/pareto.svg");
    let figure = svg.is_file().then(|| inline_svg(&svg)).transpose()?;
    let markup = html! {
        section id={ "study" (i) } {
            h2 { (s.heading) } "\n"
            p {
                "NSGA-II over " (factors.join(", ")) ": objectives " (objectives.join(", "))
                @if !constraints.is_empty() { "; constraints " (constraints.join(", ")) }
                ". Failed, invalid and chaotic runs are infeasible; the front holds the feasible designs no other evaluated design dominates."
            } "\n"
            @if let Some(svg) = &figure {
                figure.plot id={ "s" (i) "-pareto" } {
                    (svg)
                    figcaption { "Every evaluation and the Pareto front (pareto.csv)." }
                } "\n"
            }
            h3 { "The Pareto front (pareto.csv, first 50 rows)" } "\n"
            (table)
        } "\n"
    };
    Ok((markup, usize::from(figure.is_some())))
}

fn study_section(i: usize, s: &ReportStudy) -> Result<(Markup, usize)> {
    if s.dir.join("optimize.json").is_file() && s.dir.join("pareto.csv").is_file() {
        return optimize_section(i, s);
    }
    if s.dir.join("sensitivity.csv").is_file() && !s.dir.join("figures/index.json").is_file() {
        return sensitivity_section(i, s);
    }
    let index = read_index(&s.dir.join("figures"))?;
    let rank = s.dir.join("ranking.csv");
    let ranking = rank.is_file().then(|| csv_table(&rank, 10)).transpose()?;
    let inf = s.dir.join("parameter_influence.csv");
    let influence = inf.is_file().then(|| csv_table(&inf, 100)).transpose()?;
    // The regimes of the study's cases, from cases.csv (absent: none written).
    let cases = s.dir.join("cases.csv");
    let regimes = cases
        .is_file()
        .then(|| deasim_study::cases::read_cases(&cases))
        .transpose()?
        .map(|records| {
            let chaotic: Vec<deasim_study::cases::CaseRecord> = records
                .iter()
                .filter(|r| r.regime == "chaotic")
                .cloned()
                .collect();
            (
                format!(
                    "{} cases: {}.",
                    records.len(),
                    deasim_study::cases::regime_counts(&records)
                ),
                chaotic,
            )
        });
    let mut figures = Vec::new();
    for (path, caption) in figure_files(&s.dir, &index) {
        let id = format!(
            "s{i}-{}",
            path.file_stem()
                .and_then(|x| x.to_str())
                .unwrap_or("figure")
        );
        figures.push((id, inline_svg(&path)?, caption));
    }
    let markup = html! {
        section id={ "study" (i) } {
            h2 { (s.heading) } "\n"
            p { (index.study) } "\n"
            @if !index.baseline.is_null() {
                h3 { "Resolved baseline parameters" } "\n"
                (parameters_table(&index.baseline))
            }
            @if let Some(t) = ranking {
                h3 { "Ranking (top 10)" } "\n"
                (t)
            }
            @if let Some(t) = influence {
                h3 { "Parameters by influence" } "\n"
                (t)
            }
            @if let Some((counts, chaotic)) = &regimes {
                h3 { "Regimes" } "\n"
                p { (counts) } "\n"
                @if !chaotic.is_empty() {
                    p { "Chaotic cases: their one-period indicators (As, Mp, Ts, λmax, λmin) depend on the solver tolerance; they are ranked like failed runs. The attractor's As range is reproducible." } "\n"
                    table {
                        tr { th { "case" } th { "group" } th { "value" } th { "λ₁ (1/s)" } th { "As over the attractor" } }
                        @for r in chaotic.iter().take(50) {
                            tr {
                                td { (r.case_id) } td { (r.group) } td { (r.value) }
                                td { (r.largest_lyapunov_exponent_per_s.map_or("—".to_string(), |x| format!("{x:.2} ± {:.2}", r.lyapunov_half_width_per_s.unwrap_or(f64::NAN)))) }
                                td { (match (r.attractor_amplitude_min, r.attractor_amplitude_max) { (Some(a), Some(b)) => format!("{a:.4} – {b:.4}"), _ => "—".into() }) }
                            }
                        }
                    } "\n"
                }
            }
            h3 { "Figures" } "\n"
            @for (id, svg, caption) in &figures {
                figure.plot id=(id) { (svg) figcaption { (caption) } } "\n"
            }
        } "\n"
    };
    Ok((markup, figures.len()))
}

/// The summary's Markdown as HTML, its own top heading (which repeats the page
/// title) demoted to `<h3>`.
fn summary_html(md: &str) -> PreEscaped<String> {
    let parser = pulldown_cmark::Parser::new_ext(md, pulldown_cmark::Options::ENABLE_TABLES);
    let mut html = String::new();
    pulldown_cmark::html::push_html(&mut html, parser);
    PreEscaped(
        html.replacen("<h1>", "<h3>", 1)
            .replacen("</h1>", "</h3>", 1),
    )
}

/// The whole page.
fn page(
    title: &str,
    summary_markdown: Option<&str>,
    studies: &[ReportStudy],
) -> Result<(Markup, usize)> {
    let compared = (studies.len() > 1)
        .then(|| comparison(studies))
        .transpose()?;
    let mut sections = Vec::new();
    let mut figures = 0;
    for (i, s) in studies.iter().enumerate() {
        let (section, n) = study_section(i, s)?;
        sections.push(section);
        figures += n;
    }
    let markup = html! {
        (DOCTYPE) "\n"
        html lang="en" {
            head { meta charset="utf-8"; title { (title) } style { (PreEscaped(STYLE)) } } "\n"
            body {
                "\n"
                h1 { (title) } "\n"
                p {
                    "Generated by deasim " (env!("CARGO_PKG_VERSION"))
                    " — every figure below is inline SVG, drawn from the data files next to this report."
                } "\n"
                nav {
                    @if summary_markdown.is_some() { a href="#summary" { "Summary" } }
                    @if compared.is_some() { a href="#comparison" { "Comparison" } }
                    @for (i, s) in studies.iter().enumerate() {
                        a href={ "#study" (i) } { (s.heading) }
                    }
                } "\n"
                @if let Some(md) = summary_markdown {
                    section id="summary" {
                        h2 { "Summary and comparison with the paper" } "\n"
                        (summary_html(md))
                    } "\n"
                }
                @if let Some(c) = compared {
                    section id="comparison" { h2 { "Comparison" } "\n" (c) } "\n"
                }
                @for s in &sections { (s) }
            }
        } "\n"
    };
    Ok((markup, figures))
}

/// Writes `out/report/index.html`; returns its path and the number of figures.
pub fn write_report(
    out: &Path,
    title: &str,
    summary_markdown: Option<&str>,
    studies: &[ReportStudy],
) -> Result<(PathBuf, usize)> {
    let (page, figures) = page(title, summary_markdown, studies)?;
    let dir = out.join("report");
    std::fs::create_dir_all(&dir).map_err(io("cannot create", &dir))?;
    let path = dir.join("index.html");
    write_atomic(&path, page.into_string().as_bytes())?;
    Ok((path, figures))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hostile_text_is_escaped() {
        let hostile = "<script>alert('x')</script> & \"quoted\"";
        let dir = std::env::temp_dir().join(format!("deasim-report-{}", std::process::id()));
        let fig = dir.join("figures");
        std::fs::create_dir_all(&fig).unwrap();
        let index = FigureIndex {
            study: hostile.to_string(),
            ..Default::default()
        };
        deasim_study::figure_data::write_index(&fig, &index).unwrap();
        std::fs::write(
            dir.join("parameter_influence.csv"),
            format!(
                "rank,parameter,spread,best_value,comprehensive_score\n1,\"{}\",0.5,\"{}\",1\n",
                hostile.replace('"', "\"\""),
                hostile.replace('"', "\"\"")
            ),
        )
        .unwrap();
        let study = |heading: &str| ReportStudy {
            heading: heading.to_string(),
            dir: dir.clone(),
        };
        let (path, n) = write_report(
            &dir,
            hostile,
            Some("# Title\n\nplain *markdown*\n"),
            &[study(hostile), study("b")],
        )
        .unwrap();
        assert_eq!(n, 0);
        let html = std::fs::read_to_string(path).unwrap();
        assert!(!html.contains("<script"), "{html}");
        assert!(!html.contains("\"quoted\""), "{html}");
        let escaped = "&lt;script&gt;alert('x')&lt;/script&gt; &amp; &quot;quoted&quot;";
        // Title, h1, nav, study heading, study name, table cells and comparison.
        assert!(html.matches(escaped).count() >= 8, "{html}");
        assert!(html.contains("<title>&lt;script&gt;"), "{html}");
        assert!(html.contains("<h3>Title</h3>") && html.contains("<em>markdown</em>"));
    }
}
