//! Joining a sharded campaign (`srths campaign merge DIR`) and reporting its progress
//! (`srths campaign status DIR`).
//!
//! Merge checks that every shard was made with the campaign's settings (design digest, FMU
//! digests, study), reports missing and failed samples by index, and writes `results.csv`
//! byte for byte as an unsharded run on one machine writes it, with campaign.json marked
//! completed, so `srths surrogate` reads a merged campaign as any other.

use super::results_file::{digests_path, read_rows, write_sorted};
use super::shard::{SHARDS_DIR, Shard, unix_now};
use super::{
    CAMPAIGN_JSON, CampaignSettings, RESULTS_CSV, json_differences, read_json,
    write_json_atomically,
};
use anyhow::{Context, Result, anyhow, bail};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One shard's files as found in a campaign folder.
struct ShardFiles {
    shard: Shard,
    csv: PathBuf,
    /// Its campaign.json-like record (settings and status), if it has started.
    record: Option<serde_json::Value>,
}

impl ShardFiles {
    /// True when the shard's record says its results have row digests.
    fn keeps_digests(&self) -> bool {
        self.record.as_ref().is_some_and(super::keeps_row_digests)
    }
}

/// A sharded campaign folder, read.
struct Sharded {
    record: serde_json::Value,
    settings: CampaignSettings,
    design: Vec<Vec<f64>>,
    count: usize,
    shards: Vec<ShardFiles>,
}

/// `1, 4-7, 9` for sorted indices.
pub fn ranges(v: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let mut j = i;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        out.push(if j > i {
            format!("{}-{}", v[i], v[j])
        } else {
            v[i].to_string()
        });
        i = j + 1;
    }
    out.join(", ")
}

fn read_sharded(dir: &Path) -> Result<Sharded> {
    let json = dir.join(CAMPAIGN_JSON);
    let record = read_json(&json)?
        .with_context(|| format!("{} not found: not a campaign folder", json.display()))?;
    let settings: CampaignSettings = serde_json::from_value(record["settings"].clone())
        .with_context(|| format!("{}: unreadable campaign settings", json.display()))?;
    super::check_samples(
        settings.samples,
        settings.inputs.len(),
        settings.qois.len(),
        &format!("{}: settings.samples", json.display()),
    )?;
    let distributions: Vec<_> = settings.inputs.iter().map(|i| i.distribution).collect();
    let design = super::design::design_of(
        settings.design,
        settings.samples,
        settings.seed,
        &distributions,
    );
    if super::design_sha256(&design) != settings.design_sha256 {
        bail!(
            "{}: the recorded design digest does not match the design of the recorded inputs, samples and seed",
            json.display()
        );
    }
    let folder = dir.join(SHARDS_DIR);
    let mut found: Vec<Shard> = Vec::new();
    if let Ok(entries) = std::fs::read_dir(&folder) {
        for e in entries {
            let name = e?.file_name();
            if let Some(s) = Shard::from_file_name(&name.to_string_lossy())
                && !found.contains(&s)
            {
                found.push(s);
            }
        }
    }
    let counts: std::collections::BTreeSet<usize> = found.iter().map(|s| s.count).collect();
    let count = match (counts.len(), record["status"]["shards"].as_u64()) {
        (0, None) => bail!(
            "{}: no shards (run `srths campaign --shard K/N` first)",
            folder.display()
        ),
        (0, Some(n)) => n as usize,
        (1, _) => *counts.iter().next().expect("one count"),
        _ => bail!(
            "{} holds shards of different splits ({:?} shards): use one split per campaign folder",
            folder.display(),
            counts
        ),
    };
    let mut shards = Vec::new();
    for index in 0..count {
        let shard = Shard { index, count };
        let json = folder.join(shard.json_name());
        let shard_record = read_json(&json)?;
        let csv = folder.join(shard.csv_name());
        if shard_record.is_none() && csv.exists() {
            bail!(
                "shard {shard}: {} exists without {}: its settings are unknown, so it cannot be merged (rerun the shard into a fresh folder)",
                csv.display(),
                json.display()
            );
        }
        if let Some(r) = &shard_record {
            let mut diff = Vec::new();
            json_differences("", &record["settings"], &r["settings"], &mut diff);
            if !diff.is_empty() {
                bail!(
                    "shard {shard} ({}) was made with other settings than the campaign's:\n  {}",
                    json.display(),
                    super::shorten(&diff)
                        .iter()
                        .map(|d| d
                            .replace("recorded", "campaign")
                            .replace("requested", "shard"))
                        .collect::<Vec<_>>()
                        .join("\n  ")
                );
            }
        }
        shards.push(ShardFiles {
            shard,
            csv,
            record: shard_record,
        });
    }
    Ok(Sharded {
        record,
        settings,
        design,
        count,
        shards,
    })
}

/// What a merge found.
#[derive(Clone, Debug, PartialEq)]
pub struct MergeReport {
    /// Number of shards.
    pub shards: usize,
    /// Samples in the design.
    pub samples: usize,
    /// Successful runs.
    pub n_ok: usize,
    /// Failed runs: (sample, reason).
    pub failed: Vec<(usize, String)>,
    /// The merged results file.
    pub results: PathBuf,
}

/// Merges the shards of the campaign in `dir` into `dir/results.csv`. Refuses (naming them)
/// shards made with other settings, rows that belong to another shard, and missing samples.
pub fn merge(dir: &Path) -> Result<MergeReport> {
    let _lock = super::files::Lock::take(
        &dir.join(super::LOCK_FILE),
        &format!("campaign folder {}", dir.display()),
    )?;
    let results = dir.join(RESULTS_CSV);
    let json = dir.join(CAMPAIGN_JSON);
    super::files::remove_stray_temps(&[&json, &results, &digests_path(&results)])?;
    let c = read_sharded(dir)?;
    let header = &c.settings.results_columns;
    let mut rows: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    let mut missing: Vec<String> = Vec::new();
    for f in &c.shards {
        let shard_rows = read_rows(&f.csv, header, &c.design, f.keeps_digests())?.rows;
        if let Some(s) = shard_rows.keys().find(|s| !f.shard.owns(**s)) {
            bail!(
                "{}: sample {s} does not belong to shard {}",
                f.csv.display(),
                f.shard
            );
        }
        let absent: Vec<usize> = f
            .shard
            .samples(c.design.len())
            .filter(|s| !shard_rows.contains_key(s))
            .collect();
        if !absent.is_empty() {
            missing.push(format!(
                "shard {} ({}): samples {}",
                f.shard,
                if f.record.is_none() {
                    "not started"
                } else {
                    "unfinished"
                },
                ranges(&absent)
            ));
        }
        rows.extend(shard_rows);
    }
    if !missing.is_empty() {
        bail!(
            "{}: cannot merge, samples are missing (rerun their shards):\n  {}",
            dir.display(),
            missing.join("\n  ")
        );
    }
    let status = header.len() - 2;
    let failed: Vec<(usize, String)> = rows
        .iter()
        .filter(|(_, f)| f[status] == "failed")
        .map(|(s, f)| (*s, f[status + 1].clone()))
        .collect();
    write_sorted(&results, header, &rows)?;
    let mut record = c.record.clone();
    record[super::ROW_DIGESTS] = serde_json::json!(true);
    record["status"] = serde_json::json!({
        "completed": true,
        "shards": c.count,
        "n_ok": rows.len() - failed.len(),
        "n_failed": failed.len(),
        "merged_unix_s": unix_now(),
    });
    write_json_atomically(&json, &record)?;
    Ok(MergeReport {
        shards: c.count,
        samples: c.design.len(),
        n_ok: rows.len() - failed.len(),
        failed,
        results,
    })
}

/// Per shard and overall: done, failed and missing samples, throughput and ETA, as text.
pub fn status(dir: &Path) -> Result<String> {
    let c = read_sharded(dir)?;
    let header = &c.settings.results_columns;
    let status_col = header.len() - 2;
    let now = unix_now();
    let mut out = format!(
        "campaign {} ({}): {} samples in {} shards\n{:<10} {:>7} {:>7} {:>7} {:>9}  state\n",
        dir.display(),
        c.settings.title,
        c.design.len(),
        c.count,
        "shard",
        "done",
        "failed",
        "missing",
        "of"
    );
    let (mut done, mut failed, mut first_start, mut last_row) = (0, 0, f64::INFINITY, 0.0f64);
    let mut unfinished = Vec::new();
    for f in &c.shards {
        let rows = read_rows(&f.csv, header, &c.design, f.keeps_digests())
            .map_err(|e| anyhow!("shard {}: {e:#}", f.shard))?
            .rows;
        let n = f.shard.samples(c.design.len()).count();
        let bad = rows.values().filter(|r| r[status_col] == "failed").count();
        let state = match &f.record {
            None => "not started",
            Some(r) if r["status"]["completed"] == true => "completed",
            Some(_) => "running or stopped",
        };
        if rows.len() < n {
            unfinished.push(f.shard.index);
        }
        if let Some(t) = f
            .record
            .as_ref()
            .and_then(|r| r["status"]["started_unix_s"].as_f64())
        {
            first_start = first_start.min(t);
        }
        if let Ok(m) = std::fs::metadata(&f.csv).and_then(|m| m.modified()) {
            let t = m
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs_f64())
                .unwrap_or(0.0);
            last_row = last_row.max(t);
        }
        out += &format!(
            "{:<10} {:>7} {:>7} {:>7} {:>9}  {state}\n",
            f.shard.to_string(),
            rows.len() - bad,
            bad,
            n - rows.len(),
            n
        );
        done += rows.len();
        failed += bad;
    }
    let total = c.design.len();
    out += &format!(
        "{:<10} {:>7} {:>7} {:>7} {:>9}\n",
        "all",
        done - failed,
        failed,
        total - done,
        total
    );
    let end = if done == total { last_row } else { now };
    let elapsed = end - first_start;
    if done > 0 && elapsed.is_finite() && elapsed > 0.0 {
        let rate = done as f64 / elapsed;
        out += &format!(
            "throughput {rate:.2} runs/s over {elapsed:.1} s since the first shard started"
        );
        if done < total {
            out += &format!(
                "; ETA {:.0} s at this rate (unfinished shards: {})",
                (total - done) as f64 / rate,
                ranges(&unfinished)
            );
        }
        out.push('\n');
    }
    if done == total {
        out += if dir.join(RESULTS_CSV).exists() && c.record["status"]["completed"] == true {
            "all samples done; merged into results.csv\n"
        } else {
            "all samples done: run `srths campaign merge` to write results.csv\n"
        };
    }
    Ok(out)
}

/// The indices of the shards of the campaign in `dir` that have not finished (all of them when
/// none has started), for resubmitting only those.
pub fn unfinished_shards(dir: &Path) -> Result<Vec<usize>> {
    let c = read_sharded(dir)?;
    let mut out = Vec::new();
    for f in &c.shards {
        let rows = read_rows(
            &f.csv,
            &c.settings.results_columns,
            &c.design,
            f.keeps_digests(),
        )?
        .rows;
        if rows.len() < f.shard.samples(c.design.len()).count() {
            out.push(f.shard.index);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_ranges() {
        assert_eq!(ranges(&[1, 4, 5, 6, 7, 9]), "1, 4-7, 9");
        assert_eq!(ranges(&[]), "");
        assert_eq!(ranges(&[3]), "3");
    }
}
