//! The ground motion as an FMI 2.0 Co-Simulation model: its variable table (the single source of
//! the model description) and the [`Model`](srths_fmi::Model) implementation.
//!
//! The record is read at initialisation (fmi2ExitInitializationMode), from the built-in El
//! Centro 1940 N-S, a file in the FMU's `resources/` folder or an absolute path, by the reader
//! of `srths-record`; a file that cannot be read or parsed fails the initialisation with
//! fmi2Error and a message naming the file and the line. The samples are
//! [`GroundMotion::at`](srths_record::GroundMotion::at) of the time since the first
//! communication point, the same function the master's excitation samples, so both give the
//! same a_g bit for bit.

use std::path::{Component, Path, PathBuf};

use serde::{Deserialize, Serialize};
use srths_fmi::{Messages, Model, ModelInfo, Range, Values, Variable};
use srths_record::record::BUILT_IN_RECORD;
use srths_record::{AccelUnit, GroundMotion, Record, RecordFormat};

/// Largest scale factor on the record (100 times the record: beyond any physical ground motion).
const MAX_INTENSITY: f64 = 100.0;
/// Longest tail or cut (s): a run of the master's longest excitation,
/// [`srths_record::excitation::MAX_SAMPLES`] steps at 4096 Hz (32,768 s).
const MAX_SECONDS: f64 = srths_record::excitation::MAX_SAMPLES as f64 * srths_numerics::SIM_STEP;

srths_fmi::variables! {
    /// The record played: the built-in one, a file in `resources/` or an absolute path.
    pub RECORD = string_parameter("record", BUILT_IN_RECORD,
        "Record played: builtin:elcentro_1940_ns (El Centro 1940 N-S, in g), a file name in the \
         FMU's resources/ folder (resources/elcentro_1940_ns.txt is the same record), or an absolute \
         path; two-column text (time s, acceleration) or PEER NGA .AT2");
    /// The file format of the record.
    pub FORMAT = string_parameter("format", "auto",
        "Record format: auto (.at2 is PEER NGA, anything else two-column text), text or at2");
    /// The acceleration unit of a text record.
    pub UNITS = string_parameter("units", "g",
        "Acceleration unit of a text record: g (9.80665 m/s^2), m/s2 or cm/s2 (AT2 files are in g)");
    /// The acceleration column of a text record.
    // At least 1 (column 0 is the time); written as an interval so that the model description
    // states min="1" whatever the layer writes for Range::Positive.
    pub COLUMN = integer_parameter("column", 1, Range::Between(1.0, i32::MAX as f64),
        "0-based column of the acceleration in a text record (column 0 is the time, s)");
    /// Scale factor on the record.
    pub INTENSITY = parameter("intensity", 1.0, None, Range::Between(0.0, MAX_INTENSITY),
        "Scale factor on the record, dimensionless (0.4: the benchmark's 40 %)");
    /// The zero tail after the record (s).
    pub TAIL = parameter("tail", 0.0, Some("s"), Range::Between(0.0, MAX_SECONDS),
        "Zeros after the record's last sample, s (the master's excitation.tail)");
    /// The cut of the record (s), 0 for the whole record.
    pub DURATION = parameter("duration", 0.0, Some("s"), Range::Between(0.0, MAX_SECONDS),
        "Use only the first seconds of the record, s; 0: the whole record (the master's \
         excitation.duration)");
    /// Time of the last record sample played (s).
    pub RECORD_END = calculated_parameter("record_end", Some("s"),
        "Time of the last record sample played, where the zero tail begins, s");
    /// End of the zero tail (s): the stop time of a run over the whole record.
    pub END_TIME = calculated_parameter("end_time", Some("s"),
        "End of the zero tail, record_end + tail, s after the first communication point: the stop \
         time of a run over the whole record");
    /// Peak |a_g| of the scaled record (m/s^2).
    pub PGA = calculated_parameter("pga", Some("m/s2"),
        "Peak ground acceleration of the played record, intensity included, m/s^2");
    /// The ground acceleration (m/s^2).
    pub A_G = output("a_g", Some("m/s2"), [],
        "Ground acceleration at the current communication point, m/s^2");
}

/// How the time since the first communication point is counted.
#[derive(Clone, Debug, Serialize, Deserialize)]
enum Clock {
    /// Before the first step: t = 0.
    Start,
    /// `n` equal steps of `h` seconds so far: t = n h, as the master's k * step.
    Fixed { n: u64, h: f64 },
    /// Steps of different lengths: their sum (s).
    Variable { t: f64 },
}

impl Clock {
    fn time(&self) -> f64 {
        match *self {
            Clock::Start => 0.0,
            Clock::Fixed { n, h } => n as f64 * h,
            Clock::Variable { t } => t,
        }
    }

    fn advance(&mut self, h: f64) {
        *self = match *self {
            Clock::Start => Clock::Fixed { n: 1, h },
            Clock::Fixed { n, h: h0 } if h == h0 => Clock::Fixed { n: n + 1, h },
            ref c => Clock::Variable { t: c.time() + h },
        };
    }
}

/// One instance: the record as played and the time since the first communication point.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GroundMotionFmu {
    motion: GroundMotion,
    pga: f64,
    clock: Clock,
}

/// Where the `record` parameter points: the built-in record or a file.
fn record_path(record: &str, resources: Option<&Path>) -> Result<Option<PathBuf>, String> {
    if record == BUILT_IN_RECORD {
        return Ok(None);
    }
    if record.starts_with("builtin:") {
        return Err(format!(
            "parameter 'record': unknown built-in record {record:?} (the built-in record is \
             {BUILT_IN_RECORD:?})"
        ));
    }
    let path = Path::new(record);
    if path.is_absolute() {
        return Ok(Some(path.to_path_buf()));
    }
    if record.is_empty() || !path.components().all(|c| matches!(c, Component::Normal(_))) {
        return Err(format!(
            "parameter 'record': {record:?} is neither {BUILT_IN_RECORD:?}, an absolute path nor \
             a file name inside the FMU's resources/ folder (no '..')"
        ));
    }
    match resources {
        Some(dir) => Ok(Some(dir.join(path))),
        None => Err(format!(
            "parameter 'record': {record:?} names a file in the FMU's resources/ folder, but the \
             host passed no local file: resource location"
        )),
    }
}

/// The record the parameters name, read with the master's reader.
fn read_record(values: &Values, resources: Option<&Path>) -> Result<Record, String> {
    let format = values.string(FORMAT);
    let format = RecordFormat::from_label(format).ok_or_else(|| {
        let all: Vec<_> = RecordFormat::ALL.iter().map(|f| f.label()).collect();
        format!("parameter 'format': {format:?} is not one of {all:?}")
    })?;
    let units = values.string(UNITS);
    let units = AccelUnit::from_label(units).ok_or_else(|| {
        let all: Vec<_> = AccelUnit::ALL.iter().map(|u| u.label()).collect();
        format!("parameter 'units': {units:?} is not one of {all:?}")
    })?;
    let column = values.integer(COLUMN) as usize;
    match record_path(values.string(RECORD), resources)? {
        None => Ok(Record::default_record()),
        Some(path) => Record::read(&path, format, units, column).map_err(|e| format!("{e:#}")),
    }
}

impl Model for GroundMotionFmu {
    const INFO: ModelInfo = ModelInfo {
        model_name: "srths.GroundMotion",
        model_identifier: "srths_ground_motion",
        description: "Ground motion of the srths hybrid model: a record (El Centro 1940 N-S by \
                      default) scaled, cut, extended by a zero tail and interpolated linearly, \
                      as a_g in m/s^2",
        version: env!("CARGO_PKG_VERSION"),
        documentation: include_str!("../doc/index.html"),
        default_step: srths_numerics::SIM_STEP,
    };

    const VARIABLES: &'static [Variable] = VARIABLES;

    fn initialize(values: &Values, msg: &mut Messages) -> Result<Self, String> {
        Self::initialize_with_resources(values, None, msg)
    }

    fn initialize_with_resources(
        values: &Values,
        resources: Option<&Path>,
        msg: &mut Messages,
    ) -> Result<Self, String> {
        let record = read_record(values, resources)?;
        let duration = values.real(DURATION);
        let motion = GroundMotion::new(
            &record,
            values.real(INTENSITY),
            values.real(TAIL),
            (duration > 0.0).then_some(duration),
        )
        .map_err(|e| format!("{e:#}"))?;
        let pga = values.real(INTENSITY) * record.pga();
        msg.event(format!(
            "record {} ({} samples, sha256 {}): played to {} s, zero tail to {} s",
            record.name,
            record.time.len(),
            record.sha256,
            motion.record_end(),
            motion.end()
        ));
        Ok(GroundMotionFmu {
            motion,
            pga,
            clock: Clock::Start,
        })
    }

    fn calculate(&self, values: &mut Values) {
        values.set_real(RECORD_END, self.motion.record_end());
        values.set_real(END_TIME, self.motion.end());
        values.set_real(PGA, self.pga);
        values.set_real(A_G, self.motion.at(self.clock.time()));
    }

    fn do_step(
        &mut self,
        _values: &Values,
        _t: f64,
        h: f64,
        _msg: &mut Messages,
    ) -> Result<(), String> {
        self.clock.advance(h);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variable_table_and_committed_model_description_agree() {
        srths_fmi::description::assert_model_consistent::<GroundMotionFmu>(env!(
            "CARGO_MANIFEST_DIR"
        ));
    }

    #[test]
    fn a_fixed_step_is_counted_as_the_master_counts_it() {
        // 244140 ns, libcosim's step: n h differs from a running sum of h.
        let h = 244_140e-9;
        let mut c = Clock::Start;
        let mut sum = 0.0;
        for _ in 0..100_000 {
            c.advance(h);
            sum += h;
        }
        assert_eq!(c.time(), 100_000.0 * h);
        assert_ne!(sum, 100_000.0 * h);
        c.advance(h / 2.0);
        assert_eq!(c.time(), 100_000.0 * h + h / 2.0);
    }

    #[test]
    fn record_names_resolve_inside_resources_only() {
        let res = Path::new("/fmu/resources");
        assert_eq!(record_path(BUILT_IN_RECORD, None), Ok(None));
        assert_eq!(record_path("a.AT2", Some(res)), Ok(Some(res.join("a.AT2"))));
        assert_eq!(
            record_path("/data/b.txt", None),
            Ok(Some(PathBuf::from("/data/b.txt")))
        );
        for bad in ["", "../x.txt", "builtin:kobe"] {
            let e = record_path(bad, Some(res)).unwrap_err();
            assert!(e.contains("parameter 'record'"), "{e}");
        }
        assert!(
            record_path("a.txt", None)
                .unwrap_err()
                .contains("resource location")
        );
    }
}
