//! Shards for clusters: `study --shard K/N` (and `--shard-from-env`, Slurm's array
//! variables) and `merge`. The reference is the unsharded run of the same study on
//! one thread (its journal is then in case order): the merged folder must be
//! `cmp`-identical to it, file for file, manifest included.

use crate::common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// Every file under `root` (relative paths), hidden ones included: a finished
/// folder holds no lock file, so `diff -r` of two finished folders compares all.
fn files(root: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    let mut out = Vec::new();
    walk(root, root, &mut out);
    out.sort();
    out
}

/// `a` and `b` hold the same files with the same bytes.
fn assert_same_folder(a: &Path, b: &Path) {
    let fa = files(a);
    assert_eq!(
        fa,
        files(b),
        "{} and {} list different files",
        a.display(),
        b.display()
    );
    for f in &fa {
        assert!(
            std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(),
            "{} differs between {} and {}",
            f.display(),
            a.display(),
            b.display()
        );
    }
}

/// SMALL_STUDY as s.toml in `dir`, and its unsharded run on one thread in whole/:
/// the reference a merge must equal.
fn whole_study(dir: &Path) {
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    ok(&deasim(
        &[
            "study",
            "s.toml",
            "--out",
            "whole",
            "--quiet",
            "--threads",
            "1",
        ],
        dir,
    ));
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}{}", stdout(o), stderr(o));
}

/// Exit 2 (bad input) with `needle` in the one-line error.
fn refused(o: &Output, needle: &str) {
    assert_eq!(o.status.code(), Some(2), "{}", stderr(o));
    let e = stderr(o);
    assert!(e.starts_with("error: ") && e.contains(needle), "{e}");
}

/// Runs shards 1..=n of `study` into `prefix/K`, then merges them into `merged`.
fn shard_and_merge(dir: &Path, study: &str, n: usize, prefix: &str, merged: &str, extra: &[&str]) {
    let mut shards = Vec::new();
    for k in 1..=n {
        let out = format!("{prefix}/{k}");
        let spec = format!("{k}/{n}");
        ok(&deasim(
            &[
                "study",
                study,
                "--shard",
                &spec,
                "--out",
                &out,
                "--quiet",
                "--threads",
                "1",
            ],
            dir,
        ));
        shards.push(out);
    }
    let mut args = vec!["merge", merged];
    args.extend(shards.iter().map(String::as_str));
    args.extend(["--quiet"]);
    args.extend(extra);
    ok(&deasim(&args, dir));
}

#[test]
fn shards_merge_byte_identical_to_the_whole_study() {
    let dir = scratch("shards-identical");
    whole_study(&dir);
    // 12 cases: one shard, a few, a prime count, more shards than cases.
    for n in [1usize, 3, 7, 20] {
        let merged = format!("merged{n}");
        shard_and_merge(&dir, "s.toml", n, &format!("s{n}"), &merged, &[]);
        assert_same_folder(&dir.join("whole"), &dir.join(&merged));
    }
    // An empty shard is a complete folder of no cases.
    let empty = std::fs::read_to_string(dir.join("s20/20/shard.json")).unwrap();
    assert!(empty.contains("\"case_ids\": []"), "{empty}");
    // Round-robin: shard 2/3 holds cases 1, 4, 7, 10.
    let s = std::fs::read_to_string(dir.join("s3/2/cases.csv")).unwrap();
    let ids: Vec<&str> = s
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(ids, ["1", "4", "7", "10"]);
}

#[test]
fn merge_plot_draws_what_study_plot_draws() {
    let dir = scratch("shards-plot");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    ok(&deasim(
        &[
            "study",
            "s.toml",
            "--out",
            "whole",
            "--quiet",
            "--threads",
            "1",
            "--plot",
        ],
        &dir,
    ));
    shard_and_merge(&dir, "s.toml", 3, "s", "merged", &["--plot"]);
    assert!(dir.join("merged/ranking.csv").is_file());
    assert!(dir.join("merged/figures/index.json").is_file());
    assert_same_folder(&dir.join("whole"), &dir.join("merged"));
}

#[test]
fn saved_trajectories_merge_too() {
    let dir = scratch("shards-trajectories");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let run = |args: &[&str]| {
        let mut a = vec!["study", "s.toml", "--save-trajectories", "--quiet"];
        a.extend(args);
        ok(&deasim(&a, &dir));
    };
    run(&["--out", "whole", "--threads", "1"]);
    run(&["--out", "a", "--shard", "1/2"]);
    run(&["--out", "b", "--shard", "2/2"]);
    ok(&deasim(&["merge", "merged", "b", "a", "--quiet"], &dir));
    assert_same_folder(&dir.join("whole"), &dir.join("merged"));
}

#[test]
fn a_shard_killed_mid_run_resumes_and_merges_identical() {
    let dir = scratch("shards-kill");
    std::fs::write(dir.join("slow.toml"), SLOW_STUDY).unwrap();
    ok(&deasim(
        &[
            "study",
            "slow.toml",
            "--out",
            "whole",
            "--quiet",
            "--threads",
            "1",
        ],
        &dir,
    ));
    let n = 3;
    let mut shards = Vec::new();
    for k in 1..=n {
        let out = format!("s/{k}");
        let spec = format!("{k}/{n}");
        let args = [
            "study",
            "slow.toml",
            "--shard",
            &spec,
            "--out",
            &out,
            "--quiet",
            "--threads",
            "1",
        ];
        if k == 2 {
            let mut child = spawn(&args, &dir);
            let start = Instant::now();
            while journal_lines(&dir.join(&out).join("journal.jsonl")) < 3 {
                assert!(child.try_wait().unwrap().is_none(), "the shard ended first");
                assert!(start.elapsed().as_secs() < 120, "no progress");
                std::thread::sleep(Duration::from_millis(2));
            }
            child.kill().unwrap(); // SIGKILL
            child.wait().unwrap();
            // An incomplete shard is refused by merge, named, with the advice.
            let o = deasim(&["merge", "early", "s/1", "s/2"], &dir);
            refused(&o, "s/2 is incomplete");
            assert!(stderr(&o).contains("--resume"), "{}", stderr(&o));
            let mut resumed = args.to_vec();
            resumed.push("--resume");
            ok(&deasim(&resumed, &dir));
        } else {
            ok(&deasim(&args, &dir));
        }
        shards.push(out);
    }
    let mut args = vec!["merge", "merged", "--quiet"];
    args.extend(shards.iter().map(String::as_str));
    ok(&deasim(&args, &dir));
    assert_same_folder(&dir.join("whole"), &dir.join("merged"));
}

#[test]
fn slurm_array_tasks_from_0_or_from_1_give_the_same_merge() {
    let dir = scratch("shards-slurm");
    whole_study(&dir);
    for min in [0usize, 1] {
        let n = 4;
        let mut shards = Vec::new();
        for task in min..min + n {
            let out = format!("from{min}/task{task}");
            let o = Command::new(env!("CARGO_BIN_EXE_deasim"))
                .args([
                    "study",
                    "s.toml",
                    "--shard-from-env",
                    "--out",
                    &out,
                    "--quiet",
                ])
                .env("SLURM_ARRAY_TASK_ID", task.to_string())
                .env("SLURM_ARRAY_TASK_COUNT", n.to_string())
                .env("SLURM_ARRAY_TASK_MIN", min.to_string())
                .current_dir(&dir)
                .output()
                .unwrap();
            ok(&o);
            assert!(
                stdout(&o).contains(&format!("shard {}/{n}", task - min + 1)),
                "{}",
                stdout(&o)
            );
            shards.push(out);
        }
        let merged = format!("merged{min}");
        let mut args = vec!["merge", merged.as_str(), "--quiet"];
        args.extend(shards.iter().map(String::as_str));
        ok(&deasim(&args, &dir));
        assert_same_folder(&dir.join("whole"), &dir.join(&merged));
    }
    // Outside an array task: the variables are named.
    let o = Command::new(env!("CARGO_BIN_EXE_deasim"))
        .args(["study", "s.toml", "--shard-from-env", "--out", "none"])
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("SLURM_ARRAY_TASK_MIN")
        .current_dir(&dir)
        .output()
        .unwrap();
    refused(
        &o,
        "not set: SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN",
    );
}

#[test]
fn merge_refuses_shards_that_are_not_one_whole_study() {
    let dir = scratch("shards-refusals");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    std::fs::write(
        dir.join("t.toml"),
        SMALL_STUDY.replace("name = \"small\"", "name = \"other\""),
    )
    .unwrap();
    let shard = |study: &str, spec: &str, out: &str| {
        ok(&deasim(
            &["study", study, "--shard", spec, "--out", out, "--quiet"],
            &dir,
        ))
    };
    shard("s.toml", "1/3", "a1");
    shard("s.toml", "2/3", "a2");
    shard("s.toml", "3/3", "a3");
    shard("t.toml", "2/3", "b2");
    shard("s.toml", "2/4", "c2");
    // Shards of different studies.
    refused(
        &deasim(&["merge", "m", "a1", "b2", "a3"], &dir),
        "shards of different studies: a1",
    );
    // Another split of the same study.
    refused(
        &deasim(&["merge", "m", "a1", "c2", "a3"], &dir),
        "shards of different splits",
    );
    // A missing K.
    refused(
        &deasim(&["merge", "m", "a1", "a3"], &dir),
        "shard 2/3 missing",
    );
    // A K given twice.
    refused(
        &deasim(&["merge", "m", "a1", "a2", "a2", "a3"], &dir),
        "shard 2/3 given twice",
    );
    // A folder that is not a shard.
    ok(&deasim(
        &["study", "s.toml", "--out", "whole", "--quiet"],
        &dir,
    ));
    refused(
        &deasim(&["merge", "m", "a1", "a2", "whole"], &dir),
        "whole is not a shard folder",
    );
    // An output folder that is a shard.
    refused(
        &deasim(&["merge", "a1", "a1", "a2", "a3", "--force"], &dir),
        "is or holds the shard folder",
    );
    refused(
        &deasim(&["merge", "a1/new", "a1", "a2", "a3"], &dir),
        "is or holds the shard folder",
    );
    assert!(dir.join("a1/shard.json").is_file());
    // A bad K/N.
    refused(
        &deasim(&["study", "s.toml", "--shard", "4/3", "--out", "x"], &dir),
        "--shard '4/3': expected K/N",
    );
    // Nothing was merged by a refused merge.
    assert!(!dir.join("m/cases.csv").exists());
    // The complete set merges.
    ok(&deasim(&["merge", "m", "a3", "a1", "a2", "--quiet"], &dir));
}

/// A folder holds one split from its first case on: resuming it as the whole study,
/// as another shard (a one-task Slurm array is shard 1/1), or a whole-study folder as
/// a shard is refused, naming both; the same split resumes.
#[test]
fn a_folder_resumes_only_as_the_split_it_holds() {
    let dir = scratch("shards-split");
    std::fs::write(dir.join("s.toml"), SMALL_STUDY).unwrap();
    let study = |extra: &[&str], out: &str| {
        let mut args = vec!["study", "s.toml", "--out", out, "--quiet"];
        args.extend_from_slice(extra);
        deasim(&args, &dir)
    };
    ok(&study(&["--shard", "2/3"], "a"));
    refused(
        &study(&["--resume"], "a"),
        "it holds shard 2/3 and this run is the whole study",
    );
    let one_task = Command::new(env!("CARGO_BIN_EXE_deasim"))
        .args([
            "study",
            "s.toml",
            "--shard-from-env",
            "--out",
            "a",
            "--resume",
            "--quiet",
        ])
        .env("SLURM_ARRAY_TASK_ID", "5")
        .env("SLURM_ARRAY_TASK_COUNT", "1")
        .env("SLURM_ARRAY_TASK_MIN", "5")
        .current_dir(&dir)
        .output()
        .unwrap();
    refused(&one_task, "it holds shard 2/3 and this run is shard 1/1");
    ok(&study(&["--shard", "2/3", "--resume"], "a"));
    // Another shard: both named, before the journal's cases are looked at.
    refused(
        &study(&["--shard", "1/3", "--resume"], "a"),
        "it holds shard 2/3 and this run is shard 1/3",
    );
    // A shard with no case of its own (N above the number of cases) is still its split.
    ok(&study(&["--shard", "30/30"], "e"));
    refused(
        &study(&["--shard", "29/30", "--resume"], "e"),
        "it holds shard 30/30 and this run is shard 29/30",
    );
    ok(&study(&[], "w"));
    refused(
        &study(&["--shard", "1/3", "--resume"], "w"),
        "it holds the whole study and this run is shard 1/3",
    );
}

/// The shipped Slurm script, run without Slurm: a stand-in `sbatch` records what it
/// is asked to submit, then each array task and the merge run as Slurm would run
/// them. Its numbers come from one place (here from the environment: 3 shards of
/// 2 threads, a 0-based array); the merge takes exactly this split's folders (a
/// stale folder of another split beside them is left out); the merged folder is the
/// unsharded run's, file for file.
#[test]
fn the_slurm_script_takes_its_numbers_in_one_place_and_merges_its_own_split() {
    let dir = scratch("shards-sbatch");
    whole_study(&dir);
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/slurm/table_a1_factorial.sbatch");
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let fake = bin.join("sbatch");
    std::fs::write(
        &fake,
        "#!/bin/sh\necho \"$@\" >> \"$SBATCH_LOG\"\necho 42\n",
    )
    .unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    let run = |mode: &str, env: &[(&str, String)]| {
        let mut c = Command::new("bash");
        c.arg(&script).arg(mode).current_dir(&dir);
        c.env(
            "PATH",
            format!("{}:{}", bin.display(), std::env::var("PATH").unwrap()),
        )
        .env("SBATCH_LOG", dir.join("sbatch.log"))
        .env("STUDY", "s.toml")
        .env("SHARDS", "3")
        .env("CPUS", "2")
        .env("FIRST", "0")
        .env("DIR", "shards")
        .env("OUT", "merged")
        .env("MEM", "3G")
        .env("TIME", "00:30:00")
        .env("DEASIM", env!("CARGO_BIN_EXE_deasim"));
        for (k, v) in env {
            c.env(k, v);
        }
        c.output().unwrap()
    };
    let submitted = run("submit", &[]);
    ok(&submitted);
    assert_eq!(
        String::from_utf8_lossy(&submitted.stdout).lines().last(),
        Some("submitted array 42 (3 tasks, 0-2) and its merge")
    );
    let log = std::fs::read_to_string(dir.join("sbatch.log")).unwrap();
    let lines: Vec<&str> = log.lines().collect();
    assert_eq!(lines.len(), 2, "{log}");
    assert!(
        lines[0].contains("--array=0-2") && lines[0].contains("--cpus-per-task=2"),
        "{log}"
    );
    assert!(
        lines[1].contains("--dependency=afterok:42") && lines[1].contains("--cpus-per-task=2"),
        "{log}"
    );
    assert!(
        lines[1].contains("%j.log") && !lines[1].contains("%a"),
        "{log}"
    );
    for line in &lines {
        assert!(
            line.contains("--mem-per-cpu=3G") && line.contains("--time=00:30:00"),
            "{log}"
        );
    }
    // A stale folder of an earlier, other split.
    ok(&deasim(
        &[
            "study", "s.toml", "--shard", "1/2", "--out", "shards/7", "--quiet",
        ],
        &dir,
    ));
    for task in 0..3 {
        let env = [
            ("SLURM_ARRAY_TASK_ID", task.to_string()),
            ("SLURM_ARRAY_TASK_COUNT", "3".to_string()),
            ("SLURM_ARRAY_TASK_MIN", "0".to_string()),
            ("SLURM_ARRAY_TASK_MAX", "2".to_string()),
            ("SLURM_CPUS_PER_TASK", "2".to_string()),
        ];
        ok(&run("shard", &env));
    }
    ok(&run("merge", &[("SLURM_CPUS_PER_TASK", "2".to_string())]));
    assert_same_folder(&dir.join("whole"), &dir.join("merged"));
}
