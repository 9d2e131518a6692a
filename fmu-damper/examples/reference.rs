//! In-process reference run of the damper for the interoperability tests (tests/interop):
//! [`fmu_damper::Damper`] with the nominal parameters (plain Rust, no FMI; load-cell noise on
//! with the nominal seed, as the FMU's start values), stepped as an FMI 2.0 master steps the
//! damper FMU (master order and CSV formats: tests/interop/reference_runner.rs).
//!
//! Usage: `damper_reference <input.csv> <output.csv>`; input columns t (s), u (m, the actuator
//! command); output columns t, x_m (m), v_m (m/s), f (N), f_measured (N), voltage (V), w (1),
//! mapped to the crate's accessors as in the FMU (fmu-damper/src/fmu.rs, `calculate`).

use std::process::ExitCode;

use fmu_damper::{Damper, DamperParams};

#[path = "../../tests/interop/reference_runner.rs"]
mod reference_runner;
use reference_runner::{Subject, Value};

impl Subject<1, 6> for Damper {
    const INPUTS: [&'static str; 1] = ["u"];
    const OUTPUTS: [&'static str; 6] = ["x_m", "v_m", "f", "f_measured", "voltage", "w"];

    fn step(&mut self, [u]: [f64; 1], h: f64) -> Result<(), String> {
        Damper::step(self, u, h)
    }

    fn outputs(&self, _inputs: [f64; 1]) -> [Value; 6] {
        [
            self.displacement(),
            self.velocity(),
            self.force(),
            self.measured_force(),
            self.voltage(),
            self.dahl_state(),
        ]
        .map(Value::Real)
    }
}

fn main() -> ExitCode {
    reference_runner::main(|| Damper::new(&DamperParams::NOMINAL))
}
