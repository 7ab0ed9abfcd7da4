//! Where a study comes from: the built-in `paper` study or a study TOML file, with
//! case settings laid on top of its `[baseline]` (the CLI's case flags, Python's
//! keyword arguments), and the thread counts a run accepts. One definition for every
//! front end, so that `deasim study FILE --voltage 5kV` and
//! `deasim.run_study("FILE", voltage="5kV")` plan the same cases, byte for byte in
//! `study.json`.

use crate::error::{Error, Result};
use deasim::design::study::Study;
use deasim::physics::model::Preload;
use deasim::run::case::keys::quantity;
use deasim::run::case::{CaseBuilder, RawValue};
use std::path::Path;

/// Largest thread count: this many times the cores (more only adds memory and
/// switching; results do not depend on it).
pub const THREADS_PER_CORE: usize = 4;

/// Refuses a thread count beyond [`THREADS_PER_CORE`] × the cores (at least 8);
/// 0 means all cores.
pub fn check_threads(threads: usize) -> Result<()> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let max = (THREADS_PER_CORE * cores).max(8);
    if threads > max {
        return Err(Error::Input(deasim::Error::out_of_range(
            "threads",
            threads as f64,
            &format!(
                "0 (all cores) to {max} ({THREADS_PER_CORE} × the {cores} cores of this machine)"
            ),
        )));
    }
    Ok(())
}

/// Sets the case settings `pairs` (key, value as text) on top of the study's
/// `[baseline]` for every case. A setting for a key the study varies (a `[vary]`
/// axis or sensitivity factor, a `[[cases]]` key, `[modulate]`'s pre-stretch, an extra group's key) is
/// refused: it would be either ignored or silently win over the study. With `paper`,
/// `preload` is skipped: it has chosen the paper study's mode already. The study's
/// name gains `with key=value, …`.
pub fn apply_case_settings(study: &mut Study, pairs: &[(&str, &str)], paper: bool) -> Result<()> {
    let mut set = Vec::new();
    for &(key, value) in pairs {
        if paper && key == "preload" {
            continue;
        }
        // One quantity, however spelt: `--film-voltage` sets what `voltage` varies.
        let same = |k: &str| quantity(k) == quantity(key);
        let varied = study.axes.iter().any(|a| same(&a.key))
            || study
                .sampling
                .iter()
                .flat_map(|s| &s.factors)
                .any(|f| same(f.key()))
            || study.cases.iter().flatten().any(|(k, _)| same(k))
            || study
                .extra
                .iter()
                .flat_map(|g| g.cases.iter().flatten())
                .any(|(k, _)| same(k))
            || (key == "prestretch" && !study.modulator.is_empty());
        if varied {
            return Err(Error::Input(deasim::Error::invalid(
                key,
                value,
                &format!(
                    "study '{}' varies {}: a flag may set only keys the study does not vary (change the study file instead)",
                    study.name,
                    quantity(key)
                ),
            )));
        }
        let raw = RawValue::Text(value.to_string());
        // The value on its own first: the error names the key and the value.
        CaseBuilder::new().set(key, &raw, None)?;
        study.baseline.push((key.to_string(), raw));
        set.push(format!("{key}={value}"));
    }
    if !set.is_empty() {
        study.name = format!("{} with {}", study.name, set.join(", "));
        study.baseline_case()?;
    }
    Ok(())
}

/// The study `arg` names: `paper` (its preload mode from a `preload` pair; dead load
/// by default) or a study file, with the case settings `pairs` on top of its
/// baseline ([`apply_case_settings`]).
pub fn load_study(arg: &str, pairs: &[(&str, &str)]) -> Result<Study> {
    let mut study = if arg == "paper" {
        let preload = match pairs.iter().find(|(k, _)| *k == "preload") {
            Some((_, v)) => v.parse()?,
            None => Preload::DeadLoad,
        };
        Study::paper(preload)
    } else {
        Study::from_toml_file(Path::new(arg))?
    };
    apply_case_settings(&mut study, pairs, arg == "paper")?;
    Ok(study)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_takes_its_preload_from_the_pairs() {
        let s = load_study("paper", &[("preload", "released")]).unwrap();
        let plain = Study::paper(Preload::Released);
        assert_eq!(s.name, plain.name);
    }

    #[test]
    fn a_varied_key_is_refused_and_named() {
        let e = load_study("paper", &[("voltage", "5kV")]).unwrap_err();
        assert!(e.is_bad_input());
        assert!(e.to_string().contains("varies voltage"), "{e}");
    }

    #[test]
    fn a_setting_renames_the_study() {
        let s = load_study("paper", &[("duration", "1s")]).unwrap();
        assert!(s.name.ends_with("with duration=1s"), "{}", s.name);
    }

    #[test]
    fn thread_counts_beyond_four_per_core_are_refused() {
        assert!(check_threads(0).is_ok());
        assert!(check_threads(100_000).unwrap_err().is_bad_input());
    }
}
