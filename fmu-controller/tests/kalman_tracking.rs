//! The Kalman filter in the loop: the estimate converges from a wrong initial state, and a
//! constant reference is tracked without steady-state error (output-disturbance integrator).

mod common;

use common::closed_loop;
use fmu_controller::{Controller, ControllerParams};
use fmu_damper::actuator::{Actuator, ActuatorModel};
use nalgebra::Vector2;

#[test]
fn estimate_converges_from_a_wrong_initial_state() {
    let mut controller = Controller::new(&ControllerParams::NOMINAL).unwrap();
    // The plant starts displaced and moving; the controller assumes rest at zero.
    let mut actuator = Actuator::new(ActuatorModel::PAPER);
    actuator.state = Vector2::new(0.004, -0.05);
    let target = vec![0.0; 2 * 4096];
    let mut estimates = Vec::new();
    let mut updates = 0;
    let record = closed_loop(&mut controller, &mut actuator, &target, |n, c| {
        if c.control_updates() > updates {
            updates = c.control_updates();
            estimates.push((n, c.estimated_displacement(), c.estimated_velocity()));
        }
    });
    // Worst estimation errors (displacement m, velocity m/s) over a range of control updates.
    let worst = |range: std::ops::Range<usize>| {
        estimates[range]
            .iter()
            .fold((0.0f64, 0.0f64), |(wx, wv), &(n, x, v)| {
                (
                    wx.max((x - record.measured[n]).abs()),
                    wv.max((v - record.velocity[n]).abs()),
                )
            })
    };
    let first = worst(0..10);
    let late = worst(1536..2048);
    println!("estimation errors: first 10 updates {first:?}, last 0.5 s {late:?}");
    assert!(
        first.0 > 1e-4 && first.1 > 0.01,
        "the initial estimate is wrong by construction"
    );
    // The slowest error mode of the nominal filter is 0.9924 per interval (time constant 0.13 s):
    // after 1.5 s the errors are below 1e-4 of the initial ones.
    assert!(
        late.0 < 1e-4 * first.0 && late.1 < 1e-4 * first.1,
        "{late:?} vs {first:?}"
    );
    // The disturbance estimate settles at zero (the model is exact up to RK4 error).
    assert!(controller.estimated_disturbance().abs() < 1e-9);
}

#[test]
fn constant_reference_has_no_steady_state_error() {
    let mut controller = Controller::new(&ControllerParams::NOMINAL).unwrap();
    let mut actuator = Actuator::new(ActuatorModel::PAPER);
    let r = 0.01;
    let target = vec![r; 2 * 4096];
    let record = closed_loop(&mut controller, &mut actuator, &target, |_, _| {});
    let worst = record.measured[6144..]
        .iter()
        .fold(0.0f64, |m, x| m.max((x - r).abs()));
    println!(
        "constant 10 mm: max relative error over the last 0.5 s {:.3e}, constrained solves {} \
         (active set {}, clarabel {})",
        worst / r,
        controller.constrained_solves(),
        controller.active_set_solves(),
        controller.clarabel_runs()
    );
    assert!(worst < 1e-6 * r, "steady-state error {worst} m");
    // The 10 mm step was taken at the velocity limit, through the constrained QP (the active-set
    // method, no fallback), without failures.
    assert!(controller.constrained_solves() > 50);
    assert_eq!(
        controller.active_set_solves(),
        controller.constrained_solves()
    );
    assert_eq!(controller.solver_failures(), 0);
}
