//! Tracking metrics of the RTHS benchmark (docs/model.md section 7), on the measured actuator
//! displacement x_m and the target displacement x_t sampled at the same instants.
//!
//! - J1, delay: the lag that maximises the cross-correlation of x_t(n) and x_m(n + l) over
//!   l = 0..=[`MAX_LAG_SAMPLES`], reported in ms. The cross-correlation is normalised over the
//!   overlapping samples (the correlation coefficient sum x_t x_m / sqrt(sum x_t^2 sum x_m^2) on
//!   n = 0..N-1-l): the raw sum shrinks with the overlap and, for slow signals with a flat peak,
//!   reads a pure 7-sample delay of a 3.6 Hz sine as 3 samples; the coefficient is 1 exactly at
//!   the true lag of a delayed (and scaled) copy;
//! - J2, normalised RMS error: 100 std(x_m - x_t) / std(x_t) (%);
//! - J3, normalised peak error: 100 max|x_m - x_t| / max|x_t| (%);
//!
//! with std the RMS about zero (the benchmark's definition).

/// Largest lag J1 searches (samples; 49 at 4096 Hz is about 12 ms).
pub const MAX_LAG_SAMPLES: usize = 49;

/// J1, J2 and J3 of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingMetrics {
    /// J1, the delay (ms).
    pub j1_delay_ms: f64,
    /// J2, the normalised RMS error (%).
    pub j2_rms_error_percent: f64,
    /// J3, the normalised peak error (%).
    pub j3_peak_error_percent: f64,
}

fn check(measured: &[f64], target: &[f64]) -> Result<(), String> {
    if measured.len() != target.len() {
        return Err(format!(
            "metrics: measured has {} samples, target {}",
            measured.len(),
            target.len()
        ));
    }
    if target.len() <= MAX_LAG_SAMPLES {
        return Err(format!(
            "metrics: need more than {MAX_LAG_SAMPLES} samples, got {}",
            target.len()
        ));
    }
    if measured.iter().chain(target).any(|v| !v.is_finite()) {
        return Err("metrics: non-finite sample".into());
    }
    if target.iter().all(|&v| v == 0.0) {
        return Err("metrics: the target is identically zero".into());
    }
    Ok(())
}

fn rms(x: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = x.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    (sum / n as f64).sqrt()
}

fn peak(x: impl Iterator<Item = f64>) -> f64 {
    x.fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// J1 (ms): the lag l in 0..=49 samples maximising the correlation coefficient of x_t(n) and
/// x_m(n + l) over their overlap (module docs), times the sample step `dt` (s).
pub fn j1_delay_ms(measured: &[f64], target: &[f64], dt: f64) -> Result<f64, String> {
    check(measured, target)?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(format!("metrics: dt must be positive and finite, got {dt}"));
    }
    let n = target.len();
    let correlation = |lag: usize| -> f64 {
        let (mut tm, mut tt, mut mm) = (0.0, 0.0, 0.0);
        for (t, m) in target[..n - lag].iter().zip(&measured[lag..]) {
            tm += t * m;
            tt += t * t;
            mm += m * m;
        }
        if tt > 0.0 && mm > 0.0 {
            tm / (tt * mm).sqrt()
        } else {
            0.0
        }
    };
    let mut best = (0, correlation(0));
    for lag in 1..=MAX_LAG_SAMPLES {
        let c = correlation(lag);
        if c > best.1 {
            best = (lag, c);
        }
    }
    Ok(best.0 as f64 * dt * 1000.0)
}

/// J2 (%): 100 RMS(x_m - x_t) / RMS(x_t).
pub fn j2_rms_error_percent(measured: &[f64], target: &[f64]) -> Result<f64, String> {
    check(measured, target)?;
    let err = rms(measured.iter().zip(target).map(|(m, t)| m - t));
    Ok(100.0 * err / rms(target.iter().copied()))
}

/// J3 (%): 100 max|x_m - x_t| / max|x_t|.
pub fn j3_peak_error_percent(measured: &[f64], target: &[f64]) -> Result<f64, String> {
    check(measured, target)?;
    let err = peak(measured.iter().zip(target).map(|(m, t)| m - t));
    Ok(100.0 * err / peak(target.iter().copied()))
}

impl TrackingMetrics {
    /// All three metrics for samples `dt` seconds apart.
    pub fn compute(measured: &[f64], target: &[f64], dt: f64) -> Result<Self, String> {
        Ok(TrackingMetrics {
            j1_delay_ms: j1_delay_ms(measured, target, dt)?,
            j2_rms_error_percent: j2_rms_error_percent(measured, target)?,
            j3_peak_error_percent: j3_peak_error_percent(measured, target)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1.0 / 4096.0;

    fn sine(n: usize, shift: usize, amplitude: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = (i as f64 - shift as f64) * DT;
                amplitude * (2.0 * std::f64::consts::PI * 3.6 * t).sin()
            })
            .collect()
    }

    #[test]
    fn delayed_copy_has_its_delay_and_known_errors() {
        let target = sine(8192, 0, 0.003);
        let measured = sine(8192, 7, 0.003);
        let m = TrackingMetrics::compute(&measured, &target, DT).unwrap();
        assert!((m.j1_delay_ms - 7.0 * DT * 1000.0).abs() < 1e-12, "{m:?}");
        // A pure phase lag phi of a sine: RMS error ratio = 2 sin(phi / 2).
        let phi = 2.0 * std::f64::consts::PI * 3.6 * 7.0 * DT;
        let expected = 100.0 * 2.0 * (phi / 2.0).sin();
        assert!(
            (m.j2_rms_error_percent - expected).abs() < 0.01 * expected,
            "{m:?}"
        );
        assert!(
            (m.j3_peak_error_percent - expected).abs() < 0.01 * expected,
            "{m:?}"
        );
    }

    #[test]
    fn scaled_copy_has_no_delay() {
        let target = sine(4096, 0, 0.003);
        let measured: Vec<f64> = target.iter().map(|t| 0.95 * t).collect();
        let m = TrackingMetrics::compute(&measured, &target, DT).unwrap();
        assert_eq!(m.j1_delay_ms, 0.0);
        assert!((m.j2_rms_error_percent - 5.0).abs() < 1e-9);
        assert!((m.j3_peak_error_percent - 5.0).abs() < 1e-9);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(j2_rms_error_percent(&[0.0; 100], &[1.0; 99]).is_err());
        assert!(j2_rms_error_percent(&[0.0; 100], &[0.0; 100]).is_err());
        assert!(j1_delay_ms(&[0.0; 100], &[1.0; 100], 0.0).is_err());
    }
}
