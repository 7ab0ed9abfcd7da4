//! The ranking files of the radar-chart design method ([`deasim::ranking`]):
//! `ranking.csv` (every parameter value by its score S, with the normalised
//! indicators and the radar area A), `radar.csv` (the same per group, unranked),
//! `comprehensive.csv` (each parameter's best value, ranked) and
//! `parameter_influence.csv` (the parameters by the spread of S across their values).
//!
//! Numbers are written as Rust's `Display` writes them (`1`, `0.25`): the shortest
//! text that reads back to the same `f64`.

use crate::cells::display;
use crate::error::{io, Error, Result};
use crate::folder::write_atomic;
use deasim::ranking::{Ranking, Scored};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A row of `ranking.csv` and `comprehensive.csv`. The `*_norm` columns are the
/// indicators normalised to [0, 1] in [`deasim::ranking::Indicator::ALL`] order.
#[derive(Serialize)]
struct RankedRow<'a> {
    rank: usize,
    case_id: usize,
    group: &'a str,
    value: &'a str,
    #[serde(serialize_with = "display")]
    as_norm: f64,
    #[serde(serialize_with = "display")]
    mp_norm: f64,
    #[serde(serialize_with = "display")]
    ts_norm: f64,
    #[serde(serialize_with = "display")]
    lambda_max_norm: f64,
    #[serde(serialize_with = "display")]
    lambda_min_norm: f64,
    #[serde(serialize_with = "display")]
    score: f64,
    #[serde(serialize_with = "display")]
    area: f64,
}

/// A row of `radar.csv`.
#[derive(Serialize)]
struct ScoredRow<'a> {
    case_id: usize,
    group: &'a str,
    value: &'a str,
    #[serde(rename = "As_norm", serialize_with = "display")]
    as_norm: f64,
    #[serde(rename = "Mp_norm", serialize_with = "display")]
    mp_norm: f64,
    #[serde(rename = "Ts_norm", serialize_with = "display")]
    ts_norm: f64,
    #[serde(rename = "lambda_max_norm", serialize_with = "display")]
    lambda_max_norm: f64,
    #[serde(rename = "lambda_min_norm", serialize_with = "display")]
    lambda_min_norm: f64,
    #[serde(serialize_with = "display")]
    score: f64,
    #[serde(serialize_with = "display")]
    area: f64,
}

impl<'a> From<&'a Scored> for ScoredRow<'a> {
    fn from(s: &'a Scored) -> ScoredRow<'a> {
        let [as_norm, mp_norm, ts_norm, lambda_max_norm, lambda_min_norm] = s.normalized;
        ScoredRow {
            case_id: s.id,
            group: &s.group,
            value: &s.label,
            as_norm,
            mp_norm,
            ts_norm,
            lambda_max_norm,
            lambda_min_norm,
            score: s.score,
            area: s.area,
        }
    }
}

/// A row of `parameter_influence.csv`.
#[derive(Serialize)]
struct InfluenceRow<'a> {
    rank: usize,
    parameter: &'a str,
    #[serde(serialize_with = "display")]
    spread: f64,
    best_value: &'a str,
    #[serde(serialize_with = "display")]
    comprehensive_score: f64,
}

/// The CSV bytes of `rows` (a header from the first row's fields).
fn csv_of<T: Serialize>(what: &'static str, header: &[&str], rows: &[T]) -> Result<Vec<u8>> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    // The header by name, so that a file of no rows still has it.
    w.write_record(header).map_err(|e| Error::encode(what, e))?;
    for r in rows {
        w.serialize(r).map_err(|e| Error::encode(what, e))?;
    }
    w.into_inner()
        .map_err(|e| Error::encode(what, e.into_error()))
}

const SCORED_HEADER: [&str; 10] = [
    "case_id",
    "group",
    "value",
    "As_norm",
    "Mp_norm",
    "Ts_norm",
    "lambda_max_norm",
    "lambda_min_norm",
    "score",
    "area",
];

fn ranked_csv(what: &'static str, scored: &[Scored]) -> Result<Vec<u8>> {
    let rows: Vec<RankedRow> = scored
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let r = ScoredRow::from(s);
            RankedRow {
                rank: i + 1,
                case_id: r.case_id,
                group: r.group,
                value: r.value,
                as_norm: r.as_norm,
                mp_norm: r.mp_norm,
                ts_norm: r.ts_norm,
                lambda_max_norm: r.lambda_max_norm,
                lambda_min_norm: r.lambda_min_norm,
                score: r.score,
                area: r.area,
            }
        })
        .collect();
    let mut header = vec!["rank"];
    header.extend(SCORED_HEADER);
    csv_of(what, &header, &rows)
}

/// The bytes of `ranking.csv`: `scored` ranked 1, 2, … in its order.
pub fn ranking_csv(scored: &[Scored]) -> Result<Vec<u8>> {
    ranked_csv("ranking.csv", scored)
}

/// The bytes of `radar.csv`: `scored` without ranks.
pub fn radar_csv(scored: &[Scored]) -> Result<Vec<u8>> {
    let rows: Vec<ScoredRow> = scored.iter().map(ScoredRow::from).collect();
    csv_of("radar.csv", &SCORED_HEADER, &rows)
}

/// Writes `ranking.csv`, `radar.csv`, `comprehensive.csv` and
/// `parameter_influence.csv` of `ranking` into `dir`; returns their paths.
pub fn write_ranking(dir: &Path, ranking: &Ranking) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(io("cannot create output folder", dir))?;
    let mut files = Vec::new();
    let mut put = |name: &str, bytes: Vec<u8>| -> Result<()> {
        let p = dir.join(name);
        write_atomic(&p, &bytes)?;
        files.push(p);
        Ok(())
    };
    put("ranking.csv", ranking_csv(&ranking.global)?)?;
    put("radar.csv", radar_csv(&ranking.per_group)?)?;
    put(
        "comprehensive.csv",
        ranked_csv("comprehensive.csv", &ranking.comprehensive)?,
    )?;
    let influence: Vec<InfluenceRow> = ranking
        .influence
        .iter()
        .enumerate()
        .map(|(i, inf)| InfluenceRow {
            rank: i + 1,
            parameter: &inf.group,
            spread: inf.spread,
            best_value: &inf.best_label,
            comprehensive_score: inf.comprehensive_score,
        })
        .collect();
    put(
        "parameter_influence.csv",
        csv_of(
            "parameter_influence.csv",
            &[
                "rank",
                "parameter",
                "spread",
                "best_value",
                "comprehensive_score",
            ],
            &influence,
        )?,
    )?;
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use deasim::ranking::Indicator;

    #[test]
    fn the_norm_columns_follow_the_indicators() {
        let names: Vec<String> = Indicator::ALL
            .iter()
            .map(|i| format!("{}_norm", i.name()))
            .collect();
        assert_eq!(SCORED_HEADER[3..8].to_vec(), names);
    }

    #[test]
    fn numbers_are_written_as_display_writes_them() {
        let s = Scored {
            id: 3,
            group: "voltage".into(),
            label: "5kV".into(),
            normalized: [1.0, 0.0, 0.5, 1e-10, 0.1 + 0.2],
            score: 0.25,
            area: 2.0,
        };
        let text = String::from_utf8(ranking_csv(&[s]).unwrap()).unwrap();
        assert_eq!(
            text,
            "rank,case_id,group,value,As_norm,Mp_norm,Ts_norm,lambda_max_norm,lambda_min_norm,score,area\n\
             1,3,voltage,5kV,1,0,0.5,0.0000000001,0.30000000000000004,0.25,2\n"
        );
    }
}
