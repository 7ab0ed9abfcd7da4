//! Hostile conditions, round two: what deasim does when it is attacked as a fault
//! injector would — huge counts, runs that would last an hour, Ctrl-C inside one
//! long integration, planted symbolic links at any depth, outputs over its own
//! inputs, refusals that must leave the folder as they found it, keys spelt two
//! ways, values the model refuses. Each test fails without the mechanism it names.

use crate::common::{deasim, scratch, spawn, stderr, SMALL_STUDY};
use std::path::Path;
use std::time::{Duration, Instant};

/// Every entry under `dir` (relative paths), sorted: a folder's state, to compare.
fn listing(dir: &Path) -> Vec<String> {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<String>) {
        if let Ok(rd) = std::fs::read_dir(dir) {
            for e in rd.flatten() {
                let p = e.path();
                out.push(p.strip_prefix(base).unwrap().display().to_string());
                if e.file_type().is_ok_and(|t| t.is_dir()) {
                    walk(base, &p, out);
                }
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// Sends `sig` (`-INT`, `-TERM`) to a child.
fn signal(child: &std::process::Child, sig: &str) {
    let ok = std::process::Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok);
}

/// Waits for a child at most `limit`; kills it and fails past that.
fn wait_within(child: &mut std::process::Child, limit: Duration) -> std::process::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("still running {limit:?} after the signal");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

// ---- item 1: huge counts are refused before any allocation ----

#[test]
fn an_optimisation_of_a_billion_evaluations_is_refused_at_once() {
    let dir = scratch("hostile-optimize");
    for (population, generations, needle) in [
        ("1000000000", "2", "population = 1000000000"),
        ("100", "1000000000", "generations = 1000000000"),
        ("100000", "1000", "population = 100000"),
        ("10000", "1000", "10000 × 1000"),
    ] {
        std::fs::write(
            dir.join("o.toml"),
            format!(
                "[optimize]\nobjectives = [\"max steady_amplitude\"]\npopulation = {population}\ngenerations = {generations}\n[vary]\nthickness = {{ min = \"0.5mm\", max = \"1mm\" }}\n"
            ),
        )
        .unwrap();
        let started = Instant::now();
        let o = deasim(&["optimize", "o.toml", "--out", "o", "--quiet"], &dir);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(needle), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(started.elapsed() < Duration::from_secs(5));
        // Nothing written: no folder, no lock.
        assert!(!dir.join("o").exists(), "{:?}", listing(&dir));
    }
    // The product's limit is the study limit, raised by --max-cases.
    let o = deasim(&["optimize", "--help"], &dir);
    assert!(String::from_utf8_lossy(&o.stdout).contains("--max-cases"));
}

// ---- item 2: runs that would exhaust the step budget are refused up front ----

#[test]
fn a_run_that_would_last_an_hour_is_refused_with_its_estimate() {
    let dir = scratch("hostile-budget");
    for args in [
        &["simulate", "--voltage", "1GV", "--out", "s"][..],
        &["simulate", "--thickness", "1nm", "--out", "s"][..],
        &[
            "simulate",
            "--thickness",
            "1um",
            "--duration",
            "60s",
            "--out",
            "s",
        ][..],
    ] {
        let started = Instant::now();
        let o = deasim(args, &dir);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        // Past the step budget (measured by a probe), or with no turning point at all.
        assert!(
            (e.contains("solver steps") && e.contains("--max-steps"))
                || e.contains("far past any breakdown field"),
            "{e}"
        );
        assert!(started.elapsed() < Duration::from_secs(10), "{args:?}");
        assert!(!dir.join("s").exists());
    }
    // A frequency sweep bounds its periods of the fastest ring, not the rest ring.
    let o = deasim(
        &["frequency-response", "--voltage", "1GV", "--out", "f"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("breakdown"), "{}", stderr(&o));
    assert!(!dir.join("f").exists());
    // In a study: the value is refused at its place, before any case runs.
    std::fs::write(
        dir.join("s.toml"),
        "[baseline]\nlyapunov = \"off\"\n[vary]\nmode = \"oat\"\nvoltage = [\"1kV\", \"1GV\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "s.toml", "--out", "st", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("line 5"), "{}", stderr(&o));
    assert!(!dir.join("st").exists());
    // A bifurcation whose far end would: named by its point.
    let o = deasim(
        &[
            "bifurcation",
            "--vary",
            "voltage",
            "--from",
            "1kV",
            "--to",
            "1GV",
            "--points",
            "20",
            "--out",
            "b",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("point: cannot use '") && e.contains(" of 20'") && e.contains("breakdown"),
        "{e}"
    );
    assert!(!dir.join("b").exists());
}

// ---- items 3 and 7: Ctrl-C inside one long integration ----

#[test]
fn ctrl_c_stops_a_single_long_run_at_once_and_leaves_nothing() {
    let dir = scratch("hostile-sigint");
    // About a minute of integration (a thin film ringing at MHz).
    for sig in ["-INT", "-TERM"] {
        let mut child = spawn(
            &[
                "simulate",
                "--thickness",
                "2um",
                "--duration",
                "2s",
                "--out",
                "s",
            ],
            &dir,
        );
        std::thread::sleep(Duration::from_millis(1500));
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before the signal"
        );
        signal(&child, sig);
        let status = wait_within(&mut child, Duration::from_secs(3));
        assert_eq!(status.code(), Some(130), "{sig}");
        let mut err = String::new();
        use std::io::Read;
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        assert!(err.contains("interrupted"), "{err}");
        assert!(!dir.join("s").exists(), "{:?}", listing(&dir));
    }
}

#[test]
fn ctrl_c_while_a_big_study_is_planned_stops_it_and_leaves_nothing() {
    let dir = scratch("hostile-sigint-plan");
    let study = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/table_a1_factorial.toml"
    );
    let mut child = spawn(&["study", study, "--out", "f", "--quiet"], &dir);
    // Planning 18,000 cases takes seconds on a slow machine; the signal lands in it
    // (or at the latest in the first cases, which then leave a resumable folder).
    std::thread::sleep(Duration::from_millis(300));
    signal(&child, "-INT");
    let status = wait_within(&mut child, Duration::from_secs(3));
    assert_eq!(status.code(), Some(130));
    let mut err = String::new();
    use std::io::Read;
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(err.contains("interrupted"), "{err}");
    assert!(!dir.join("f").exists(), "{err}\n{:?}", listing(&dir));
}

#[test]
fn force_replaces_only_results_of_the_same_command() {
    let dir = scratch("hostile-force-kind");
    let study = dir.join("s.toml");
    std::fs::write(
        &study,
        "name = \"two\"\n[baseline]\nduration = \"0.05s\"\n[vary]\nvoltage = [\"4kV\", \"5kV\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "s.toml", "--out", "st", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = snapshot(&dir.join("st"));
    std::fs::copy(dir.join("st/cases.csv"), dir.join("c.csv")).unwrap();
    let o = deasim(&["rank", "c.csv", "--out", "st", "--force"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("`deasim rank`"), "{}", stderr(&o));
    let o2 = deasim(
        &["simulate", "--duration", "0.05s", "--out", "st", "--force"],
        &dir,
    );
    assert_eq!(o2.status.code(), Some(2), "{}", stderr(&o2));
    assert!(stderr(&o2).contains("`deasim study`"), "{}", stderr(&o2));
    // Nor is a study pointed at a simulation's folder told to --resume or --force it.
    let o3 = deasim(&["simulate", "--duration", "0.05s", "--out", "sim"], &dir);
    assert!(o3.status.success(), "{}", stderr(&o3));
    for flags in [&[][..], &["--resume"][..]] {
        let mut args = vec!["study", "s.toml", "--out", "sim", "--quiet"];
        args.extend(flags);
        let o = deasim(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("`deasim simulate`") && !e.contains("--force") && !e.contains("--resume"),
            "{e}"
        );
    }
    assert_eq!(snapshot(&dir.join("st")), before, "the study was changed");
}

// ---- item 5: planted symbolic links at any depth ----

/// Copies the files of `from` into `to` (made), recursively.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    listing(dir)
        .into_iter()
        .filter(|p| dir.join(p).is_file())
        .map(|p| {
            let bytes = std::fs::read(dir.join(&p)).unwrap();
            (p, bytes)
        })
        .collect()
}

#[test]
fn a_link_planted_anywhere_in_a_result_folder_is_never_written_through() {
    let dir = scratch("hostile-links");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "o", "--quiet", "--plot"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let whole = snapshot(&dir.join("o"));
    for planted in ["figures", "cases", "deeper/and/deeper"] {
        // The link points at a copy of what it replaces (or an empty folder): the
        // commands find what they expect there, and would write into it.
        let link = dir.join("o").join(planted);
        let elsewhere = dir.join(format!("elsewhere-{}", planted.replace('/', "-")));
        if link.is_dir() {
            copy_dir(&link, &elsewhere);
            std::fs::rename(&link, dir.join("kept")).unwrap();
        } else {
            std::fs::create_dir_all(&elsewhere).unwrap();
            std::fs::create_dir_all(link.parent().unwrap()).unwrap();
        }
        std::os::unix::fs::symlink(&elsewhere, &link).unwrap();
        let before = snapshot(&elsewhere);
        for args in [
            &[
                "study", "s.toml", "--out", "o", "--resume", "--plot", "--quiet",
            ][..],
            &[
                "study",
                "s.toml",
                "--out",
                "o",
                "--resume",
                "--save-trajectories",
                "--quiet",
            ][..],
            &["plot", "o"][..],
        ] {
            let o = deasim(args, &dir);
            assert_eq!(
                o.status.code(),
                Some(2),
                "{planted} {args:?}: {}",
                stderr(&o)
            );
            assert!(stderr(&o).contains("symbolic link"), "{}", stderr(&o));
            assert!(
                snapshot(&elsewhere) == before,
                "{planted} {args:?}: written through"
            );
        }
        std::fs::remove_file(&link).unwrap();
        if dir.join("kept").exists() {
            std::fs::rename(dir.join("kept"), &link).unwrap();
        }
        let _ = std::fs::remove_dir(dir.join("o/deeper/and"));
        let _ = std::fs::remove_dir(dir.join("o/deeper"));
    }
    // The folder is as it was, and still verifies.
    assert!(snapshot(&dir.join("o")) == whole);
    let o = deasim(&["plot", "o"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
}

// ---- item 6: no command overwrites its input or a user's file ----

#[test]
fn no_output_replaces_an_input_or_a_file_deasim_did_not_write() {
    let dir = scratch("hostile-own-input");
    let data = "stretch,nominal_stress_pa\n1.0,0\n1.5,30000\n2.0,52000\n3.0,90000\n4.0,140000\n";
    std::fs::write(dir.join("u.csv"), data).unwrap();
    // fit --out over its own data, with and without --force.
    for force in [false, true] {
        let mut args = vec![
            "fit",
            "--uniaxial",
            "u.csv",
            "--model",
            "neo-hookean",
            "--density",
            "960",
            "--relative-permittivity",
            "4.7",
            "--out",
            "u.csv",
        ];
        if force {
            args.push("--force");
        }
        let o = deasim(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("input"), "{}", stderr(&o));
        assert_eq!(std::fs::read_to_string(dir.join("u.csv")).unwrap(), data);
    }
    // statics --curve over a user's file: refused, with or without --force.
    std::fs::write(dir.join("notes.csv"), "my,notes\n1,2\n").unwrap();
    for force in [false, true] {
        let mut args = vec!["statics", "--curve", "notes.csv"];
        if force {
            args.push("--force");
        }
        let o = deasim(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert_eq!(
            std::fs::read_to_string(dir.join("notes.csv")).unwrap(),
            "my,notes\n1,2\n"
        );
    }
    // deasim's own curve: refused without --force, replaced with it.
    let o = deasim(&["statics", "--curve", "c.csv"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = deasim(&["statics", "--curve", "c.csv"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let o = deasim(&["statics", "--curve", "c.csv", "--force"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
}

// ---- item 7: a refusal leaves the folder as it found it ----

#[test]
fn a_refusal_leaves_no_lock_and_no_folder_behind() {
    let dir = scratch("hostile-refusal");
    // A user's folder that --force may not clear.
    std::fs::create_dir_all(dir.join("mine")).unwrap();
    std::fs::write(dir.join("mine/thesis.tex"), "precious").unwrap();
    let before = listing(&dir.join("mine"));
    let o = deasim(
        &["simulate", "--duration", "0.1s", "--out", "mine", "--force"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(listing(&dir.join("mine")), before);
    // A refusal after the folder was opened: nothing left, not even the folder.
    let o = deasim(
        &[
            "simulate",
            "--duration",
            "0.1s",
            "--critical-amplitude",
            "--amplitude-tolerance",
            "0",
            "--out",
            "new",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("amplitude_tolerance"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("rel_tol"), "{}", stderr(&o));
    assert!(!dir.join("new").exists(), "{:?}", listing(&dir));
    // Nor the new parents of a deeper --out.
    let o = deasim(
        &[
            "simulate",
            "--duration",
            "0.1s",
            "--critical-amplitude",
            "--amplitude-tolerance",
            "0",
            "--out",
            "n/x/y",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!dir.join("n").exists(), "{:?}", listing(&dir));
    // An existing empty folder stays empty.
    std::fs::create_dir_all(dir.join("empty")).unwrap();
    let o = deasim(
        &[
            "simulate",
            "--duration",
            "0.1s",
            "--critical-amplitude",
            "--amplitude-tolerance",
            "0",
            "--out",
            "empty",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        listing(&dir.join("empty")).is_empty(),
        "{:?}",
        listing(&dir.join("empty"))
    );
}

// ---- item 18: a finished folder holds no lock ----

#[test]
fn a_finished_folder_holds_only_its_results() {
    let dir = scratch("hostile-lock");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(&["study", "s.toml", "--out", "o", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.join("o/.deasim.lock").exists());
    let o = deasim(&["simulate", "--duration", "0.1s", "--out", "s"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.join("s/.deasim.lock").exists());
    // Still deasim's: --force replaces it, --resume finds it complete.
    let o = deasim(
        &["simulate", "--duration", "0.1s", "--out", "s", "--force"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = deasim(
        &["study", "s.toml", "--out", "o", "--resume", "--quiet"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

// ---- item 8: keys spelt two ways ----

#[test]
fn a_key_spelt_two_ways_is_refused_naming_both_lines() {
    let dir = scratch("hostile-keys");
    for (name, text, line_a, line_b) in [
        (
            "case.toml",
            "voltage = \"5kV\"\nVoltage = \"6kV\"\n",
            "line 2",
            "line 1",
        ),
        (
            "dash.toml",
            "output_step = \"1ms\"\noutput-step = \"2ms\"\n",
            "line 2",
            "line 1",
        ),
    ] {
        std::fs::write(dir.join(name), text).unwrap();
        let o = deasim(
            &[
                "simulate",
                "--config",
                name,
                "--duration",
                "0.1s",
                "--out",
                "c",
            ],
            &dir,
        );
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(line_a) && e.contains(line_b) && e.contains("spelt"),
            "{e}"
        );
        assert!(!dir.join("c").exists());
    }
    std::fs::write(
        dir.join("s.toml"),
        "[baseline]\nduration = \"0.1s\"\n[vary]\nmode = \"oat\"\nvoltage = [\"1kV\"]\nVOLTAGE = [\"2kV\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "s.toml", "--out", "st", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("line 6") && stderr(&o).contains("line 5"),
        "{}",
        stderr(&o)
    );
}

// ---- items 9 and 17: every [vary] value on the baseline, each once ----

#[test]
fn a_vary_value_the_model_refuses_is_refused_at_its_place() {
    let dir = scratch("hostile-vary");
    for (list, needle) in [
        ("thickness = [\"1mm\", \"0\"]", "thickness"),
        ("prestretch = [1.6, 0.5]", "prestretch"),
        ("duration = [\"1s\", \"1e308s\"]", "duration"),
        ("voltage = [\"1kV\", \"1000V\"]", "again"),
    ] {
        std::fs::write(
            dir.join("s.toml"),
            format!("[baseline]\nduration = \"0.1s\"\n[vary]\nmode = \"oat\"\n{list}\n"),
        )
        .unwrap();
        let o = deasim(&["study", "s.toml", "--out", "st", "--quiet"], &dir);
        assert_eq!(o.status.code(), Some(2), "{list}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("s.toml") && e.contains("line 5") && e.contains(needle),
            "{e}"
        );
        assert!(!dir.join("st").exists());
    }
}

// ---- item 12: messages name the user's words ----

#[test]
fn messages_name_the_users_words() {
    let dir = scratch("hostile-messages");
    // An overflowing factorial (1000^7 > 2^64 cases): no 18446744073709551615.
    let list = |f: &dyn Fn(usize) -> String| (1..=1000).map(f).collect::<Vec<_>>().join(", ");
    let text = format!(
        "[vary]\nmode = \"factorial\"\nprestretch = [{}]\nlength = [{}]\nthickness = [{}]\nvoltage = [{}]\nfrequency = [{}]\ndamping_ratio = [{}]\natol = [{}]\n",
        list(&|i| format!("{}", 1.0 + i as f64 * 1e-3)),
        list(&|i| format!("\"{}mm\"", 10.0 + i as f64 * 0.1)),
        list(&|i| format!("\"{}um\"", 500 + i)),
        list(&|i| format!("\"{i}V\"")),
        list(&|i| format!("\"{}Hz\"", 1.0 + i as f64 * 0.1)),
        list(&|i| format!("{}", i as f64 * 1e-4)),
        list(&|i| format!("{}", i as f64 * 1e-7)),
    );
    std::fs::write(dir.join("f.toml"), text).unwrap();
    let o = deasim(&["study", "f.toml", "--out", "f", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("overflows") && !e.contains("18446744073709551615"),
        "{e}"
    );
    // A suggestion is never the value already in use.
    let o = deasim(&["simulate", "--duration", "2000", "--out", "d"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("output_step") && !e.contains("≥ 1.000e-4"),
        "{e}"
    );
    // `plot` of a file says so.
    std::fs::write(dir.join("notes.txt"), "x").unwrap();
    let o = deasim(&["plot", "notes.txt"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is a file"), "{}", stderr(&o));
    // A missing material in [baseline]: the line, not the study's name.
    std::fs::write(
        dir.join("m.toml"),
        "name = \"s\"\n[baseline]\nmaterial = \"no-such.toml\"\n[vary]\nvoltage = [\"1kV\"]\n",
    )
    .unwrap();
    let o = deasim(&["study", "m.toml", "--out", "m", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("line 3") && e.contains("no-such.toml"), "{e}");
    assert!(!e.contains("cannot use 's'"), "{e}");
}

// ---- the census: every hostile input of scripts/census.sh ends cleanly ----

#[test]
fn the_bad_input_census_finds_no_abort() {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/census.sh");
    let o = std::process::Command::new("bash")
        .arg(&script)
        .arg(env!("CARGO_BIN_EXE_deasim"))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}{}", stderr(&o));
    assert!(
        out.contains("| 0 |\n") || out.trim_end().ends_with("| 0 |"),
        "{out}"
    );
}

// ---- item 4: memory is bounded before a study starts ----

#[test]
fn a_study_that_could_not_fit_in_memory_is_refused_before_it_starts() {
    let dir = scratch("hostile-memory");
    // 32 cases of 2e7 output points each, 8 threads × 4 lanes at once: about 51 GB.
    let v: Vec<String> = (1..=32).map(|i| format!("\"{i}kV\"")).collect();
    std::fs::write(
        dir.join("big.toml"),
        format!(
            "[baseline]\nduration = \"1999s\"\nlyapunov = \"off\"\n[vary]\nmode = \"oat\"\nvoltage = [{}]\n",
            v.join(", ")
        ),
    )
    .unwrap();
    let started = Instant::now();
    let o = deasim(
        &[
            "study",
            "big.toml",
            "--out",
            "b",
            "--quiet",
            "--threads",
            "8",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("GB") && e.contains("--threads"), "{e}");
    assert!(started.elapsed() < Duration::from_secs(10));
    assert!(!dir.join("b").exists());
}

// ---- item 18: advice that does not destroy a shard ----

#[test]
fn a_shard_resumed_as_another_split_is_told_its_own_flags() {
    let dir = scratch("hostile-shard-advice");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(
        &["study", "s.toml", "--shard", "2/3", "--out", "k", "--quiet"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let before = snapshot(&dir.join("k"));
    let o = deasim(
        &["study", "s.toml", "--out", "k", "--resume", "--quiet"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("--shard 2/3 --resume") && !e.contains("use --force"),
        "{e}"
    );
    assert!(snapshot(&dir.join("k")) == before);
}

// ---- found by a new user's trial: nested user files, fit's other files, [[cases]] ----

#[test]
fn force_keeps_a_users_file_inside_a_folder_deasim_made() {
    let dir = scratch("hostile-nested-force");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "s", "--plot", "--quiet"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(dir.join("s/figures/notes.txt"), "mine").unwrap();
    let o = deasim(
        &["study", "s.toml", "--out", "s", "--force", "--quiet"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("figures/notes.txt"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.join("s/figures/notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn fit_force_replaces_none_of_a_users_files_beside_the_material() {
    let dir = scratch("hostile-fit-files");
    std::fs::write(
        dir.join("u.csv"),
        "stretch,nominal_stress_pa\n1.0,0\n1.5,30000\n2.0,52000\n3.0,90000\n",
    )
    .unwrap();
    let fit = |force: bool| {
        let mut a = vec![
            "fit",
            "--uniaxial",
            "u.csv",
            "--model",
            "neo-hookean",
            "--density",
            "960",
            "--relative-permittivity",
            "4.7",
            "--out",
            "k.toml",
        ];
        if force {
            a.push("--force");
        }
        deasim(&a, &dir)
    };
    assert!(fit(false).status.success());
    assert!(
        fit(true).status.success(),
        "an earlier fit's files are replaced"
    );
    for name in ["k.fit.json", "k.fit.csv", "k.fit_curve.csv"] {
        assert!(fit(true).status.success());
        std::fs::write(dir.join(name), "my,own\n").unwrap();
        let o = fit(true);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert_eq!(std::fs::read_to_string(dir.join(name)).unwrap(), "my,own\n");
        std::fs::remove_file(dir.join(name)).unwrap();
    }
}

#[test]
fn a_listed_case_the_model_refuses_is_refused_before_any_case() {
    let dir = scratch("hostile-list");
    std::fs::write(
        dir.join("l.toml"),
        "[vary]\nmode = \"list\"\n[[cases]]\nvoltage = \"1kV\"\n[[cases]]\nthickness = \"0\"\n",
    )
    .unwrap();
    let o = deasim(&["study", "l.toml", "--out", "l", "--quiet"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("line 6") && e.contains("[[cases]] number 2"),
        "{e}"
    );
    assert!(!dir.join("l").exists());
}
