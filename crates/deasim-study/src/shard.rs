//! Shards: a study split into N deterministic parts for a cluster, each run into its
//! own folder (resumable like any study), then merged ([`crate::merge`]) into the
//! folder the whole study would have written, byte for byte.
//!
//! Shard K of N (1 ≤ K ≤ N) holds the cases whose id i satisfies i mod N = K − 1:
//! **round-robin** by case id. Round-robin rather than contiguous blocks because the
//! cost of a case follows its place in the plan (a factorial's last axis, a `[vary]`
//! list of growing durations, the modulator repeat at the end): interleaving gives
//! every shard a like mix, so the array's slowest task is about 1/N of the study.
//! A case keeps its id, and is the same case to the bit, in a shard and in the whole
//! study. N may exceed the number of cases: the extra shards are empty, and merge
//! fine.
//!
//! A finished shard holds `shard.json` ([`ShardFile`]): K, N, the plan's fingerprint
//! (the SHA-256 of `study.json`'s bytes and [`RESULT_FORMAT`]), its case ids, and the
//! study it came from (to re-run the cases the figures need at merge time).

use crate::error::{Error, Result};
use deasim::design::study::PlannedCase;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The file name of a shard's description.
pub const SHARD_FILE: &str = "shard.json";

/// The version of the result format (`cases.csv`, `journal.jsonl`, `study.json`,
/// `shard.json`): shards merge only with shards of the same format.
pub const RESULT_FORMAT: u32 = 1;

/// Shard `k` of `n` (1 ≤ k ≤ n): the cases with id mod n = k − 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    k: usize,
    n: usize,
}

fn refused(message: String) -> Error {
    Error::Shards(message)
}

impl Shard {
    /// Shard `k` of `n`; refused unless 1 ≤ k ≤ n.
    pub fn new(k: usize, n: usize) -> Result<Shard> {
        if n == 0 || k == 0 || k > n {
            return Err(refused(format!(
                "shard {k}/{n}: a shard is K/N with 1 <= K <= N (shard K of N), e.g. --shard 2/8"
            )));
        }
        Ok(Shard { k, n })
    }

    /// K, from 1.
    pub fn k(&self) -> usize {
        self.k
    }

    /// N.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Whether case `id` is in this shard.
    pub fn contains(&self, id: usize) -> bool {
        id % self.n == self.k - 1
    }

    /// The ids of this shard among `cases` cases, ascending.
    pub fn case_ids(&self, cases: usize) -> Vec<usize> {
        (self.k - 1..cases).step_by(self.n).collect()
    }

    /// The planned cases of this shard, in plan order.
    pub fn select(&self, plan: &[PlannedCase]) -> Vec<PlannedCase> {
        plan.iter()
            .filter(|p| self.contains(p.id))
            .cloned()
            .collect()
    }

    /// The shard of a Slurm array task, from the values of `SLURM_ARRAY_TASK_ID`,
    /// `SLURM_ARRAY_TASK_COUNT` and `SLURM_ARRAY_TASK_MIN` (`None`: unset), checked
    /// against `SLURM_ARRAY_TASK_MAX` when it is set.
    ///
    /// K = ID − MIN + 1 and N = COUNT, so an array numbered from 1
    /// (`sbatch --array=1-N`) and one numbered from 0 (`--array=0-(N-1)`) give the
    /// same shards; any contiguous range (`--array=5-12`) works. An array with a step
    /// (`--array=1-9:2`) or a gap is refused (its tasks are not shards 1..N).
    pub fn from_slurm(
        id: Option<&str>,
        count: Option<&str>,
        min: Option<&str>,
        max: Option<&str>,
    ) -> Result<Shard> {
        let vars = [
            ("SLURM_ARRAY_TASK_ID", id),
            ("SLURM_ARRAY_TASK_COUNT", count),
            ("SLURM_ARRAY_TASK_MIN", min),
        ];
        let missing: Vec<&str> = vars
            .iter()
            .filter(|(_, v)| v.is_none())
            .map(|(n, _)| *n)
            .collect();
        if !missing.is_empty() {
            return Err(refused(format!(
                "--shard-from-env needs SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT and SLURM_ARRAY_TASK_MIN (set by Slurm in each task of `sbatch --array=1-N`); not set: {}",
                missing.join(", ")
            )));
        }
        let mut parsed = [0usize; 3];
        for (slot, (name, v)) in parsed.iter_mut().zip(vars) {
            let v = v.unwrap_or_default();
            *slot = v.trim().parse().map_err(|_| {
                refused(format!(
                    "--shard-from-env: {name} = '{v}' is not a whole number"
                ))
            })?;
        }
        let [id, count, min] = parsed;
        let stepped = max
            .and_then(|m| m.trim().parse::<usize>().ok())
            .is_some_and(|max| max < min || max - min + 1 != count);
        if stepped {
            return Err(refused(format!(
                "--shard-from-env: the array has a step or gaps (SLURM_ARRAY_TASK_MIN = {min}, SLURM_ARRAY_TASK_MAX = {}, {count} tasks): use a contiguous array without a step (--array=1-N)",
                max.unwrap_or_default().trim()
            )));
        }
        if id < min || id - min >= count {
            return Err(refused(format!(
                "--shard-from-env: task {id} is outside the array's tasks {min} to {} (SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT = {count}): use a contiguous array without a step (--array=1-N)",
                min + count.saturating_sub(1)
            )));
        }
        Shard::new(id - min + 1, count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

impl FromStr for Shard {
    type Err = Error;
    /// `K/N`, e.g. `2/8`.
    fn from_str(s: &str) -> Result<Shard> {
        let bad = || {
            refused(format!(
                "--shard '{s}': expected K/N with 1 <= K <= N (shard K of N), e.g. --shard 2/8"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n).map_err(|_| bad())
    }
}

/// Where a shard's study came from: enough to plan it again at merge time (the
/// re-planned study must give the same `study.json`, byte for byte, or it is refused).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct StudySource {
    /// The study as the command line named it: `paper`, or the study file's absolute
    /// path.
    pub study: String,
    /// The case flags set on top of its baseline, as (key, value) text.
    pub case_flags: Vec<(String, String)>,
}

/// `shard.json`: what a finished shard is.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardFile {
    /// [`RESULT_FORMAT`] of the deasim that ran it.
    pub result_format: u32,
    /// The SHA-256 of the study's `study.json` bytes, in hex: the plan's fingerprint.
    pub plan_sha256: String,
    /// K.
    pub k: usize,
    /// N.
    pub n: usize,
    /// The number of cases of the whole study.
    pub cases: usize,
    /// The ids of this shard's cases, ascending.
    pub case_ids: Vec<usize>,
    /// The study it came from.
    pub source: StudySource,
}

impl ShardFile {
    /// The bytes of `shard.json`: pretty JSON and a newline.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut text =
            serde_json::to_string_pretty(self).map_err(|e| Error::encode(SHARD_FILE, e))?;
        text.push('\n');
        Ok(text.into_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_ids() {
        for cases in [0usize, 1, 5, 12, 13] {
            for n in 1..=15 {
                let mut all: Vec<usize> = (1..=n)
                    .flat_map(|k| Shard::new(k, n).unwrap().case_ids(cases))
                    .collect();
                all.sort();
                assert_eq!(
                    all,
                    (0..cases).collect::<Vec<_>>(),
                    "{cases} cases, {n} shards"
                );
            }
        }
        assert_eq!(Shard::new(2, 3).unwrap().case_ids(8), vec![1, 4, 7]);
    }

    #[test]
    fn slurm_arrays_from_0_and_from_1_give_the_same_shards() {
        for n in [1usize, 3, 7] {
            for k in 1..=n {
                let one =
                    Shard::from_slurm(Some(&k.to_string()), Some(&n.to_string()), Some("1"), None)
                        .unwrap();
                let zero = Shard::from_slurm(
                    Some(&(k - 1).to_string()),
                    Some(&n.to_string()),
                    Some("0"),
                    None,
                )
                .unwrap();
                assert_eq!(one, Shard::new(k, n).unwrap());
                assert_eq!(zero, one);
            }
        }
        let e = Shard::from_slurm(None, Some("3"), None, None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN"),
            "{e}"
        );
        let outside = Shard::from_slurm(Some("9"), Some("5"), Some("1"), None)
            .unwrap_err()
            .to_string();
        assert!(
            outside.contains("task 9 is outside the array's tasks 1 to 5"),
            "{outside}"
        );
        let stepped = Shard::from_slurm(Some("3"), Some("5"), Some("1"), Some("9"))
            .unwrap_err()
            .to_string();
        assert!(
            stepped.contains("the array has a step or gaps"),
            "{stepped}"
        );
        // --array=1-9:2: five tasks 1, 3, …, 9 are not shards 1..5.
        assert!(Shard::from_slurm(Some("3"), Some("5"), Some("1"), Some("9")).is_err());
    }

    #[test]
    fn k_slash_n_parses_and_is_checked() {
        assert_eq!("2/8".parse::<Shard>().unwrap(), Shard::new(2, 8).unwrap());
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
