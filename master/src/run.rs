//! `srths run`: one deterministic hybrid run at nominal parameters, its time series (CSV) and
//! its summary (JSON).

use crate::backend::Backend;
use crate::coupling::Series;
use crate::excitation::{Excitation, ExcitationSettings};
use crate::hybrid::run_hybrid;
use crate::qoi::RunMetrics;
use crate::record::Record;
use crate::wiring::{NOMINAL_INPUTS, Probe, parameter_values};
use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// A finished run.
pub struct RunOutput {
    /// The recorded signals.
    pub series: Series,
    /// QoIs and tracking metrics.
    pub metrics: RunMetrics,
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

/// Runs the hybrid loop once at nominal inputs, recording `probes` (which must include the
/// target, measured and force signals of [`crate::wiring::CAMPAIGN_PROBES`]).
pub fn nominal_run(
    backend: &dyn Backend,
    excitation: &Excitation,
    probes: &[Probe],
) -> Result<RunOutput> {
    let accel = Arc::new(excitation.accel.clone());
    let mut factory = backend.factory()?;
    let start = Instant::now();
    let series = run_hybrid(
        factory.as_mut(),
        &parameter_values(&NOMINAL_INPUTS),
        &accel,
        excitation.step,
        probes,
    )?;
    let wall_time_s = start.elapsed().as_secs_f64();
    let metrics = RunMetrics::from_series(&series, excitation.step)?;
    Ok(RunOutput {
        series,
        metrics,
        wall_time_s,
        simulated_s: excitation.duration(),
    })
}

/// Writes the series as CSV: `t_s` then one column per probe, values in shortest round-trip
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

/// The JSON summary of a run.
pub fn summary_json(
    out: &RunOutput,
    record: &Record,
    settings: &ExcitationSettings,
    backend: &dyn Backend,
) -> serde_json::Value {
    let peak = |name: &str| {
        out.series
            .column(name)
            .map(|c| c.iter().fold(0.0f64, |m, v| m.max(v.abs())))
            .ok()
    };
    serde_json::json!({
        "srths_version": env!("CARGO_PKG_VERSION"),
        "qoi": {
            "mean_abs_x1_m": out.metrics.qoi_mean_abs_x1,
            "mean_abs_f_N": out.metrics.qoi_mean_abs_f,
        },
        "tracking": {
            "J1_delay_s": out.metrics.j1,
            "J1_delay_ms": out.metrics.j1 * 1e3,
            "J2_rms_error_percent": out.metrics.j2,
            "J3_peak_error_percent": out.metrics.j3,
        },
        "peaks": {
            "abs_a_g_m_s2": peak("a_g_m_s2"),
            "abs_x1_m": out.metrics.peak_abs_x1,
            "abs_x2_m": peak("x2_m"),
            "abs_x3_m": peak("x3_m"),
            "abs_x_m_m": peak("x_m_m"),
            "abs_u_m": peak("u_m"),
            "abs_f_N": out.metrics.peak_abs_f,
            "abs_f_measured_N": peak("f_measured_N"),
        },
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
        "excitation": settings,
        "inputs": crate::wiring::CAMPAIGN_PARAMETERS
            .iter()
            .zip(NOMINAL_INPUTS)
            .map(|(p, v)| (p.column.to_string(), serde_json::json!(v)))
            .collect::<serde_json::Map<_, _>>(),
        "backend": backend.describe(),
    })
}
