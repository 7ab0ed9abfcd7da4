//! Merging the shards of a study ([`crate::shard`]) into the folder the whole study
//! writes: `study.json`, `cases.csv` and `cases/ID/` byte-identical to an unsharded
//! run, `journal.jsonl` with the same records in case order (as an unsharded run
//! rewrites its journal once complete).
//!
//! [`check_shards`] reads and checks the shard folders without writing anything:
//! - each is complete: it has its `manifest.json` (an incomplete shard is named, with
//!   the advice to run it again with `--resume`) and its files match it;
//! - all belong to the same study: the same plan fingerprint (SHA-256 of
//!   `study.json`), the same result format, the same N;
//! - K = 1..N each exactly once;
//! - each shard's journal holds exactly its cases, so no case is missing or
//!   duplicated across the set.
//!
//! [`write_merged`] then writes the merged folder (the caller holds its lock and
//! writes its manifest).

use crate::cases::{records_csv, CaseRecord};
use crate::error::{io, Error, Result};
use crate::folder::{sha256_hex, verify, write_atomic, MANIFEST};
use crate::journal::{journal_line, read_records, JOURNAL};
use crate::shard::{Shard, ShardFile, RESULT_FORMAT, SHARD_FILE};
use crate::study_file::STUDY_FILE;
use std::path::{Path, PathBuf};

/// A checked set of shards: everything the merged folder is made of.
#[derive(Debug)]
pub struct ShardSet {
    /// The shard folders, by K.
    pub dirs: Vec<PathBuf>,
    /// Their `shard.json`, by K.
    pub shards: Vec<ShardFile>,
    /// The bytes of the study's `study.json` (the same in every shard).
    pub study_json: Vec<u8>,
    /// The records of every case of the study, by id.
    pub records: Vec<CaseRecord>,
}

impl ShardSet {
    /// The study's name (from its `study.json`).
    pub fn study_name(&self) -> String {
        #[derive(serde::Deserialize)]
        struct Name {
            name: String,
        }
        serde_json::from_slice::<Name>(&self.study_json)
            .map(|n| n.name)
            .unwrap_or_default()
    }
}

fn refused(message: String) -> Error {
    Error::Shards(message)
}

/// Reads one shard folder: complete, verified, with its `shard.json`.
fn read_shard(dir: &Path) -> Result<ShardFile> {
    let shown = dir.display();
    if !dir.is_dir() {
        return Err(refused(format!("shard folder {shown} does not exist")));
    }
    let has = |name: &str| dir.join(name).exists();
    if !has(MANIFEST) {
        if has(JOURNAL) || has(STUDY_FILE) {
            return Err(refused(format!(
                "shard {shown} is incomplete (no manifest.json: its run was interrupted or is still running): finish it with its `deasim study … --shard K/N` command and --resume, then merge again"
            )));
        }
        return Err(refused(format!(
            "{shown} is not a shard folder (no shard.json): give the --out folders of `deasim study … --shard K/N`"
        )));
    }
    if !has(SHARD_FILE) {
        return Err(refused(format!(
            "{shown} is not a shard folder (no shard.json; a whole study?): give the --out folders of `deasim study … --shard K/N`"
        )));
    }
    // An edited shard is refused; its advice is the shard's own command (a plain
    // --force would write the whole study there as shard 1/1).
    verify(dir, None).map_err(|e| {
        let what = e.to_string();
        let what = what
            .split(": the folder mixes")
            .next()
            .unwrap_or(&what)
            .to_string();
        refused(format!(
            "shard {shown} was changed after its run ({what}): run that shard again with its own `deasim study FILE --shard K/N --out {shown} --force`, then merge again"
        ))
    })?;
    let path = dir.join(SHARD_FILE);
    let text = deasim::base::input::read_text(&path, deasim::base::input::MAX_INPUT_BYTES)?;
    serde_json::from_str(&text).map_err(|e| {
        Error::Input(deasim::Error::File {
            path: path.clone(),
            message: format!("not a deasim shard.json ({e})"),
        })
    })
}

/// Reads and checks the shard folders `dirs` (see the module documentation).
pub fn check_shards(dirs: &[PathBuf]) -> Result<ShardSet> {
    let Some(first_dir) = dirs.first() else {
        return Err(refused("merge needs the folders of the shards".into()));
    };
    let mut read = Vec::new();
    for d in dirs {
        read.push((d.clone(), read_shard(d)?));
    }
    let (_, first) = &read[0];
    for (d, s) in &read {
        if s.result_format != RESULT_FORMAT {
            return Err(refused(format!(
                "shard {} was written in result format {} and this deasim writes format {RESULT_FORMAT}: run it again with this deasim",
                d.display(),
                s.result_format
            )));
        }
        if s.plan_sha256 != first.plan_sha256 {
            return Err(refused(format!(
                "shards of different studies: {} (plan {}) and {} (plan {}) have different study.json; merge only the shards of one study",
                first_dir.display(),
                &first.plan_sha256[..first.plan_sha256.len().min(12)],
                d.display(),
                &s.plan_sha256[..s.plan_sha256.len().min(12)]
            )));
        }
        if s.n != first.n || s.cases != first.cases {
            return Err(refused(format!(
                "shards of different splits: {} is shard {}/{} and {} is shard {}/{}; merge the N shards of one split",
                first_dir.display(),
                first.k,
                first.n,
                d.display(),
                s.k,
                s.n
            )));
        }
    }
    let n = first.n;
    let mut by_k: Vec<Option<(PathBuf, ShardFile)>> = vec![None; n];
    for (d, s) in read {
        let shard = Shard::new(s.k, s.n)?;
        if s.case_ids != shard.case_ids(s.cases) {
            return Err(refused(format!(
                "shard {} in {}: its shard.json lists cases that are not those of shard {shard}",
                shard,
                d.display()
            )));
        }
        let slot = &mut by_k[s.k - 1];
        if let Some((other, _)) = slot {
            return Err(refused(format!(
                "shard {shard} given twice: {} and {}",
                other.display(),
                d.display()
            )));
        }
        *slot = Some((d, s));
    }
    let missing: Vec<String> = by_k
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_none())
        .map(|(i, _)| format!("{}/{n}", i + 1))
        .collect();
    if !missing.is_empty() {
        return Err(refused(format!(
            "shard{} {} missing: give the folders of all {n} shards (K = 1..{n})",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", ")
        )));
    }
    let (dirs, shards): (Vec<PathBuf>, Vec<ShardFile>) = by_k.into_iter().flatten().unzip();
    let study_path = dirs[0].join(STUDY_FILE);
    let study_json = std::fs::read(&study_path).map_err(io("cannot read", &study_path))?;
    let mut records = Vec::new();
    for (d, s) in dirs.iter().zip(&shards) {
        let p = d.join(STUDY_FILE);
        let bytes = std::fs::read(&p).map_err(io("cannot read", &p))?;
        if sha256_hex(&bytes) != s.plan_sha256 {
            return Err(refused(format!(
                "shard {}/{} in {}: its study.json is not the one its shard.json names: run the shard again with --force",
                s.k,
                s.n,
                d.display()
            )));
        }
        let shard = Shard::new(s.k, s.n)?;
        let mut seen = vec![false; s.cases];
        let recs = read_records(&d.join(JOURNAL), |r| {
            let id = r.case_id;
            if id >= s.cases || !shard.contains(id) {
                return Err(format!("case {id} is not in shard {shard}"));
            }
            if std::mem::replace(&mut seen[id], true) {
                return Err(format!("case {id} appears twice"));
            }
            Ok(())
        })?;
        if recs.len() != s.case_ids.len() {
            let lacking: Vec<String> = s
                .case_ids
                .iter()
                .filter(|&&i| !seen[i])
                .take(8)
                .map(|i| i.to_string())
                .collect();
            return Err(refused(format!(
                "shard {shard} in {} lacks case(s) {}: finish it with its `deasim study … --shard {shard}` command and --resume",
                d.display(),
                lacking.join(", ")
            )));
        }
        records.extend(recs);
    }
    records.sort_by_key(|r| r.case_id);
    Ok(ShardSet {
        dirs,
        shards,
        study_json,
        records,
    })
}

/// Writes the merged study into `out`: `study.json`, `journal.jsonl` (by case id),
/// `cases.csv`, each shard's `cases/ID/` files and, for a `sobol` or `morris` study,
/// `sensitivity.csv` ([`crate::sensitivity_files`]: returned).
pub fn write_merged(
    out: &Path,
    set: &ShardSet,
) -> Result<Option<crate::sensitivity_files::SensitivityFiles>> {
    std::fs::create_dir_all(out).map_err(io("cannot create output folder", out))?;
    write_atomic(&out.join(STUDY_FILE), &set.study_json)?;
    let mut journal = Vec::new();
    for r in &set.records {
        journal.extend(journal_line(r)?);
    }
    write_atomic(&out.join(JOURNAL), &journal)?;
    write_atomic(&out.join("cases.csv"), &records_csv(&set.records)?)?;
    // A sensitivity study's analysis needs every run: it is the merge's to write.
    let file: crate::study_file::StudyFile = serde_json::from_slice(&set.study_json)
        .map_err(|e| refused(format!("{STUDY_FILE} of the shards: {e}")))?;
    let sensitivity = match &file.sampling {
        Some(entry) => {
            let sampling = entry
                .sampling()
                .map_err(|e| refused(format!("{STUDY_FILE} of the shards: {e}")))?;
            Some(crate::sensitivity_files::write_sensitivity_files(
                out,
                &sampling,
                &set.records,
            )?)
        }
        None => None,
    };
    for d in &set.dirs {
        copy_tree(&d.join("cases"), &out.join("cases"))?;
    }
    Ok(sensitivity)
}

/// Copies the regular files under `from` (absent: nothing) to `to`.
fn copy_tree(from: &Path, to: &Path) -> Result<()> {
    let entries = match std::fs::read_dir(from) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(Error::io("cannot read folder", from, e)),
    };
    std::fs::create_dir_all(to).map_err(io("cannot create output folder", to))?;
    for e in entries {
        let e = e.map_err(io("cannot read folder", from))?;
        let t = e.file_type().map_err(io("cannot read folder", from))?;
        let target = to.join(e.file_name());
        if t.is_dir() {
            copy_tree(&e.path(), &target)?;
        } else if t.is_file() {
            let bytes = std::fs::read(e.path()).map_err(io("cannot read", &e.path()))?;
            write_atomic(&target, &bytes)?;
        }
    }
    Ok(())
}
