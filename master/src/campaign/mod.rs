//! Stochastic campaigns (MODEL.md section 6): one hybrid run per design row, in parallel over
//! worker threads (each with its own units), each result appended to the results CSV as it
//! finishes; resumable after a kill; the settings recorded in a JSON file beside it.

pub mod design;
pub mod results_file;

use crate::backend::Backend;
use crate::hybrid::run_hybrid;
use crate::qoi::RunMetrics;
use crate::wiring::{CAMPAIGN_PROBES, parameter_values};
use anyhow::{Context, Result, bail};
use results_file::{Outcome, ResultRow, ResultsFile};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};
use std::time::Instant;

/// Name of the results CSV inside a campaign directory.
pub const RESULTS_CSV: &str = "results.csv";
/// Name of the settings / status JSON inside a campaign directory.
pub const CAMPAIGN_JSON: &str = "campaign.json";

/// SHA-256 (hex) of a design, over the text of its values, to pin it in the settings.
pub fn design_sha256(design: &[[f64; 6]]) -> String {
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

/// What a campaign runs.
pub struct CampaignSpec {
    /// Everything that determines the results (seed, design, record, excitation, back end,
    /// versions). A resumed campaign must have exactly the same settings.
    pub settings: serde_json::Value,
    /// One row of the six inputs (SI) per sample.
    pub design: Vec<[f64; 6]>,
    /// Ground acceleration samples (m/s^2) at `step`.
    pub accel: Arc<Vec<f64>>,
    /// Communication step (s).
    pub step: f64,
    /// Worker threads.
    pub workers: usize,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

/// How a campaign went.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CampaignSummary {
    /// Samples in the design.
    pub n_samples: usize,
    /// Samples already in the results file when this invocation started.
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

fn read_settings(json: &Path) -> Result<Option<serde_json::Value>> {
    match std::fs::read_to_string(json) {
        Ok(text) => {
            let v: serde_json::Value = serde_json::from_str(&text)
                .with_context(|| format!("campaign file {} is not valid JSON", json.display()))?;
            Ok(v.get("settings").cloned())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e).with_context(|| format!("cannot read {}", json.display())),
    }
}

fn write_json_atomically(path: &Path, value: &serde_json::Value) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    serde_json::to_writer_pretty(&mut tmp, value)?;
    std::io::Write::write_all(&mut tmp, b"\n")?;
    tmp.as_file().sync_all()?;
    tmp.persist(path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// Runs (or resumes) a campaign in `dir`: `results.csv` and `campaign.json`. Samples already in
/// the results file are kept when the recorded settings equal `spec.settings`; the rest run.
/// On completion the results file is rewritten sorted by sample, so it is the same whether or
/// not the campaign was interrupted.
pub fn run_campaign(
    backend: &dyn Backend,
    spec: &CampaignSpec,
    dir: &Path,
) -> Result<CampaignSummary> {
    let start = Instant::now();
    if spec.workers == 0 {
        bail!("workers must be at least 1");
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let json = dir.join(CAMPAIGN_JSON);
    let csv_path = dir.join(RESULTS_CSV);
    match read_settings(&json)? {
        Some(old) if old != spec.settings => bail!(
            "{} holds a campaign with other settings; use another output directory (recorded: {old}, requested: {})",
            json.display(),
            spec.settings
        ),
        Some(_) => {}
        None => {
            if csv_path.exists() {
                bail!(
                    "{} exists without {}: refusing to resume a campaign of unknown settings",
                    csv_path.display(),
                    json.display()
                );
            }
        }
    }
    write_json_atomically(
        &json,
        &serde_json::json!({ "settings": spec.settings, "status": { "completed": false } }),
    )?;

    let mut results = ResultsFile::open(&csv_path, &spec.design)?;
    let resumed = results.len();
    let done: std::collections::BTreeSet<usize> = results.finished().collect();
    let todo: Vec<usize> = (0..spec.design.len())
        .filter(|s| !done.contains(s))
        .collect();

    let bar = if spec.progress {
        let bar = indicatif::ProgressBar::new(spec.design.len() as u64);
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
    let (tx, rx) = mpsc::channel::<ResultRow>();
    let workers = spec.workers.min(todo.len().max(1));
    let outcome: Result<()> = std::thread::scope(|scope| {
        for _ in 0..workers {
            let tx = tx.clone();
            let (todo, next, stop) = (&todo, &next, &stop);
            scope.spawn(move || {
                let mut factory = match backend.factory() {
                    Ok(f) => Some(f),
                    Err(e) => {
                        // Without units this worker records every sample it takes as failed.
                        let reason = format!("{e:#}");
                        while let Some(&s) = todo.get(next.fetch_add(1, Ordering::SeqCst)) {
                            let row = ResultRow {
                                sample: s,
                                inputs: spec.design[s],
                                outcome: Outcome::Failed(reason.clone()),
                            };
                            if tx.send(row).is_err() {
                                return;
                            }
                        }
                        None
                    }
                };
                let Some(factory) = factory.as_mut() else {
                    return;
                };
                while !stop.load(Ordering::SeqCst) {
                    let Some(&s) = todo.get(next.fetch_add(1, Ordering::SeqCst)) else {
                        break;
                    };
                    let inputs = spec.design[s];
                    let params = parameter_values(&inputs);
                    let result = run_hybrid(
                        factory.as_mut(),
                        &params,
                        &spec.accel,
                        spec.step,
                        CAMPAIGN_PROBES,
                    )
                    .and_then(|series| RunMetrics::from_series(&series, spec.step));
                    let outcome = match result {
                        Ok(m) => {
                            Outcome::Ok([m.qoi_mean_abs_x1, m.qoi_mean_abs_f, m.j1, m.j2, m.j3])
                        }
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
    if results.len() != spec.design.len() {
        bail!(
            "only {} of {} samples finished",
            results.len(),
            spec.design.len()
        );
    }
    results.finalize()?;

    let mut n_failed = 0;
    let mut reader = csv::Reader::from_path(&csv_path)?;
    for r in reader.records() {
        if &r?[12] == "failed" {
            n_failed += 1;
        }
    }
    let summary = CampaignSummary {
        n_samples: spec.design.len(),
        resumed,
        n_ok: spec.design.len() - n_failed,
        n_failed,
        wall_time_s: start.elapsed().as_secs_f64(),
        workers,
        results: csv_path,
    };
    write_json_atomically(
        &json,
        &serde_json::json!({
            "settings": spec.settings,
            "status": {
                "completed": true,
                "n_ok": summary.n_ok,
                "n_failed": summary.n_failed,
                "resumed_samples": resumed,
                "last_invocation_wall_time_s": summary.wall_time_s,
                "last_invocation_workers": workers,
            }
        }),
    )?;
    Ok(summary)
}
