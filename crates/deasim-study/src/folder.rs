//! Result folders written as one consistent set ([`ResultDir`]: lock,
//! refuse-non-empty / `--force` / `--resume`, manifest written last), and files written
//! atomically ([`write_atomic`]: exclusive temporary file, fsync, rename, fsync of the
//! folder).

use crate::error::{io, Error, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// What to do when the output folder already holds files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IfExists {
    /// Refuse a non-empty folder.
    Refuse,
    /// Continue an interrupted study in it (`--resume`).
    Resume,
    /// Replace what deasim wrote there (`--force`).
    Replace,
}

impl IfExists {
    /// `Replace` when `--force` was given, else `Refuse`.
    pub fn from_force(force: bool) -> IfExists {
        if force {
            IfExists::Replace
        } else {
            IfExists::Refuse
        }
    }

    /// `Resume` for `--resume`, else [`IfExists::from_force`].
    pub fn from_flags(resume: bool, force: bool) -> IfExists {
        if resume {
            IfExists::Resume
        } else {
            IfExists::from_force(force)
        }
    }
}

/// The command whose results a folder holds: recorded in its manifest, so that
/// `--force` replaces only results of the same kind (a `rank --out STUDY --force` does
/// not wipe a study).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Writer {
    /// `deasim simulate` and Python `simulate(out=…)`.
    Simulate,
    /// `deasim study`, `merge` and Python `run_study`.
    Study,
    /// `deasim rank` and Python `rank(out=…)`.
    Rank,
    /// `deasim reproduce`.
    Reproduce,
    /// `deasim optimize`.
    Optimize,
    /// `deasim frequency-response` and its Python function.
    FrequencyResponse,
    /// `deasim bifurcation`.
    Bifurcation,
    /// `deasim regime-map`.
    RegimeMap,
    /// `deasim envelope`.
    Envelope,
}

impl Writer {
    /// The command's name, as the manifest records it.
    pub fn name(self) -> &'static str {
        match self {
            Writer::Simulate => "simulate",
            Writer::Study => "study",
            Writer::Rank => "rank",
            Writer::Reproduce => "reproduce",
            Writer::Optimize => "optimize",
            Writer::FrequencyResponse => "frequency-response",
            Writer::Bifurcation => "bifurcation",
            Writer::RegimeMap => "regime-map",
            Writer::Envelope => "envelope",
        }
    }

    /// Whether an interrupted run of the command can be continued (`--resume`).
    pub fn resumable(self) -> bool {
        matches!(self, Writer::Study | Writer::Reproduce | Writer::Optimize)
    }
}

/// The two pre-load modes of a `reproduce` folder, one sub-folder each.
pub const REPRODUCE_MODES: [&str; 2] = ["dead-load", "released"];

/// The lock file of a result folder: holds the pid of the process writing it.
pub const LOCK: &str = ".deasim.lock";
/// The manifest of a complete result folder: every file with its size and SHA-256,
/// written last. A folder without it is incomplete (its writer died or is running).
pub const MANIFEST: &str = "manifest.json";
/// Prefix of the temporary files of [`write_atomic`].
const TMP_PREFIX: &str = ".deasim-tmp-";

/// Names deasim writes at the top of a result folder (files and folders): what
/// `--force` may remove from a folder that has no manifest (an interrupted run, or one
/// written by a deasim before manifests).
const KNOWN: [&str; 33] = [
    "cases.csv",
    "optimize.json",
    "evaluations.csv",
    "pareto.csv",
    "sensitivity.csv",
    "sensitivity_second_order.csv",
    "shard.json",
    "study.json",
    "journal.jsonl",
    "ranking.csv",
    "radar.csv",
    "comprehensive.csv",
    "parameter_influence.csv",
    "acceptability.csv",
    "rank_acceptability.csv",
    "acceptability.json",
    "trajectory.csv",
    "spectrum.csv",
    "stroboscopic.csv",
    "indicators.json",
    "summary.md",
    "frequency_response.csv",
    "frequency_response.json",
    "frequency_response.svg",
    "frequency_response.png",
    MANIFEST,
    "cases",
    "figures",
    "report",
    "modulator",
    "dead-load",
    "released",
    LOCK,
];

/// A result folder being written: the one mechanism of every command that writes a
/// folder (`simulate`, `study`, `rank`, `reproduce`, `frequency-response`, `plot`).
///
/// - [`ResultDir::open`] refuses an `--out` that is a symbolic link or a file, takes an
///   advisory exclusive lock on `DIR/.deasim.lock` (a second deasim process is refused
///   at once, with the pid of the holder), then applies [`IfExists`]: a non-empty
///   folder is refused; `--force` removes what deasim wrote (the files of the old
///   manifest and deasim's known names) and refuses a folder that holds anything
///   else, naming it; `--resume` checks the old manifest, if any. The manifest is
///   removed before anything is written, so an interrupted writer leaves a folder
///   that is recognisably incomplete.
/// - [`ResultDir::finish`] writes `manifest.json` (each file, its size and SHA-256),
///   atomically, last: the folder is then one consistent set, which `plot` and
///   `--resume` verify.
pub struct ResultDir {
    path: PathBuf,
    /// The command recorded in the manifest ([`Writer::name`]); `None` keeps an old
    /// folder's (none recorded) when `plot` updates it.
    writer: Option<String>,
    _lock: fs::File,
    had_files: bool,
    /// What a run that writes nothing must leave behind: the folder as it was found.
    found: Found,
    finished: bool,
}

/// The state of a result folder before [`ResultDir::open`] touched it: what a refusal
/// restores.
#[derive(Debug, Default)]
struct Found {
    /// The folders open created, deepest first (`--out new/a/b` creates three).
    created: Vec<PathBuf>,
    /// Its lock file existed already (an interrupted run's).
    had_lock: bool,
    /// Its top-level names, without the lock.
    names: Vec<String>,
}

/// The files under `dir/sub` that deasim did not write (relative paths): those the
/// manifest `listed` does not name, and, when there is no manifest, those of a kind
/// deasim never writes (its files are .csv, .json, .jsonl, .svg, .png, .html, .md and
/// .toml, and its temporary files).
fn foreign_files(dir: &Path, sub: &str, listed: &[(String, u64, String)]) -> Result<Vec<String>> {
    let mut files = Vec::new();
    collect_files(&dir.join(sub), sub, &mut files)?;
    let ours = |rel: &str| {
        if listed.iter().any(|(p, _, _)| p == rel) {
            return true;
        }
        let name = rel.rsplit('/').next().unwrap_or(rel);
        let kind = name.rsplit_once('.').map_or("", |(_, e)| e);
        let drawn = matches!(kind, "svg" | "png" | "html");
        drawn
            || (listed.is_empty() && matches!(kind, "csv" | "json" | "jsonl" | "md" | "toml"))
            || name.starts_with(TMP_PREFIX)
            || name.contains(".tmp-")
    };
    Ok(files.into_iter().filter(|f| !ours(f)).collect())
}

/// The first symbolic link at any depth under `dir` (not `dir` itself), if any.
fn find_link(dir: &Path) -> Result<Option<PathBuf>> {
    for e in fs::read_dir(dir).map_err(io("cannot read folder", dir))? {
        let e = e.map_err(io("cannot read folder", dir))?;
        let t = e.file_type().map_err(io("cannot read folder", dir))?;
        if t.is_symlink() {
            return Ok(Some(e.path()));
        }
        if t.is_dir() {
            if let Some(link) = find_link(&e.path())? {
                return Ok(Some(link));
            }
        }
    }
    Ok(None)
}

/// Refuses a result folder that holds a symbolic link at any depth: deasim writes
/// into its folders, and a link planted there (`figures -> /elsewhere`) would carry
/// those writes outside.
fn refuse_links(dir: &Path) -> Result<()> {
    match find_link(dir)? {
        Some(link) => Err(out_error(
            dir,
            &format!(
                "holds a symbolic link, {}: deasim never writes through a link it did not create; remove the link (or start over with --force, which removes links, not their targets)",
                link.display()
            ),
        )),
        None => Ok(()),
    }
}

fn out_error(dir: &Path, expected: &str) -> Error {
    Error::Input(deasim::Error::invalid(
        "out",
        &dir.display().to_string(),
        expected,
    ))
}

/// The names in `dir` other than its lock file.
fn entries(dir: &Path) -> Result<Vec<String>> {
    let mut names = Vec::new();
    for e in fs::read_dir(dir).map_err(io("cannot read folder", dir))? {
        let name = e
            .map_err(io("cannot read folder", dir))?
            .file_name()
            .to_string_lossy()
            .into_owned();
        if name != LOCK {
            names.push(name);
        }
    }
    names.sort();
    Ok(names)
}

impl ResultDir {
    /// Opens `dir` for `writer`'s results (see the type's documentation). A resumable
    /// writer adds `--resume` to the advice given for a non-empty folder; `--force`
    /// refuses a folder whose manifest records another command.
    pub fn open(dir: &Path, existing: IfExists, writer: Writer) -> Result<ResultDir> {
        let resumable = writer.resumable();
        if let Ok(m) = fs::symlink_metadata(dir) {
            if m.file_type().is_symlink() {
                return Err(out_error(
                    dir,
                    "is a symbolic link: give the folder it points to, or another --out",
                ));
            }
            if !m.is_dir() {
                return Err(out_error(
                    dir,
                    "exists and is not a folder; choose another --out",
                ));
            }
        }
        let created = missing_ancestors(dir);
        fs::create_dir_all(dir).map_err(io("cannot create output folder", dir))?;
        let had_lock = fs::symlink_metadata(dir.join(LOCK)).is_ok();
        // deasim's mark on a folder: its lock file (left in place) or a manifest. Without
        // either, no file there is known to be deasim's, whatever its name.
        let marked = dir.join(LOCK).exists() || dir.join(MANIFEST).exists();
        let lock = lock(dir)?;
        let names = entries(dir)?;
        let had_files = !names.is_empty();
        let rd = ResultDir {
            path: dir.to_path_buf(),
            writer: Some(writer.name().to_string()),
            _lock: lock,
            had_files,
            found: Found {
                created,
                had_lock,
                names: names.clone(),
            },
            finished: false,
        };
        // A folder of another command's results: neither --resume nor --force applies.
        if had_files && existing != IfExists::Replace {
            if let Some(other) = manifest_writer(dir).filter(|w| w != writer.name()) {
                return Err(out_error(
                    dir,
                    &format!(
                        "holds the results of `deasim {other}`, not of `deasim {}`: choose another --out",
                        writer.name()
                    ),
                ));
            }
        }
        match existing {
            IfExists::Refuse if had_files => {
                return Err(out_error(
                    dir,
                    if resumable {
                        "the folder is not empty: use --resume to continue the run there, --force to start over, or another --out"
                    } else {
                        "the folder is not empty: use --force to replace its results, or another --out"
                    },
                ))
            }
            IfExists::Replace if had_files => {
                if let Some(other) = manifest_writer(dir).filter(|w| w != writer.name()) {
                    return Err(out_error(
                        dir,
                        &format!(
                            "holds the results of `deasim {other}`, and --force replaces only results of `deasim {}`: choose another --out (or remove the folder yourself)",
                            writer.name()
                        ),
                    ));
                }
                let listed = manifest_entries(dir).unwrap_or_default();
                let known = |n: &str| {
                    (marked
                        && (KNOWN.contains(&n)
                            || n.starts_with(TMP_PREFIX)
                            || n.contains(".tmp-")
                            || n.ends_with(".svg")
                            || n.ends_with(".png")))
                        || listed
                            .iter()
                            .any(|(p, _, _)| p.split('/').next() == Some(n))
                };
                let mut unknown: Vec<String> =
                    names.iter().filter(|n| !known(n)).cloned().collect();
                // Inside deasim's folders (figures/, cases/, report/, a mode folder), a
                // file is deasim's when the old manifest lists it, or — without one (an
                // interrupted run) — when it is of a kind deasim writes there.
                for n in names.iter().filter(|n| known(n) && dir.join(n).is_dir()) {
                    unknown.extend(foreign_files(dir, n, &listed)?);
                }
                if !unknown.is_empty() {
                    let list: Vec<&str> = unknown.iter().map(|s| s.as_str()).collect();
                    return Err(out_error(
                        dir,
                        &format!(
                            "--force replaces only what deasim wrote, and the folder also holds {}: move them away or choose another --out",
                            list.join(", ")
                        ),
                    ));
                }
                // The manifest first: a folder half-cleared is then incomplete.
                remove_entry(&dir.join(MANIFEST))?;
                for n in &names {
                    remove_entry(&dir.join(n))?;
                }
            }
            IfExists::Resume if had_files => {
                refuse_links(dir)?;
                // Verified, and kept until the resume's own checks pass
                // ([`ResultDir::begin_writing`]): a refused resume leaves a complete
                // folder complete.
                if dir.join(MANIFEST).exists() {
                    verify(dir, None)?;
                }
            }
            _ => remove_entry(&dir.join(MANIFEST))?,
        }
        Ok(rd)
    }

    /// Opens a complete result folder to update it in place (`deasim plot`): locks it,
    /// checks its data files against the manifest (refusing a folder whose files do not
    /// match it, naming the file; figures and report are redrawn, so not checked) and
    /// keeps the manifest until [`ResultDir::finish`] rewrites it.
    /// A mode folder of `reproduce` (no manifest of its own) updates its parent.
    pub fn update(dir: &Path) -> Result<ResultDir> {
        if !dir.join(MANIFEST).is_file() {
            if let Some(parent) = dir.parent().filter(|p| !p.as_os_str().is_empty()) {
                if parent.join(MANIFEST).is_file() {
                    return ResultDir::update(parent);
                }
            }
        }
        let had_lock = fs::symlink_metadata(dir.join(LOCK)).is_ok();
        let lock = lock(dir)?;
        let rd = ResultDir {
            path: dir.to_path_buf(),
            writer: manifest_writer(dir),
            _lock: lock,
            had_files: true,
            found: Found {
                created: Vec::new(),
                had_lock,
                names: entries(dir)?,
            },
            finished: false,
        };
        refuse_links(dir)?;
        // The data must be intact; the drawn files are about to be redrawn. The
        // manifest stays until `finish` rewrites it: a `plot` refused on its inputs
        // (or killed while drawing) leaves a folder whose data still verify.
        verify_files(dir, None, true)?;
        Ok(rd)
    }

    /// Marks the folder incomplete before its first write: removes the manifest. Opening
    /// it does so at once, except to resume, where the caller first checks that the
    /// folder holds its study ([`crate::run::check_resume`]; [`crate::run::run_study`]
    /// calls this itself for its folder).
    pub fn begin_writing(&self) -> Result<()> {
        mark_incomplete(&self.path)
    }

    /// Whether the folder held files when it was opened (a resumed study).
    pub fn had_files(&self) -> bool {
        self.had_files
    }

    /// Writes the manifest: the folder is complete. Removes the lock file and
    /// releases the lock: a finished folder holds only its results and manifest (so
    /// that two runs of one study compare equal file for file).
    pub fn finish(mut self) -> Result<PathBuf> {
        let mut files = Vec::new();
        collect_files(&self.path, "", &mut files)?;
        files.sort();
        let list: Vec<ManifestEntry> = files
            .into_iter()
            .map(|rel| {
                let (bytes, sha256) = sha256_of_file(&self.path.join(&rel))?;
                Ok(ManifestEntry {
                    bytes,
                    sha256,
                    path: rel,
                })
            })
            .collect::<Result<_>>()?;
        let mut text = serde_json::to_string_pretty(&Manifest {
            deasim_version: env!("CARGO_PKG_VERSION").to_string(),
            written_by: self.writer.clone(),
            files: list,
        })
        .map_err(|e| Error::encode("manifest.json", e))?;
        text.push('\n');
        let path = self.path.join(MANIFEST);
        write_atomic(&path, text.as_bytes())?;
        self.finished = true;
        remove_entry(&self.path.join(LOCK))?;
        Ok(path)
    }
}

impl Drop for ResultDir {
    /// A run that ends without [`ResultDir::finish`] and wrote nothing at the top of
    /// the folder (a refusal after the folder was opened) leaves it as it was found:
    /// its own lock file removed, and the folders open created (the result folder and
    /// any new parents), each only while empty. A run that
    /// wrote keeps its lock file, deasim's mark on an incomplete folder.
    fn drop(&mut self) {
        if self.finished || self.found.had_lock {
            return;
        }
        if entries(&self.path).is_ok_and(|now| now == self.found.names) {
            let _ = fs::remove_file(self.path.join(LOCK));
            for d in &self.found.created {
                if fs::remove_dir(d).is_err() {
                    break;
                }
            }
        }
    }
}

/// `manifest.json`: every file of a complete result folder.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Manifest {
    /// The deasim that wrote the folder.
    #[serde(default)]
    pub deasim_version: String,
    /// The command whose results these are ([`Writer::name`]); absent in folders
    /// written before deasim recorded it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub written_by: Option<String>,
    /// Every file (not the lock, the manifest or temporary files), by path.
    pub files: Vec<ManifestEntry>,
}

/// One file of a [`Manifest`].
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct ManifestEntry {
    /// Its path in the folder, with `/`.
    pub path: String,
    /// Its size in bytes.
    pub bytes: u64,
    /// The SHA-256 of its bytes, in lowercase hex.
    pub sha256: String,
}

/// Takes the exclusive advisory lock of `dir`, or says who holds it.
fn lock(dir: &Path) -> Result<fs::File> {
    use fs4::fs_std::FileExt;
    use std::io::{Read, Seek};
    use std::os::unix::fs::OpenOptionsExt;
    let path = dir.join(LOCK);
    let mut f = fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .custom_flags(libc::O_NOFOLLOW)
        .open(&path)
        .map_err(io("cannot write to folder", dir))?;
    if !f.try_lock_exclusive().map_err(io("cannot lock", &path))? {
        let mut pid = String::new();
        let _ = f.read_to_string(&mut pid);
        let pid = pid.trim();
        let who = if pid.is_empty() {
            "another deasim process".to_string()
        } else {
            format!("another deasim process (pid {pid})")
        };
        return Err(out_error(
            dir,
            &format!(
                "{who} is writing this folder: wait for it to finish, or choose another --out"
            ),
        ));
    }
    f.set_len(0).map_err(io("cannot write", &path))?;
    f.rewind().map_err(io("cannot write", &path))?;
    f.write_all(std::process::id().to_string().as_bytes())
        .map_err(io("cannot write", &path))?;
    f.sync_all().map_err(io("cannot write", &path))?;
    Ok(f)
}

/// Removes the manifest of `dir`, if any: the folder is being written.
pub(crate) fn mark_incomplete(dir: &Path) -> Result<()> {
    remove_entry(&dir.join(MANIFEST))
}

/// Removes a file, a symbolic link (not its target) or a folder; absent is fine.
fn remove_entry(path: &Path) -> Result<()> {
    let m = match fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e).map_err(io("cannot read", path)),
    };
    let r = if m.is_dir() {
        fs::remove_dir_all(path)
    } else {
        fs::remove_file(path)
    };
    r.map_err(io("cannot remove", path))
}

/// Every regular file under `dir` (relative paths with `/`), without the lock, the
/// manifest and temporary files.
fn collect_files(dir: &Path, prefix: &str, out: &mut Vec<String>) -> Result<()> {
    for e in fs::read_dir(dir).map_err(io("cannot read folder", dir))? {
        let e = e.map_err(io("cannot read folder", dir))?;
        let name = e.file_name().to_string_lossy().into_owned();
        if prefix.is_empty() && (name == LOCK || name == MANIFEST) {
            continue;
        }
        if name.starts_with(TMP_PREFIX) {
            continue;
        }
        let rel = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}/{name}")
        };
        let t = e.file_type().map_err(io("cannot read folder", dir))?;
        if t.is_dir() {
            collect_files(&e.path(), &rel, out)?;
        } else if t.is_file() {
            out.push(rel);
        }
    }
    Ok(())
}

/// The SHA-256 of some bytes, in lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The size and SHA-256 (lowercase hex) of a file, read in pieces: a 1.3 GB
/// trajectory.csv is hashed without holding it in memory.
pub fn sha256_of_file(path: &Path) -> Result<(u64, String)> {
    use sha2::Digest;
    let mut f = fs::File::open(path).map_err(io("cannot read", path))?;
    let mut hasher = sha2::Sha256::new();
    let n = std::io::copy(&mut f, &mut hasher).map_err(io("cannot read", path))?;
    let hex = hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    Ok((n, hex))
}

/// A short, stable fingerprint of some bytes (the first 16 hex digits of SHA-256).
pub fn fingerprint(bytes: &[u8]) -> String {
    sha256_hex(bytes)[..16].to_string()
}

/// The (path, size, sha256) entries of the manifest of `dir`.
/// The folders of `dir` and its ancestors that do not exist yet, deepest first.
fn missing_ancestors(dir: &Path) -> Vec<PathBuf> {
    dir.ancestors()
        .filter(|a| !a.as_os_str().is_empty())
        .take_while(|a| fs::symlink_metadata(a).is_err())
        .map(Path::to_path_buf)
        .collect()
}

/// The command a folder's manifest records as its writer, if it has one.
fn manifest_writer(dir: &Path) -> Option<String> {
    let text =
        deasim::base::input::read_text(&dir.join(MANIFEST), deasim::base::input::MAX_INPUT_BYTES)
            .ok()?;
    let m: Manifest = serde_json::from_str(&text).ok()?;
    m.written_by
}

fn manifest_entries(dir: &Path) -> Result<Vec<(String, u64, String)>> {
    let path = dir.join(MANIFEST);
    let text = deasim::base::input::read_text(&path, deasim::base::input::MAX_INPUT_BYTES)?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| deasim::Error::File {
        path: path.clone(),
        message: e.to_string(),
    })?;
    let m: Manifest = serde_json::from_value(v).map_err(|_| deasim::Error::File {
        path: path.clone(),
        message: "not a deasim manifest (expected a list of files)".into(),
    })?;
    Ok(m.files
        .into_iter()
        .map(|f| (f.path, f.bytes, f.sha256))
        .collect())
}

/// Checks that the files of a result folder are the ones its manifest lists (sizes
/// and SHA-256). `under` restricts the check to one sub-folder (`dead-load` of a
/// reproduce folder). A missing manifest means an incomplete folder: refused.
/// Drawn files (`.svg`, `.png`, `report/`) may be missing, since `plot` redraws them;
/// when present they must match too.
pub fn verify(dir: &Path, under: Option<&str>) -> Result<()> {
    verify_files(dir, under, false)
}

/// [`verify`], skipping the drawn files (figures, report) when `skip_drawn`.
fn verify_files(dir: &Path, under: Option<&str>, skip_drawn: bool) -> Result<()> {
    if !dir.join(MANIFEST).is_file() {
        return Err(Error::Input(deasim::Error::invalid(
            "result folder",
            &dir.display().to_string(),
            "has no manifest.json: it is incomplete (its run was interrupted, is still running, or was written by an older deasim); run the command again with --force",
        )));
    }
    for (rel, size, hash) in manifest_entries(dir)? {
        if let Some(u) = under {
            if !rel.starts_with(&format!("{u}/")) {
                continue;
            }
        }
        let path = dir.join(&rel);
        let mismatch = |what: &str| {
            Error::Input(deasim::Error::invalid(
                "result folder",
                &dir.display().to_string(),
                &format!(
                    "{rel} {what} its manifest.json: the folder mixes files of different runs; run the command again with --force"
                ),
            ))
        };
        let drawn = rel.ends_with(".svg") || rel.ends_with(".png") || rel.starts_with("report/");
        if drawn && skip_drawn {
            continue;
        }
        let m = match fs::symlink_metadata(&path) {
            Ok(m) => m,
            Err(_) if drawn => continue,
            Err(_) => return Err(mismatch("is missing but listed in")),
        };
        if !m.is_file() || m.len() != size {
            return Err(mismatch("does not match"));
        }
        if sha256_of_file(&path)?.1 != hash {
            return Err(mismatch("does not match"));
        }
    }
    Ok(())
}

/// Checks that a single output file (not a result folder: `statics --curve`, the
/// files of `fit --out`) may be written at `path`: refused when it is one of the
/// command's `inputs` (writing would destroy the data it reads), when it exists and
/// is not a regular file, when it exists and `force` is not given, and — even with
/// `force` — when its first line does not show it is deasim's (`ours`): deasim
/// replaces only files it wrote. `flag` names the option that gave `path`.
pub fn check_output_file(
    path: &Path,
    flag: &str,
    force: bool,
    inputs: &[&Path],
    ours: &dyn Fn(&str) -> bool,
) -> Result<()> {
    use std::os::unix::fs::MetadataExt;
    let refuse = |why: &str| out_file_error(flag, path, why);
    let Ok(m) = fs::symlink_metadata(path) else {
        return Ok(());
    };
    let same =
        |input: &Path| fs::metadata(input).is_ok_and(|i| i.dev() == m.dev() && i.ino() == m.ino());
    if let Some(input) = inputs.iter().find(|i| same(i)) {
        return Err(refuse(&format!(
            "is also this command's input {}: writing it would destroy the data; choose another {flag}",
            input.display()
        )));
    }
    if !m.is_file() {
        return Err(refuse(&format!(
            "exists and is not a regular file: choose another {flag}"
        )));
    }
    if !force {
        return Err(refuse(&format!(
            "exists: use --force to replace a file deasim wrote, or another {flag}"
        )));
    }
    let first = first_line(path);
    if !ours(&first) {
        return Err(refuse(&format!(
            "exists and was not written by deasim (its first line is not a deasim header), so even --force does not replace it: move it away or choose another {flag}"
        )));
    }
    Ok(())
}

/// The first line of a file (at most 4 KiB of it), empty when unreadable.
fn first_line(path: &Path) -> String {
    use std::io::Read;
    let mut head = Vec::new();
    if let Ok(f) = fs::File::open(path) {
        let _ = f.take(4096).read_to_end(&mut head);
    }
    String::from_utf8_lossy(&head)
        .lines()
        .next()
        .unwrap_or("")
        .to_string()
}

fn out_file_error(flag: &str, path: &Path, why: &str) -> Error {
    Error::Input(deasim::Error::invalid(
        flag.trim_start_matches('-'),
        &path.display().to_string(),
        why,
    ))
}

/// Writes `contents` to `path` through a new temporary file in the same folder
/// (created exclusively, so a planted symbolic link is never followed), fsync, rename
/// over `path` (a symbolic link there is replaced, not followed), fsync of the
/// folder: readers never see a half-written file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(contents))
}

/// [`write_atomic`] of what `fill` writes, streamed through a buffer (a large file
/// is never held in memory).
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    use std::os::unix::fs::PermissionsExt;
    let mut tmp = tempfile::Builder::new()
        .prefix(TMP_PREFIX)
        // As any file a tool writes (the umask applies): tempfile's default is 0600.
        .permissions(fs::Permissions::from_mode(0o644))
        .tempfile_in(dir)
        .map_err(io("cannot write to folder", dir))?;
    {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, tmp.as_file_mut());
        fill(&mut w)
            .and_then(|_| w.flush())
            .map_err(io("cannot write", path))?;
    }
    tmp.as_file().sync_all().map_err(io("cannot write", path))?;
    tmp.persist(path)
        .map_err(|e| e.error)
        .map_err(io("cannot write", path))?;
    if let Ok(d) = fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("deasim-out-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_planted_temporary_name_is_not_followed() {
        let d = scratch("planted");
        let victim = d.join("victim");
        fs::write(&victim, "precious").unwrap();
        let out = d.join("out");
        fs::create_dir_all(&out).unwrap();
        // The name the old writer used for its temporary file.
        let planted = out.join(format!(".x.csv.tmp-{}", std::process::id()));
        std::os::unix::fs::symlink(&victim, &planted).unwrap();
        write_atomic(&out.join("x.csv"), b"new").unwrap();
        assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
        assert_eq!(fs::read_to_string(out.join("x.csv")).unwrap(), "new");
    }

    #[test]
    fn a_symlink_at_the_final_name_is_replaced() {
        let d = scratch("final");
        let victim = d.join("victim");
        fs::write(&victim, "precious").unwrap();
        let out = d.join("out");
        fs::create_dir_all(&out).unwrap();
        std::os::unix::fs::symlink(&victim, out.join("cases.csv")).unwrap();
        write_atomic(&out.join("cases.csv"), b"rows").unwrap();
        assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
        let m = fs::symlink_metadata(out.join("cases.csv")).unwrap();
        assert!(m.is_file());
    }

    #[test]
    fn a_link_planted_at_any_depth_is_refused_and_a_refusal_leaves_no_trace() {
        let d = scratch("depth");
        let target = d.join("elsewhere");
        fs::create_dir_all(&target).unwrap();
        for depth in 1..=5 {
            let out = d.join(format!("r{depth}"));
            let rd = ResultDir::open(&out, IfExists::Refuse, Writer::Study).unwrap();
            write_atomic(&out.join("cases.csv"), b"a\n1\n").unwrap();
            rd.finish().unwrap();
            assert!(!out.join(LOCK).exists(), "a finished folder holds no lock");
            let mut dir = out.clone();
            for level in 1..depth {
                dir = dir.join(format!("d{level}"));
            }
            fs::create_dir_all(&dir).unwrap();
            std::os::unix::fs::symlink(&target, dir.join("link")).unwrap();
            let before = entries(&out).unwrap();
            for e in [
                ResultDir::open(&out, IfExists::Resume, Writer::Study).err(),
                ResultDir::update(&out).err(),
            ] {
                let e = e.expect("refused").to_string();
                assert!(e.contains("symbolic link"), "{depth}: {e}");
            }
            assert_eq!(
                entries(&out).unwrap(),
                before,
                "{depth}: the folder changed"
            );
            assert!(!out.join(LOCK).exists(), "{depth}: a refusal left its lock");
        }
        assert!(fs::read_dir(&target).unwrap().next().is_none());
        // A folder made by a refused open is removed again.
        let fresh = d.join("fresh");
        drop(ResultDir::open(&fresh, IfExists::Refuse, Writer::Simulate).unwrap());
        assert!(!fresh.exists());
        // And so are the new parents it made, up to the first that existed.
        drop(ResultDir::open(&d.join("n/x/y"), IfExists::Refuse, Writer::Simulate).unwrap());
        assert!(!d.join("n").exists());
        assert!(d.exists());
    }

    #[test]
    fn force_replaces_only_results_of_the_same_command() {
        let d = scratch("writer");
        let out = d.join("study");
        let rd = ResultDir::open(&out, IfExists::Refuse, Writer::Study).unwrap();
        write_atomic(&out.join("cases.csv"), b"a\n1\n").unwrap();
        rd.finish().unwrap();
        let e = ResultDir::open(&out, IfExists::Replace, Writer::Rank)
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("`deasim study`") && e.contains("`deasim rank`"),
            "{e}"
        );
        assert!(out.join("cases.csv").exists() && out.join(MANIFEST).exists());
        // The same command replaces it.
        drop(ResultDir::open(&out, IfExists::Replace, Writer::Study).unwrap());
        assert!(!out.join("cases.csv").exists());
    }

    #[test]
    fn the_manifest_catches_a_changed_file() {
        let d = scratch("manifest");
        let rd = ResultDir::open(&d.join("r"), IfExists::Refuse, Writer::Simulate).unwrap();
        write_atomic(&d.join("r/cases.csv"), b"a,b\n1,2\n").unwrap();
        rd.finish().unwrap();
        verify(&d.join("r"), None).unwrap();
        fs::write(d.join("r/cases.csv"), b"a,b\n1,3\n").unwrap();
        let e = verify(&d.join("r"), None).unwrap_err().to_string();
        assert!(e.contains("cases.csv"), "{e}");
        // A second writer is refused while the first holds the lock.
        let first = ResultDir::open(&d.join("s"), IfExists::Refuse, Writer::Simulate).unwrap();
        let e = ResultDir::open(&d.join("s"), IfExists::Replace, Writer::Simulate)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains(&format!("pid {}", std::process::id())), "{e}");
        drop(first);
    }
}
