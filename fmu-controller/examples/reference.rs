//! In-process reference run of the controller for the interoperability tests (tests/interop):
//! [`fmu_controller::Controller`] with the nominal parameters (plain Rust, no FMI), stepped as
//! an FMI 2.0 master steps the controller FMU (master order and CSV formats: tests/interop/
//! reference_runner.rs).
//!
//! Usage: `controller_reference <input.csv> <output.csv>`; input columns t (s), x_ref (m),
//! x_meas (m); output columns t, u (m), r_hat (m), x_hat (m), solver_failures (Integer),
//! constraint_active (Boolean, 0/1), clarabel_solves (Integer), mapped to the crate's accessors
//! as in the FMU (fmu-controller/src/fmu.rs, `calculate`).

use std::process::ExitCode;

use fmu_controller::{Controller, ControllerParams};

#[path = "../../tests/interop/reference_runner.rs"]
mod reference_runner;
use reference_runner::{Subject, Value};

impl Subject<2, 6> for Controller {
    const INPUTS: [&'static str; 2] = ["x_ref", "x_meas"];
    const OUTPUTS: [&'static str; 6] = [
        "u",
        "r_hat",
        "x_hat",
        "solver_failures",
        "constraint_active",
        "clarabel_solves",
    ];

    fn step(&mut self, [x_ref, x_meas]: [f64; 2], h: f64) -> Result<(), String> {
        Controller::step(self, x_ref, x_meas, h)
    }

    fn outputs(&self, _inputs: [f64; 2]) -> [Value; 6] {
        [
            Value::Real(self.command()),
            Value::Real(self.extrapolated_reference()),
            Value::Real(self.estimated_displacement()),
            Value::Integer(self.solver_failures()),
            Value::Boolean(self.constraint_active()),
            Value::Integer(self.constrained_solves()),
        ]
    }
}

fn main() -> ExitCode {
    reference_runner::main(|| Controller::new(&ControllerParams::NOMINAL))
}
