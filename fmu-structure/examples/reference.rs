//! In-process reference run of the structure for the interoperability tests (tests/interop):
//! [`fmu_structure::Structure`] with the nominal parameters (plain Rust, no FMI), stepped as an
//! FMI 2.0 master steps the structure FMU (master order and CSV formats: tests/interop/
//! reference_runner.rs).
//!
//! Usage: `structure_reference <input.csv> <output.csv>`; input columns t (s), a_g (m/s^2),
//! f (N); output columns t, x[1..3] (m), v[1..3] (m/s), a[1..3] (m/s^2, relative to the ground;
//! direct feedthrough of the held a_g and f).

use std::process::ExitCode;

use fmu_structure::{Structure, StructureParams};

#[path = "../../tests/interop/reference_runner.rs"]
mod reference_runner;
use reference_runner::{Subject, Value};

impl Subject<2, 9> for Structure {
    const INPUTS: [&'static str; 2] = ["a_g", "f"];
    const OUTPUTS: [&'static str; 9] = [
        "x[1]", "x[2]", "x[3]", "v[1]", "v[2]", "v[3]", "a[1]", "a[2]", "a[3]",
    ];

    fn step(&mut self, [a_g, f]: [f64; 2], h: f64) -> Result<(), String> {
        Structure::step(self, a_g, f, h);
        Ok(())
    }

    fn outputs(&self, [a_g, f]: [f64; 2]) -> [Value; 9] {
        let [x, v, a] = [
            self.displacements(),
            self.velocities(),
            self.accelerations(a_g, f),
        ];
        let mut out = [Value::Real(0.0); 9];
        for (slot, value) in out.iter_mut().zip(x.iter().chain(&v).chain(&a)) {
            *slot = Value::Real(*value);
        }
        out
    }
}

fn main() -> ExitCode {
    reference_runner::main(|| Structure::new(&StructureParams::NOMINAL))
}
