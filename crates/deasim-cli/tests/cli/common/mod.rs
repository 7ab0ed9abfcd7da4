//! Helpers shared by the CLI integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `deasim` binary in `cwd`.
pub fn deasim(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_deasim"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

/// Starts the `deasim` binary in `cwd` with its output captured (to signal or kill it).
pub fn spawn(args: &[&str], cwd: &Path) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_deasim"))
        .args(args)
        .current_dir(cwd)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary starts")
}

/// A fresh, empty folder for one test.
///
/// The folder's name holds the calling test file's name, so that tests of different
/// files, which share one process, never share a folder.
#[track_caller]
pub fn scratch(name: &str) -> PathBuf {
    let file = std::path::Path::new(std::panic::Location::caller().file());
    let subject = file
        .file_stem()
        .map_or("test".into(), |s| s.to_string_lossy());
    let dir = std::env::temp_dir().join(format!(
        "deasim-test-{subject}-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A 48-case study of about 40 ms a case on one thread: long enough to be killed
/// mid-way (the resume and interruption tests).
pub const SLOW_STUDY: &str = r#"
name = "slow"
[baseline]
preload = "released"
duration = "1s"
[vary]
mode = "factorial"
voltage = ["1kV", "2kV", "3kV", "4kV", "5kV", "6kV", "7kV", "8kV"]
frequency = ["5Hz", "10Hz", "15Hz", "20Hz", "25Hz", "30Hz"]
"#;

/// The number of lines of a journal (0 when it does not exist).
pub fn journal_lines(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|t| t.lines().count())
        .unwrap_or(0)
}

/// A study of 12 short cases (a few ms each): an OAT space and its modulator repeat.
pub const SMALL_STUDY: &str = r#"
name = "small"
[baseline]
duration = "0.2s"
output_step = "0.2ms"
[vary]
mode = "oat"
voltage = ["1kV", "5kV"]
length = ["10mm", "40mm"]
[modulate]
prestretch = [1.2, 2.0]
"#;

/// Masks the wall times a summary states (`in 8.1 s;`, `Total wall time: 12.0 s.`),
/// the only bytes of a result folder that differ between two runs.
pub fn mask_times(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(|c: char| c.is_ascii_digit()) {
        let (head, tail) = rest.split_at(i);
        let n = tail
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(tail.len());
        let timed = (head.ends_with(") in ") && tail[n..].starts_with(" s;"))
            || (head.ends_with("Total wall time: ") && tail[n..].starts_with(" s."));
        out.push_str(head);
        out.push_str(if timed { "T" } else { &tail[..n] });
        rest = &tail[n..];
    }
    out.push_str(rest);
    out
}

/// `sha256  path` of every file under `root`, sorted by path, as
/// `tests/golden/*.sha256` hold them: without the manifest, the lock and the journal
/// (completion order), wall times masked.
pub fn digest(root: &Path) -> String {
    use sha2::{Digest, Sha256};
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(root, &mut files);
    let mut lines: Vec<String> = files
        .iter()
        .filter_map(|p| {
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            let name = p.file_name().unwrap().to_string_lossy();
            if name == "manifest.json" || name == "journal.jsonl" || name.starts_with('.') {
                return None;
            }
            let mut bytes = std::fs::read(p).unwrap();
            if rel.ends_with("summary.md") || rel.ends_with(".html") {
                bytes = mask_times(&String::from_utf8(bytes).unwrap()).into_bytes();
            }
            let hex: String = Sha256::digest(&bytes)
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect();
            Some(format!("{hex}  {rel}"))
        })
        .collect();
    lines.sort_by(|a, b| a[66..].cmp(&b[66..]));
    lines.join("\n") + "\n"
}
