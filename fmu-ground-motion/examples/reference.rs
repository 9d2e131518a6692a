//! In-process reference run of the ground motion for the interoperability tests
//! (tests/interop): [`srths_record::GroundMotion`] of the built-in record at the FMU's start
//! values (intensity 1, no tail, the whole record), plain Rust, no FMI, read at the time the
//! steps reach (master order and CSV formats: tests/reference-runner).
//!
//! Usage: `ground_motion_reference <input.csv> <output.csv>`; input column t (s) only (the FMU
//! has no inputs); output columns t, a_g (m/s^2).

use std::process::ExitCode;

use srths_record::{GroundMotion, Record};
use srths_reference_runner::{Subject, Value};

/// The ground motion and the number and size of the steps taken (n equal steps of h reach
/// n h, as the FMU and the master count time).
struct Reference {
    motion: GroundMotion,
    steps: u64,
    h: f64,
    /// The time reached when the steps were not all equal (their running sum).
    uneven: Option<f64>,
}

impl Reference {
    fn time(&self) -> f64 {
        self.uneven.unwrap_or(self.steps as f64 * self.h)
    }
}

impl Subject<0, 1> for Reference {
    const INPUTS: [&'static str; 0] = [];
    const OUTPUTS: [&'static str; 1] = ["a_g"];

    fn step(&mut self, _: [f64; 0], h: f64) -> Result<(), String> {
        if self.steps > 0 && h != self.h && self.uneven.is_none() {
            self.uneven = Some(self.time());
        }
        if let Some(t) = &mut self.uneven {
            *t += h;
        }
        self.h = h;
        self.steps += 1;
        Ok(())
    }

    fn outputs(&self, _: [f64; 0]) -> [Value; 1] {
        [Value::Real(self.motion.at(self.time()))]
    }
}

fn main() -> ExitCode {
    srths_reference_runner::run(|| {
        let motion = GroundMotion::new(&Record::default_record(), 1.0, 0.0, None)
            .map_err(|e| format!("{e:#}"))?;
        Ok(Reference {
            motion,
            steps: 0,
            h: 0.0,
            uneven: None,
        })
    })
}
