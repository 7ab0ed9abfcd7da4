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

/// A fresh, empty folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("deasim-test-{name}-{}", std::process::id()));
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
