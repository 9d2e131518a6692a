//! In-process reference run of the controller for the interoperability tests (tests/interop):
//! [`fmu_controller::Controller`] with the nominal parameters (plain Rust, no FMI), stepped as
//! an FMI 2.0 master steps the controller FMU (master order and CSV formats:
//! tests/reference-runner).
//!
//! Usage: `controller_reference <input.csv> <output.csv>`; input columns t (s), x_ref (m),
//! x_meas (m); output columns t, u (m), r_hat (m), x_hat (m), solver_failures (Integer),
//! constraint_active (Boolean, 0/1), clarabel_solves (Integer), mapped to the crate's accessors
//! as in the FMU (fmu-controller/src/fmu.rs, `calculate`).

use std::process::ExitCode;

use fmu_controller::{Controller, ControllerParams};

use srths_reference_runner::{Subject, Value};

/// The model as the runner's subject (a local type: the trait and Controller are both foreign).
struct Reference(Controller);

impl Subject<2, 6> for Reference {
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
        self.0.step(x_ref, x_meas, h)
    }

    fn outputs(&self, _inputs: [f64; 2]) -> [Value; 6] {
        [
            Value::Real(self.0.command()),
            Value::Real(self.0.extrapolated_reference()),
            Value::Real(self.0.estimated_displacement()),
            Value::Integer(self.0.solver_failures()),
            Value::Boolean(self.0.constraint_active()),
            Value::Integer(self.0.constrained_solves()),
        ]
    }
}

fn main() -> ExitCode {
    srths_reference_runner::run(|| Controller::new(&ControllerParams::NOMINAL).map(Reference))
}
