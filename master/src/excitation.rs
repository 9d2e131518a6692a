//! The excitation of a hybrid run: a record scaled by an intensity, extended by a zero tail and
//! interpolated linearly to the simulation rate (docs/model.md sections 5 to 7).

use crate::record::Record;
use anyhow::{Result, bail};

/// How a record becomes the ground acceleration fed to the structure.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ExcitationSettings {
    /// Scale factor on the record (1): 0.4 is the benchmark's 40 % intensity.
    pub intensity: f64,
    /// Length of the zero tail appended after the record's last sample (s).
    pub tail: f64,
    /// Cap on the record length used (s), `None` for the whole record (tests use a few seconds).
    pub max_duration: Option<f64>,
    /// Simulation / communication step (s).
    pub step: f64,
}

impl Default for ExcitationSettings {
    fn default() -> Self {
        ExcitationSettings {
            intensity: 0.4,
            tail: 10.0,
            max_duration: None,
            step: srths_numerics::SIM_STEP,
        }
    }
}

/// Ground acceleration a_g(t_k) at t_k = k * step, k = 0..=n_steps (m/s^2).
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// Step between samples (s).
    pub step: f64,
    /// Samples a_g(k * step), k = 0..=n_steps (m/s^2).
    pub accel: Vec<f64>,
    /// Time of the last record sample used, where the zero tail begins (s).
    pub record_end: f64,
}

impl Excitation {
    /// Number of communication steps of the run (one less than the number of samples).
    pub fn n_steps(&self) -> usize {
        self.accel.len() - 1
    }

    /// Simulated time of the run (s).
    pub fn duration(&self) -> f64 {
        self.n_steps() as f64 * self.step
    }

    /// Number of leading samples within the record, t_k = k step <= [`Excitation::record_end`]
    /// (the QoI window `record`).
    pub fn record_samples(&self) -> usize {
        ((self.record_end / self.step * (1.0 + 1e-12)).floor() as usize + 1).min(self.accel.len())
    }

    /// Builds the excitation: the record (cut at `max_duration` if given) times `intensity`,
    /// followed by zeros from one record interval after its last sample up to `tail` seconds
    /// after it (as appending zero samples at the record's rate does), sampled by linear
    /// interpolation at k * step for k * step <= record end + tail.
    pub fn new(record: &Record, s: &ExcitationSettings) -> Result<Excitation> {
        if !(s.intensity.is_finite() && s.intensity >= 0.0) {
            bail!("intensity must be finite and >= 0, got {}", s.intensity);
        }
        if !(s.tail.is_finite() && s.tail >= 0.0) {
            bail!("tail must be finite and >= 0 s, got {}", s.tail);
        }
        if !(s.step.is_finite() && s.step > 0.0) {
            bail!("step must be finite and > 0 s, got {}", s.step);
        }
        let mut time = record.time.clone();
        let mut accel: Vec<f64> = record.accel.iter().map(|a| a * s.intensity).collect();
        if let Some(cap) = s.max_duration {
            if !(cap.is_finite() && cap > 0.0) {
                bail!("max_duration must be finite and > 0 s, got {cap}");
            }
            let keep = time.partition_point(|&t| t <= cap).max(2);
            time.truncate(keep);
            accel.truncate(keep);
        }
        let n = time.len();
        let end = time[n - 1];
        if s.tail > 0.0 {
            let dt_last = time[n - 1] - time[n - 2];
            if dt_last < s.tail {
                time.push(end + dt_last);
                accel.push(0.0);
            }
            time.push(end + s.tail);
            accel.push(0.0);
        }
        let total = end + s.tail;
        let n_steps = (total / s.step * (1.0 + 1e-12)).floor() as usize;
        let mut out = Vec::with_capacity(n_steps + 1);
        let mut j = 0;
        for k in 0..=n_steps {
            let t = k as f64 * s.step;
            while j + 2 < time.len() && time[j + 1] <= t {
                j += 1;
            }
            let (t0, t1) = (time[j], time[j + 1]);
            let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
            out.push(accel[j] + w * (accel[j + 1] - accel[j]));
        }
        Ok(Excitation {
            step: s.step,
            accel: out,
            record_end: end,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{AccelUnit, parse_text};

    fn ramp() -> Record {
        parse_text("ramp", "0 0\n0.02 1\n0.04 -1\n", AccelUnit::MPerS2, 1).unwrap()
    }

    #[test]
    fn linear_interpolation_scaling_and_tail() {
        let s = ExcitationSettings {
            intensity: 0.5,
            tail: 0.1,
            max_duration: None,
            step: 0.005,
        };
        let e = Excitation::new(&ramp(), &s).unwrap();
        // 0.04 s of record + 0.1 s of tail at 5 ms: 28 steps.
        assert_eq!(e.n_steps(), 28);
        let want = [
            0.0, 0.125, 0.25, 0.375, 0.5, 0.25, 0.0, -0.25, -0.5, -0.375, -0.25,
        ];
        for (k, w) in want.iter().enumerate() {
            assert!(
                (e.accel[k] - w).abs() < 1e-15,
                "k {k}: {} vs {w}",
                e.accel[k]
            );
        }
        // The tail: the last record sample ramps to zero over one record interval, then zeros.
        assert!(e.accel[12] == 0.0 && e.accel[28] == 0.0);
    }

    #[test]
    fn default_settings_on_the_built_in_record() {
        let r = Record::default_record();
        let e = Excitation::new(&r, &ExcitationSettings::default()).unwrap();
        assert_eq!(
            e.n_steps(),
            ((3994.0 * 0.02 + 10.0) * 4096.0_f64).floor() as usize
        );
        let peak = e.accel.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        assert!(peak <= 0.4 * r.pga() + 1e-12 && peak > 0.39 * r.pga());
        // t = 1 s lies on both grids (record sample 50, simulation step 4096).
        assert!((e.accel[4096] - 0.4 * r.accel[50]).abs() < 1e-12);
    }

    #[test]
    fn max_duration_cuts_and_bad_settings_are_named() {
        let r = Record::default_record();
        let s = ExcitationSettings {
            max_duration: Some(2.0),
            tail: 0.5,
            ..Default::default()
        };
        let e = Excitation::new(&r, &s).unwrap();
        assert_eq!(e.n_steps(), 10240);
        // The record ends at 2 s (sample 100 at 0.02 s): samples 0..=8192 lie within it.
        assert_eq!((e.record_end, e.record_samples()), (2.0, 8193));
        let bad = ExcitationSettings {
            intensity: -1.0,
            ..Default::default()
        };
        let e = Excitation::new(&r, &bad).unwrap_err().to_string();
        assert!(e.contains("intensity"), "{e}");
    }
}
