//! The ranking files of the radar-chart design method ([`deasim::design::ranking`]):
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
use deasim::design::ranking::{Ranking, Scored};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A row of `ranking.csv` and `comprehensive.csv` (its serde names are the columns).
/// The `*_norm` columns are the indicators normalised to [0, 1] in
/// [`deasim::design::ranking::Indicator::ALL`] order.
#[derive(Debug, Serialize)]
pub struct RankedRow<'a> {
    /// 1 for the best.
    pub rank: usize,
    /// The case's id in the study.
    pub case_id: usize,
    /// Its parameter group.
    pub group: &'a str,
    /// Its value of the group's parameter, as written.
    pub value: &'a str,
    /// As, normalised.
    #[serde(rename = "As_norm", serialize_with = "display")]
    pub as_norm: f64,
    /// Mp, normalised.
    #[serde(rename = "Mp_norm", serialize_with = "display")]
    pub mp_norm: f64,
    /// Ts, normalised.
    #[serde(rename = "Ts_norm", serialize_with = "display")]
    pub ts_norm: f64,
    /// λmax, normalised.
    #[serde(serialize_with = "display")]
    pub lambda_max_norm: f64,
    /// λmin, normalised.
    #[serde(serialize_with = "display")]
    pub lambda_min_norm: f64,
    /// The weighted score S.
    #[serde(serialize_with = "display")]
    pub score: f64,
    /// The radar's area A.
    #[serde(serialize_with = "display")]
    pub area: f64,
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

/// A row of `parameter_influence.csv` (its serde names are the columns).
#[derive(Debug, Serialize)]
pub struct InfluenceRow<'a> {
    /// 1 for the parameter to fix first.
    pub rank: usize,
    /// The parameter (group).
    pub parameter: &'a str,
    /// The spread of the score S across its values.
    #[serde(serialize_with = "display")]
    pub spread: f64,
    /// Its best value, as written.
    pub best_value: &'a str,
    /// The best value's score among the best values.
    #[serde(serialize_with = "display")]
    pub comprehensive_score: f64,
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

/// The rows of `scored` ranked 1, 2, … in its order (`ranking.csv` of
/// [`Ranking::global`], `comprehensive.csv` of [`Ranking::comprehensive`]).
pub fn ranked_rows(scored: &[Scored]) -> Vec<RankedRow<'_>> {
    scored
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
        .collect()
}

/// The rows of `parameter_influence.csv`: the parameters of `ranking` by influence.
pub fn influence_rows(ranking: &Ranking) -> Vec<InfluenceRow<'_>> {
    ranking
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
        .collect()
}

fn ranked_csv(what: &'static str, scored: &[Scored]) -> Result<Vec<u8>> {
    let mut header = vec!["rank"];
    header.extend(SCORED_HEADER);
    csv_of(what, &header, &ranked_rows(scored))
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
    let influence = influence_rows(ranking);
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
    use deasim::design::ranking::Indicator;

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
