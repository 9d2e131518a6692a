//! The excitation of a hybrid run: a record scaled by an intensity, extended by a zero tail and
//! interpolated linearly (docs/model.md sections 5 to 7). [`GroundMotion`] gives a_g at any time
//! (the ground-motion FMU samples it at its communication points); [`Excitation`] samples it at
//! k * step for a whole run (the master). Both evaluate the one interpolation
//! [`GroundMotion::at`], so that they agree bit for bit.

use crate::record::Record;
use anyhow::{Result, bail};

/// Most samples of an [`Excitation`]: 2^27 = 134,217,728, 9.1 h of simulated time at the 4096 Hz
/// step. The estimate behind it: a run holds the excitation twice (8 bytes a sample each: the
/// samples and the copy the ground-motion unit plays) and its recorded series (8 bytes a sample
/// for the time and for each signal; the paper's study records 9), about 90 bytes a sample in
/// all, so 11 GiB at the bound, within the 24 GiB of the project's machines. A longer run is
/// refused, naming the input that makes it long, before anything is allocated; so is one whose
/// excitation alone would not fit in the memory available now ([`available_memory`]).
pub const MAX_SAMPLES: usize = 1 << 27;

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

/// The record as played: scaled by the intensity, cut at the duration, extended by the zero
/// tail; a_g at any time by linear interpolation between its knots.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GroundMotion {
    /// Knot times (s), strictly increasing from 0.
    time: Vec<f64>,
    /// a_g at each knot (m/s^2).
    accel: Vec<f64>,
    /// Time of the last record sample used, where the zero tail begins (s).
    record_end: f64,
    /// The tail (s).
    tail: f64,
}

impl GroundMotion {
    /// The record (cut at `max_duration` seconds if given) times `intensity`, followed by zeros
    /// from one record interval after its last sample up to `tail` seconds after it (as
    /// appending zero samples at the record's rate does). The errors name the setting, or the
    /// record and line of a sample that the intensity takes beyond the range of f64.
    pub fn new(
        record: &Record,
        intensity: f64,
        tail: f64,
        max_duration: Option<f64>,
    ) -> Result<GroundMotion> {
        if !(intensity.is_finite() && intensity >= 0.0) {
            bail!("intensity must be finite and >= 0, got {intensity}");
        }
        if !(tail.is_finite() && tail >= 0.0) {
            bail!("tail must be finite and >= 0 s, got {tail}");
        }
        let mut keep = record.time.len();
        if let Some(cap) = max_duration {
            if !(cap.is_finite() && cap > 0.0) {
                bail!("max_duration must be finite and > 0 s, got {cap}");
            }
            keep = record.time.partition_point(|&t| t <= cap).max(2);
        }
        let mut time = record.time[..keep].to_vec();
        let mut accel = Vec::with_capacity(keep + 2);
        for (k, a) in record.accel[..keep].iter().enumerate() {
            let scaled = a * intensity;
            if !scaled.is_finite() {
                bail!(
                    "record {}, line {}: acceleration {a} m/s^2 times the intensity {intensity} \
                     is beyond the range of f64",
                    record.name,
                    record.lines.get(k).copied().unwrap_or(0)
                );
            }
            accel.push(scaled);
        }
        let n = time.len();
        let end = time[n - 1];
        if !(end + tail).is_finite() {
            bail!("the record end {end} s plus the tail {tail} s is beyond the range of f64");
        }
        if tail > 0.0 {
            let dt_last = time[n - 1] - time[n - 2];
            if dt_last < tail {
                time.push(end + dt_last);
                accel.push(0.0);
            }
            time.push(end + tail);
            accel.push(0.0);
        }
        Ok(GroundMotion {
            time,
            accel,
            record_end: end,
            tail,
        })
    }

    /// Time of the last record sample used, where the zero tail begins (s).
    pub fn record_end(&self) -> f64 {
        self.record_end
    }

    /// The end of the zero tail: record end + tail (s).
    pub fn end(&self) -> f64 {
        self.record_end + self.tail
    }

    /// a_g at time `t` (s; m/s^2): linear between the two knots around `t`, the first value
    /// before 0 and the last one after [`GroundMotion::end`].
    pub fn at(&self, t: f64) -> f64 {
        // The interval [time[j], time[j + 1]] with j the number of inner knots at or before t.
        let n = self.time.len();
        let j = self.time[1..n - 1].partition_point(|&x| x <= t);
        let (t0, t1) = (self.time[j], self.time[j + 1]);
        let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        self.accel[j] + w * (self.accel[j + 1] - self.accel[j])
    }
}

/// Memory available to a new allocation now (bytes): `MemAvailable` of /proc/meminfo, `None`
/// where it cannot be read.
pub fn available_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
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

    /// Builds the excitation: [`GroundMotion::new`] sampled at k * step for k * step <= record
    /// end + tail. A run of more than [`MAX_SAMPLES`] samples, or whose samples would not fit
    /// in the available memory, is refused with the record, the tail and the step named.
    pub fn new(record: &Record, s: &ExcitationSettings) -> Result<Excitation> {
        let motion = GroundMotion::new(record, s.intensity, s.tail, s.max_duration)?;
        if !(s.step.is_finite() && s.step > 0.0) {
            bail!("step must be finite and > 0 s, got {}", s.step);
        }
        let end = motion.record_end();
        let steps = (motion.end() / s.step * (1.0 + 1e-12)).floor();
        let too_long = |why: String| -> anyhow::Error {
            // Counts and times in plain digits up to 1e15, else in scientific notation.
            let num = |x: f64| {
                if x < 1e15 {
                    format!("{x}")
                } else {
                    format!("{x:.3e}")
                }
            };
            let samples = |t: f64| num((t / s.step).floor() + 1.0);
            let culprit = if s.tail > end {
                format!("the tail excitation.tail = {} s is too long", num(s.tail))
            } else {
                format!(
                    "the record {} ({} s) is too long: cut it with excitation.duration",
                    record.name,
                    num(end)
                )
            };
            anyhow::anyhow!(
                "{culprit}: the run (record {} s + tail {} s) would have {} samples at the step \
                 {} s, {why}",
                num(end),
                num(s.tail),
                samples(motion.end()),
                s.step,
            )
        };
        // n_steps + 1 samples; the comparison is in f64, so that no count overflows.
        if steps + 1.0 > MAX_SAMPLES as f64 {
            return Err(too_long(format!(
                "more than the bound of {MAX_SAMPLES} (srths_record::MAX_SAMPLES)"
            )));
        }
        let n_steps = steps as usize;
        let bytes = 16 * (n_steps as u64 + 1);
        if let Some(free) = available_memory()
            && bytes > free
        {
            return Err(too_long(format!(
                "{} MiB for the excitation alone, with {} MiB of memory available",
                bytes >> 20,
                free >> 20
            )));
        }
        let accel = (0..=n_steps)
            .map(|k| motion.at(k as f64 * s.step))
            .collect();
        Ok(Excitation {
            step: s.step,
            accel,
            record_end: end,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{AccelUnit, parse_text};

    /// The paper's settings: 40 %, a 10 s tail, the 4096 Hz step.
    fn paper() -> ExcitationSettings {
        ExcitationSettings {
            intensity: 0.4,
            tail: 10.0,
            max_duration: None,
            step: 1.0 / 4096.0,
        }
    }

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
        let e = Excitation::new(&r, &paper()).unwrap();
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
            ..paper()
        };
        let e = Excitation::new(&r, &s).unwrap();
        assert_eq!(e.n_steps(), 10240);
        // The record ends at 2 s (sample 100 at 0.02 s): samples 0..=8192 lie within it.
        assert_eq!((e.record_end, e.record_samples()), (2.0, 8193));
        let bad = ExcitationSettings {
            intensity: -1.0,
            ..paper()
        };
        let e = Excitation::new(&r, &bad).unwrap_err().to_string();
        assert!(e.contains("intensity"), "{e}");
    }
    fn at(intensity: f64, tail: f64) -> ExcitationSettings {
        ExcitationSettings {
            intensity,
            tail,
            max_duration: None,
            step: 1.0 / 4096.0,
        }
    }

    // Issue 12 item 7: a run beyond the sample bound is refused, naming what makes it long,
    // instead of aborting on the allocation.
    #[test]
    fn absurd_lengths_are_refused_naming_the_input() {
        let long = parse_text("long.txt", "0 0\n1e9 0\n", AccelUnit::G, 1).unwrap();
        let e = Excitation::new(&long, &at(1.0, 0.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("long.txt") && e.contains("samples"), "{e}");
        let e = Excitation::new(&ramp(), &at(1.0, 1e9))
            .unwrap_err()
            .to_string();
        assert!(e.contains("tail") && e.contains("samples"), "{e}");
        let at2 = "h\nh\nh\nNPTS= 3, DT= 1e300 SEC\n0 .1 0\n";
        let wide = crate::record::parse_at2("wide.AT2", at2).unwrap();
        let e = Excitation::new(&wide, &at(1.0, 0.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("wide.AT2") && e.contains("samples"), "{e}");
    }

    // Issue 12 item 14: an intensity that overflows a sample names the record and its line.
    #[test]
    fn overflowing_intensity_names_record_and_line() {
        let r = parse_text("big.txt", "0 0\n0.02 1e300\n", AccelUnit::MPerS2, 1).unwrap();
        let e = Excitation::new(&r, &at(1e10, 0.0)).unwrap_err().to_string();
        assert!(e.contains("big.txt") && e.contains("line 2"), "{e}");
    }
}
