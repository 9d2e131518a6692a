//! Shared closed-loop harness of the controller tests and benchmark: the Jacobi hybrid loop at
//! 4096 Hz with `fmu_damper::actuator::Actuator` as the plant.
#![allow(dead_code)]

use fmu_controller::Controller;
use fmu_damper::actuator::Actuator;

/// The hybrid loop's communication step (s).
pub const H: f64 = 1.0 / 4096.0;

/// Signals of one closed-loop run, one sample per communication step at the step start.
#[derive(Clone, Debug, Default)]
pub struct LoopRecord {
    /// Target (reference) displacement x_t (m).
    pub target: Vec<f64>,
    /// Measured actuator displacement x_m (m).
    pub measured: Vec<f64>,
    /// Actuator velocity (m/s).
    pub velocity: Vec<f64>,
}

/// Runs the Jacobi loop over `target` (one sample per step): at each step start t the controller
/// gets x_ref(t) and x_meas(t) and is stepped, while the actuator integrates [t, t + h) with the
/// command the controller output after the previous step. `after_step` sees the controller after
/// every step (with the step index).
pub fn closed_loop(
    controller: &mut Controller,
    actuator: &mut Actuator,
    target: &[f64],
    mut after_step: impl FnMut(usize, &Controller),
) -> LoopRecord {
    let mut record = LoopRecord::default();
    let mut applied = controller.command();
    for (n, &x_t) in target.iter().enumerate() {
        let x_m = actuator.displacement();
        record.target.push(x_t);
        record.measured.push(x_m);
        record.velocity.push(actuator.velocity());
        controller.step(x_t, x_m, H).expect("controller step");
        actuator.step(applied, H);
        applied = controller.command();
        after_step(n, controller);
    }
    record
}

/// A sine target of `amplitude` (m) and `frequency` (Hz) sampled at 4096 Hz for `steps` steps.
pub fn sine(amplitude: f64, frequency: f64, steps: usize) -> Vec<f64> {
    (0..steps)
        .map(|n| amplitude * (2.0 * std::f64::consts::PI * frequency * n as f64 * H).sin())
        .collect()
}

/// The El Centro 1940 S00E record (m/s^2, 0.02 s; tests/data, CC0), the record of the reference
/// magnitudes in docs/model.md.
pub fn elcentro_record() -> Vec<f64> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/elcentro_1940_s00e.txt"
    );
    let text = std::fs::read_to_string(path).expect("El Centro record");
    text.lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .nth(1)
                .expect("acceleration column")
                .parse::<f64>()
                .expect("number")
        })
        .collect()
}

/// The record scaled by `intensity`, linearly interpolated to 4096 Hz over `seconds`.
pub fn ground_acceleration(intensity: f64, seconds: f64) -> Vec<f64> {
    let record = elcentro_record();
    let dt = 0.02;
    let steps = (seconds / H).round() as usize;
    (0..steps)
        .map(|n| {
            let t = n as f64 * H;
            let i = (t / dt).floor() as usize;
            let value = if i + 1 < record.len() {
                let s = t / dt - i as f64;
                record[i] * (1.0 - s) + record[i + 1] * s
            } else {
                0.0
            };
            intensity * value
        })
        .collect()
}

/// First-floor displacement (m) of the bare nominal structure (ideal coupling, f = 0) under El
/// Centro S00E at 40 %, one sample per 4096 Hz step over `seconds`.
pub fn elcentro_target(seconds: f64) -> Vec<f64> {
    use fmu_structure::{Structure, StructureParams};
    let mut structure = Structure::new(&StructureParams::NOMINAL).expect("nominal structure");
    ground_acceleration(0.4, seconds)
        .iter()
        .map(|&a_g| {
            let x1 = structure.displacements()[0];
            structure.step(a_g, 0.0, H);
            x1
        })
        .collect()
}
