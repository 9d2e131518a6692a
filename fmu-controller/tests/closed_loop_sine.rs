//! Closed loop (a): tracking a 3 mm, 3.6 Hz sine with the paper's actuator as the plant.

mod common;

use common::{H, closed_loop, sine};
use fmu_controller::{Controller, ControllerParams, TrackingMetrics};
use fmu_damper::actuator::{Actuator, ActuatorModel};

#[test]
fn tracks_a_3mm_3_6hz_sine() {
    let mut controller = Controller::new(&ControllerParams::NOMINAL).unwrap();
    let mut actuator = Actuator::new(ActuatorModel::PAPER);
    let target = sine(0.003, 3.6, 4 * 4096);
    let record = closed_loop(&mut controller, &mut actuator, &target, |_, _| {});
    let m = TrackingMetrics::compute(&record.measured, &record.target, H).unwrap();
    println!(
        "sine 3 mm 3.6 Hz: J1 = {:.4} ms, J2 = {:.4} %, J3 = {:.4} %, fast path {}, clarabel {}",
        m.j1_delay_ms,
        m.j2_rms_error_percent,
        m.j3_peak_error_percent,
        controller.fast_path_solves(),
        controller.clarabel_solves()
    );
    assert_eq!(controller.solver_failures(), 0);
    assert!(m.j2_rms_error_percent <= 1.9, "J2 {m:?}");
    assert!(m.j1_delay_ms <= 1000.0 * H + 1e-12, "J1 {m:?}");
}
