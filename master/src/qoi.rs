//! Quantities of interest of one hybrid run, from its recorded series, as the study defines
//! them: mean |s|, peak |s| and RMS of a signal, and the tracking metrics J1 to J3 of a
//! (target, measured) pair (docs/model.md section 7), over the whole run or the record only.

use crate::coupling::Series;
use crate::study::{QoiSpec, Stat, Window};
use anyhow::{Result, anyhow, bail};
use srths_numerics::metrics::TrackingMetrics;

/// Mean of |v| (unit of v).
pub fn mean_abs(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).sum::<f64>() / v.len() as f64
}

/// Peak of |v| (unit of v).
pub fn peak_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Root mean square of v (unit of v).
pub fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

/// The QoIs of a run, in `qois` order. `step` is the sampling step (s, for J1 in seconds);
/// `record_samples` the number of leading samples that lie within the record (t <= its end),
/// the [`Window::Record`] window.
pub fn evaluate(
    qois: &[QoiSpec],
    series: &Series,
    step: f64,
    record_samples: usize,
) -> Result<Vec<f64>> {
    if series.time.is_empty() {
        bail!("the run recorded no samples");
    }
    fn window(w: Window, v: &[f64], record_samples: usize) -> &[f64] {
        match w {
            Window::Run => v,
            Window::Record => &v[..record_samples.clamp(1, v.len())],
        }
    }
    // The three tracking metrics of one pair are computed together, once.
    let mut tracking: Vec<((&str, &str, Window), TrackingMetrics)> = Vec::new();
    let mut out = Vec::with_capacity(qois.len());
    for q in qois {
        let s = window(q.window, series.column(&q.signal)?, record_samples);
        let value = match q.stat {
            Stat::MeanAbs => mean_abs(s),
            Stat::PeakAbs => peak_abs(s),
            Stat::Rms => rms(s),
            Stat::J1 | Stat::J2 | Stat::J3 => {
                let target = q.target.as_deref().expect("checked by the study");
                let key = (q.signal.as_str(), target, q.window);
                let t = match tracking.iter().find(|(k, _)| *k == key) {
                    Some((_, t)) => *t,
                    None => {
                        let tg = window(q.window, series.column(target)?, record_samples);
                        let t = TrackingMetrics::compute(s, tg, step)
                            .map_err(|e| anyhow!("{}: tracking metrics: {e}", q.column))?;
                        tracking.push((key, t));
                        t
                    }
                };
                match q.stat {
                    Stat::J1 => t.j1_delay_ms * 1e-3,
                    Stat::J2 => t.j2_rms_error_percent,
                    _ => t.j3_peak_error_percent,
                }
            }
        };
        // A non-finite QoI (a statistic that overflowed, say) is no result.
        if !value.is_finite() {
            bail!(
                "QoI {} ({}) is not finite ({value}): the run gives no result",
                q.column,
                q.label
            );
        }
        out.push(value);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::Loc;

    fn q(column: &str, stat: Stat, signal: &str, target: Option<&str>, window: Window) -> QoiSpec {
        QoiSpec {
            column: column.into(),
            stat,
            signal: signal.into(),
            target: target.map(String::from),
            window,
            label: column.into(),
            at: Loc::cli("test"),
        }
    }

    #[test]
    fn statistics_and_windows() {
        // 60 samples (the tracking metrics need more than 49): 3, -4, 0, 10, then zeros.
        let mut a = vec![0.0; 60];
        a[..4].copy_from_slice(&[3.0, -4.0, 0.0, 10.0]);
        let s = Series {
            names: vec!["a".into(), "b".into()],
            time: (0..60).map(f64::from).collect(),
            columns: vec![a.clone(), a],
        };
        let qs = [
            q("m", Stat::MeanAbs, "a", None, Window::Run),
            q("p", Stat::PeakAbs, "a", None, Window::Record),
            q("r", Stat::Rms, "a", None, Window::Record),
            q("j2", Stat::J2, "b", Some("a"), Window::Run),
        ];
        let v = evaluate(&qs, &s, 1.0, 3).unwrap();
        assert_eq!(v[0], 17.0 / 60.0);
        assert_eq!(v[1], 4.0);
        assert_eq!(v[2], (25.0f64 / 3.0).sqrt());
        assert_eq!(v[3], 0.0);
        let e = evaluate(&[q("x", Stat::Rms, "nope", None, Window::Run)], &s, 1.0, 3).unwrap_err();
        assert!(e.to_string().contains("nope"), "{e}");
    }

    /// Regression (issue 12, item 10): a statistic that overflows was returned as a QoI.
    #[test]
    fn a_non_finite_qoi_is_an_error_naming_it() {
        let s = Series {
            names: vec!["a".into()],
            time: (0..60).map(f64::from).collect(),
            columns: vec![vec![1e200; 60]],
        };
        let ok = q("peak", Stat::PeakAbs, "a", None, Window::Run);
        assert_eq!(
            evaluate(std::slice::from_ref(&ok), &s, 1.0, 60).unwrap(),
            [1e200]
        );
        let e = evaluate(
            &[ok, q("r", Stat::Rms, "a", None, Window::Run)],
            &s,
            1.0,
            60,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("QoI r") && e.contains("not finite (inf)"), "{e}");
    }
}
