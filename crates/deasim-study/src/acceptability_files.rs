//! The files of a stochastic multicriteria acceptability analysis
//! ([`deasim::design::acceptability`], `deasim rank --weight-samples N`):
//!
//! - `acceptability.csv`: one row per parameter value and scope (`parameter`: the
//!   value among its group's values, normalised within the group; `global`: among all
//!   values, normalised together), with its rank under the given weights
//!   (`rank_given_weights`), its first-rank acceptability `p_first` (the share of
//!   weight draws for which it is best), its mean rank, its central weights
//!   (`central_<indicator>`, the mean of the weights that make it best; empty when it
//!   is never best) and, under indicator noise, its confidence factor (empty
//!   otherwise);
//! - `rank_acceptability.csv`: the full rank distribution, long format: one row per
//!   value, scope and rank r with the share of draws in which the value took rank r;
//! - `acceptability.json`: how the weights were drawn (samples, seed, bounds,
//!   noise, directions, candidates drawn).
//!
//! Numbers are written as Rust's `Display` writes them, the shortest text that reads
//! back to the same `f64`.

use crate::error::{io, Error, Result};
use crate::folder::write_atomic;
use deasim::design::acceptability::{ScopeAcceptability, Smaa};
use deasim::design::ranking::{DesignSettings, Indicator};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The file names, in the order [`write_acceptability`] writes them.
pub const ACCEPTABILITY_FILES: [&str; 3] = [
    "acceptability.csv",
    "rank_acceptability.csv",
    "acceptability.json",
];

/// The header of `acceptability.csv`.
pub fn acceptability_header() -> Vec<String> {
    let mut h: Vec<String> = [
        "scope",
        "group",
        "case_id",
        "value",
        "rank_given_weights",
        "p_first",
        "mean_rank",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend(
        Indicator::ALL
            .iter()
            .map(|i| format!("central_{}", i.name())),
    );
    h.push("confidence".into());
    h
}

/// The header of `rank_acceptability.csv`.
pub const RANK_HEADER: [&str; 6] = [
    "scope",
    "group",
    "case_id",
    "value",
    "rank",
    "acceptability",
];

fn cell(x: Option<f64>) -> String {
    x.map_or(String::new(), |x| x.to_string())
}

fn scopes(smaa: &Smaa) -> impl Iterator<Item = &ScopeAcceptability> {
    smaa.groups.iter().chain(std::iter::once(&smaa.global))
}

fn finish(what: &'static str, w: csv::Writer<Vec<u8>>) -> Result<Vec<u8>> {
    w.into_inner()
        .map_err(|e| Error::encode(what, e.into_error()))
}

/// The bytes of `acceptability.csv`: the groups (order of first appearance), then the
/// global scope; rows in input order.
pub fn acceptability_csv(smaa: &Smaa) -> Result<Vec<u8>> {
    const WHAT: &str = "acceptability.csv";
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(acceptability_header())
        .map_err(|e| Error::encode(WHAT, e))?;
    for s in scopes(smaa) {
        for r in &s.rows {
            let mut rec = vec![
                s.scope.kind().to_string(),
                r.group.clone(),
                r.id.to_string(),
                r.label.clone(),
                r.deterministic_rank.to_string(),
                r.first_rank().to_string(),
                r.mean_rank.to_string(),
            ];
            for j in 0..Indicator::ALL.len() {
                rec.push(cell(r.central_weights.map(|c| c[j])));
            }
            rec.push(cell(r.confidence));
            w.write_record(&rec).map_err(|e| Error::encode(WHAT, e))?;
        }
    }
    finish(WHAT, w)
}

/// The bytes of `rank_acceptability.csv` (every rank of every row, zeros included, so
/// that each row's shares sum to 1).
pub fn rank_acceptability_csv(smaa: &Smaa) -> Result<Vec<u8>> {
    const WHAT: &str = "rank_acceptability.csv";
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(RANK_HEADER)
        .map_err(|e| Error::encode(WHAT, e))?;
    for s in scopes(smaa) {
        for r in &s.rows {
            for (k, b) in r.rank_acceptability.iter().enumerate() {
                let id = r.id.to_string();
                let rank = (k + 1).to_string();
                let b = b.to_string();
                w.write_record([s.scope.kind(), &r.group, &id, &r.label, &rank, &b])
                    .map_err(|e| Error::encode(WHAT, e))?;
            }
        }
    }
    finish(WHAT, w)
}

/// `acceptability.json`: how the draws were made.
#[derive(Debug, Serialize)]
pub struct AcceptabilityInfo {
    /// Weight draws N.
    pub samples: usize,
    /// The generator's seed.
    pub seed: u64,
    /// Relative Gaussian noise on the indicators, if any.
    pub indicator_noise: Option<f64>,
    /// Weight candidates drawn (more than `samples` when upper bounds reject some).
    pub attempts: u64,
    /// Per indicator, in [`Indicator::ALL`] order: bounds, direction, given weight.
    pub indicators: Vec<IndicatorInfo>,
}

/// One indicator of [`AcceptabilityInfo`].
#[derive(Debug, Serialize)]
pub struct IndicatorInfo {
    /// `As`, `Mp`, `Ts`, `lambda_max`, `lambda_min`.
    pub indicator: &'static str,
    /// Lower bound of its drawn weight (the weights sum to 1).
    pub lo: f64,
    /// Upper bound of its drawn weight.
    pub hi: f64,
    /// `max` (larger is better) or `min`.
    pub direction: String,
    /// Its weight in the ranking `rank_given_weights` is from (as given, not
    /// normalised).
    pub given_weight: f64,
}

impl AcceptabilityInfo {
    /// The record of `smaa`, drawn with the directions of `design`.
    pub fn new(smaa: &Smaa, design: &DesignSettings) -> Self {
        AcceptabilityInfo {
            samples: smaa.settings.samples,
            seed: smaa.settings.seed,
            indicator_noise: smaa.settings.indicator_noise,
            attempts: smaa.attempts,
            indicators: Indicator::ALL
                .iter()
                .enumerate()
                .map(|(j, i)| IndicatorInfo {
                    indicator: i.name(),
                    lo: smaa.settings.bounds[j][0],
                    hi: smaa.settings.bounds[j][1],
                    direction: design.directions[j].to_string(),
                    given_weight: design.weights[j],
                })
                .collect(),
        }
    }
}

/// Writes [`ACCEPTABILITY_FILES`] of `smaa` (drawn with the directions of `design`)
/// into `dir`; returns their paths.
pub fn write_acceptability(
    dir: &Path,
    smaa: &Smaa,
    design: &DesignSettings,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(io("cannot create output folder", dir))?;
    let json = serde_json::to_vec_pretty(&AcceptabilityInfo::new(smaa, design))
        .map_err(|e| Error::encode("acceptability.json", e))?;
    let contents = [
        acceptability_csv(smaa)?,
        rank_acceptability_csv(smaa)?,
        json,
    ];
    let mut files = Vec::new();
    for (name, bytes) in ACCEPTABILITY_FILES.iter().zip(contents) {
        let p = dir.join(name);
        write_atomic(&p, &bytes)?;
        files.push(p);
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use deasim::design::acceptability::{smaa, SmaaSettings};
    use deasim::design::ranking::Row;

    fn rows() -> Vec<Row> {
        let r = |id, group: &str, v: [f64; 5]| Row {
            id,
            group: group.into(),
            label: format!("{id}V"),
            ok: true,
            values: v.map(Some),
        };
        vec![
            r(1, "voltage", [2.0, 1.0, 1.0, 1.0, 1.0]),
            r(2, "voltage", [1.0, 1.0, 1.0, 1.0, 1.0]),
        ]
    }

    #[test]
    fn a_dominating_value_is_always_first() {
        let design = DesignSettings::default();
        let s = smaa(
            &rows(),
            &design,
            &SmaaSettings {
                samples: 100,
                ..Default::default()
            },
        )
        .unwrap();
        let text = String::from_utf8(acceptability_csv(&s).unwrap()).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "scope,group,case_id,value,rank_given_weights,p_first,mean_rank,central_As,central_Mp,central_Ts,central_lambda_max,central_lambda_min,confidence"
        );
        assert!(lines[1].starts_with("parameter,voltage,1,1V,1,1,1,"));
        assert_eq!(lines[2], "parameter,voltage,2,2V,2,0,2,,,,,,");
        assert!(lines[3].starts_with("global,voltage,1,1V,1,1,1,"));
        let ranks = String::from_utf8(rank_acceptability_csv(&s).unwrap()).unwrap();
        assert_eq!(
            ranks,
            "scope,group,case_id,value,rank,acceptability\n\
             parameter,voltage,1,1V,1,1\nparameter,voltage,1,1V,2,0\n\
             parameter,voltage,2,2V,1,0\nparameter,voltage,2,2V,2,1\n\
             global,voltage,1,1V,1,1\nglobal,voltage,1,1V,2,0\n\
             global,voltage,2,2V,1,0\nglobal,voltage,2,2V,2,1\n"
        );
    }
}
