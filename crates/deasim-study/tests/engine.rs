//! The study engine without a process: a run reports its progress, a stop request
//! ends it with what is saved, a resume continues the journal to the same records,
//! shards and their merge give the whole study's bytes.

use deasim::design::study::{PlannedCase, Study};
use deasim_study::cases::records_csv;
use deasim_study::journal::JOURNAL;
use deasim_study::merge::{check_shards, write_merged};
use deasim_study::run::{run_study, Progress, RunSettings, ShardSpec, Start};
use deasim_study::shard::{Shard, StudySource};
use deasim_study::Error;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

const STUDY: &str = r#"
name = "engine"
[baseline]
duration = "0.1s"
output_step = "0.2ms"
[vary]
mode = "oat"
voltage = ["1kV", "3kV", "5kV"]
length = ["10mm", "40mm"]
"#;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("deasim-engine-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn study() -> (Study, Vec<PlannedCase>) {
    let s = Study::from_toml_str(STUDY, Path::new("engine.toml")).unwrap();
    let plan = s.plan().unwrap();
    (s, plan)
}

fn settings<'a>(
    stop: &'a AtomicBool,
    progress: &'a (dyn Fn(Progress) + Sync),
    keep: &'a (dyn Fn(&PlannedCase) -> bool + Sync),
) -> RunSettings<'a> {
    RunSettings {
        threads: 1,
        save_trajectories: false,
        keep_trajectories: keep,
        stop,
        progress,
    }
}

#[test]
fn a_stopped_run_resumes_to_the_same_records() {
    let (s, plan) = study();
    let never = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let count = |p: Progress| {
        if let Progress::CaseDone(_) = p {
            done.fetch_add(1, Ordering::SeqCst);
        }
    };
    let whole = scratch("whole");
    let full = run_study(
        &s,
        &plan,
        &whole,
        Start::Fresh,
        None,
        &settings(&never, &count, &|_| false),
    )
    .unwrap();
    assert_eq!(done.load(Ordering::SeqCst), plan.len());
    assert_eq!(full.records.len(), plan.len());

    // Stopped at the first finished case: no case starts after it, the ones running
    // (up to four lanes on the one thread) finish; the error says what is saved and
    // where.
    let part = scratch("part");
    let stop = AtomicBool::new(false);
    let stop_at_first = |p: Progress| {
        if let Progress::CaseDone(_) = p {
            stop.store(true, Ordering::SeqCst);
        }
    };
    let e = run_study(
        &s,
        &plan,
        &part,
        Start::Fresh,
        None,
        &settings(&stop, &stop_at_first, &|_| false),
    )
    .err()
    .unwrap();
    let Error::Stopped {
        saved,
        cases: 5,
        dir,
    } = &e
    else {
        panic!("{e}")
    };
    let saved = *saved;
    assert!((1..5).contains(&saved) && dir == &part, "{e}");
    assert!(e.is_interrupted());
    // Resumed: the journaled cases are not run again, the records are the same.
    let started = AtomicUsize::new(usize::MAX);
    let on_start = |p: Progress| {
        if let Progress::Started { saved, .. } = p {
            started.store(saved, Ordering::SeqCst);
        }
    };
    let resumed = run_study(
        &s,
        &plan,
        &part,
        Start::Resume,
        None,
        &settings(&never, &on_start, &|_| false),
    )
    .unwrap();
    assert_eq!(started.load(Ordering::SeqCst), saved);
    assert_eq!(resumed.resumed.len(), saved);
    assert_eq!(resumed.records, full.records);
    assert_eq!(
        std::fs::read(part.join("cases.csv")).unwrap(),
        records_csv(&full.records).unwrap()
    );
}

#[test]
fn shards_merge_to_the_whole_study() {
    let (s, plan) = study();
    let never = AtomicBool::new(false);
    let quiet = |_: Progress| ();
    let root = scratch("shards");
    run_study(
        &s,
        &plan,
        &root.join("whole"),
        Start::Fresh,
        None,
        &settings(&never, &quiet, &|_| false),
    )
    .unwrap();
    let n = 4;
    let dirs: Vec<PathBuf> = (1..=n).map(|k| root.join(format!("shard{k}"))).collect();
    for (k, d) in (1..=n).zip(&dirs) {
        let spec = ShardSpec {
            shard: Shard::new(k, n).unwrap(),
            source: StudySource {
                study: "engine.toml".into(),
                case_flags: Vec::new(),
            },
        };
        let run = run_study(
            &s,
            &plan,
            d,
            Start::Fresh,
            Some(&spec),
            &settings(&never, &quiet, &|_| false),
        )
        .unwrap();
        assert!(run.records.iter().all(|r| r.case_id % n == k - 1));
        // The manifest marks a complete shard; the engine leaves it to the caller.
        deasim_study::folder::ResultDir::open(
            d,
            deasim_study::folder::IfExists::Resume,
            deasim_study::folder::Writer::Study,
        )
        .unwrap()
        .finish()
        .unwrap();
    }
    let set = check_shards(&dirs).unwrap();
    assert_eq!(set.study_name(), "engine");
    write_merged(&root.join("merged"), &set).unwrap();
    for f in ["study.json", "cases.csv", JOURNAL] {
        assert_eq!(
            std::fs::read(root.join("merged").join(f)).unwrap(),
            std::fs::read(root.join("whole").join(f)).unwrap(),
            "{f}"
        );
    }
    // A shard left out is named.
    let e = check_shards(&dirs[..3]).unwrap_err().to_string();
    assert!(e.contains("shard 4/4 missing"), "{e}");
    assert!(check_shards(&dirs[..3]).unwrap_err().is_bad_input());
}

/// A resume of a complete study, with every case done, keeps its manifest while it
/// rewrites the same bytes: a write that fails there (a full disk) leaves the folder
/// complete. An incomplete one is marked incomplete before its first write.
#[test]
fn a_resume_of_a_complete_study_keeps_its_manifest_until_replaced() {
    use deasim_study::folder::{IfExists, ResultDir, MANIFEST};
    let (s, plan) = study();
    let never = AtomicBool::new(false);
    let quiet = |_: Progress| {};
    let keep = |_: &PlannedCase| false;
    let dir = scratch("complete");
    let out = dir.join("r");
    let rd = ResultDir::open(&out, IfExists::Refuse, deasim_study::folder::Writer::Study).unwrap();
    run_study(
        &s,
        &plan,
        &out,
        Start::Fresh,
        None,
        &settings(&never, &quiet, &keep),
    )
    .unwrap();
    rd.finish().unwrap();
    let manifest = std::fs::read(out.join(MANIFEST)).unwrap();
    let rd = ResultDir::open(&out, IfExists::Resume, deasim_study::folder::Writer::Study).unwrap();
    let begun = deasim_study::run::begin_run(&s, &plan, &out, Start::Resume, None).unwrap();
    assert_eq!(std::fs::read(out.join(MANIFEST)).unwrap(), manifest);
    begun.run(&settings(&never, &quiet, &keep)).unwrap();
    rd.finish().unwrap();
    assert_eq!(std::fs::read(out.join(MANIFEST)).unwrap(), manifest);
    // With a case missing from its journal, the folder is marked incomplete first.
    let journal = out.join(JOURNAL);
    let text = std::fs::read_to_string(&journal).unwrap();
    let kept: Vec<&str> = text.lines().take(plan.len() - 1).collect();
    std::fs::write(&journal, kept.join("\n") + "\n").unwrap();
    std::fs::remove_file(out.join(MANIFEST)).unwrap();
    let rd = ResultDir::open(&out, IfExists::Resume, deasim_study::folder::Writer::Study).unwrap();
    std::fs::write(out.join(MANIFEST), &manifest).unwrap();
    drop(deasim_study::run::begin_run(&s, &plan, &out, Start::Resume, None).unwrap());
    assert!(!out.join(MANIFEST).exists());
    drop(rd);
}
