//! The files of a failure envelope (`deasim envelope`, [`deasim::physics::envelope::envelope`]):
//!
//! - `envelope.csv`: one row per pre-stretch λₚ with the voltage V₀ (one-eighth
//!   model, V; 2V₀ across the film) at which each limit is first reached, for a slow
//!   ramp (`static_*`) and for a step from the pre-stretched state (`step_*`,
//!   `dynamic_pull_in_v`), and the lowest of each set (`*_allowable_v`). An empty
//!   cell: not reached below the envelope's highest voltage, or no such limit given;
//! - `envelope.json`: what it was computed for (the material with its limits, H₀,
//!   the preload, the ranges).

use crate::error::{Error, Result};
use crate::folder::write_atomic;
use crate::records::{material_json, MaterialRecord};
use deasim::physics::envelope::EnvelopeRow;
use deasim::physics::material::Material;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One row of `envelope.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeRecord {
    /// λₚ.
    pub prestretch: f64,
    /// Static (slow-ramp) pull-in, V.
    pub static_pull_in_v: Option<f64>,
    /// Breakdown on a slow ramp, V.
    pub static_breakdown_v: Option<f64>,
    /// Rupture on a slow ramp, V.
    pub static_rupture_v: Option<f64>,
    /// The lowest of the slow-ramp limits, V.
    pub static_allowable_v: Option<f64>,
    /// Dynamic pull-in of a step, V.
    pub dynamic_pull_in_v: Option<f64>,
    /// Breakdown at a step's thin turning point, V.
    pub step_breakdown_v: Option<f64>,
    /// Rupture at a step's thin turning point, V.
    pub step_rupture_v: Option<f64>,
    /// Loss of tension during a step's swing, V (0: without any voltage).
    pub step_tension_loss_v: Option<f64>,
    /// The lowest of the step limits, V.
    pub step_allowable_v: Option<f64>,
}

impl From<&EnvelopeRow> for EnvelopeRecord {
    fn from(r: &EnvelopeRow) -> Self {
        EnvelopeRecord {
            prestretch: r.prestretch,
            static_pull_in_v: r.static_pull_in_v,
            static_breakdown_v: r.static_breakdown_v,
            static_rupture_v: r.static_rupture_v,
            static_allowable_v: r.static_allowable_v(),
            dynamic_pull_in_v: r.dynamic_pull_in_v,
            step_breakdown_v: r.step_breakdown_v,
            step_rupture_v: r.step_rupture_v,
            step_tension_loss_v: r.step_tension_loss_v,
            step_allowable_v: r.step_allowable_v(),
        }
    }
}

/// `envelope.json`: what an envelope was computed for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeJson {
    /// The material, with its limits.
    pub material: MaterialRecord,
    /// The effective rupture stretch (given, or a Gent lock), in-plane.
    pub rupture_stretch: Option<f64>,
    /// H₀, m.
    pub thickness_m: f64,
    /// `dead-load` or `released`.
    pub preload: String,
    /// The first and last λₚ and their count.
    pub prestretch_range: [f64; 2],
    /// Number of pre-stretches.
    pub points: usize,
    /// The voltage range, V.
    pub voltage_range_v: [f64; 2],
    /// The version of deasim that wrote the file.
    pub deasim_version: String,
}

/// Most pre-stretches of one envelope.
pub const MAX_POINTS: usize = 2000;

/// What one failure envelope is computed for, checked: the film (the material with
/// its limits, H₀, the preload) and the grid (λₚ evenly from FROM to TO, voltages up
/// to the range's end). The CLI's `deasim envelope` and Python's `deasim.envelope`
/// both build one, so that they compute and write the same.
#[derive(Debug, Clone)]
pub struct EnvelopeSpec {
    /// The material, with the limits of the envelope.
    pub material: Material,
    /// H₀, m.
    pub half_thickness: f64,
    /// `dead-load` or `released`.
    pub preload: deasim::physics::model::Preload,
    /// The pre-stretches, in order.
    pub prestretches: Vec<f64>,
    /// The voltage range [FROM, TO], V (one-eighth model).
    pub voltage_range: [f64; 2],
}

/// Overrides of a material's failure limits (`None`: the material's own).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LimitOverrides {
    /// E_B0, V/m.
    pub breakdown_field: Option<f64>,
    /// k of E_B = E_B0·λ^(−k).
    pub breakdown_field_exponent: Option<f64>,
    /// Rupture stretch (in-plane).
    pub rupture_stretch: Option<f64>,
}

impl EnvelopeSpec {
    /// Checks and builds the envelope of `case`'s film (its material, H₀ and preload)
    /// over `points` pre-stretches from `prestretch.0` to `prestretch.1` and the
    /// voltages `voltages` (V₀, one-eighth model), with `limits` laid on the
    /// material's. Bad input is a typed error naming the parameter.
    pub fn new(
        case: &deasim::run::case::Case,
        prestretch: (f64, f64),
        points: usize,
        voltages: (f64, f64),
        limits: LimitOverrides,
    ) -> Result<Self> {
        let bad = |e: deasim::Error| Error::Input(e);
        let text = |a: f64, b: f64| format!("{a}..{b}");
        deasim::physics::prestretch::validate_prestretch(prestretch.0).map_err(bad)?;
        deasim::physics::prestretch::validate_prestretch(prestretch.1).map_err(bad)?;
        if prestretch.1 <= prestretch.0 {
            return Err(bad(deasim::Error::invalid(
                "prestretch-range",
                &text(prestretch.0, prestretch.1),
                "TO must be larger than FROM",
            )));
        }
        if voltages.1 <= voltages.0 || !voltages.1.is_finite() {
            return Err(bad(deasim::Error::invalid(
                "voltage-range",
                &text(voltages.0, voltages.1),
                "TO must be larger than FROM",
            )));
        }
        if voltages.0 < 0.0 {
            return Err(bad(deasim::Error::out_of_range(
                "voltage-range",
                voltages.0,
                "starts at 0 V or above (the envelope is symmetric in V0)",
            )));
        }
        if !(2..=MAX_POINTS).contains(&points) {
            return Err(bad(deasim::Error::out_of_range(
                "points",
                points as f64,
                "must be between 2 and 2000",
            )));
        }
        let given = case.material.limits();
        let limits = deasim::physics::material::FailureLimits::new(
            limits.breakdown_field.or(given.breakdown_field()),
            limits
                .breakdown_field_exponent
                .unwrap_or(given.breakdown_field_exponent()),
            limits.rupture_stretch.or(given.rupture_stretch()),
        )
        .map_err(bad)?;
        let (lp0, lp1) = prestretch;
        Ok(EnvelopeSpec {
            material: case.material.clone().with_limits(limits),
            half_thickness: case.geometry.half_thickness(),
            preload: case.preload,
            prestretches: (0..points)
                .map(|i| lp0 + (lp1 - lp0) * i as f64 / (points - 1) as f64)
                .collect(),
            voltage_range: [voltages.0, voltages.1],
        })
    }

    /// The envelope's rows ([`deasim::physics::envelope::envelope`]).
    pub fn compute(&self) -> deasim::Result<Vec<EnvelopeRow>> {
        deasim::physics::envelope::envelope(
            &self.material,
            self.half_thickness,
            self.preload == deasim::physics::model::Preload::Released,
            &self.prestretches,
            self.voltage_range[1],
        )
    }

    /// `envelope.json`'s record of `rows` ([`envelope_record`]).
    pub fn record(&self, rows: &[EnvelopeRow]) -> Result<EnvelopeJson> {
        envelope_record(
            rows,
            &self.material,
            self.half_thickness,
            self.preload.name(),
            self.voltage_range,
        )
    }

    /// Writes `envelope.csv` and `envelope.json` of `rows` into `dir`
    /// ([`write_envelope`]).
    pub fn write(&self, dir: &Path, rows: &[EnvelopeRow]) -> Result<Vec<PathBuf>> {
        write_envelope(
            dir,
            rows,
            &self.material,
            self.half_thickness,
            self.preload.name(),
            self.voltage_range,
        )
    }
}

/// `envelope.csv` of `rows`.
pub fn envelope_csv(rows: &[EnvelopeRow]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(EnvelopeRecord::from(r))
            .map_err(|e| Error::encode("envelope.csv", e))?;
    }
    w.into_inner()
        .map_err(|e| Error::encode("envelope.csv", e.into_error()))
}

/// `envelope.json`'s record of `rows`.
pub fn envelope_record(
    rows: &[EnvelopeRow],
    material: &Material,
    thickness: f64,
    preload: &str,
    voltage_range: [f64; 2],
) -> Result<EnvelopeJson> {
    Ok(EnvelopeJson {
        material: serde_json::from_value(material_json(material))
            .map_err(|e| Error::encode("envelope.json", e))?,
        rupture_stretch: material.rupture_stretch(),
        thickness_m: thickness,
        preload: preload.to_string(),
        prestretch_range: [
            rows.first().map_or(f64::NAN, |r| r.prestretch),
            rows.last().map_or(f64::NAN, |r| r.prestretch),
        ],
        points: rows.len(),
        voltage_range_v: voltage_range,
        deasim_version: env!("CARGO_PKG_VERSION").into(),
    })
}

/// Writes `envelope.csv` and `envelope.json` into `dir`; returns the files written.
pub fn write_envelope(
    dir: &Path,
    rows: &[EnvelopeRow],
    material: &Material,
    thickness: f64,
    preload: &str,
    voltage_range: [f64; 2],
) -> Result<Vec<PathBuf>> {
    let csv_path = dir.join("envelope.csv");
    write_atomic(&csv_path, &envelope_csv(rows)?)?;
    let record = envelope_record(rows, material, thickness, preload, voltage_range)?;
    let json_path = dir.join("envelope.json");
    let mut text =
        serde_json::to_string_pretty(&record).map_err(|e| Error::encode("envelope.json", e))?;
    text.push('\n');
    write_atomic(&json_path, text.as_bytes())?;
    Ok(vec![csv_path, json_path])
}

/// Reads `envelope.csv` and `envelope.json` of `dir` back (for the figure).
pub fn read_envelope(dir: &Path) -> Result<(Vec<EnvelopeRecord>, EnvelopeJson)> {
    let csv_path = dir.join("envelope.csv");
    let text = deasim::base::input::read_text(&csv_path, deasim::base::input::MAX_INPUT_BYTES)?;
    let mut rows = Vec::new();
    for (i, r) in csv::Reader::from_reader(text.as_bytes())
        .deserialize()
        .enumerate()
    {
        rows.push(r.map_err(|e| {
            Error::Input(deasim::Error::File {
                path: csv_path.clone(),
                message: format!("row {}: {e}", i + 1),
            })
        })?);
    }
    let json_path = dir.join("envelope.json");
    let text = deasim::base::input::read_text(&json_path, deasim::base::input::MAX_INPUT_BYTES)?;
    let info = serde_json::from_str(&text).map_err(|e| {
        Error::Input(deasim::Error::File {
            path: json_path.clone(),
            message: e.to_string(),
        })
    })?;
    Ok((rows, info))
}

/// `critical_amplitude.json`: the critical amplitude of a case's drive
/// ([`deasim::analysis::critical::critical_amplitude`]) with its bracket, scan and the case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriticalAmplitudeJson {
    /// The critical amplitude V₀ (one-eighth model), V; `None`: none up to the bound.
    pub critical_amplitude_v: Option<f64>,
    /// The largest amplitude known to survive, V.
    pub survives_v: f64,
    /// The smallest amplitude known to pull in, V.
    pub pulls_in_v: Option<f64>,
    /// When the run at `pulls_in_v` collapsed, s.
    pub pull_in_time_s: Option<f64>,
    /// The largest amplitude tried, V.
    pub max_amplitude_v: f64,
    /// The scan's amplitudes, V.
    pub scan_amplitudes_v: Vec<f64>,
    /// Whether each scanned amplitude pulled the film in.
    pub scan_pulled_in: Vec<bool>,
    /// Runs made.
    pub runs: usize,
    /// The dynamic pull-in of a step (energy method), V, for comparison.
    pub dynamic_pull_in_voltage_v: Option<f64>,
    /// The static pull-in voltage, V.
    pub static_pull_in_voltage_v: Option<f64>,
    /// The case (its drive amplitude is `max_amplitude_v`).
    pub case: crate::records::CaseJson,
    /// The version of deasim that wrote the file.
    pub deasim_version: String,
}

/// `critical_amplitude.json`'s record of `found` for `case`.
pub fn critical_amplitude_record(
    case: &deasim::run::case::Case,
    found: &deasim::analysis::critical::CriticalAmplitude,
) -> CriticalAmplitudeJson {
    let model = case.model().ok();
    CriticalAmplitudeJson {
        critical_amplitude_v: found.voltage_v,
        survives_v: found.survives_v,
        pulls_in_v: found.pulls_in_v,
        pull_in_time_s: found.pull_in_time_s,
        max_amplitude_v: case.drive.amplitude(),
        scan_amplitudes_v: found.scan.iter().map(|s| s.0).collect(),
        scan_pulled_in: found.scan.iter().map(|s| s.1).collect(),
        runs: found.runs,
        dynamic_pull_in_voltage_v: model.as_ref().and_then(|m| m.dynamic_pull_in_voltage()),
        static_pull_in_voltage_v: model.as_ref().and_then(|m| m.critical_voltage()),
        case: crate::records::CaseJson::from(case),
        deasim_version: env!("CARGO_PKG_VERSION").into(),
    }
}

/// Writes `critical_amplitude.json` into `dir`; returns its path.
pub fn write_critical_amplitude(
    dir: &Path,
    case: &deasim::run::case::Case,
    found: &deasim::analysis::critical::CriticalAmplitude,
) -> Result<PathBuf> {
    let record = critical_amplitude_record(case, found);
    let path = dir.join("critical_amplitude.json");
    let mut text = serde_json::to_string_pretty(&record)
        .map_err(|e| Error::encode("critical_amplitude.json", e))?;
    text.push('\n');
    write_atomic(&path, text.as_bytes())?;
    Ok(path)
}
