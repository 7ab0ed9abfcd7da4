//! `study.json`: the resolved study — its settings as written, and every planned case
//! resolved to SI units — so that any result can be re-run exactly. Its bytes are the
//! study's identity: `--resume` continues only a folder whose `study.json` is the same
//! byte for byte, and the shards of one study share its SHA-256
//! ([`crate::shard::ShardFile::plan_sha256`]).

use crate::error::{Error, Result};
use crate::records::case_json;
use deasim::case::RawValue;
use deasim::study::{self, PlannedCase, Study};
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
    /// The pre-stretches of the `[modulate]` repeat.
    pub modulate_prestretch: Vec<f64>,
    /// The relative tolerance of a study's cases unless set
    /// ([`deasim::study::STUDY_RTOL`]).
    pub default_rtol: f64,
    /// The absolute tolerance of a study's cases unless set
    /// ([`deasim::study::STUDY_ATOL`]).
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
