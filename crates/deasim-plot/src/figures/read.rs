//! The readers of the files the figures are drawn from; they draw nothing.
//!
//! - the generic numeric reader: the named columns of a CSV, for the per-group
//!   long-format files `figures/PREFIX_*.csv` (one block of rows per parameter value,
//!   its first column) and a run's `trajectory.csv` and `spectrum.csv`; an empty cell
//!   is NaN;
//! - typed rows (`serde`) for the files whose columns are fixed: the ranking files
//!   (`ranking.csv`, `radar.csv`, `comprehensive.csv`), `parameter_influence.csv`,
//!   `modulator/influence_by_prestretch.csv`, `frequency_response.csv`, the static
//!   curve of `deasim statics --curve` and the two files of `deasim fit`
//!   (`NAME.fit.csv`, `NAME.fit_curve.csv`);
//! - the JSON files of a run (`indicators.json`, `frequency_response.json`), through
//!   the science library's size-checked text reader.
//!
//! Rows are counted as a text editor counts lines of a file without quoted line
//! breaks: the header is row 1, the first record row 2.

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use serde::Deserialize;
use serde_json::Value;
use std::path::Path;

/// Rows of a long-format CSV grouped by its first column (in order of first
/// appearance), with the named numeric columns (empty cells → NaN).
pub(super) type Long = Vec<(String, Vec<Vec<f64>>)>;

/// A CSV reader on `path` and its header row.
fn open(path: &Path) -> Result<(csv::Reader<std::fs::File>, csv::StringRecord)> {
    let csv_err = |source| Error::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut r = csv::Reader::from_path(path).map_err(csv_err)?;
    let header = r.headers().map_err(csv_err)?.clone();
    Ok((r, header))
}

/// The position of each of `columns` in `header`.
fn positions(path: &Path, header: &csv::StringRecord, columns: &[&str]) -> Result<Vec<usize>> {
    columns
        .iter()
        .map(|c| {
            header
                .iter()
                .position(|h| h == *c)
                .ok_or_else(|| Error::MissingColumn {
                    path: path.to_path_buf(),
                    column: c.to_string(),
                })
        })
        .collect()
}

/// The row number of the `k`-th record (0-based): the header is row 1.
fn row_number(k: usize) -> u64 {
    k as u64 + 2
}

/// A per-group long-format file (`figures/PREFIX_*.csv`): the named columns of
/// each block of rows that shares its first column.
pub(super) fn read_long(path: &Path, columns: &[&str]) -> Result<Long> {
    read_numeric(path, columns, true)
}

/// A plain CSV (one header row) as a vector of the named columns.
pub(super) fn read_columns(path: &Path, columns: &[&str]) -> Result<Vec<Vec<f64>>> {
    Ok(read_numeric(path, columns, false)?
        .pop()
        .map(|(_, c)| c)
        .unwrap_or_else(|| vec![Vec::new(); columns.len()]))
}

/// The named numeric columns of a CSV, grouped by its first column when `grouped`
/// (else all rows in one group).
fn read_numeric(path: &Path, columns: &[&str], grouped: bool) -> Result<Long> {
    let (mut r, header) = open(path)?;
    let idx = positions(path, &header, columns)?;
    let mut out: Long = Vec::new();
    for (k, rec) in r.records().enumerate() {
        let row = row_number(k);
        let rec = rec.map_err(|source| Error::BadRow {
            path: path.to_path_buf(),
            row,
            source,
        })?;
        let label = if grouped {
            rec.get(0).unwrap_or("")
        } else {
            ""
        };
        let pos = match out.iter().position(|(l, _)| l == label) {
            Some(p) => p,
            None => {
                out.push((label.to_string(), vec![Vec::new(); columns.len()]));
                out.len() - 1
            }
        };
        for (c, &j) in idx.iter().enumerate() {
            let cell = rec.get(j).unwrap_or("");
            let v = if cell.is_empty() {
                f64::NAN
            } else {
                cell.parse::<f64>().map_err(|source| Error::NotANumber {
                    path: path.to_path_buf(),
                    row,
                    column: columns[c].to_string(),
                    cell: cell.to_string(),
                    source,
                })?
            };
            out[pos].1[c].push(v);
        }
    }
    Ok(out)
}

/// The rows of a CSV with fixed columns, as `T`; every one of `columns` must be in
/// the header (others are ignored). A cell that does not parse names its row and
/// column.
fn read_rows<T: DeserializeOwned>(path: &Path, columns: &[&str]) -> Result<Vec<T>> {
    let (mut r, header) = open(path)?;
    positions(path, &header, columns)?;
    let mut out = Vec::new();
    for (k, rec) in r.records().enumerate() {
        let row = row_number(k);
        let bad_row = |source| Error::BadRow {
            path: path.to_path_buf(),
            row,
            source,
        };
        let rec = rec.map_err(bad_row)?;
        match rec.deserialize::<T>(Some(&header)) {
            Ok(t) => out.push(t),
            Err(e) => {
                return Err(match e.kind() {
                    csv::ErrorKind::Deserialize { err, .. } => match (err.field(), err.kind()) {
                        (Some(j), csv::DeserializeErrorKind::ParseFloat(source)) => {
                            let j = j as usize;
                            Error::NotANumber {
                                path: path.to_path_buf(),
                                row,
                                column: header.get(j).unwrap_or("").to_string(),
                                cell: rec.get(j).unwrap_or("").to_string(),
                                source: source.clone(),
                            }
                        }
                        _ => bad_row(e),
                    },
                    _ => bad_row(e),
                })
            }
        }
    }
    Ok(out)
}

/// A JSON file written by a run.
pub(crate) fn read_json(path: &Path) -> Result<Value> {
    let t = deasim::base::input::read_text(path, deasim::base::input::MAX_INPUT_BYTES).map_err(
        |source| Error::Unreadable {
            path: path.to_path_buf(),
            source,
        },
    )?;
    serde_json::from_str(&t).map_err(|source| Error::NotJson {
        path: path.to_path_buf(),
        source,
    })
}

/// A row of a ranking file (`ranking.csv`, `radar.csv`, `comprehensive.csv`) as the
/// CSV has it; the columns not read here (`rank`, `case_id`, `area`) are ignored.
#[derive(Debug, Deserialize)]
struct ScoredRow {
    group: String,
    value: String,
    #[serde(rename = "As_norm")]
    as_norm: f64,
    #[serde(rename = "Mp_norm")]
    mp_norm: f64,
    #[serde(rename = "Ts_norm")]
    ts_norm: f64,
    lambda_max_norm: f64,
    lambda_min_norm: f64,
    score: f64,
}

/// The columns of [`ScoredRow`], the normalised indicators in the order of
/// `deasim::design::ranking::Indicator::ALL` (a test holds them to it).
const SCORED_COLUMNS: [&str; 8] = [
    "group",
    "value",
    "score",
    "As_norm",
    "Mp_norm",
    "Ts_norm",
    "lambda_max_norm",
    "lambda_min_norm",
];

/// A row of a ranking file: (group, value, normalised indicators, score).
pub(super) struct Scored {
    /// The parameter group.
    pub group: String,
    /// The parameter value as the study wrote it.
    pub value: String,
    /// The normalised indicators, in the order of the radar axes.
    pub norm: Vec<f64>,
    /// The weighted score.
    pub score: f64,
}

/// A ranking file (`ranking.csv`, `radar.csv`, `comprehensive.csv`).
pub(super) fn read_scored(path: &Path) -> Result<Vec<Scored>> {
    Ok(read_rows::<ScoredRow>(path, &SCORED_COLUMNS)?
        .into_iter()
        .map(|r| Scored {
            group: r.group,
            value: r.value,
            norm: vec![
                r.as_norm,
                r.mp_norm,
                r.ts_norm,
                r.lambda_max_norm,
                r.lambda_min_norm,
            ],
            score: r.score,
        })
        .collect())
}

/// A row of `parameter_influence.csv`; a number that does not parse is shown empty.
#[derive(Debug, Deserialize)]
pub(crate) struct Influence {
    /// The influence rank, as written.
    pub rank: String,
    /// The parameter group.
    pub parameter: String,
    /// The spread of the group's scores.
    #[serde(deserialize_with = "csv::invalid_option")]
    pub spread: Option<f64>,
    /// The group's best value, as written.
    pub best_value: String,
    /// The best value's comprehensive score.
    #[serde(deserialize_with = "csv::invalid_option")]
    pub comprehensive_score: Option<f64>,
}

/// `parameter_influence.csv`.
pub(crate) fn read_influence(path: &Path) -> Result<Vec<Influence>> {
    read_rows(
        path,
        &[
            "rank",
            "parameter",
            "spread",
            "best_value",
            "comprehensive_score",
        ],
    )
}

/// A row of `modulator/influence_by_prestretch.csv`.
#[derive(Debug, Deserialize)]
pub(super) struct ModulatorRow {
    /// The pre-stretch λp of the repeated study.
    pub prestretch: f64,
    /// The parameter group.
    pub parameter: String,
    /// The spread of its scores at that pre-stretch.
    pub spread: f64,
}

/// `modulator/influence_by_prestretch.csv`.
pub(super) fn read_modulator(path: &Path) -> Result<Vec<ModulatorRow>> {
    read_rows(path, &["prestretch", "parameter", "spread"])
}

/// A row of the static curve of `deasim statics --curve FILE.csv`.
#[derive(Debug, Deserialize)]
pub(super) struct StaticPoint {
    /// Thickness stretch λ.
    pub lambda: f64,
    /// Voltage V0 of the one-eighth model, V.
    pub voltage_v: f64,
    /// `true` on a stable branch (any other text: unstable).
    pub stable: String,
}

/// The static curve of `deasim statics --curve`.
pub(super) fn read_static_curve(path: &Path) -> Result<Vec<StaticPoint>> {
    read_rows(path, &["lambda", "voltage_v", "stable"])
}

/// A row of `frequency_response.csv`; an empty amplitude (no steady state) is NaN.
#[derive(Debug, Deserialize)]
struct ResponseRow {
    drive_frequency_hz: Option<f64>,
    up_amplitude: Option<f64>,
    down_amplitude: Option<f64>,
}

/// `frequency_response.csv` as three columns: drive frequency f (Hz) and the steady
/// amplitude of the up- and of the down-sweep (NaN where a cell is empty).
pub(super) fn read_response(path: &Path) -> Result<[Vec<f64>; 3]> {
    let rows: Vec<ResponseRow> = read_rows(
        path,
        &["drive_frequency_hz", "up_amplitude", "down_amplitude"],
    )?;
    let col = |f: fn(&ResponseRow) -> Option<f64>| -> Vec<f64> {
        rows.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect()
    };
    Ok([
        col(|r| r.drive_frequency_hz),
        col(|r| r.up_amplitude),
        col(|r| r.down_amplitude),
    ])
}

/// The loading modes of `deasim fit`, in the order its figure shows them, as its
/// files spell them.
pub(super) const FIT_MODES: [&str; 3] = ["uniaxial", "equibiaxial", "pure-shear"];

/// `mode` of row `k` (0-based) of `path` if it is one of [`FIT_MODES`], else an
/// error naming the file and the row.
fn fit_mode(path: &Path, k: usize, mode: &str) -> Result<()> {
    if FIT_MODES.contains(&mode) {
        Ok(())
    } else {
        Err(deasim::Error::invalid(
            &format!("{}: row {}, column 'mode'", path.display(), row_number(k)),
            mode,
            "expected uniaxial, equibiaxial or pure-shear",
        )
        .into())
    }
}

/// A row of `NAME.fit.csv` of `deasim fit`: one measured point and the fitted law
/// there.
#[derive(Debug, Deserialize)]
pub(super) struct FitPoint {
    /// The loading mode (one of [`FIT_MODES`]).
    pub mode: String,
    /// The stretch λ.
    pub stretch: f64,
    /// The measured nominal stress, Pa.
    pub data_pa: f64,
    /// The fitted law's nominal stress, Pa.
    pub model_pa: f64,
    /// model/data − 1; empty (`None`) where the measured stress is 0.
    pub relative_residual: Option<f64>,
}

/// `NAME.fit.csv` of `deasim fit`; a mode other than [`FIT_MODES`] is refused.
pub(super) fn read_fit_points(path: &Path) -> Result<Vec<FitPoint>> {
    let rows: Vec<FitPoint> = read_rows(
        path,
        &[
            "mode",
            "stretch",
            "data_pa",
            "model_pa",
            "relative_residual",
        ],
    )?;
    for (k, r) in rows.iter().enumerate() {
        fit_mode(path, k, &r.mode)?;
    }
    Ok(rows)
}

/// A row of `NAME.fit_curve.csv` of `deasim fit`: the fitted law at one stretch of
/// one mode, measured or not.
#[derive(Debug, Deserialize)]
pub(super) struct FitCurvePoint {
    /// The loading mode (one of [`FIT_MODES`]).
    pub mode: String,
    /// The stretch λ.
    pub stretch: f64,
    /// The fitted law's nominal stress, Pa.
    pub model_pa: f64,
    /// Whether the law was fitted to data of this mode (`true`/`false`).
    pub has_data: bool,
}

/// `NAME.fit_curve.csv` of `deasim fit`; a mode other than [`FIT_MODES`] is refused.
pub(super) fn read_fit_curve(path: &Path) -> Result<Vec<FitCurvePoint>> {
    let rows: Vec<FitCurvePoint> = read_rows(path, &["mode", "stretch", "model_pa", "has_data"])?;
    for (k, r) in rows.iter().enumerate() {
        fit_mode(path, k, &r.mode)?;
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::path::PathBuf;

    fn temp(name: &str, bytes: &[u8]) -> PathBuf {
        let p = std::env::temp_dir().join(format!("deasim-fig-{}-{name}", std::process::id()));
        std::fs::write(&p, bytes).unwrap();
        p
    }

    #[test]
    fn long_files_group_by_value_in_order_of_appearance() {
        let p = temp("long.csv", b"value,t,lambda\nb,0,1\na,0,2\nb,1,3\na,1,\n");
        let l = read_long(&p, &["t", "lambda"]).unwrap();
        assert_eq!(l.len(), 2);
        assert_eq!(l[0].0, "b");
        assert_eq!(l[0].1[1], vec![1.0, 3.0]);
        assert!(l[1].1[1][1].is_nan(), "empty cell");
        let c = read_columns(&p, &["lambda"]).unwrap();
        assert_eq!(c[0].len(), 4);
    }

    #[test]
    fn bad_cells_and_missing_columns_name_the_file_and_row() {
        let p = temp("bad.csv", b"value,t,lambda\nb,0,1\nb,x,2\n");
        let e = read_long(&p, &["t", "lambda"]).unwrap_err();
        assert!(
            matches!(&e, Error::NotANumber { row: 3, column, cell, .. } if column == "t" && cell == "x"),
            "{e:?}"
        );
        let e = e.to_string();
        assert!(
            e.contains("row 3") && e.contains("'x' is not a number"),
            "{e}"
        );
        let e = read_long(&p, &["frequency_hz"]).unwrap_err().to_string();
        assert!(e.contains("no column 'frequency_hz'"), "{e}");
    }

    #[test]
    fn scored_columns_follow_the_indicator_order() {
        let names: Vec<String> = deasim::design::ranking::Indicator::ALL
            .iter()
            .map(|i| format!("{}_norm", i.name()))
            .collect();
        assert_eq!(
            SCORED_COLUMNS[3..],
            names.iter().map(String::as_str).collect::<Vec<_>>()[..]
        );
        // Columns in another order than the struct's, and extra ones, read by name.
        let p = temp(
            "scored.csv",
            b"rank,score,lambda_min_norm,lambda_max_norm,Ts_norm,Mp_norm,As_norm,value,group,area\n\
              1,0.5,0.5,0.4,0.3,0.2,0.1,20mm,length,9\n",
        );
        let s = read_scored(&p).unwrap();
        assert_eq!(
            (s[0].group.as_str(), s[0].value.as_str()),
            ("length", "20mm")
        );
        assert_eq!(s[0].norm, vec![0.1, 0.2, 0.3, 0.4, 0.5]);
        assert_eq!(s[0].score, 0.5);
    }

    #[test]
    fn typed_rows_name_the_cell_that_is_not_a_number() {
        let p = temp(
            "curve.csv",
            b"lambda,in_plane_stretch,nominal_field_v_per_m,voltage_v,stable\n\
              1,1,0,0,true\n0.9,1.05,1e6,oops,true\n",
        );
        let e = read_static_curve(&p).unwrap_err();
        assert!(
            matches!(&e, Error::NotANumber { row: 3, column, cell, .. } if column == "voltage_v" && cell == "oops"),
            "{e:?}"
        );
        let p = temp("curve2.csv", b"lambda,stable\n1,true\n");
        let e = read_static_curve(&p).unwrap_err().to_string();
        assert!(e.contains("no column 'voltage_v'"), "{e}");
    }

    #[test]
    fn influence_shows_unparsable_numbers_empty() {
        let p = temp(
            "influence.csv",
            b"rank,parameter,spread,best_value,comprehensive_score\n1,length,x,20mm,0.5\n",
        );
        let i = read_influence(&p).unwrap();
        assert_eq!(i[0].spread, None);
        assert_eq!(i[0].comprehensive_score, Some(0.5));
        assert_eq!(i[0].best_value, "20mm");
    }

    #[test]
    fn empty_amplitudes_of_a_response_are_nan() {
        let p = temp(
            "response.csv",
            b"drive_frequency_hz,response_frequency_hz,up_amplitude,down_amplitude\n100,200,0.1,\n",
        );
        let [f, up, down] = read_response(&p).unwrap();
        assert_eq!((f[0], up[0]), (100.0, 0.1));
        assert!(down[0].is_nan());
    }

    #[test]
    fn fit_files_read_empty_residuals_and_refuse_unknown_modes() {
        let p = temp(
            "t.fit.csv",
            b"mode,stretch,data_pa,model_pa,relative_residual\n\
              uniaxial,1,0,0,\nuniaxial,2,100,110,0.1\n",
        );
        let r = read_fit_points(&p).unwrap();
        assert_eq!(r[0].relative_residual, None);
        assert_eq!((r[1].stretch, r[1].relative_residual), (2.0, Some(0.1)));
        let p = temp(
            "t.fit_curve.csv",
            b"mode,stretch,model_pa,has_data\npure-shear,1,0,true\nbiaxial,1,0,false\n",
        );
        let e = read_fit_curve(&p).unwrap_err();
        assert!(e.is_bad_input());
        let e = e.to_string();
        assert!(e.contains("row 3") && e.contains("'biaxial'"), "{e}");
        assert!(e.contains("t.fit_curve.csv"), "{e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 200,
            rng_seed: proptest::test_runner::RngSeed::Fixed(11),
            ..ProptestConfig::default()
        })]
        #[test]
        fn figure_readers_never_panic(body in prop::collection::vec(any::<u8>(), 0..300)) {
            let p = temp("fuzz.csv", &body);
            let _ = read_long(&p, &["t", "lambda"]);
            let _ = read_columns(&p, &["t"]);
            let _ = read_scored(&p);
            let _ = read_influence(&p);
            let _ = read_modulator(&p);
            let _ = read_static_curve(&p);
            let _ = read_response(&p);
            let _ = read_fit_points(&p);
            let _ = read_fit_curve(&p);
        }
    }
}

/// A row of `sensitivity.csv` (Sobol' or Morris columns; the other method's are
/// absent, and an empty cell, an undefined index, is `None`).
#[derive(Debug, Deserialize)]
pub(super) struct SensitivityRow {
    /// The output.
    pub indicator: String,
    /// The factor.
    pub parameter: String,
    /// S1.
    #[serde(default, rename = "S1", deserialize_with = "csv::invalid_option")]
    pub s1: Option<f64>,
    /// S1's 95 % half-width.
    #[serde(default, rename = "S1_conf", deserialize_with = "csv::invalid_option")]
    pub s1_conf: Option<f64>,
    /// ST.
    #[serde(default, rename = "ST", deserialize_with = "csv::invalid_option")]
    pub st: Option<f64>,
    /// ST's 95 % half-width.
    #[serde(default, rename = "ST_conf", deserialize_with = "csv::invalid_option")]
    pub st_conf: Option<f64>,
    /// Base samples without a missing output (Sobol').
    #[serde(default, deserialize_with = "csv::invalid_option")]
    pub samples_used: Option<usize>,
    /// N (Sobol').
    #[serde(default, deserialize_with = "csv::invalid_option")]
    pub samples: Option<usize>,
    /// Elementary effects used (Morris).
    #[serde(default, deserialize_with = "csv::invalid_option")]
    pub effects_used: Option<usize>,
    /// r (Morris).
    #[serde(default, deserialize_with = "csv::invalid_option")]
    pub trajectories: Option<usize>,
    /// μ* (Morris).
    #[serde(default, deserialize_with = "csv::invalid_option")]
    pub mu_star: Option<f64>,
    /// σ (Morris).
    #[serde(default, deserialize_with = "csv::invalid_option")]
    pub sigma: Option<f64>,
}

/// `sensitivity.csv`: whether it holds Sobol' indices (else Morris statistics), and
/// its rows.
pub(super) fn read_sensitivity(path: &Path) -> Result<(bool, Vec<SensitivityRow>)> {
    let (_, header) = open(path)?;
    let sobol = header.iter().any(|h| h == "ST");
    let columns: &[&str] = if sobol {
        &["indicator", "parameter", "S1", "S1_conf", "ST", "ST_conf"]
    } else {
        &["indicator", "parameter", "mu_star", "sigma", "mu_star_conf"]
    };
    Ok((sobol, read_rows(path, columns)?))
}

/// A row of `rank_acceptability.csv` (SMAA, `deasim rank --weight-samples`).
#[derive(Debug, Deserialize)]
pub(super) struct RankShare {
    /// `parameter` (the value among its group's) or `global`.
    pub scope: String,
    /// The parameter group.
    pub group: String,
    /// The parameter value as the study wrote it.
    pub value: String,
    /// The rank, 1 for the best.
    pub rank: usize,
    /// The share of weight draws in which the value took that rank.
    pub acceptability: f64,
}

/// `rank_acceptability.csv`.
pub(super) fn read_rank_shares(path: &Path) -> Result<Vec<RankShare>> {
    read_rows(path, &["scope", "group", "value", "rank", "acceptability"])
}
