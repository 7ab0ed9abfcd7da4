//! Issue #10 ("trustworthy under bad input, interruption and misuse"): result folders,
//! journals, locks, signals and limits of `study`, `rank`, `simulate` and `plot`.

use crate::common::*;
use std::path::Path;
use std::process::{Child, Command};
use std::time::{Duration, Instant};

/// Waits until the journal of `dir` holds at least `n` records.
fn wait_for_journal(dir: &Path, n: usize, child: &mut Child) {
    let start = Instant::now();
    while journal_lines(&dir.join("journal.jsonl")) < n {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the study ended before {n} cases were journaled"
        );
        assert!(
            start.elapsed().as_secs() < 120,
            "the study made no progress"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {sig} failed");
}

fn header(path: &Path) -> Vec<String> {
    csv::Reader::from_path(path)
        .unwrap()
        .headers()
        .unwrap()
        .iter()
        .map(String::from)
        .collect()
}

fn column(path: &Path, name: &str) -> Vec<String> {
    let h = header(path);
    let i = h
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {h:?}"));
    csv::Reader::from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap()[i].to_string())
        .collect()
}

// ---- item 1: case flags of `study`, and cases.csv carries every parameter ----

#[test]
fn study_case_flags_override_the_baseline() {
    let dir = scratch("trust-flags");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "plain", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = deasim(
        &[
            "study",
            "s.toml",
            "--out",
            "flags",
            "--quiet",
            "--preload",
            "released",
            "--damping-ratio",
            "0.05",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let cases = dir.join("flags/cases.csv");
    assert!(column(&cases, "preload").iter().all(|p| p == "released"));
    assert!(column(&cases, "damping_ratio").iter().all(|z| z == "0.05"));
    assert_ne!(
        std::fs::read(dir.join("plain/cases.csv")).unwrap(),
        std::fs::read(&cases).unwrap()
    );
    // A flag for a key the study varies is a conflict, refused before anything runs.
    let o = deasim(
        &[
            "study",
            "s.toml",
            "--out",
            "c",
            "--quiet",
            "--voltage",
            "3kV",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("voltage"), "{}", stderr(&o));
    assert!(!dir.join("c").exists());
    // A bad flag value: exit 2, nothing written.
    let o = deasim(
        &[
            "study",
            "s.toml",
            "--out",
            "d",
            "--quiet",
            "--damping-ratio",
            "-1",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!dir.join("d").exists());
}

#[test]
fn cases_csv_carries_every_case_parameter() {
    let dir = scratch("trust-columns");
    std::fs::write(
        dir.join("my-film.toml"),
        "name = \"my-film\"\nmodel = \"neo-hookean\"\ndensity = 960\nrelative_permittivity = 4.7\nshear_modulus = 50000\n",
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("b")).unwrap();
    std::fs::write(
        dir.join("b/my-film.toml"),
        "name = \"my-film\"\nmodel = \"neo-hookean\"\ndensity = 960\nrelative_permittivity = 4.7\nshear_modulus = 60000\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("s.toml"),
        "[baseline]\nduration = \"0.1s\"\n[vary]\nmode = \"oat\"\nmaterial = [\"my-film.toml\", \"b/my-film.toml\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let cases = dir.join("r/cases.csv");
    let h = header(&cases);
    for col in [
        "damping_ratio",
        "damping_coefficient_per_s",
        "prestretch_y",
        "dt_s",
        "output_step_s",
        "max_steps",
        "spectrum_window",
        "spectrum_start_s",
        "material",
        "material_fingerprint",
    ] {
        assert!(h.contains(&col.to_string()), "cases.csv lacks {col}: {h:?}");
    }
    let names = column(&cases, "material");
    assert_eq!(names[0], names[1]);
    let prints = column(&cases, "material_fingerprint");
    assert_ne!(prints[0], prints[1], "two different films named alike");
    assert!(prints.iter().all(|p| p.len() >= 8));
}

// ---- items 2 and 8: resume is byte-identical; journals are checked; one writer ----

fn kill_and_resume(dir: &Path, args: &[&str], out: &str, after: usize) {
    let mut full = vec!["study"];
    full.extend(args);
    full.extend(["--out", out, "--quiet", "--threads", "2"]);
    let mut child = spawn(&full, dir);
    wait_for_journal(&dir.join(out), after, &mut child);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    full.push("--resume");
    let o = deasim(&full, dir);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn paper_study_killed_in_both_modes_resumes_byte_identical() {
    let dir = scratch("trust-paper");
    for (mode, after) in [("dead-load", 60), ("released", 90)] {
        let full = format!("full-{mode}");
        let o = deasim(
            &[
                "study",
                "paper",
                "--preload",
                mode,
                "--out",
                &full,
                "--quiet",
                "--threads",
                "2",
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let part = format!("part-{mode}");
        kill_and_resume(&dir, &["paper", "--preload", mode], &part, after);
        let reference = std::fs::read(dir.join(&full).join("cases.csv")).unwrap();
        assert_eq!(
            std::fs::read(dir.join(&part).join("cases.csv")).unwrap(),
            reference,
            "{mode}: resumed cases.csv differs"
        );
        // Resuming a finished study changes nothing.
        let o = deasim(
            &[
                "study",
                "paper",
                "--preload",
                mode,
                "--out",
                &full,
                "--quiet",
                "--resume",
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(
            std::fs::read(dir.join(&full).join("cases.csv")).unwrap(),
            reference,
            "{mode}: resuming a finished study changed cases.csv"
        );
    }
}

#[test]
fn study_killed_at_many_points_resumes_byte_identical() {
    let dir = scratch("trust-kills");
    std::fs::write(dir.join("s.toml"), SLOW_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "full", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let reference = std::fs::read(dir.join("full/cases.csv")).unwrap();
    // Killed, resumed, killed again, …: every resume continues the same journal.
    let mut child = spawn(&["study", "s.toml", "--out", "p", "--quiet"], &dir);
    wait_for_journal(&dir.join("p"), 3, &mut child);
    child.kill().unwrap();
    child.wait().unwrap();
    for after in [10, 20, 35] {
        let mut child = spawn(
            &[
                "study",
                "s.toml",
                "--out",
                "p",
                "--quiet",
                "--resume",
                "--threads",
                "2",
            ],
            &dir,
        );
        wait_for_journal(&dir.join("p"), after, &mut child);
        child.kill().unwrap();
        child.wait().unwrap();
    }
    let o = deasim(
        &["study", "s.toml", "--out", "p", "--quiet", "--resume"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(journal_lines(&dir.join("p/journal.jsonl")), 48);
    assert_eq!(std::fs::read(dir.join("p/cases.csv")).unwrap(), reference);
}

#[test]
fn a_second_writer_is_refused_at_once() {
    let dir = scratch("trust-lock");
    std::fs::write(dir.join("s.toml"), SLOW_STUDY).unwrap();
    let mut first = spawn(
        &["study", "s.toml", "--out", "r", "--quiet", "--threads", "1"],
        &dir,
    );
    wait_for_journal(&dir.join("r"), 1, &mut first);
    let started = Instant::now();
    for extra in [&["--resume"][..], &["--force"][..]] {
        let mut args = vec!["study", "s.toml", "--out", "r", "--quiet"];
        args.extend(extra);
        let o = deasim(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("another deasim process") && e.contains(&first.id().to_string()),
            "{e}"
        );
    }
    // rank and simulate into a locked folder are refused too.
    let o = deasim(&["simulate", "--out", "r", "--force"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("another deasim process"));
    assert!(started.elapsed() < Duration::from_secs(5), "not at once");
    first.kill().unwrap();
    first.wait().unwrap();
    // Once the writer is gone, the folder can be resumed.
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--resume"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(journal_lines(&dir.join("r/journal.jsonl")), 48);
}

#[test]
fn journal_records_are_checked_against_the_plan() {
    let dir = scratch("trust-journal");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let journal = std::fs::read_to_string(dir.join("r/journal.jsonl")).unwrap();
    // Cases finish in any order on two threads: put case 0's record first.
    let mut lines: Vec<&str> = journal.lines().collect();
    let first = lines
        .iter()
        .position(|l| l.starts_with("{\"case_id\":0,"))
        .unwrap();
    let case0 = lines.remove(first);
    lines.insert(0, case0);
    let journal = format!("{}\n", lines.join("\n"));
    // As a killed run leaves it: no manifest, no cases.csv (a complete folder whose
    // journal was edited is refused by its manifest already).
    std::fs::remove_file(dir.join("r/manifest.json")).unwrap();
    std::fs::remove_file(dir.join("r/cases.csv")).unwrap();
    let resume = |dir: &Path| {
        deasim(
            &["study", "s.toml", "--out", "r", "--quiet", "--resume"],
            dir,
        )
    };
    // A duplicated record.
    std::fs::write(
        dir.join("r/journal.jsonl"),
        format!("{journal}{}\n", lines[2]),
    )
    .unwrap();
    let o = resume(&dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("line 13"), "{}", stderr(&o));
    assert!(stderr(&o).contains("twice"), "{}", stderr(&o));
    // An id out of range.
    let foreign = lines[0].replacen("\"case_id\":0", "\"case_id\":99", 1);
    assert_ne!(foreign, lines[0]);
    std::fs::write(
        dir.join("r/journal.jsonl"),
        format!("{foreign}\n{}\n", lines[1..].join("\n")),
    )
    .unwrap();
    let o = resume(&dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("line 1"), "{}", stderr(&o));
    // A record whose parameters are not the plan's.
    let changed = lines[0].replacen("\"voltage_v\":1000.0", "\"voltage_v\":2000.0", 1);
    assert_ne!(changed, lines[0]);
    std::fs::write(
        dir.join("r/journal.jsonl"),
        format!("{changed}\n{}\n", lines[1..].join("\n")),
    )
    .unwrap();
    let o = resume(&dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("voltage_v"), "{}", stderr(&o));
    // An edited journal of a complete folder: its manifest says so.
    std::fs::write(dir.join("r/journal.jsonl"), &journal).unwrap();
    let o = resume(&dir);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(
        dir.join("r/journal.jsonl"),
        format!("{journal}{}\n", lines[2]),
    )
    .unwrap();
    let o = resume(&dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("journal.jsonl does not match"),
        "{}",
        stderr(&o)
    );
}

// ---- item 9: a result folder is one consistent set ----

#[test]
fn force_removes_what_it_replaces_and_only_that() {
    let dir = scratch("trust-force");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--plot"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("r/ranking.csv").exists() && dir.join("r/figures").exists());
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--force"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for stale in ["ranking.csv", "radar.csv", "figures"] {
        assert!(!dir.join("r").join(stale).exists(), "{stale} kept");
    }
    // A file deasim did not write: --force refuses and deletes nothing.
    std::fs::write(dir.join("r/notes.txt"), "mine").unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "r", "--quiet", "--force"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("notes.txt"), "{}", stderr(&o));
    assert!(dir.join("r/notes.txt").exists() && dir.join("r/cases.csv").exists());
}

#[test]
fn simulate_and_rank_refuse_a_non_empty_folder_without_force() {
    let dir = scratch("trust-nonempty");
    let sim = ["simulate", "--duration", "0.1s", "--out", "s"];
    assert!(deasim(&sim, &dir).status.success());
    let o = deasim(&sim, &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let mut forced = sim.to_vec();
    forced.push("--force");
    let o = deasim(&forced, &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    assert!(deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir)
        .status
        .success());
    assert!(deasim(&["rank", "r/cases.csv", "--out", "k"], &dir)
        .status
        .success());
    let o = deasim(&["rank", "r/cases.csv", "--out", "k"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = deasim(&["rank", "r/cases.csv", "--out", "k", "--force"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn plot_refuses_a_folder_whose_files_do_not_match() {
    let dir = scratch("trust-mixed");
    let o = deasim(&["simulate", "--duration", "0.1s", "--out", "s"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("s/manifest.json").exists());
    assert!(deasim(&["plot", "s"], &dir).status.success());
    // A newer trajectory beside the older indicators (a killed rewrite).
    let t = std::fs::read_to_string(dir.join("s/trajectory.csv")).unwrap();
    std::fs::write(dir.join("s/trajectory.csv"), t.replacen(",1", ",2", 1)).unwrap();
    let o = deasim(&["plot", "s"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("trajectory.csv"), "{}", stderr(&o));
    // A folder without its manifest (a killed run) is refused too.
    std::fs::remove_file(dir.join("s/manifest.json")).unwrap();
    let o = deasim(&["plot", "s"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("manifest"), "{}", stderr(&o));
}

// ---- item 10: symlinks ----

#[test]
fn symlinks_never_redirect_a_write() {
    let dir = scratch("trust-symlink");
    std::fs::write(dir.join("victim"), "precious").unwrap();
    std::fs::create_dir_all(dir.join("real")).unwrap();
    std::os::unix::fs::symlink(dir.join("real"), dir.join("link")).unwrap();
    let o = deasim(&["simulate", "--duration", "0.1s", "--out", "link"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("symbolic link"), "{}", stderr(&o));
    // A symlink planted at a final name is replaced, its target untouched.
    let o = deasim(&["simulate", "--duration", "0.1s", "--out", "s"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_file(dir.join("s/indicators.json")).unwrap();
    std::os::unix::fs::symlink(dir.join("victim"), dir.join("s/indicators.json")).unwrap();
    let o = deasim(
        &["simulate", "--duration", "0.1s", "--out", "s", "--force"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.join("victim")).unwrap(),
        "precious"
    );
    assert!(!std::fs::symlink_metadata(dir.join("s/indicators.json"))
        .unwrap()
        .file_type()
        .is_symlink());
}

// ---- item 11: limits ----

#[test]
fn runaway_plans_threads_and_inputs_are_refused() {
    let dir = scratch("trust-limits");
    // 10^9 cases: refused at once, before any plan is built.
    let values: Vec<String> = (1..=1000).map(|i| format!("\"{i}mm\"")).collect();
    let list = values.join(", ");
    std::fs::write(
        dir.join("huge.toml"),
        format!(
            "[vary]\nmode = \"factorial\"\nlength = [{list}]\nthickness = [{}]\nvoltage = [{}]\n",
            list.replace("mm", "um"),
            list.replace("mm", "V")
        ),
    )
    .unwrap();
    let started = Instant::now();
    let o = deasim(&["study", "huge.toml", "--out", "h", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("1000000000"), "{}", stderr(&o));
    assert!(stderr(&o).contains("--max-cases"), "{}", stderr(&o));
    assert!(started.elapsed() < Duration::from_secs(5));
    assert!(!dir.join("h").exists());
    // A list of 200 000 values (more cases than the default limit).
    let values: Vec<String> = (1..=200_000)
        .map(|i| format!("{}", 1.0 + i as f64 * 1e-6))
        .collect();
    std::fs::write(
        dir.join("long.toml"),
        format!(
            "[vary]\nmode = \"oat\"\nprestretch = [{}]\n",
            values.join(",")
        ),
    )
    .unwrap();
    let o = deasim(&["study", "long.toml", "--out", "h", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("200000"), "{}", stderr(&o));
    // Threads.
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(
        &[
            "study",
            "s.toml",
            "--out",
            "t",
            "--quiet",
            "--threads",
            "100000",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("threads"), "{}", stderr(&o));
    // An endless input.
    let o = deasim(&["rank", "/dev/zero", "--out", "z"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn a_big_study_prints_an_estimate_first() {
    let dir = scratch("trust-estimate");
    let v: Vec<String> = (1..=40).map(|i| format!("\"{i}kV\"")).collect();
    let f: Vec<String> = (1..=30).map(|i| format!("\"{i}Hz\"")).collect();
    std::fs::write(
        dir.join("big.toml"),
        format!(
            "[baseline]\nduration = \"2ms\"\noutput_step = \"1ms\"\n[vary]\nmode = \"factorial\"\nvoltage = [{}]\nfrequency = [{}]\n",
            v.join(", "),
            f.join(", ")
        ),
    )
    .unwrap();
    let o = deasim(&["study", "big.toml", "--out", "b", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("1200 cases") && e.contains("simulated"), "{e}");
}

// ---- item 12: every value of the plan is checked up front ----

#[test]
fn a_bad_vary_value_is_refused_with_its_place() {
    let dir = scratch("trust-vary");
    std::fs::write(
        dir.join("s.toml"),
        "[baseline]\nduration = \"0.1s\"\n[vary]\nmode = \"oat\"\nvoltage = [\"1kV\", \"5 kv\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("s.toml") && e.contains("line 5, column 19") && e.contains("5 kv"),
        "{e}"
    );
    assert!(!dir.join("r").exists());
}

// ---- item 14: signals, and rank --modulator ----

#[test]
fn interrupted_study_says_how_to_resume() {
    let dir = scratch("trust-sigint");
    std::fs::write(dir.join("s.toml"), SLOW_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "full", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    for sig in ["-INT", "-TERM"] {
        let out = format!("p{sig}");
        let mut child = spawn(
            &[
                "study",
                "s.toml",
                "--out",
                &out,
                "--quiet",
                "--threads",
                "1",
            ],
            &dir,
        );
        wait_for_journal(&dir.join(&out), 3, &mut child);
        signal(&child, sig);
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "{sig}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("interrupted:") && e.contains("of 48 cases saved") && e.contains("--resume"),
            "{sig}: {e}"
        );
        let o = deasim(
            &["study", "s.toml", "--out", &out, "--quiet", "--resume"],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(
            std::fs::read(dir.join(&out).join("cases.csv")).unwrap(),
            std::fs::read(dir.join("full/cases.csv")).unwrap()
        );
    }
}

#[test]
fn rank_names_missing_columns_and_modulators() {
    let dir = scratch("trust-rank");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    assert!(deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir)
        .status
        .success());
    let o = deasim(
        &["rank", "r/cases.csv", "--out", "k", "--modulator", "1.5"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("1.2") && stderr(&o).contains("2"),
        "{}",
        stderr(&o)
    );
    let text = std::fs::read_to_string(dir.join("r/cases.csv")).unwrap();
    std::fs::write(
        dir.join("renamed.csv"),
        text.replacen("settling_time", "settle_time", 1),
    )
    .unwrap();
    let o = deasim(&["rank", "renamed.csv", "--out", "k2"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("settling_time"), "{}", stderr(&o));
    assert!(!dir.join("k2").exists());
}

#[test]
fn rank_refuses_cells_no_run_writes() {
    let dir = scratch("trust-rank-cells");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    assert!(deasim(&["study", "s.toml", "--out", "r", "--quiet"], &dir)
        .status
        .success());
    let text = std::fs::read_to_string(dir.join("r/cases.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let edit = |name: &str, value: &str| {
        let mut l = lines.clone();
        let mut cells: Vec<String> = l[1].split(',').map(String::from).collect();
        cells[col(name)] = value.to_string();
        l[1] = cells.join(",");
        l.join("\n") + "\n"
    };
    for (name, value, why) in [
        ("steady_amplitude", "NaN", "steady_amplitude"),
        ("steady_amplitude", "inf", "steady_amplitude"),
        ("steady_amplitude", "-5", "steady_amplitude"),
        ("lambda_min", "0", "lambda_min"),
        ("settling_time", "-1", "settling_time"),
        ("status", "bogus", "status 'bogus'"),
        ("status", "", "status ''"),
    ] {
        std::fs::write(dir.join("t.csv"), edit(name, value)).unwrap();
        let o = deasim(&["rank", "t.csv", "--out", "k"], &dir);
        assert_eq!(o.status.code(), Some(2), "{name}={value}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("row 2") && e.contains(why),
            "{name}={value}: {e}"
        );
        assert!(!dir.join("k").exists());
    }
    // A duplicated row.
    lines.push(lines[1].clone());
    std::fs::write(dir.join("t.csv"), lines.join("\n") + "\n").unwrap();
    let o = deasim(&["rank", "t.csv", "--out", "k"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("appears twice"), "{}", stderr(&o));
}

#[test]
fn force_keeps_files_deasim_did_not_write_whatever_their_name() {
    // A folder deasim never wrote (no lock file, no manifest): a file named like one of
    // deasim's is the user's, and --force refuses rather than delete it.
    let dir = scratch("trust-force-names");
    std::fs::create_dir_all(dir.join("z")).unwrap();
    std::fs::write(dir.join("z/trajectory.csv"), "precious\n").unwrap();
    let o = deasim(
        &["simulate", "--duration", "0.05s", "--out", "z", "--force"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("trajectory.csv"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.join("z/trajectory.csv")).unwrap(),
        "precious\n"
    );
    // A folder deasim did write is replaced.
    assert!(
        deasim(&["simulate", "--duration", "0.05s", "--out", "w"], &dir)
            .status
            .success()
    );
    let o = deasim(
        &["simulate", "--duration", "0.05s", "--out", "w", "--force"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn devices_and_fifos_are_neither_read_nor_replaced() {
    let dir = scratch("trust-devices");
    let fifo = dir.join("f");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let started = Instant::now();
    for args in [
        vec!["simulate", "--config", "f", "--out", "o"],
        vec!["study", "f", "--out", "o"],
        vec!["rank", "f", "--out", "o"],
    ] {
        let o = deasim(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    }
    assert!(
        started.elapsed() < Duration::from_secs(20),
        "a FIFO blocked"
    );
    // statics --curve onto a FIFO (or a device) is refused, and it stays a FIFO.
    let o = deasim(&["statics", "--prestretch", "1", "--curve", "f"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
}

#[test]
fn a_closed_standard_output_is_an_error_not_a_panic() {
    let dir = scratch("trust-stdout");
    let o = Command::new(env!("CARGO_BIN_EXE_deasim"))
        .args(["simulate", "--duration", "0.05s", "--out", "o"])
        .current_dir(&dir)
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.starts_with("error: cannot write to standard output") && !e.contains("panicked"),
        "{e}"
    );
    // The folder was completed before the summary was printed.
    assert!(dir.join("o/manifest.json").is_file());
}

#[test]
fn closed_standard_output_and_error_end_with_exit_1_not_an_abort() {
    // Both streams full (`deasim … 2>&1 | head` after head has gone): the report of
    // the failed write cannot be written either; the run still ends with exit 1.
    let dir = scratch("trust-both");
    let o = Command::new(env!("CARGO_BIN_EXE_deasim"))
        .args(["simulate", "--duration", "0.05s", "--out", "o"])
        .current_dir(&dir)
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .stderr(std::fs::File::create("/dev/full").unwrap())
        .status()
        .unwrap();
    assert_eq!(o.code(), Some(1), "{o:?}");
    assert!(dir.join("o/manifest.json").is_file());
}

/// `reproduce` runs through the study engine: SIGINT stops it with the command that
/// continues it, `kill -9` loses no finished case, and `--resume` ends with the golden
/// folder (every file of an uninterrupted reproduce, byte for byte).
#[test]
fn reproduce_interrupted_then_killed_resumes_to_the_golden_folder() {
    let dir = scratch("trust-reproduce");
    let args = ["reproduce", "--out", "r", "--quiet", "--threads", "2"];
    // SIGINT in the first mode: 130 and the resume command.
    let mut child = spawn(&args, &dir);
    wait_for_journal(&dir.join("r/dead-load"), 5, &mut child);
    signal(&child, "-INT");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("cases saved in r/dead-load")
            && e.contains("continue with: deasim reproduce --out r --quiet --threads 2 --resume"),
        "{e}"
    );
    // Resumed, then killed in the second mode.
    let mut resumed = args.to_vec();
    resumed.push("--resume");
    let mut child = spawn(&resumed, &dir);
    wait_for_journal(&dir.join("r/released"), 5, &mut child);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    // Without --resume the folder is refused, and the advice names --resume.
    let o = deasim(&args, &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--resume"), "{}", stderr(&o));
    let o = deasim(&resumed, &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let want = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/reproduce.sha256"),
    )
    .unwrap();
    assert_eq!(digest(&dir.join("r")), want);
}
