//! A target faster than the actuator's 100 mm/s limit (50 mm, 2 Hz sine: 628 mm/s peak) saturates
//! gracefully: every QP stays feasible and solved, and the predicted velocity respects the limit;
//! with the active-set method (the default) and with clarabel alone.

mod common;

use common::{closed_loop, sine};
use fmu_controller::{ConstrainedSolver, Controller, ControllerParams};
use fmu_damper::actuator::{Actuator, ActuatorModel};

#[test]
fn fast_target_saturates_gracefully_with_the_active_set_method() {
    // One second = 1024 control updates, two cycles.
    saturates_gracefully(ConstrainedSolver::ActiveSet, 4096);
}

#[test]
fn fast_target_saturates_gracefully_with_clarabel() {
    // A quarter second = 256 control updates, through the first turn at 0.125 s (nearly every
    // update is a clarabel solve, and debug-mode clarabel is slow, so keep it at that).
    saturates_gracefully(ConstrainedSolver::ClarabelOnly, 1024);
}

fn saturates_gracefully(solver: ConstrainedSolver, steps: usize) {
    let params = ControllerParams::NOMINAL;
    let mut controller = Controller::with_solver(&params, solver).unwrap();
    let mut actuator = Actuator::new(ActuatorModel::PAPER);
    let target = sine(0.05, 2.0, steps);
    let limit = params.velocity_limit;
    let stroke = params.stroke_limit;
    let (mut worst_velocity, mut worst_stroke, mut constrained_updates) = (0.0f64, 0.0f64, 0);
    let mut updates = 0;
    let record = closed_loop(&mut controller, &mut actuator, &target, |_, c| {
        if c.control_updates() > updates {
            updates = c.control_updates();
            if c.constraint_active() {
                constrained_updates += 1;
            }
            for v in c.predicted_velocities() {
                worst_velocity = worst_velocity.max(v.abs());
            }
            for y in c.predicted_displacements() {
                worst_stroke = worst_stroke.max(y.abs());
            }
        }
    });
    let plant_velocity = record.velocity.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!(
        "50 mm 2 Hz, {solver:?}: {constrained_updates} of {updates} updates constrained \
         ({} constrained solves: active set {}, clarabel {}; active-set iterations {:?} total, max), \
         max predicted |v| {worst_velocity:.9} m/s, max plant |v| {plant_velocity:.6} m/s, \
         max predicted |x| {worst_stroke:.6} m, failures {}, almost solved {}",
        controller.constrained_solves(),
        controller.active_set_solves(),
        controller.clarabel_runs(),
        controller.active_set_iterations(),
        controller.solver_failures(),
        controller.almost_solved()
    );
    assert_eq!(controller.solver_failures(), 0);
    assert_eq!(controller.almost_solved(), 0);
    assert!(controller.take_warnings().is_empty());
    assert_eq!(controller.constrained_solves(), constrained_updates);
    match solver {
        // No fallback: the active-set method solves every constrained update.
        ConstrainedSolver::ActiveSet => {
            assert_eq!(controller.active_set_solves(), constrained_updates);
            assert_eq!(controller.clarabel_runs(), 0);
        }
        ConstrainedSolver::ClarabelOnly => {
            assert_eq!(controller.clarabel_runs(), constrained_updates);
            assert_eq!(controller.active_set_solves(), 0);
        }
    }
    // Most of the run rides the velocity limit.
    assert!(
        constrained_updates > updates / 2,
        "{constrained_updates} of {updates}"
    );
    // The limit holds on the prediction to solver tolerance (1e-8 relative feasibility).
    assert!(
        worst_velocity <= limit * (1.0 + 1e-6),
        "predicted |v| {worst_velocity}"
    );
    assert!(worst_stroke <= stroke);
    // The actuator's own velocity is only sampled at the control instants by the prediction; between
    // them it overshoots the limit (reported above), but stays bounded.
    assert!(plant_velocity < 2.0 * limit, "plant |v| {plant_velocity}");
}

/// An infeasible QP (the plant kicked far outside the stroke limit): the active-set method
/// detects it, clarabel (its fallback) confirms it; the controller then applies the previous plan
/// shifted by one interval, counts the failure and queues one warning, without an error. Also
/// with clarabel alone.
#[test]
fn infeasible_qp_falls_back_to_the_shifted_plan() {
    infeasible_qp(ConstrainedSolver::ActiveSet);
    infeasible_qp(ConstrainedSolver::ClarabelOnly);
}

fn infeasible_qp(solver: ConstrainedSolver) {
    use nalgebra::Vector2;
    let params = ControllerParams {
        stroke_limit: 0.001,
        ..ControllerParams::NOMINAL
    };
    let mut controller = Controller::with_solver(&params, solver).unwrap();
    let h = 1.0 / 4096.0;
    let mut actuator = Actuator::new(ActuatorModel::PAPER);
    let mut previous_plan = controller.plan();
    let (mut checked, mut nonzero) = (0, 0);
    for n in 0..256 {
        if n == 128 {
            // An external kick to 5 mm, five times the stroke limit.
            actuator.state = Vector2::new(0.005, 0.0);
        }
        let before = controller.control_updates();
        let failures_before = controller.solver_failures();
        controller.step(0.0005, actuator.displacement(), h).unwrap();
        actuator.step(controller.command(), h);
        if controller.control_updates() > before {
            if controller.solver_failures() > failures_before {
                let p = &previous_plan;
                let shifted: Vec<f64> = (0..p.len()).map(|i| p[(i + 1).min(p.len() - 1)]).collect();
                assert_eq!(controller.plan(), shifted, "step {n}");
                assert_eq!(controller.command(), shifted[0]);
                checked += 1;
                if shifted[0] != 0.0 {
                    nonzero += 1;
                }
            }
            previous_plan = controller.plan();
        }
    }
    println!(
        "{solver:?}: fallbacks checked: {checked} ({nonzero} with a nonzero command), \
         active-set failures {}, clarabel runs {}",
        controller.active_set_failures(),
        controller.clarabel_runs()
    );
    assert!(
        checked >= 4 && nonzero >= 1,
        "{checked} fallbacks, {nonzero} nonzero"
    );
    let warnings = controller.take_warnings();
    assert_eq!(warnings.len() as u64, controller.solver_failures());
    assert!(warnings[0].contains("MPC solve failed"), "{}", warnings[0]);
    assert!(controller.take_warnings().is_empty());
}
