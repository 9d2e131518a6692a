//! Prints the condensed stiffness K (N/m), the modal damping C (N s/m) and the natural circular
//! frequencies omega (rad/s) of the frame at its nominal parameters as one JSON object, for
//! scripts/paper-comparison: `cargo run --release --example structure_matrices -p fmu-structure`.

use fmu_structure::{FrameMatrices, StructureParams};
use nalgebra::Matrix3;

/// A 3x3 matrix as JSON rows; f64's Display is the shortest round-trip decimal.
fn rows(m: &Matrix3<f64>) -> String {
    let row = |i: usize| format!("[{}, {}, {}]", m[(i, 0)], m[(i, 1)], m[(i, 2)]);
    format!("[{}, {}, {}]", row(0), row(1), row(2))
}

fn main() {
    let m = FrameMatrices::new(&StructureParams::NOMINAL).expect("nominal frame");
    println!(
        "{{\"K\": {}, \"C\": {}, \"omega\": [{}, {}, {}]}}",
        rows(&m.stiffness),
        rows(&m.damping),
        m.omega[0],
        m.omega[1],
        m.omega[2]
    );
}
