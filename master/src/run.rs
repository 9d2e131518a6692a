//! `srths run`: one deterministic hybrid run of a study at its nominal parameters, its time
//! series (CSV) and its summary (JSON).

use crate::backend::Backend;
use crate::coupling::Series;
use crate::excitation::Excitation;
use crate::record::Record;
use crate::study::{ExcitationSpec, RecordSource, Signal};
use crate::system::System;
use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// Reads the record an excitation names.
pub fn load_record(spec: &ExcitationSpec) -> Result<Record> {
    match &spec.record {
        RecordSource::BuiltIn => Ok(Record::default_record()),
        RecordSource::File(p) => Record::read(p, spec.format, spec.units, spec.column)
            .with_context(|| format!("{}: record", spec.at)),
    }
}

/// A finished run.
pub struct RunOutput {
    /// The recorded signals.
    pub series: Series,
    /// The study's QoIs, in study order (units in [`System::qoi_units`]).
    pub qois: Vec<f64>,
    /// Wall time of the coupled loop, unit instantiation included (s).
    pub wall_time_s: f64,
    /// Simulated time (s).
    pub simulated_s: f64,
}

impl RunOutput {
    /// Simulated time over wall time.
    pub fn real_time_factor(&self) -> f64 {
        self.simulated_s / self.wall_time_s
    }
}

/// Runs the hybrid loop once at the study's parameters, recording `signals` (which must hold
/// every signal the QoIs use).
pub fn nominal_run(
    system: &System,
    backend: &dyn Backend,
    record: &Record,
    signals: &[Signal],
) -> Result<RunOutput> {
    let excitation = Excitation::new(record, &system.excitation_for(None))?;
    run_with(
        system,
        backend,
        &excitation,
        signals,
        &mut crate::coupling::Untimed,
    )
}

/// One run over `excitation` with its loop told to `timer`: units built, coupled, stepped, and
/// the QoIs of the series.
fn run_with<T: crate::coupling::StepTimer>(
    system: &System,
    backend: &dyn Backend,
    excitation: &Excitation,
    signals: &[Signal],
    timer: &mut T,
) -> Result<RunOutput> {
    let accel = Arc::new(excitation.accel.clone());
    let mut factory = backend.factory()?;
    let start = Instant::now();
    let series = crate::hybrid::run_hybrid_timed(
        factory.as_mut(),
        &system.parameters,
        &accel,
        excitation.step,
        &system.study,
        signals,
        timer,
    )?;
    let wall_time_s = start.elapsed().as_secs_f64();
    let qois = crate::qoi::evaluate(
        &system.study.qois,
        &series,
        excitation.step,
        excitation.record_samples(),
    )?;
    Ok(RunOutput {
        series,
        qois,
        wall_time_s,
        simulated_s: excitation.duration(),
    })
}

/// A paced run (`srths run --realtime`): the nominal run released step by step on the wall
/// clock, with its deadline statistics and the pacer's per-step records (for the figure).
pub fn realtime_run(
    system: &System,
    backend: &dyn Backend,
    record: &Record,
    signals: &[Signal],
    options: &crate::realtime::RealtimeOptions,
) -> Result<(
    RunOutput,
    crate::realtime::RealtimeReport,
    crate::realtime::Pacer,
)> {
    use crate::realtime::{Pacer, RealtimeReport, setup};
    let excitation = Excitation::new(record, &system.excitation_for(None))?;
    let mut names = system.units.clone();
    names.push(crate::study::EXCITATION.to_string());
    let done = setup(options);
    let mut pacer = Pacer::new(
        excitation.n_steps(),
        excitation.step,
        names.len(),
        options.on_miss,
    );
    let out = run_with(system, backend, &excitation, signals, &mut pacer)?;
    let report = RealtimeReport::new(
        &pacer,
        &names,
        excitation.step,
        options,
        done,
        out.wall_time_s,
    )?;
    Ok((out, report, pacer))
}

/// Writes the series as CSV: `t_s` then one column per signal, values in shortest round-trip
/// form.
pub fn write_series_csv(path: &Path, series: &Series) -> Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    write!(w, "t_s")?;
    for n in &series.names {
        write!(w, ",{n}")?;
    }
    writeln!(w)?;
    for (k, t) in series.time.iter().enumerate() {
        write!(w, "{t}")?;
        for c in &series.columns {
            write!(w, ",{}", c[k])?;
        }
        writeln!(w)?;
    }
    w.flush()?;
    Ok(())
}

/// The JSON summary of a run: the QoIs (with units), the peak |s| of every recorded signal,
/// timing, the record, the excitation, the nominal value of each campaign input, the back end.
pub fn summary_json(
    out: &RunOutput,
    system: &System,
    record: &Record,
    backend: &dyn Backend,
) -> serde_json::Value {
    let s = &system.study;
    let qoi: serde_json::Map<String, serde_json::Value> = s
        .qois
        .iter()
        .zip(&out.qois)
        .map(|(q, v)| (q.column.clone(), serde_json::json!(v)))
        .collect();
    let qoi_info: Vec<serde_json::Value> = s
        .qois
        .iter()
        .zip(&system.qoi_units)
        .map(|(q, unit)| {
            serde_json::json!({
                "column": q.column, "stat": q.stat, "signal": q.signal, "target": q.target,
                "window": q.window, "unit": unit, "label": q.label,
            })
        })
        .collect();
    let peaks: serde_json::Map<String, serde_json::Value> = out
        .series
        .names
        .iter()
        .zip(&out.series.columns)
        .map(|(n, c)| {
            (
                format!("abs_{n}"),
                serde_json::json!(crate::qoi::peak_abs(c)),
            )
        })
        .collect();
    let excitation = system.excitation_for(None);
    serde_json::json!({
        "srths_version": env!("CARGO_PKG_VERSION"),
        "study": { "source": s.source, "title": s.title },
        "qoi": qoi,
        "qoi_info": qoi_info,
        "peaks": peaks,
        "timing": {
            "simulated_s": out.simulated_s,
            "wall_time_s": out.wall_time_s,
            "real_time_factor": out.real_time_factor(),
            "steps": out.series.time.len() - 1,
        },
        "record": {
            "name": record.name,
            "sha256": record.sha256,
            "samples": record.time.len(),
            "pga_m_s2": record.pga(),
        },
        "excitation": excitation,
        "inputs": system
            .inputs
            .iter()
            .map(|i| (i.spec.column.clone(), serde_json::json!(i.nominal)))
            .collect::<serde_json::Map<_, _>>(),
        "backend": backend.describe(),
    })
}
