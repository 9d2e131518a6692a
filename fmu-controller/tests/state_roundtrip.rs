//! Saving the controller state mid-run and restoring it gives bit-identical subsequent commands,
//! through both the fast path and the constrained QP, with the active-set method (the default)
//! and with clarabel alone.

mod common;

use common::{H, sine};
use fmu_controller::{ConstrainedSolver, Controller, ControllerParams};
use fmu_damper::actuator::{Actuator, ActuatorModel};

#[test]
fn restored_controller_gives_bit_identical_commands() {
    roundtrip(ConstrainedSolver::ActiveSet);
}

#[test]
fn restored_clarabel_controller_gives_bit_identical_commands() {
    roundtrip(ConstrainedSolver::ClarabelOnly);
}

fn roundtrip(solver: ConstrainedSolver) {
    let mut original = Controller::with_solver(&ControllerParams::NOMINAL, solver).unwrap();
    let mut actuator = Actuator::new(ActuatorModel::PAPER);
    // A 3 mm sine (fast path) with a 10 mm step after the restore (taken at the velocity limit,
    // through the constrained QP).
    let target: Vec<f64> = sine(0.003, 3.6, 1600)
        .iter()
        .enumerate()
        .map(|(n, x)| if n >= 1200 { x + 0.01 } else { *x })
        .collect();
    let save_at = 1003; // mid control interval
    let mut restored: Option<Controller> = None;
    let mut applied = 0.0;
    let (mut compared, mut constrained_after) = (0, 0);
    for (n, &x_t) in target.iter().enumerate() {
        if n == save_at {
            let bytes = postcard::to_allocvec(&original).unwrap();
            let copy: Controller = postcard::from_bytes(&bytes).unwrap();
            assert_eq!(postcard::to_allocvec(&copy).unwrap(), bytes);
            assert_eq!(copy.solver(), solver);
            restored = Some(copy);
            constrained_after = original.constrained_solves();
        }
        let x_m = actuator.displacement();
        original.step(x_t, x_m, H).unwrap();
        if let Some(copy) = restored.as_mut() {
            copy.step(x_t, x_m, H).unwrap();
            assert_eq!(
                copy.command().to_bits(),
                original.command().to_bits(),
                "step {n}"
            );
            assert_eq!(copy.plan(), original.plan());
            compared += 1;
        }
        actuator.step(applied, H);
        applied = original.command();
    }
    let restored = restored.unwrap();
    assert_eq!(compared, target.len() - save_at);
    assert!(
        original.constrained_solves() > constrained_after + 20,
        "the constrained QP must be solved after the restore"
    );
    assert_eq!(restored.constrained_solves(), original.constrained_solves());
    match solver {
        ConstrainedSolver::ActiveSet => {
            assert_eq!(original.active_set_solves(), original.constrained_solves())
        }
        ConstrainedSolver::ClarabelOnly => {
            assert_eq!(original.clarabel_runs(), original.constrained_solves())
        }
    }
    assert_eq!(
        postcard::to_allocvec(&restored).unwrap(),
        postcard::to_allocvec(&original).unwrap()
    );
}

#[test]
fn inconsistent_state_is_rejected() {
    let c = Controller::new(&ControllerParams::NOMINAL).unwrap();
    let mut json: serde_json::Value = serde_json::to_value(&c).unwrap();
    json["params"]["horizon"] = serde_json::json!(12);
    let err = serde_json::from_value::<Controller>(json)
        .unwrap_err()
        .to_string();
    assert!(err.contains("horizon"), "{err}");
    let mut json: serde_json::Value = serde_json::to_value(&c).unwrap();
    json["params"]["extrapolation_delay"] = serde_json::json!(0.0015);
    let err = serde_json::from_value::<Controller>(json)
        .unwrap_err()
        .to_string();
    assert!(err.contains("extrapolation_delay"), "{err}");
}
