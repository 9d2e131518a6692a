//! Closed-loop tracking with the paper's actuator as the plant (Jacobi timing, 4096 Hz):
//! (a) a 3 mm, 3.6 Hz sine; (b) the first-floor displacement of the bare structure under El Centro
//! S00E at 40 % (ideal coupling). Targets: J2 <= 1.9 % (the paper's figure) and J1 <= one
//! simulation step.

mod common;

use common::{H, closed_loop, elcentro_target, sine};
use fmu_controller::{Controller, ControllerParams, TrackingMetrics};
use fmu_damper::actuator::{Actuator, ActuatorModel};

/// Runs the nominal controller on `target`, prints and checks J1-J3 (also after the first second,
/// to separate the start-up transient), and returns them.
fn track(name: &str, target: &[f64]) -> TrackingMetrics {
    let mut controller = Controller::new(&ControllerParams::NOMINAL).unwrap();
    let mut actuator = Actuator::new(ActuatorModel::PAPER);
    let record = closed_loop(&mut controller, &mut actuator, target, |_, _| {});
    let m = TrackingMetrics::compute(&record.measured, &record.target, H).unwrap();
    let late =
        TrackingMetrics::compute(&record.measured[4096..], &record.target[4096..], H).unwrap();
    println!(
        "{name}: J1 = {:.4} ms, J2 = {:.4} %, J3 = {:.4} % (after 1 s: J2 = {:.4} %, J3 = {:.4} %); \
         fast path {}, constrained {} (clarabel {})",
        m.j1_delay_ms,
        m.j2_rms_error_percent,
        m.j3_peak_error_percent,
        late.j2_rms_error_percent,
        late.j3_peak_error_percent,
        controller.fast_path_solves(),
        controller.constrained_solves(),
        controller.clarabel_runs()
    );
    assert_eq!(controller.solver_failures(), 0);
    assert!(m.j2_rms_error_percent <= 1.9, "J2 {m:?}");
    assert!(m.j1_delay_ms <= 1000.0 * H + 1e-12, "J1 {m:?}");
    m
}

#[test]
fn tracks_a_3mm_3_6hz_sine() {
    track("sine 3 mm 3.6 Hz, 4 s", &sine(0.003, 3.6, 4 * 4096));
}

#[test]
fn tracks_elcentro_first_floor_displacement() {
    let target = elcentro_target(10.0);
    let peak = target.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    // MODEL.md section 4: 3.65 mm peak at 40 % over the whole record.
    assert!(peak > 3e-3 && peak < 4e-3, "peak |x1| {peak} m");
    track("El Centro 40 %, first 10 s", &target);
}
