//! A campaign as a Slurm job array (`srths campaign slurm`): one array task per shard, each
//! task's CPUs its campaign workers, and a merge job that runs after every task succeeded
//! (`--dependency=afterok`). Slurm places the work; srths makes the pieces exact and resumable.
//!
//! Everything a task reads is copied into the campaign folder first, so that every node reads
//! the same bytes: the srths binary, the study file, the FMUs and a record file, under
//! `OUT/slurm/`; for an SSP system (`--system`), the archive (or its folder, whole) instead of the
//! study and the FMUs. The campaign folder must be on a file system all nodes share (as a
//! cluster's home or scratch file system is). An FMU or a record named by an absolute path outside
//! the study's folder and the FMU folder is read where it is (a warning says so).

use super::merge::{ranges, unfinished_shards};
use super::{CAMPAIGN_JSON, CampaignSettings, json_differences, read_json};
use crate::study::{DEFAULT_STUDY_TEXT, RecordSource};
use crate::system::System;
use anyhow::{Context, Result, bail};
use clap::ValueEnum;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What to write.
pub struct SlurmJob<'a> {
    /// The study file (`None`: the built-in paper study).
    pub study_file: Option<PathBuf>,
    /// The folder `{fmu_dir}` stands for.
    pub fmu_dir: PathBuf,
    /// The SSP system (an .ssp archive or its folder) the campaign runs instead of a study file
    /// (`--system`): copied whole, the tasks run `--system` on the copy.
    pub ssp: Option<PathBuf>,
    /// The checked system.
    pub system: &'a System,
    /// The campaign's settings (checked against a campaign already in the folder).
    pub settings: &'a CampaignSettings,
    /// Options every task repeats (`--set`, excitation, samples, seed, back end).
    pub forward: Vec<String>,
    /// Array tasks, one shard each.
    pub tasks: usize,
    /// CPUs per task (its workers).
    pub cpus_per_task: usize,
    /// sbatch --partition.
    pub partition: Option<String>,
    /// sbatch --time.
    pub time: Option<String>,
    /// The campaign folder.
    pub out: PathBuf,
}

/// The scripts written.
pub struct Scripts {
    /// The array job.
    pub array: PathBuf,
    /// The merge job.
    pub merge: PathBuf,
    /// Number of tasks (shards).
    pub tasks: usize,
}

/// Quotes a word for bash.
fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// Copies `from` to `to` unless `to` already holds the same bytes.
fn copy(from: &Path, to: &Path) -> Result<()> {
    if let Ok(existing) = std::fs::read(to)
        && std::fs::read(from).is_ok_and(|b| b == existing)
    {
        return Ok(());
    }
    if let Some(d) = to.parent() {
        std::fs::create_dir_all(d).with_context(|| format!("cannot create {}", d.display()))?;
    }
    std::fs::copy(from, to)
        .with_context(|| format!("cannot copy {} to {}", from.display(), to.display()))?;
    Ok(())
}

/// Copies the folder `from` to `to` (regular files and folders; a link or other file is an
/// error naming it), file by file with [`copy`].
fn copy_dir(from: &Path, to: &Path) -> Result<()> {
    for entry in
        std::fs::read_dir(from).with_context(|| format!("cannot read {}", from.display()))?
    {
        let entry = entry.with_context(|| format!("cannot read {}", from.display()))?;
        let (path, kind) = (entry.path(), entry.file_type()?);
        let target = to.join(entry.file_name());
        if kind.is_dir() {
            copy_dir(&path, &target)?;
        } else if kind.is_file() {
            copy(&path, &target)?;
        } else {
            bail!(
                "{}: not a regular file or folder (a system folder holds only those)",
                path.display()
            );
        }
    }
    Ok(())
}

/// Where a file the study names goes in the job folder: the FMU folder's files to `fmus/`,
/// files below the study's folder to the same relative place; `None` for others (read in place).
fn relocate(path: &Path, fmu_dir: &Path, study_dir: &Path, job: &Path) -> Option<PathBuf> {
    let clean = |p: &Path| p.components().collect::<PathBuf>();
    let p = clean(path);
    if let Ok(rel) = p.strip_prefix(clean(fmu_dir)) {
        return Some(job.join("fmus").join(rel));
    }
    match p.strip_prefix(clean(study_dir)) {
        Ok(rel) if !rel.as_os_str().is_empty() && !rel.starts_with("fmus") => Some(job.join(rel)),
        _ => None,
    }
}

/// Copies the study file and its FMUs into the job folder; the options that name them.
fn copy_study(j: &SlurmJob, job: &Path) -> Result<String> {
    let study = job.join("study.toml");
    let study_dir = match &j.study_file {
        Some(f) => {
            copy(f, &study)?;
            std::fs::canonicalize(f.parent().unwrap_or(Path::new(".")))?
        }
        None => {
            std::fs::write(&study, DEFAULT_STUDY_TEXT)?;
            PathBuf::from("/nonexistent")
        }
    };
    let fmu_dir = std::fs::canonicalize(&j.fmu_dir).unwrap_or_else(|_| j.fmu_dir.clone());
    for u in &j.system.study.units {
        let fmu = std::fs::canonicalize(&u.fmu)
            .with_context(|| format!("unit {}: {}", u.name, u.fmu.display()))?;
        match relocate(&fmu, &fmu_dir, &study_dir, job) {
            Some(to) => copy(&fmu, &to)?,
            None => eprintln!(
                "srths: warning: unit {}: {} is read in place by every task (it is neither in the FMU folder nor below the study's folder)",
                u.name,
                fmu.display()
            ),
        }
    }
    Ok(format!(
        "--study {} \\\n    --fmu-dir {}",
        quote(&study.display().to_string()),
        quote(&job.join("fmus").display().to_string())
    ))
}

/// Writes `OUT/slurm/campaign.sbatch` and `OUT/slurm/merge.sbatch` and copies what the tasks
/// read. Refuses when the folder holds a campaign with other settings or another split.
pub fn write_job(j: &SlurmJob) -> Result<Scripts> {
    if j.tasks == 0 || j.cpus_per_task == 0 {
        bail!("--tasks and --cpus-per-task must be at least 1");
    }
    let json = j.out.join(CAMPAIGN_JSON);
    if let Some(old) = read_json(&json)? {
        let mut diff = Vec::new();
        json_differences(
            "",
            &old["settings"],
            &serde_json::to_value(j.settings)?,
            &mut diff,
        );
        if !diff.is_empty() {
            bail!(
                "{} holds a campaign with other settings; use another output folder. What changed:\n  {}",
                json.display(),
                super::shorten(&diff).join("\n  ")
            );
        }
        if let Some(n) = old["status"]["shards"].as_u64()
            && n as usize != j.tasks
        {
            bail!(
                "{} is a campaign in {n} shards: rerun with --tasks {n}",
                json.display()
            );
        }
    }
    let out = std::fs::canonicalize({
        std::fs::create_dir_all(&j.out)
            .with_context(|| format!("cannot create {}", j.out.display()))?;
        &j.out
    })?;
    let job = out.join("slurm");
    std::fs::create_dir_all(job.join("logs"))?;

    // What the tasks read, copied.
    let exe = std::env::current_exe().context("cannot locate the srths binary")?;
    let srths = job.join("srths");
    copy(&exe, &srths)?;
    // The system: the study and its FMUs, or the SSP system whole.
    let what = match &j.ssp {
        Some(ssp) => {
            let name = ssp.file_name().context("the system's file name")?;
            let to = job.join("system").join(name);
            if ssp.is_dir() {
                copy_dir(ssp, &to)?;
            } else {
                copy(ssp, &to)?;
            }
            format!("--system {}", quote(&to.display().to_string()))
        }
        None => copy_study(j, &job)?,
    };
    let mut forward = j.forward.clone();
    let e = &j.system.study.excitation;
    if let RecordSource::File(r) = &e.record {
        let name = r.file_name().context("record file name")?;
        let to = job.join("record").join(name);
        copy(r, &to)?;
        let value = |v: Option<clap::builder::PossibleValue>| {
            v.map(|v| v.get_name().to_string()).unwrap_or_default()
        };
        forward.extend([
            "--record".into(),
            to.display().to_string(),
            "--format".into(),
            value(e.format.to_possible_value()),
            "--units".into(),
            value(e.units.to_possible_value()),
            "--column".into(),
            e.column.to_string(),
        ]);
    }

    let n = j.tasks;
    let mut directives = vec![
        format!("#SBATCH --job-name=srths-campaign"),
        format!("#SBATCH --array=0-{}", n - 1),
        format!("#SBATCH --ntasks=1"),
        format!("#SBATCH --cpus-per-task={}", j.cpus_per_task),
        format!("#SBATCH --output={}/logs/%A_%a.out", job.display()),
    ];
    if let Some(p) = &j.partition {
        directives.push(format!("#SBATCH --partition={p}"));
    }
    if let Some(t) = &j.time {
        directives.push(format!("#SBATCH --time={t}"));
    }
    let args: Vec<String> = forward.iter().map(|a| quote(a)).collect();
    let array = format!(
        "#!/bin/bash\n\
         # srths campaign as a Slurm job array: task K runs shard K of {n} (the samples s with\n\
         # s mod {n} = K) on its CPUs, into {out}/shards/K-of-{n}.csv. A task killed or failed is\n\
         # resumed by running it again (`srths campaign slurm ... --submit` resubmits only the\n\
         # unfinished shards). Written by srths {version}; study: {title}.\n\
         {directives}\n\
         set -euo pipefail\n\
         exec {srths} campaign \\\n    \
             {what} \\\n    \
             --shard \"$SLURM_ARRAY_TASK_ID/{n}\" \\\n    \
             --workers \"${{SLURM_CPUS_PER_TASK:-1}}\" \\\n    \
             --out {out} --quiet{args}\n",
        out = quote(&out.display().to_string()),
        version = env!("CARGO_PKG_VERSION"),
        title = j.system.study.title,
        directives = directives.join("\n"),
        srths = quote(&srths.display().to_string()),
        args = if args.is_empty() {
            String::new()
        } else {
            format!(" \\\n    {}", args.join(" "))
        },
    );
    let merge = format!(
        "#!/bin/bash\n\
         # Merges the {n} shards of the srths campaign in {out} into results.csv once every\n\
         # array task has succeeded (submitted with --dependency=afterok:<array job id>; if a task\n\
         # fails or is cancelled, Slurm cancels this job: resubmit with `srths campaign slurm`).\n\
         #SBATCH --job-name=srths-merge\n\
         #SBATCH --kill-on-invalid-dep=yes\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --output={logs}/merge_%j.out\n{partition}\
         set -euo pipefail\n\
         exec {srths} campaign merge {out}\n",
        out = quote(&out.display().to_string()),
        logs = job.join("logs").display(),
        partition = j
            .partition
            .as_ref()
            .map(|p| format!("#SBATCH --partition={p}\n"))
            .unwrap_or_default(),
        srths = quote(&srths.display().to_string()),
    );
    let scripts = Scripts {
        array: job.join("campaign.sbatch"),
        merge: job.join("merge.sbatch"),
        tasks: n,
    };
    std::fs::write(&scripts.array, array)?;
    std::fs::write(&scripts.merge, merge)?;
    Ok(scripts)
}

fn sbatch(args: &[String]) -> Result<String> {
    let o = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .context("cannot run sbatch (is Slurm installed and on PATH?)")?;
    if !o.status.success() {
        bail!(
            "sbatch {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr).trim()
        );
    }
    // --parsable prints "jobid" or "jobid;cluster".
    let text = String::from_utf8_lossy(&o.stdout);
    let id = text.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() {
        bail!("sbatch printed no job id");
    }
    Ok(id)
}

/// Submits the array (only its unfinished shards when the campaign has started) and the merge
/// job after it; returns a line with the job ids.
pub fn submit(out: &Path, s: &Scripts) -> Result<String> {
    let started = out.join(CAMPAIGN_JSON).exists();
    let todo: Vec<usize> = if started {
        unfinished_shards(out)?
    } else {
        (0..s.tasks).collect()
    };
    let merge = s.merge.display().to_string();
    if todo.is_empty() {
        let id = sbatch(&[merge])?;
        return Ok(format!(
            "every shard is finished: submitted the merge job {id}"
        ));
    }
    let list = todo
        .iter()
        .map(|k| k.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let array = sbatch(&[format!("--array={list}"), s.array.display().to_string()])?;
    let merge_id = sbatch(&[format!("--dependency=afterok:{array}"), merge])?;
    Ok(format!(
        "submitted array job {array} (shards {} of {}) and merge job {merge_id} (after the array succeeds)",
        ranges(&todo),
        s.tasks
    ))
}
