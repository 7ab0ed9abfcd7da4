//! `study.json`: the resolved study — its settings as written, and every planned case
//! resolved to SI units — so that any result can be re-run exactly. Its bytes are the
//! study's identity: `--resume` continues only a folder whose `study.json` is the same
//! byte for byte, and the shards of one study share its SHA-256
//! ([`crate::shard::ShardFile::plan_sha256`]).

use crate::error::{Error, Result};
use crate::records::case_json;
use deasim::design::sensitivity::{Factor, Method, Sampling};
use deasim::design::space::Scale;
use deasim::design::study::{self, PlannedCase, Study};
use deasim::run::case::RawValue;
use serde::{Deserialize, Serialize};

/// The file name of a study's resolved settings.
pub const STUDY_FILE: &str = "study.json";

/// A value as the study file wrote it: a number or a text (`"5kV"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Written {
    /// A plain number.
    Number(f64),
    /// A text, usually a number with its unit.
    Text(String),
}

impl From<&RawValue> for Written {
    fn from(v: &RawValue) -> Written {
        match v {
            RawValue::Number(x) => Written::Number(*x),
            RawValue::Text(s) => Written::Text(s.clone()),
        }
    }
}

/// A `[vary]` axis: its key and values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VaryAxis {
    /// The varied key.
    pub key: String,
    /// Its values, as written.
    pub values: Vec<Written>,
}

/// A sensitivity design in `study.json`: the method and its size, the seed and the
/// factors (range ends in SI).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SamplingEntry {
    /// `sobol` or `morris`.
    pub method: String,
    /// N, the base samples (Sobol').
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// Whether the design has the runs of second-order indices (Sobol').
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub second_order: Option<bool>,
    /// r, the trajectories (Morris).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectories: Option<usize>,
    /// p, the grid levels (Morris).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub levels: Option<usize>,
    /// The seed of the design (and of the bootstrap).
    pub seed: u64,
    /// The factors, in design order.
    pub factors: Vec<FactorEntry>,
}

/// One factor of a [`SamplingEntry`]: a range (`min`, `max`, `scale`) or a list of
/// `values`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FactorEntry {
    /// The case key.
    pub key: String,
    /// Lower end of a range (SI).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Upper end of a range (SI).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    /// `linear` or `log` (a range).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<String>,
    /// The levels of a list, as written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<Written>>,
}

impl SamplingEntry {
    /// The entry of `sampling`.
    pub fn new(sampling: &Sampling) -> SamplingEntry {
        let (samples, second_order, trajectories, levels) = match sampling.method {
            Method::Sobol {
                samples,
                second_order,
            } => (Some(samples), Some(second_order), None, None),
            Method::Morris {
                trajectories,
                levels,
            } => (None, None, Some(trajectories), Some(levels)),
        };
        SamplingEntry {
            method: sampling.method.name().to_string(),
            samples,
            second_order,
            trajectories,
            levels,
            seed: sampling.seed,
            factors: sampling
                .factors
                .iter()
                .map(|f| match f {
                    Factor::Range {
                        key,
                        min,
                        max,
                        scale,
                    } => FactorEntry {
                        key: key.clone(),
                        min: Some(*min),
                        max: Some(*max),
                        scale: Some(scale.name().to_string()),
                        values: None,
                    },
                    Factor::Levels { key, values } => FactorEntry {
                        key: key.clone(),
                        min: None,
                        max: None,
                        scale: None,
                        values: Some(values.iter().map(Written::from).collect()),
                    },
                })
                .collect(),
        }
    }

    /// The design it records (validated), or what is wrong with it.
    pub fn sampling(&self) -> std::result::Result<Sampling, String> {
        let need = |x: Option<usize>, name: &str| {
            x.ok_or_else(|| format!("sampling of method '{}' lacks '{name}'", self.method))
        };
        let method = match self.method.as_str() {
            "sobol" => Method::Sobol {
                samples: need(self.samples, "samples")?,
                second_order: self.second_order.unwrap_or(false),
            },
            "morris" => Method::Morris {
                trajectories: need(self.trajectories, "trajectories")?,
                levels: need(self.levels, "levels")?,
            },
            other => return Err(format!("unknown sampling method '{other}'")),
        };
        let factors = self
            .factors
            .iter()
            .map(|f| match (&f.values, f.min, f.max) {
                (Some(values), _, _) => Ok(Factor::Levels {
                    key: f.key.clone(),
                    values: values
                        .iter()
                        .map(|w| match w {
                            Written::Number(x) => RawValue::Number(*x),
                            Written::Text(s) => RawValue::Text(s.clone()),
                        })
                        .collect(),
                }),
                (None, Some(min), Some(max)) => Ok(Factor::Range {
                    key: f.key.clone(),
                    min,
                    max,
                    scale: match f.scale.as_deref() {
                        None | Some("linear") => Scale::Linear,
                        Some("log") => Scale::Log,
                        Some(other) => return Err(format!("unknown scale '{other}'")),
                    },
                }),
                _ => Err(format!(
                    "factor '{}' has neither values nor min and max",
                    f.key
                )),
            })
            .collect::<std::result::Result<Vec<_>, String>>()?;
        let s = Sampling {
            method,
            seed: self.seed,
            factors,
        };
        s.validate().map_err(|e| e.to_string())?;
        Ok(s)
    }
}

/// A planned case's resolved parameters, or why it cannot run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ResolvedCase {
    /// A case that cannot run: the message that says why.
    Invalid {
        /// The message.
        invalid: String,
    },
    /// The resolved case in SI units ([`crate::records::case_json`]).
    Case(serde_json::Value),
}

/// One planned case of `study.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedCaseEntry {
    /// Its number in the plan (the `case_id` of cases.csv).
    pub case_id: usize,
    /// Its plan group.
    pub group: String,
    /// Its label (the varied value as written).
    pub value: String,
    /// The keys set on top of the baseline, as written.
    pub overrides: Vec<(String, Written)>,
    /// The resolved case.
    pub case: ResolvedCase,
}

/// The contents of `study.json`, in its field order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyFile {
    /// The study's name (with the case flags that changed its baseline).
    pub name: String,
    /// The deasim that planned it.
    pub deasim_version: String,
    /// The kind of space: `oat`, `factorial` or `list`.
    pub kind: String,
    /// The `[baseline]` keys, as written.
    pub baseline: Vec<(String, Written)>,
    /// The `[vary]` axes.
    pub vary: Vec<VaryAxis>,
    /// The sensitivity design of a `sobol` or `morris` study (absent for the other
    /// kinds, whose `study.json` is unchanged by it): enough to rebuild the analysis
    /// from the folder alone (`deasim merge`, `deasim plot`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sampling: Option<SamplingEntry>,
    /// The pre-stretches of the `[modulate]` repeat.
    pub modulate_prestretch: Vec<f64>,
    /// The relative tolerance of a study's cases unless set
    /// ([`deasim::design::study::STUDY_RTOL`]).
    pub default_rtol: f64,
    /// The absolute tolerance of a study's cases unless set
    /// ([`deasim::design::study::STUDY_ATOL`]).
    pub default_atol: f64,
    /// Every planned case, by id.
    pub cases: Vec<PlannedCaseEntry>,
}

impl StudyFile {
    /// The study file of `study` planned as `plan`.
    pub fn new(study: &Study, plan: &[PlannedCase]) -> StudyFile {
        let written = |kv: &[(String, RawValue)]| -> Vec<(String, Written)> {
            kv.iter().map(|(k, v)| (k.clone(), v.into())).collect()
        };
        StudyFile {
            name: study.name.clone(),
            deasim_version: env!("CARGO_PKG_VERSION").to_string(),
            kind: study.kind.name().to_string(),
            baseline: written(&study.baseline),
            vary: study
                .axes
                .iter()
                .map(|a| VaryAxis {
                    key: a.key.clone(),
                    values: a.values.iter().map(Written::from).collect(),
                })
                .collect(),
            sampling: study.sampling.as_ref().map(SamplingEntry::new),
            modulate_prestretch: study.modulator.clone(),
            default_rtol: study::STUDY_RTOL,
            default_atol: study::STUDY_ATOL,
            cases: plan
                .iter()
                .map(|p| PlannedCaseEntry {
                    case_id: p.id,
                    group: p.group.clone(),
                    value: p.label.clone(),
                    overrides: written(&p.overrides),
                    case: match &p.case {
                        Ok(c) => ResolvedCase::Case(case_json(c)),
                        Err(e) => ResolvedCase::Invalid { invalid: e.clone() },
                    },
                })
                .collect(),
        }
    }

    /// The bytes of `study.json`: pretty JSON and a newline.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut text =
            serde_json::to_string_pretty(self).map_err(|e| Error::encode(STUDY_FILE, e))?;
        text.push('\n');
        Ok(text.into_bytes())
    }
}

/// The bytes of `study.json` for `study` planned as `plan`.
pub fn study_json(study: &Study, plan: &[PlannedCase]) -> Result<Vec<u8>> {
    StudyFile::new(study, plan).to_bytes()
}
