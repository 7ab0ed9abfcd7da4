//! The files of a global sensitivity study ([`deasim::design::sensitivity`]):
//! `sensitivity.csv` (one row per output and factor) and, for a Sobol' design with
//! second-order runs, `sensitivity_second_order.csv` (one row per output and pair).
//!
//! **Outputs** ([`OUTPUTS`]), read from each case's record in `cases.csv`: the five
//! indicators As, Mp, Ts, λmax, λmin (`steady_amplitude`, `overshoot_percent`,
//! `settling_time`, `lambda_max`, `lambda_min`), `dominant_frequency_hz`,
//! `natural_frequency_hz` and `score`, the design method's weighted score S of the
//! case among all the study's cases (equal weights, the default directions:
//! [`deasim::design::ranking::normalize`] over every row).
//!
//! **Missing outputs, explicitly.** A case that is not `ok` (invalid parameters, a
//! collapsed or failed run) and a chaotic case (its one-period indicators are one draw
//! from its attractor, which the tolerance picks) give NaN for every output; a Ts that
//! never settles is NaN for `settling_time` (the score counts it as the worst Ts, as
//! the ranking does). The estimators leave out what a NaN enters (a Sobol' block, a
//! Morris elementary effect) and nothing is imputed: the columns `samples_used`
//! (of N) and `effects_used` (of r) say how much of the design each row rests on, and
//! [`SensitivityFiles::dropped`] counts the cases left out and why. Where an output
//! has no variance over the runs left (a constant, or no run left) its indices are
//! NaN, written as empty cells.
//!
//! Indices are estimated with [`deasim::design::sensitivity::DEFAULT_RESAMPLES`] bootstrap
//! resamples of the design's seed: the files are the same bytes for the same study.

use crate::cases::CaseRecord;
use crate::error::{Error, Result};
use crate::folder::write_atomic;
use deasim::design::ranking::{normalize, DesignSettings, Row};
use deasim::design::sensitivity::{self, Bootstrap, Method, Sampling};
use std::path::{Path, PathBuf};

/// The file of the indices.
pub const SENSITIVITY_FILE: &str = "sensitivity.csv";
/// The file of the second-order indices.
pub const SECOND_ORDER_FILE: &str = "sensitivity_second_order.csv";

/// The outputs whose sensitivity is estimated, as named in `sensitivity.csv`'s
/// `indicator` column (the columns of `cases.csv`, and `score`).
pub const OUTPUTS: [&str; 8] = [
    "steady_amplitude",
    "overshoot_percent",
    "settling_time",
    "lambda_max",
    "lambda_min",
    "dominant_frequency_hz",
    "natural_frequency_hz",
    "score",
];

/// Why cases were left out of the analysis.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Dropped {
    /// Cases whose parameters were invalid.
    pub invalid: usize,
    /// Cases whose run failed (collapsed, out of steps, …).
    pub failed: usize,
    /// Chaotic cases.
    pub chaotic: usize,
    /// Cases whose Ts never settled (left out of `settling_time` only).
    pub unsettled: usize,
}

impl Dropped {
    /// Cases left out of every output.
    pub fn total(&self) -> usize {
        self.invalid + self.failed + self.chaotic
    }
}

/// What [`write_sensitivity_files`] wrote.
#[derive(Debug, Clone)]
pub struct SensitivityFiles {
    /// The files, `sensitivity.csv` first.
    pub files: Vec<PathBuf>,
    /// The cases left out, by reason.
    pub dropped: Dropped,
    /// The runs of the design.
    pub runs: usize,
    /// What `samples_used` and `effects_used` count of: N base samples (Sobol') or
    /// r trajectories (Morris).
    pub base: usize,
    /// The rows of `sensitivity.csv`.
    pub rows: Vec<SensitivityRow>,
}

/// The analysis of a sensitivity study ([`sensitivity()`]): its rows and the bytes of
/// its files.
#[derive(Debug, Clone)]
pub struct Sensitivity {
    /// The bytes of `sensitivity.csv`.
    pub csv: Vec<u8>,
    /// The bytes of `sensitivity_second_order.csv` (a Sobol' design with second-order
    /// runs).
    pub second_order_csv: Option<Vec<u8>>,
    /// The cases left out, by reason.
    pub dropped: Dropped,
    /// The runs of the design.
    pub runs: usize,
    /// What `samples_used` and `effects_used` count of: N base samples (Sobol') or
    /// r trajectories (Morris).
    pub base: usize,
    /// The rows of `sensitivity.csv`.
    pub rows: Vec<SensitivityRow>,
}

/// One row of `sensitivity.csv`.
#[derive(Debug, Clone, PartialEq)]
pub enum SensitivityRow {
    /// Sobol' indices of one output to one factor.
    Sobol {
        /// The output.
        output: &'static str,
        /// The factor's key.
        parameter: String,
        /// First order S1 with its 95 % half-width.
        first: sensitivity::Estimate,
        /// Total ST with its 95 % half-width.
        total: sensitivity::Estimate,
        /// Base samples (blocks) without a missing output, of N.
        samples_used: usize,
    },
    /// Morris statistics of one output to one factor.
    Morris {
        /// The output.
        output: &'static str,
        /// The factor's key.
        parameter: String,
        /// μ, μ*, σ, μ*'s half-width and the effects used.
        effect: sensitivity::MorrisEffect,
    },
}

/// The value of output `name` of a record (NaN where missing, see the module
/// documentation), given its score.
fn output(r: &CaseRecord, name: &str, score: f64) -> f64 {
    if r.status != "ok" || r.regime == "chaotic" {
        return f64::NAN;
    }
    let v = match name {
        "steady_amplitude" => r.steady_amplitude,
        "overshoot_percent" => r.overshoot_percent,
        "settling_time" => r.settling_time,
        "lambda_max" => r.lambda_max,
        "lambda_min" => r.lambda_min,
        "dominant_frequency_hz" => r.dominant_frequency_hz,
        "natural_frequency_hz" => r.natural_frequency_hz,
        _ => Some(score),
    };
    v.filter(|x| x.is_finite()).unwrap_or(f64::NAN)
}

/// The cases' scores S among all of them (equal weights, default directions).
fn scores(records: &[CaseRecord]) -> Vec<f64> {
    let rows: Vec<Row> = crate::cases::design_rows(records, None);
    let refs: Vec<&Row> = rows.iter().collect();
    let settings = DesignSettings::default();
    let scored = normalize(&refs, &settings);
    let mut by_id = vec![f64::NAN; records.len()];
    for s in scored {
        if let Some(slot) = records.iter().position(|r| r.case_id == s.id) {
            by_id[slot] = s.score;
        }
    }
    by_id
}

/// Counts the records left out, by reason.
fn dropped(records: &[CaseRecord]) -> Dropped {
    let mut d = Dropped::default();
    for r in records {
        match r.status.as_str() {
            "ok" if r.regime == "chaotic" => d.chaotic += 1,
            "ok" if r.settling_time.is_none() => d.unsettled += 1,
            "ok" => {}
            "invalid" => d.invalid += 1,
            _ => d.failed += 1,
        }
    }
    d
}

/// A cell: the shortest round-trip decimal, empty for NaN.
fn cell(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// Estimates the indices of every output of `records` (the cases of a study of
/// design `sampling`, by id) and writes `sensitivity.csv` (and
/// `sensitivity_second_order.csv`) into `dir`.
///
/// Errors: those of [`sensitivity()`], I/O.
pub fn write_sensitivity_files(
    dir: &Path,
    sampling: &Sampling,
    records: &[CaseRecord],
) -> Result<SensitivityFiles> {
    let a = sensitivity(sampling, records)?;
    let mut files = vec![dir.join(SENSITIVITY_FILE)];
    write_atomic(&files[0], &a.csv)?;
    if let Some(second) = &a.second_order_csv {
        files.push(dir.join(SECOND_ORDER_FILE));
        write_atomic(&files[1], second)?;
    }
    Ok(SensitivityFiles {
        files,
        dropped: a.dropped,
        runs: a.runs,
        base: a.base,
        rows: a.rows,
    })
}

/// Estimates the indices of every output of `records` (the cases of a study of
/// design `sampling`, by id): the rows and bytes of the files, written by no one
/// (the Python package returns them).
///
/// Errors: records that are not the design's runs (a count or id mismatch).
pub fn sensitivity(sampling: &Sampling, records: &[CaseRecord]) -> Result<Sensitivity> {
    let design = sampling.design()?;
    let runs = design.points.len();
    if records.len() != runs || records.iter().enumerate().any(|(i, r)| r.case_id != i) {
        return Err(Error::Input(deasim::Error::invalid(
            "cases",
            &format!("{} records", records.len()),
            &format!(
                "the {runs} runs of the {} design, by case id",
                sampling.method.name()
            ),
        )));
    }
    let d = sampling.factors.len();
    let score = scores(records);
    // One output of every run, in design order.
    let outputs = |name: &str| -> Vec<f64> {
        records
            .iter()
            .zip(&score)
            .map(|(r, &s)| output(r, name, s))
            .collect()
    };
    let bootstrap = Bootstrap {
        resamples: sensitivity::DEFAULT_RESAMPLES,
        seed: sampling.seed,
    };
    let mut rows = Vec::new();
    let mut table = String::new();
    let mut second = String::new();
    match sampling.method {
        Method::Sobol {
            samples,
            second_order,
        } => {
            table.push_str("indicator,parameter,S1,S1_conf,ST,ST_conf,samples_used,samples\n");
            if second_order {
                second.push_str("indicator,parameter_i,parameter_k,S2,S2_conf,samples_used\n");
            }
            for name in OUTPUTS {
                let y = outputs(name);
                let ix = sensitivity::sobol_indices(&y, d, second_order, bootstrap)?;
                for (i, f) in sampling.factors.iter().enumerate() {
                    let (s1, st) = (ix.first[i], ix.total[i]);
                    table.push_str(&format!(
                        "{name},{},{},{},{},{},{},{samples}\n",
                        f.key(),
                        cell(s1.value),
                        cell(s1.conf),
                        cell(st.value),
                        cell(st.conf),
                        ix.blocks_used
                    ));
                    rows.push(SensitivityRow::Sobol {
                        output: name,
                        parameter: f.key().to_string(),
                        first: s1,
                        total: st,
                        samples_used: ix.blocks_used,
                    });
                }
                for (i, k, e) in &ix.second {
                    second.push_str(&format!(
                        "{name},{},{},{},{},{}\n",
                        sampling.factors[*i].key(),
                        sampling.factors[*k].key(),
                        cell(e.value),
                        cell(e.conf),
                        ix.blocks_used
                    ));
                }
            }
        }
        Method::Morris { trajectories, .. } => {
            table.push_str(
                "indicator,parameter,mu,mu_star,sigma,mu_star_conf,effects_used,trajectories\n",
            );
            for name in OUTPUTS {
                let y = outputs(name);
                let effects = sensitivity::morris_effects(&design.trajectories, &y, d, bootstrap)?;
                for (f, e) in sampling.factors.iter().zip(effects) {
                    table.push_str(&format!(
                        "{name},{},{},{},{},{},{},{trajectories}\n",
                        f.key(),
                        cell(e.mu),
                        cell(e.mu_star),
                        cell(e.sigma),
                        cell(e.mu_star_conf),
                        e.effects_used
                    ));
                    rows.push(SensitivityRow::Morris {
                        output: name,
                        parameter: f.key().to_string(),
                        effect: e,
                    });
                }
            }
        }
    }
    Ok(Sensitivity {
        csv: table.into_bytes(),
        second_order_csv: (!second.is_empty()).then(|| second.into_bytes()),
        dropped: dropped(records),
        runs,
        base: match sampling.method {
            Method::Sobol { samples, .. } => samples,
            Method::Morris { trajectories, .. } => trajectories,
        },
        rows,
    })
}
