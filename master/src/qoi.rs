//! Quantities of interest and tracking metrics of one hybrid run, from its recorded series.

use crate::coupling::Series;
use crate::wiring::{FORCE, MEASURED, TARGET};
use anyhow::{Result, bail};
use fmu_controller::TrackingMetrics;

/// QoIs (MODEL.md section 4) and tracking metrics (section 5) of a run.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct RunMetrics {
    /// Mean over the recorded samples of |x1(t)| (m).
    pub qoi_mean_abs_x1: f64,
    /// Mean over the recorded samples of |f(t)|, the force the damper generates (N).
    pub qoi_mean_abs_f: f64,
    /// J1: the delay of the measured actuator displacement behind the target (s; the benchmark
    /// quotes it in ms).
    pub j1: f64,
    /// J2: normalised RMS tracking error (%).
    pub j2: f64,
    /// J3: normalised peak tracking error (%).
    pub j3: f64,
    /// Peak |x1| (m).
    pub peak_abs_x1: f64,
    /// Peak |f| (N).
    pub peak_abs_f: f64,
}

fn mean_abs(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).sum::<f64>() / v.len() as f64
}

fn peak_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl RunMetrics {
    /// Computes the metrics from a series holding the target, measured and force columns;
    /// `step` is the sampling step (s), used to express J1 in seconds.
    pub fn from_series(series: &Series, step: f64) -> Result<RunMetrics> {
        let x1 = series.column(TARGET)?;
        let xm = series.column(MEASURED)?;
        let f = series.column(FORCE)?;
        if x1.is_empty() {
            bail!("the run recorded no samples");
        }
        let t = TrackingMetrics::compute(xm, x1, step)
            .map_err(|e| anyhow::anyhow!("tracking metrics: {e}"))?;
        Ok(RunMetrics {
            qoi_mean_abs_x1: mean_abs(x1),
            qoi_mean_abs_f: mean_abs(f),
            j1: t.j1_delay_ms * 1e-3,
            j2: t.j2_rms_error_percent,
            j3: t.j3_peak_error_percent,
            peak_abs_x1: peak_abs(x1),
            peak_abs_f: peak_abs(f),
        })
    }
}
