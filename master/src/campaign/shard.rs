//! Shards of a campaign, for job arrays: shard K of N runs the samples s with s mod N = K
//! (a fixed split of the sample indices, independent of timing and balanced to one sample),
//! into its own results file `shards/K-of-N.csv` with its status `shards/K-of-N.json`, both
//! resumable like a whole campaign. `srths campaign merge` joins them into `results.csv`.

use anyhow::{Result, bail};
use std::fmt;

/// The folder of a campaign that holds its shards' files.
pub const SHARDS_DIR: &str = "shards";

/// Shard `index` of `count` (0 <= index < count).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index (Slurm's `SLURM_ARRAY_TASK_ID` for an array 0..count-1).
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N`.
    pub fn parse(text: &str) -> Result<Shard> {
        let Some((k, n)) = text.split_once('/') else {
            bail!("--shard {text:?}: expected K/N, e.g. 0/4 (shard K of N, 0 <= K < N)");
        };
        let (Ok(index), Ok(count)) = (k.trim().parse::<usize>(), n.trim().parse::<usize>()) else {
            bail!("--shard {text:?}: K and N must be integers, e.g. 0/4");
        };
        if count == 0 || index >= count {
            bail!("--shard {text:?}: need 0 <= K < N");
        }
        Ok(Shard { index, count })
    }

    /// True when sample `s` belongs to this shard.
    pub fn owns(&self, s: usize) -> bool {
        s % self.count == self.index
    }

    /// The samples of this shard among `n`.
    pub fn samples(&self, n: usize) -> impl Iterator<Item = usize> + '_ {
        (self.index..n).step_by(self.count)
    }

    /// `K-of-N.csv`.
    pub fn csv_name(&self) -> String {
        format!("{}-of-{}.csv", self.index, self.count)
    }

    /// `K-of-N.json`.
    pub fn json_name(&self) -> String {
        format!("{}-of-{}.json", self.index, self.count)
    }

    /// `K-of-N.lock`, the lock its writer holds.
    pub fn lock_name(&self) -> String {
        format!("{}-of-{}.lock", self.index, self.count)
    }

    /// The shard a file name `K-of-N.json` (or `.csv`) names.
    pub fn from_file_name(name: &str) -> Option<Shard> {
        let stem = name
            .strip_suffix(".json")
            .or_else(|| name.strip_suffix(".csv"))?;
        let (k, n) = stem.split_once("-of-")?;
        let (index, count) = (k.parse().ok()?, n.parse().ok()?);
        (count > 0 && index < count).then_some(Shard { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Seconds since the Unix epoch.
pub fn unix_now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_samples() {
        for n in 1..8 {
            let mut seen = vec![0; 23];
            for k in 0..n {
                let s = Shard::parse(&format!("{k}/{n}")).unwrap();
                assert_eq!(Shard::from_file_name(&s.json_name()), Some(s));
                for i in s.samples(23) {
                    assert!(s.owns(i));
                    seen[i] += 1;
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "{n}: {seen:?}");
        }
        for bad in ["3/3", "1", "a/2", "0/0", "-1/2"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
