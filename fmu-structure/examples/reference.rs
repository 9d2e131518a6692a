//! In-process reference run of the structure for the interoperability tests (tests/interop):
//! [`fmu_structure::Structure`] with the nominal parameters (plain Rust, no FMI), stepped as an
//! FMI 2.0 master steps the structure FMU (master order and CSV formats:
//! tests/reference-runner).
//!
//! Usage: `structure_reference <input.csv> <output.csv>`; input columns t (s), a_g (m/s^2),
//! f (N); output columns t, x[1..3] (m), v[1..3] (m/s), a[1..3] (m/s^2, relative to the ground;
//! direct feedthrough of the held a_g and f).

use std::process::ExitCode;

use fmu_structure::{Structure, StructureParams};

use srths_reference_runner::{Subject, Value};

/// The model as the runner's subject (a local type: the trait and Structure are both foreign).
struct Reference(Structure);

impl Subject<2, 9> for Reference {
    const INPUTS: [&'static str; 2] = ["a_g", "f"];
    const OUTPUTS: [&'static str; 9] = [
        "x[1]", "x[2]", "x[3]", "v[1]", "v[2]", "v[3]", "a[1]", "a[2]", "a[3]",
    ];

    fn step(&mut self, [a_g, f]: [f64; 2], h: f64) -> Result<(), String> {
        self.0.step(a_g, f, h);
        Ok(())
    }

    fn outputs(&self, [a_g, f]: [f64; 2]) -> [Value; 9] {
        let [x, v, a] = [
            self.0.displacements(),
            self.0.velocities(),
            self.0.accelerations(a_g, f),
        ];
        let mut out = [Value::Real(0.0); 9];
        for (slot, value) in out.iter_mut().zip(x.iter().chain(&v).chain(&a)) {
            *slot = Value::Real(*value);
        }
        out
    }
}

fn main() -> ExitCode {
    srths_reference_runner::run(|| Structure::new(&StructureParams::NOMINAL).map(Reference))
}
