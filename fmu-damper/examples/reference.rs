//! In-process reference run of the damper for the interoperability tests (tests/interop):
//! [`fmu_damper::Damper`] with the nominal parameters (plain Rust, no FMI; load-cell noise on
//! with the nominal seed, as the FMU's start values), stepped as an FMI 2.0 master steps the
//! damper FMU (master order and CSV formats: tests/reference-runner).
//!
//! Usage: `damper_reference <input.csv> <output.csv>`; input columns t (s), u (m, the actuator
//! command); output columns t, x_m (m), v_m (m/s), f (N), f_measured (N), voltage (V), w (1),
//! mapped to the crate's accessors as in the FMU (fmu-damper/src/fmu.rs, `calculate`).

use std::process::ExitCode;

use fmu_damper::{Damper, DamperParams};

use srths_reference_runner::{Subject, Value};

/// The model as the runner's subject (a local type: the trait and Damper are both foreign).
struct Reference(Damper);

impl Subject<1, 6> for Reference {
    const INPUTS: [&'static str; 1] = ["u"];
    const OUTPUTS: [&'static str; 6] = ["x_m", "v_m", "f", "f_measured", "voltage", "w"];

    fn step(&mut self, [u]: [f64; 1], h: f64) -> Result<(), String> {
        self.0.step(u, h)
    }

    fn outputs(&self, _inputs: [f64; 1]) -> [Value; 6] {
        [
            self.0.displacement(),
            self.0.velocity(),
            self.0.force(),
            self.0.measured_force(),
            self.0.voltage(),
            self.0.dahl_state(),
        ]
        .map(Value::Real)
    }
}

fn main() -> ExitCode {
    srths_reference_runner::run(|| Damper::new(&DamperParams::NOMINAL).map(Reference))
}
