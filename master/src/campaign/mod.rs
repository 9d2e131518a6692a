//! Stochastic campaigns (docs/model.md section 8): one hybrid run per design row, in parallel over
//! worker threads (each with its own units), each result appended to the results CSV as it
//! finishes; resumable after a kill; the settings recorded in a JSON file beside it.

pub mod design;
pub mod files;
pub mod merge;
pub mod results_file;
pub mod shard;
pub mod slurm;
pub mod surrogate;

use crate::backend::Backend;
use crate::excitation::{Excitation, ExcitationSettings};
use crate::hybrid::run_hybrid;
use crate::record::Record;
use crate::study::{Design, ParamValue, QoiSpec, Signal, SurrogateStudy};
use crate::system::System;
use anyhow::{Context, Result, bail};
use results_file::{Outcome, ResultRow, ResultsFile};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};
use std::time::Instant;

/// Name of the results CSV inside a campaign directory.
pub const RESULTS_CSV: &str = "results.csv";
/// Name of the settings / status JSON inside a campaign directory.
pub const CAMPAIGN_JSON: &str = "campaign.json";

/// SHA-256 (hex) of a design, over the text of its values, to pin it in the settings.
pub fn design_sha256(design: &[Vec<f64>]) -> String {
    let mut h = Sha256::new();
    for row in design {
        for v in row {
            h.update(results_file::format_value(*v).as_bytes());
            h.update(b",");
        }
        h.update(b"\n");
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// An uncertain input as recorded in campaign.json (what `srths surrogate` reads).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InputSettings {
    /// Column in the results file.
    pub column: String,
    /// The parameter it sets (`unit.parameter`).
    pub target: String,
    /// Its distribution (SI).
    pub distribution: srths_uq::Distribution,
    /// The parameter's unit.
    pub unit: String,
    /// Label for figures.
    pub label: String,
}

/// A QoI as recorded in campaign.json.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QoiSettings {
    /// The study's definition.
    #[serde(flatten)]
    pub spec: QoiSpec,
    /// Its unit.
    pub unit: String,
}

/// A unit as recorded in campaign.json: its FMU file's name (the FMU itself is pinned by the
/// back end's digests) and the parameter values set by the study and `--set`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnitSettings {
    /// Unit name.
    pub name: String,
    /// File name of its FMU.
    pub fmu: String,
    /// Parameter values (the last assignment of each).
    pub parameters: BTreeMap<String, ParamValue>,
    /// Stepped every `decimation` communication steps (absent: 1).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub decimation: u32,
}

fn one() -> u32 {
    1
}

fn is_one(d: &u32) -> bool {
    *d == 1
}

/// Everything that determines a campaign's results. A resumed campaign must have exactly the
/// same settings; `srths surrogate` reads the inputs and QoIs from here.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CampaignSettings {
    /// The study's title.
    pub title: String,
    /// Latin Hypercube or Monte Carlo.
    pub design: Design,
    /// Number of samples.
    pub samples: usize,
    /// Seed of the design.
    pub seed: u64,
    /// SHA-256 of the design's values as text.
    pub design_sha256: String,
    /// The uncertain inputs, in column order.
    pub inputs: Vec<InputSettings>,
    /// The QoIs, in column order.
    pub qois: Vec<QoiSettings>,
    /// Communication step (s).
    pub step: f64,
    /// The units.
    pub units: Vec<UnitSettings>,
    /// The connections, `from -> to`, the excitation's included.
    pub connections: Vec<String>,
    /// The scheduled overrides, `input = value from t0 s until t1 s` (absent: none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub overrides: Vec<String>,
    /// The record: name, SHA-256 of its file, number of samples.
    pub record: serde_json::Value,
    /// The excitation settings of the study (before any campaign input changes them).
    pub excitation: ExcitationSettings,
    /// What the runs are made of (FMU digests and GUIDs).
    pub backend: serde_json::Value,
    /// Software versions.
    pub versions: BTreeMap<String, String>,
    /// The header of the results file.
    pub results_columns: Vec<String>,
}

impl CampaignSettings {
    /// The settings of the campaign of `system` over `design`.
    pub fn new(
        system: &System,
        record: &Record,
        backend: &dyn Backend,
        design: &[Vec<f64>],
    ) -> Result<CampaignSettings> {
        let s = &system.study;
        let c = s.campaign()?;
        let inputs: Vec<InputSettings> = system
            .inputs
            .iter()
            .map(|i| InputSettings {
                column: i.spec.column.clone(),
                target: i.spec.target.to_string(),
                distribution: i.spec.distribution,
                unit: i.unit.clone(),
                label: i.label.clone(),
            })
            .collect();
        let qois: Vec<QoiSettings> = s
            .qois
            .iter()
            .zip(&system.qoi_units)
            .map(|(q, u)| QoiSettings {
                spec: q.clone(),
                unit: u.clone(),
            })
            .collect();
        let results_columns = results_file::header(
            &inputs.iter().map(|i| i.column.clone()).collect::<Vec<_>>(),
            &qois
                .iter()
                .map(|q| q.spec.column.clone())
                .collect::<Vec<_>>(),
        );
        Ok(CampaignSettings {
            title: s.title.clone(),
            design: c.design,
            samples: c.samples,
            seed: c.seed,
            design_sha256: design_sha256(design),
            inputs,
            qois,
            step: s.step,
            units: s
                .units
                .iter()
                .map(|u| UnitSettings {
                    name: u.name.clone(),
                    fmu: u
                        .fmu
                        .file_name()
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_default(),
                    parameters: u
                        .parameters
                        .iter()
                        .map(|p| (p.var.clone(), p.value.clone()))
                        .collect(),
                    decimation: u.decimation,
                })
                .collect(),
            connections: s
                .connections
                .iter()
                .map(|c| format!("{} -> {}", c.from, c.to))
                .collect(),
            overrides: s
                .overrides
                .iter()
                .map(|o| {
                    format!(
                        "{} = {} from {} s until {} s",
                        o.input, o.value, o.from, o.until
                    )
                })
                .collect(),
            record: serde_json::json!({
                "name": record.name, "sha256": record.sha256, "samples": record.time.len(),
            }),
            excitation: system.excitation_for(None),
            backend: backend.describe(),
            versions: BTreeMap::from([(
                "srths".to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            )]),
            results_columns,
        })
    }
}

/// A JSON value as text of at most 72 characters (a longer one cut, with its length).
fn short(v: &serde_json::Value) -> String {
    let text = v.to_string();
    if text.chars().count() <= 72 {
        return text;
    }
    let head: String = text.chars().take(56).collect();
    format!("{head}... ({} characters)", text.chars().count())
}

/// The differences between two JSON values, as `path: recorded X, requested Y` lines, one per
/// key (or array element) that differs, each value shown in at most 72 characters.
pub fn json_differences(
    path: &str,
    old: &serde_json::Value,
    new: &serde_json::Value,
    out: &mut Vec<String>,
) {
    use serde_json::Value;
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
            for k in keys {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                json_differences(
                    &p,
                    a.get(k).unwrap_or(&Value::Null),
                    b.get(k).unwrap_or(&Value::Null),
                    out,
                );
            }
        }
        (Value::Array(a), Value::Array(b)) if a != b => {
            if a.len() != b.len() {
                out.push(format!(
                    "{path}: recorded {} entries, requested {}",
                    a.len(),
                    b.len()
                ));
            }
            for i in 0..a.len().max(b.len()) {
                json_differences(
                    &format!("{path}[{i}]"),
                    a.get(i).unwrap_or(&Value::Null),
                    b.get(i).unwrap_or(&Value::Null),
                    out,
                );
            }
        }
        _ if old != new => out.push(format!(
            "{path}: recorded {}, requested {}",
            short(old),
            short(new)
        )),
        _ => {}
    }
}

/// The [`json_differences`] lines for a message: first the top-level keys that differ, then
/// at most 25 of the lines, and how many more there are.
pub fn shorten(differences: &[String]) -> Vec<String> {
    const SHOWN: usize = 25;
    let mut keys: Vec<&str> = differences
        .iter()
        .map(|d| d.split(['.', '[', ':']).next().unwrap_or(d))
        .collect();
    keys.dedup();
    let mut out = vec![format!("keys that differ: {}", keys.join(", "))];
    out.extend(differences.iter().take(SHOWN).cloned());
    if differences.len() > SHOWN {
        out.push(format!("... and {} more", differences.len() - SHOWN));
    }
    out
}

/// The most samples a campaign may have: the design and the results are held in memory (about
/// a kilobyte per sample), and a campaign of 1e7 runs of a few seconds each is years of CPU.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Estimated memory of a campaign per sample (bytes): the design row (and the unit-cube point
/// it is made from), the row of the results as text, and the bookkeeping of the sample.
fn bytes_per_sample(n_inputs: usize, n_qois: usize) -> usize {
    let row = 24 + 8 * n_inputs;
    let fields = (n_inputs + n_qois + 3) * (24 + 24);
    2 * row + fields + 128
}

/// The memory the machine has available (bytes): `MemAvailable` of /proc/meminfo, if known.
fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kib: u64 = text
        .lines()
        .find_map(|l| l.strip_prefix("MemAvailable:"))?
        .trim()
        .strip_suffix("kB")?
        .trim()
        .parse()
        .ok()?;
    kib.checked_mul(1024)
}

/// Refuses a campaign of `samples` samples (of `n_inputs` inputs and `n_qois` QoIs) above
/// [`MAX_SAMPLES`] or whose memory estimate exceeds the memory available; `what` names where
/// the number comes from (`--samples`, or the study's key).
pub fn check_samples(samples: usize, n_inputs: usize, n_qois: usize, what: &str) -> Result<()> {
    check_samples_within(samples, n_inputs, n_qois, what, available_memory())
}

fn check_samples_within(
    samples: usize,
    n_inputs: usize,
    n_qois: usize,
    what: &str,
    available: Option<u64>,
) -> Result<()> {
    if samples > MAX_SAMPLES {
        bail!("{what} {samples}: a campaign has at most {MAX_SAMPLES} samples");
    }
    let need = samples
        .checked_mul(bytes_per_sample(n_inputs, n_qois))
        .map(|b| b as u64);
    let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
    match (need, available) {
        (None, _) => bail!("{what} {samples}: the campaign's memory estimate overflows"),
        (Some(n), Some(a)) if n > a => bail!(
            "{what} {samples}: the campaign needs about {:.1} GiB of memory (its design and results), more than the {:.1} GiB available",
            gib(n),
            gib(a)
        ),
        _ => Ok(()),
    }
}

/// What a campaign runs.
pub struct CampaignSpec<'a> {
    /// The checked system (units, parameters, connections, QoIs, inputs).
    pub system: &'a System,
    /// The record the excitation plays.
    pub record: &'a Record,
    /// Everything that determines the results; a resumed campaign must have the same.
    pub settings: CampaignSettings,
    /// The surrogate settings, recorded beside them for `srths surrogate`.
    pub surrogate: SurrogateStudy,
    /// The study file, recorded for the reader.
    pub study_source: String,
    /// One row of the inputs (SI, in study order) per sample.
    pub design: Vec<Vec<f64>>,
    /// Worker threads.
    pub workers: usize,
    /// Show a progress bar on stderr.
    pub progress: bool,
    /// Run only this shard of the design (its own results file in `shards/`).
    pub shard: Option<shard::Shard>,
    /// Run again the samples recorded `failed` (on resume).
    pub retry_failed: bool,
}

impl<'a> CampaignSpec<'a> {
    /// The unsharded campaign of `system` over `design` (its settings, with the FMU digests of
    /// `backend`), on one worker, without a progress bar or retries; set the other fields for
    /// more.
    pub fn new(
        system: &'a System,
        record: &'a Record,
        backend: &dyn Backend,
        design: Vec<Vec<f64>>,
    ) -> Result<CampaignSpec<'a>> {
        Ok(CampaignSpec {
            settings: CampaignSettings::new(system, record, backend, &design)?,
            surrogate: system.study.surrogate.clone(),
            study_source: system.study.source.clone(),
            system,
            record,
            design,
            workers: 1,
            progress: false,
            shard: None,
            retry_failed: false,
        })
    }
}

/// How a campaign went.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CampaignSummary {
    /// Samples this invocation is responsible for (the design, or the shard's share of it).
    pub n_samples: usize,
    /// Samples already in the results file when this invocation started (the failed ones
    /// excluded with `retry_failed`).
    pub resumed: usize,
    /// Successful runs in the final file.
    pub n_ok: usize,
    /// Failed runs in the final file.
    pub n_failed: usize,
    /// Wall time of this invocation (s).
    pub wall_time_s: f64,
    /// Worker threads used.
    pub workers: usize,
    /// The results CSV.
    pub results: PathBuf,
}

/// The signals a campaign run records: those its QoIs use, in order of first use.
pub fn qoi_signals(system: &System) -> Vec<Signal> {
    let mut out: Vec<Signal> = Vec::new();
    for q in &system.study.qois {
        for name in std::iter::once(&q.signal).chain(q.target.as_ref()) {
            if !out.iter().any(|s| &s.column == name)
                && let Some(s) = system.study.signals.iter().find(|s| &s.column == name)
            {
                out.push(s.clone());
            }
        }
    }
    out
}

/// One sample: the hybrid run at its inputs and its QoIs.
fn run_sample(
    factory: &mut dyn crate::backend::UnitFactory,
    spec: &CampaignSpec,
    shared: &(Arc<Vec<f64>>, usize),
    probes: &[Signal],
    inputs: &[f64],
) -> Result<Vec<f64>> {
    let system = spec.system;
    let own;
    let (accel, record_samples) = if system.excitation_is_uncertain() {
        let e = Excitation::new(spec.record, &system.excitation_for(Some(inputs)))?;
        own = (Arc::new(e.accel.clone()), e.record_samples());
        &own
    } else {
        shared
    };
    let series = run_hybrid(
        factory,
        &system.assignments(inputs),
        accel,
        system.study.step,
        &system.study,
        probes,
    )?;
    crate::qoi::evaluate(
        &system.study.qois,
        &series,
        system.study.step,
        *record_samples,
    )
}

pub(crate) fn read_json(json: &Path) -> Result<Option<serde_json::Value>> {
    match std::fs::read_to_string(json) {
        Ok(text) => Ok(Some(serde_json::from_str(&text).with_context(|| {
            format!("campaign file {} is not valid JSON", json.display())
        })?)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e).with_context(|| format!("cannot read {}", json.display())),
    }
}

/// Compares the settings recorded in the campaign file `json` (if it exists) with `settings`;
/// an error names what changed. True when the file exists (and agrees).
fn check_settings(json: &Path, settings: &serde_json::Value) -> Result<bool> {
    let Some(old) = read_json(json)? else {
        return Ok(false);
    };
    let Some(recorded) = old.get("settings") else {
        bail!(
            "{} records no campaign settings (not a campaign file of this srths?); use another output folder",
            json.display()
        );
    };
    let mut diff = Vec::new();
    json_differences("", recorded, settings, &mut diff);
    if !diff.is_empty() {
        bail!(
            "{} holds a campaign with other settings; use another output folder, or the recorded settings. What changed:\n  {}",
            json.display(),
            shorten(&diff).join("\n  ")
        );
    }
    Ok(true)
}

/// Replaces the JSON file `path` atomically ([`files::write_atomically`]).
pub(crate) fn write_json_atomically(path: &Path, value: &serde_json::Value) -> Result<()> {
    files::write_atomically(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        w.write_all(b"\n")?;
        Ok(())
    })
}

/// The key of a campaign.json (or a shard's JSON) that says its results file has row digests.
pub const ROW_DIGESTS: &str = "row_digests";

/// True when the campaign record `record` says its results have row digests.
pub fn keeps_row_digests(record: &serde_json::Value) -> bool {
    record[ROW_DIGESTS] == true
}

/// The lock file of a campaign folder (taken by an unsharded campaign and by merge).
pub const LOCK_FILE: &str = "campaign.lock";

/// Runs (or resumes) a campaign in `dir`: `results.csv` and `campaign.json`. Samples already in
/// the results file are kept when the recorded settings equal `spec.settings`; the rest run.
/// On completion the results file is rewritten sorted by sample, so it is the same whether or
/// not the campaign was interrupted.
pub fn run_campaign(
    backend: &dyn Backend,
    spec: &CampaignSpec<'_>,
    dir: &Path,
) -> Result<CampaignSummary> {
    let start = Instant::now();
    if spec.workers == 0 {
        bail!("workers must be at least 1");
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let settings = serde_json::to_value(&spec.settings)?;
    let record = |status: serde_json::Value| {
        serde_json::json!({
            "study": spec.study_source,
            "settings": settings,
            "surrogate": spec.surrogate,
            "status": status,
            // The results file has row digests beside it (a missing digests file is then an
            // error, not a file of srths before them).
            ROW_DIGESTS: true,
        })
    };
    let folder = format!("campaign folder {}", dir.display());
    // One writer per results file: the folder's lock for an unsharded campaign, the shard's
    // for a shard (the shards of one campaign run side by side).
    let (json, csv_path, _lock) = match spec.shard {
        None => (
            dir.join(CAMPAIGN_JSON),
            dir.join(RESULTS_CSV),
            files::Lock::take(&dir.join(LOCK_FILE), &folder)?,
        ),
        Some(s) => {
            // A shard runs only against the campaign's settings: the first shard to start
            // records them in campaign.json, every other one (and every resume) compares.
            let campaign = dir.join(CAMPAIGN_JSON);
            check_settings(&campaign, &settings)?;
            if let Some(old) = read_json(&campaign)? {
                match old["status"]["shards"].as_u64() {
                    Some(n) if n as usize != s.count => bail!(
                        "{} is a campaign in {n} shards: run its shards as K/{n}, not {s}",
                        campaign.display()
                    ),
                    None if dir.join(RESULTS_CSV).exists() => bail!(
                        "{} holds an unsharded campaign: run it without --shard, or shard into another folder",
                        dir.display()
                    ),
                    _ => {}
                }
            }
            if !campaign.exists() {
                write_json_atomically(
                    &campaign,
                    &record(serde_json::json!({ "completed": false, "shards": s.count })),
                )?;
            }
            let shards = dir.join(shard::SHARDS_DIR);
            std::fs::create_dir_all(&shards)
                .with_context(|| format!("cannot create {}", shards.display()))?;
            let lock = files::Lock::take(
                &shards.join(s.lock_name()),
                &format!("shard {s} of {folder}"),
            )?;
            (shards.join(s.json_name()), shards.join(s.csv_name()), lock)
        }
    };
    files::remove_stray_temps(&[&json, &csv_path, &results_file::digests_path(&csv_path)])?;
    if !check_settings(&json, &settings)? && csv_path.exists() {
        bail!(
            "{} exists without {}: refusing to resume a campaign of unknown settings",
            csv_path.display(),
            json.display()
        );
    }
    let old = read_json(&json)?;
    let started = old
        .as_ref()
        .and_then(|v| v["status"]["started_unix_s"].as_f64())
        .unwrap_or_else(shard::unix_now);
    let digests_required = old.as_ref().is_some_and(keeps_row_digests);
    let status = |mut s: serde_json::Value| {
        s["started_unix_s"] = serde_json::json!(started);
        if let Some(sh) = spec.shard {
            s["shard"] = serde_json::json!({ "index": sh.index, "count": sh.count });
        }
        record(s)
    };
    write_json_atomically(&json, &status(serde_json::json!({ "completed": false })))?;

    let mut results = ResultsFile::open(
        &csv_path,
        &spec.settings.results_columns,
        &spec.design,
        digests_required,
        spec.retry_failed,
    )?;
    let nominal = Excitation::new(spec.record, &spec.system.excitation_for(None))?;
    let shared = (Arc::new(nominal.accel.clone()), nominal.record_samples());
    let probes = qoi_signals(spec.system);
    let mine: Vec<usize> = (0..spec.design.len())
        .filter(|&s| spec.shard.is_none_or(|sh| sh.owns(s)))
        .collect();
    if let Some(s) = results.finished().find(|s| !mine.contains(s)) {
        bail!(
            "{}: sample {s} does not belong to this shard",
            csv_path.display()
        );
    }
    let resumed = results.len();
    let done: std::collections::BTreeSet<usize> = results.finished().collect();
    let todo: Vec<usize> = mine.iter().copied().filter(|s| !done.contains(s)).collect();

    let bar = if spec.progress {
        let bar = indicatif::ProgressBar::new(mine.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} runs, ETA {eta} {msg}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        bar.set_position(resumed as u64);
        bar.reset_eta();
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };

    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    // Why a worker could not build its units: not a failure of any sample, so no sample is
    // recorded for it; the campaign stops (resumable once the cause is fixed).
    let setup_failure: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);
    let (tx, rx) = mpsc::channel::<ResultRow>();
    let workers = spec.workers.min(todo.len().max(1));
    let outcome: Result<()> = std::thread::scope(|scope| {
        // Nothing to run (a finished campaign resumed): no worker, no units to build.
        let spawned = if todo.is_empty() { 0 } else { workers };
        for _ in 0..spawned {
            let tx = tx.clone();
            let (todo, next, stop, shared, probes, setup_failure) =
                (&todo, &next, &stop, &shared, &probes, &setup_failure);
            scope.spawn(move || {
                let mut factory = match backend.factory() {
                    Ok(f) => f,
                    Err(e) => {
                        stop.store(true, Ordering::SeqCst);
                        let mut first = setup_failure.lock().unwrap_or_else(|p| p.into_inner());
                        first.get_or_insert(format!("{e:#}"));
                        return;
                    }
                };
                while !stop.load(Ordering::SeqCst) {
                    let Some(&s) = todo.get(next.fetch_add(1, Ordering::SeqCst)) else {
                        break;
                    };
                    let inputs = spec.design[s].clone();
                    let outcome = match run_sample(factory.as_mut(), spec, shared, probes, &inputs)
                    {
                        Ok(q) => Outcome::Ok(q),
                        Err(e) => Outcome::Failed(format!("{e:#}")),
                    };
                    if tx
                        .send(ResultRow {
                            sample: s,
                            inputs,
                            outcome,
                        })
                        .is_err()
                    {
                        return;
                    }
                }
            });
        }
        drop(tx);
        for row in rx {
            if let Outcome::Failed(reason) = &row.outcome {
                bar.println(format!("sample {} failed: {reason}", row.sample));
            }
            if let Err(e) = results.append(&row) {
                stop.store(true, Ordering::SeqCst);
                return Err(e);
            }
            bar.inc(1);
        }
        Ok(())
    });
    outcome?;
    bar.finish_and_clear();
    if let Some(reason) = setup_failure
        .into_inner()
        .unwrap_or_else(|p| p.into_inner())
    {
        bail!(
            "cannot build the units of a worker: {reason}\nthe campaign stopped with {} of {} samples done, no sample recorded for this; fix the cause and rerun the same command to resume",
            results.len(),
            mine.len()
        );
    }
    if results.len() != mine.len() {
        bail!("only {} of {} samples finished", results.len(), mine.len());
    }
    let n_failed = results.failed();
    results.finalize()?;
    let summary = CampaignSummary {
        n_samples: mine.len(),
        resumed,
        n_ok: mine.len() - n_failed,
        n_failed,
        wall_time_s: start.elapsed().as_secs_f64(),
        workers,
        results: csv_path,
    };
    write_json_atomically(
        &json,
        &status(serde_json::json!({
            "completed": true,
            "n_ok": summary.n_ok,
            "n_failed": summary.n_failed,
            "resumed_samples": resumed,
            "last_invocation_wall_time_s": summary.wall_time_s,
            "last_invocation_workers": workers,
        })),
    )?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (issue 12, item 7): `--samples 1e12` aborted on allocation.
    #[test]
    fn sample_counts_beyond_the_bound_or_the_memory_are_refused() {
        check_samples_within(200, 6, 5, "--samples", Some(1 << 30)).unwrap();
        check_samples_within(MAX_SAMPLES, 6, 5, "--samples", None).unwrap();
        let e = check_samples_within(MAX_SAMPLES + 1, 6, 5, "--samples", None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--samples 10000001") && e.contains("at most"),
            "{e}"
        );
        let e = check_samples_within(1_000_000, 6, 5, "study.toml: samples", Some(100 << 20))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("study.toml: samples 1000000") && e.contains("GiB of memory"),
            "{e}"
        );
    }

    #[test]
    fn differences_are_short_lines_per_key() {
        let old = serde_json::json!({ "a": [1, 2, 3], "b": { "c": "x".repeat(500) }, "d": 1 });
        let new = serde_json::json!({ "a": [1, 5], "b": { "c": "y" }, "d": 1 });
        let mut diff = Vec::new();
        json_differences("", &old, &new, &mut diff);
        let lines = shorten(&diff);
        assert_eq!(lines[0], "keys that differ: a, b");
        assert!(lines.contains(&"a: recorded 3 entries, requested 2".to_string()));
        assert!(lines.contains(&"a[1]: recorded 2, requested 5".to_string()));
        assert!(lines.iter().all(|l| l.len() < 160), "{lines:?}");
    }
}
