//! `report/index.html`: one self-contained page (inline SVG and CSS, no scripts, no
//! network fetches) with every figure of one or more studies, their ranking tables,
//! resolved parameters, a comparison between the studies (dead load vs released)
//! and a Markdown summary (the paper comparison of `reproduce`).

use anyhow::{Context, Result};
use deasim_study::figure_data::{case_facts, read_index, FigureIndex};
use deasim_study::folder::write_atomic;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One study shown in a report.
#[derive(Debug, Clone)]
pub struct ReportStudy {
    /// Section heading (e.g. "Preload: dead-load").
    pub heading: String,
    /// The study folder (with figures/, ranking.csv, parameter_influence.csv).
    pub dir: PathBuf,
}

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1500px;margin:auto;padding:1em 2em;color:#222}\
h1{border-bottom:2px solid #1f77b4}h2{margin-top:2em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:0.6em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}\
th{background:#f0f4f8}figure.plot{margin:1em 0}figure.plot svg{max-width:100%;height:auto;border:1px solid #eee}\
figcaption{font-size:0.9em;color:#555}nav a{margin-right:1em}pre{background:#f6f6f6;padding:0.6em;overflow-x:auto}";

/// An SVG file as an inline element (its XML declaration dropped).
fn inline_svg(path: &Path) -> Result<String> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let start = text
        .find("<svg")
        .with_context(|| format!("{} is not an SVG", path.display()))?;
    Ok(text[start..].to_string())
}

fn csv_table(path: &Path, max_rows: usize, out: &mut String) -> Result<()> {
    let mut r =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
    out.push_str("<table><tr>");
    for h in r.headers()? {
        let _ = write!(out, "<th>{}</th>", escape(h));
    }
    out.push_str("</tr>\n");
    for rec in r.records().take(max_rows) {
        out.push_str("<tr>");
        for c in rec?.iter() {
            let cell = match c.parse::<f64>() {
                Ok(v) if c.contains('.') || c.contains('e') => format!("{v:.4}"),
                _ => c.to_string(),
            };
            let _ = write!(out, "<td>{}</td>", escape(&cell));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
    Ok(())
}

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
    let modulator = "modulator_influence";
    v.push((
        fig.join(format!("{modulator}.svg")),
        "Pre-stretch as a modulator: the influence of each parameter at each pre-stretch".into(),
    ));
    v.retain(|(p, _)| p.is_file());
    v
}

fn parameters_table(baseline: &Value, out: &mut String) {
    out.push_str("<table><tr><th>parameter</th><th>value</th></tr>\n");
    let mut row = |k: &str, v: String| {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td>{}</td></tr>",
            escape(k),
            escape(&v)
        );
    };
    for (k, v) in case_facts(baseline) {
        row(k, v);
    }
    if let Some(m) = baseline.get("material") {
        row("material (resolved)", m.to_string());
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
            row(k, v.to_string().trim_matches('"').to_string());
        }
    }
    out.push_str("</table>\n");
}

/// Best value and influence rank of each parameter, per study, side by side.
fn comparison(studies: &[ReportStudy], out: &mut String) -> Result<()> {
    let mut columns: Vec<Vec<(String, String, String)>> = Vec::new();
    for s in studies {
        let p = s.dir.join("parameter_influence.csv");
        let mut rows = Vec::new();
        if p.is_file() {
            let mut r = csv::Reader::from_path(&p)?;
            for rec in r.records() {
                let rec = rec?;
                rows.push((
                    rec.get(1).unwrap_or("").to_string(),
                    rec.get(0).unwrap_or("").to_string(),
                    rec.get(3).unwrap_or("").to_string(),
                ));
            }
        }
        columns.push(rows);
    }
    let mut params: Vec<String> = Vec::new();
    for c in &columns {
        for (p, _, _) in c {
            if !params.contains(p) {
                params.push(p.clone());
            }
        }
    }
    out.push_str("<table><tr><th>parameter</th>");
    for s in studies {
        let _ = write!(
            out,
            "<th>{0}: best value</th><th>{0}: influence rank</th>",
            escape(&s.heading)
        );
    }
    out.push_str("</tr>\n");
    for p in &params {
        let _ = write!(out, "<tr><td>{}</td>", escape(p));
        for c in &columns {
            match c.iter().find(|r| &r.0 == p) {
                Some((_, rank, best)) => {
                    let _ = write!(out, "<td>{}</td><td>{}</td>", escape(best), escape(rank));
                }
                None => out.push_str("<td>—</td><td>—</td>"),
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
    Ok(())
}

/// Writes `out/report/index.html`; returns its path and the number of figures.
pub fn write_report(
    out: &Path,
    title: &str,
    summary_markdown: Option<&str>,
    studies: &[ReportStudy],
) -> Result<(PathBuf, usize)> {
    let mut body = String::new();
    let mut figures = 0;
    let _ = writeln!(body, "<h1>{}</h1>", escape(title));
    let _ = writeln!(
        body,
        "<p>Generated by deasim {} — every figure below is inline SVG, drawn from the data files next to this report.</p>",
        env!("CARGO_PKG_VERSION")
    );
    body.push_str("<nav>");
    if summary_markdown.is_some() {
        body.push_str("<a href=\"#summary\">Summary</a>");
    }
    if studies.len() > 1 {
        body.push_str("<a href=\"#comparison\">Comparison</a>");
    }
    for (i, s) in studies.iter().enumerate() {
        let _ = write!(body, "<a href=\"#study{i}\">{}</a>", escape(&s.heading));
    }
    body.push_str("</nav>\n");
    if let Some(md) = summary_markdown {
        body.push_str("<section id=\"summary\"><h2>Summary and comparison with the paper</h2>\n");
        let parser = pulldown_cmark::Parser::new_ext(md, pulldown_cmark::Options::ENABLE_TABLES);
        let mut html = String::new();
        pulldown_cmark::html::push_html(&mut html, parser);
        // The summary's own top heading repeats the page title.
        body.push_str(
            &html
                .replacen("<h1>", "<h3>", 1)
                .replacen("</h1>", "</h3>", 1),
        );
        body.push_str("</section>\n");
    }
    if studies.len() > 1 {
        body.push_str("<section id=\"comparison\"><h2>Comparison</h2>\n");
        comparison(studies, &mut body)?;
        body.push_str("</section>\n");
    }
    for (i, s) in studies.iter().enumerate() {
        let index = read_index(&s.dir.join("figures"))?;
        let _ = writeln!(
            body,
            "<section id=\"study{i}\"><h2>{}</h2>\n<p>{}</p>",
            escape(&s.heading),
            escape(&index.study)
        );
        if !index.baseline.is_null() {
            body.push_str("<h3>Resolved baseline parameters</h3>\n");
            parameters_table(&index.baseline, &mut body);
        }
        let rank = s.dir.join("ranking.csv");
        if rank.is_file() {
            body.push_str("<h3>Ranking (top 10)</h3>\n");
            csv_table(&rank, 10, &mut body)?;
        }
        let inf = s.dir.join("parameter_influence.csv");
        if inf.is_file() {
            body.push_str("<h3>Parameters by influence</h3>\n");
            csv_table(&inf, 100, &mut body)?;
        }
        body.push_str("<h3>Figures</h3>\n");
        for (path, caption) in figure_files(&s.dir, &index) {
            let id = format!(
                "s{i}-{}",
                path.file_stem()
                    .and_then(|x| x.to_str())
                    .unwrap_or("figure")
            );
            let _ = writeln!(
                body,
                "<figure class=\"plot\" id=\"{id}\">{}<figcaption>{}</figcaption></figure>",
                inline_svg(&path)?,
                escape(caption.as_str())
            );
            figures += 1;
        }
        body.push_str("</section>\n");
    }
    let page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head>\n<body>\n{body}</body></html>\n",
        escape(title)
    );
    let path = out.join("report").join("index.html");
    std::fs::create_dir_all(path.parent().expect("has a parent"))?;
    write_atomic(&path, page.as_bytes())?;
    Ok((path, figures))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup() {
        assert_eq!(escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
