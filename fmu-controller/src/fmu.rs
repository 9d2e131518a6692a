//! The tracking controller as an FMI 2.0 Co-Simulation model: its variable table (the single
//! source of the model description) and the [`Model`](srths_fmi::Model) implementation. The C exports are in the
//! thin `fmu-controller/fmu` crate.

use fmu_damper::actuator::ActuatorModel;
use fmu_damper::fmu::{ACTUATOR_DAMPING_RANGE, ACTUATOR_SQUARE_RANGE};
use serde::{Deserialize, Serialize};
use srths_fmi::{Messages, Model, ModelInfo, Range, Values, Variable};
use srths_numerics::SIM_STEP;

use crate::params::MAX_HORIZON;
use crate::{Controller, ControllerParams};

const N: ControllerParams = ControllerParams::NOMINAL;

/// Physical range of the control interval: 10 us to 1 s (s).
pub const INTERVAL_RANGE: Range = Range::Between(1e-5, 1.0);
/// Physical range of the extrapolation delay Td: 10 us to 1000 s (s); it must also be 1 to
/// 1000 control intervals (checked at initialisation).
pub const TD_RANGE: Range = Range::Between(1e-5, 1000.0);
/// Physical range of the command delay: 0 to 1 s (s); it must also be shorter than the
/// control interval (checked at initialisation).
pub const DELAY_RANGE: Range = Range::Between(0.0, 1.0);
/// Range of the output and move-suppression weights: 1e-6 to 1e6 (1/mm, 1/mm^2).
pub const WEIGHT_RANGE: Range = Range::Between(1e-6, 1e6);
/// Physical range of the stroke limit: 1 um to 10 m (m).
pub const STROKE_RANGE: Range = Range::Between(1e-6, 10.0);
/// Physical range of the velocity limit: 1 um/s to 100 m/s (m/s).
pub const VELOCITY_RANGE: Range = Range::Between(1e-6, 100.0);
/// Range of the Kalman filter's variances: 1e-20 m^2 (a 1e-10 m standard deviation) to 1 m^2.
pub const VARIANCE_RANGE: Range = Range::Between(1e-20, 1.0);

srths_fmi::variables! {
    params ControllerParams;
    /// Control interval (s).
    pub CONTROL_INTERVAL => control_interval = parameter("control_interval", N.control_interval, Some("s"), INTERVAL_RANGE,
        "Control interval: a new command every interval, held in between, s (paper: 1/1024 s)");
    /// Prediction horizon P.
    pub HORIZON => horizon = integer_parameter("P", N.horizon as i32, Range::Between(1.0, MAX_HORIZON as f64),
        "Prediction horizon, number of control intervals and of future commands (paper: 10); a constrained update costs about 5 us at P = 10, 0.27 ms at 50, 2.3 ms at 100");
    /// Output weight w.
    pub OUTPUT_WEIGHT => output_weight = parameter("output_weight", N.output_weight, None, WEIGHT_RANGE,
        "Output weight w on the tracking error in mm, 1/mm (paper: 64.072)");
    /// Move-suppression weight.
    pub MOVE_WEIGHT => move_weight = parameter("move_weight", N.move_weight, None, WEIGHT_RANGE,
        "Move-suppression weight on the command increments in mm, 1/mm^2 (decision: 0.1)");
    /// Stroke limit (m).
    pub STROKE_LIMIT => stroke_limit = parameter("stroke_limit", N.stroke_limit, Some("m"), STROKE_RANGE,
        "Limit on the predicted actuator displacement |x_m|, m (paper: 250 mm)");
    /// Velocity limit (m/s).
    pub VELOCITY_LIMIT => velocity_limit = parameter("velocity_limit", N.velocity_limit, Some("m/s"), VELOCITY_RANGE,
        "Limit on the predicted actuator velocity |x_m'|, m/s (paper: 100 mm/s)");
    /// Extrapolation delay Td (s).
    pub TD => extrapolation_delay = parameter("Td", N.extrapolation_delay, Some("s"), TD_RANGE,
        "Extrapolation delay Td of the quartic reference extrapolation, a multiple of the control interval, s (decision: 3 control intervals)");
    /// Command delay (s).
    pub COMMAND_DELAY => command_delay = parameter("command_delay", N.command_delay, Some("s"), DELAY_RANGE,
        "Delay from a control instant to the actuator applying its command, in [0, control_interval), s (decision: one 1/4096 s step of the Jacobi loop)");
    /// Kalman process noise variance (m^2).
    pub PROCESS_NOISE => process_noise = parameter("kalman.process_noise", N.process_noise, Some("m2"), VARIANCE_RANGE,
        "Kalman filter: variance of a white disturbance on the command per control interval, m^2 (decision)");
    /// Kalman measurement noise variance (m^2).
    pub MEASUREMENT_NOISE => measurement_noise = parameter("kalman.measurement_noise", N.measurement_noise, Some("m2"), VARIANCE_RANGE,
        "Kalman filter: variance of the displacement measurement, m^2 (decision)");
    /// Kalman disturbance noise variance (m^2).
    pub DISTURBANCE_NOISE => disturbance_noise = parameter("kalman.disturbance_noise", N.disturbance_noise, Some("m2"), VARIANCE_RANGE,
        "Kalman filter: variance of the per-interval increment of the output disturbance, m^2 (decision)");
    /// The prediction model of the actuator, G(s) = b0/(s^2 + a1 s + a0).
    actuator: ActuatorModel {
        /// Actuator model numerator gain b0 (1/s^2).
        pub B0 => b0 = parameter("actuator.b0", N.actuator.b0, Some("1/s2"), ACTUATOR_SQUARE_RANGE,
            "Prediction model G(s) = b0/(s^2 + a1 s + a0): b0, 1/s^2 (default: the damper FMU's actuator)");
        /// Actuator model a1 (1/s).
        pub A1 => a1 = parameter("actuator.a1", N.actuator.a1, Some("1/s"), ACTUATOR_DAMPING_RANGE,
            "Prediction model G(s): a1, 1/s");
        /// Actuator model a0 (1/s^2).
        pub A0 => a0 = parameter("actuator.a0", N.actuator.a0, Some("1/s2"), ACTUATOR_SQUARE_RANGE,
            "Prediction model G(s): a0, 1/s^2");
    }
    /// Target displacement (m).
    pub X_REF = input("x_ref", 0.0, Some("m"),
        "Target displacement (the structure's first floor), m");
    /// Measured actuator displacement (m).
    pub X_MEAS = input("x_meas", 0.0, Some("m"), "Measured actuator displacement, m");
    /// Actuator command (m).
    pub U = output("u", Some("m"), [], "Actuator command, m, held between control instants");
    /// Extrapolated reference (m).
    pub R_HAT = output("r_hat", Some("m"), [],
        "Extrapolated reference used by the last control update, m");
    /// Estimated actuator displacement (m).
    pub X_HAT = output("x_hat", Some("m"), [], "Kalman estimate of the actuator displacement, m");
    /// Solver failures so far.
    pub SOLVER_FAILURES = integer_output("solver_failures",
        "Number of control updates where neither the active-set method nor its fallback clarabel solved the QP (a safe command was applied and a warning logged)");
    /// Whether a constraint was active at the last update.
    pub CONSTRAINT_ACTIVE = boolean_output("constraint_active",
        "The last control update had an active stroke or velocity constraint (solved by the active-set method, clarabel its fallback)");
    /// Control updates that needed the constrained QP so far (named when clarabel solved them all; now
    /// the active-set method does, clarabel being its fallback; the name stays for the hosts that
    /// read it).
    pub CLARABEL_SOLVES = integer_output("clarabel_solves",
        "Number of control updates that needed the constrained QP (active-set method, clarabel its fallback; the name is from before the active-set method); the rest used the unconstrained closed form");
}

/// The controller FMU model.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ControllerFmu {
    /// The MPC tracking controller.
    pub controller: Controller,
}

fn saturating_i32(n: u64) -> i32 {
    n.min(i32::MAX as u64) as i32
}

impl Model for ControllerFmu {
    const INFO: ModelInfo = ModelInfo {
        model_name: "srths.Controller",
        model_identifier: "srths_controller",
        description: "Tracking controller of srths: model predictive control (active-set QP, clarabel fallback) with a Kalman filter and quartic reference extrapolation",
        version: env!("CARGO_PKG_VERSION"),
        documentation: include_str!("../doc/index.html"),
        default_step: SIM_STEP,
    };

    const VARIABLES: &'static [Variable] = VARIABLES;

    fn initialize(values: &Values, _msg: &mut Messages) -> Result<Self, String> {
        let p = ControllerParams::from_values(values);
        Ok(ControllerFmu {
            controller: Controller::new(&p)?,
        })
    }

    fn calculate(&self, values: &mut Values) {
        let c = &self.controller;
        values.set_real(U, c.command());
        values.set_real(R_HAT, c.extrapolated_reference());
        values.set_real(X_HAT, c.estimated_displacement());
        values.set_integer(SOLVER_FAILURES, saturating_i32(c.solver_failures()));
        values.set_boolean(CONSTRAINT_ACTIVE, c.constraint_active());
        // `clarabel_solves` keeps its name and meaning from before the active-set solver: the
        // control updates that needed the constrained QP.
        values.set_integer(CLARABEL_SOLVES, saturating_i32(c.constrained_solves()));
    }

    fn internal_steps(&self, h: f64) -> f64 {
        self.controller.updates_in(h)
    }

    fn do_step(
        &mut self,
        values: &Values,
        _t: f64,
        h: f64,
        msg: &mut Messages,
    ) -> Result<(), String> {
        let result = self
            .controller
            .step(values.real(X_REF), values.real(X_MEAS), h);
        for w in self.controller.take_warnings() {
            msg.warning(w);
        }
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variable_table_and_committed_model_description_agree() {
        srths_fmi::description::assert_model_consistent::<ControllerFmu>(env!(
            "CARGO_MANIFEST_DIR"
        ));
    }

    /// Issue 12, item 19: P = 200 (the former maximum) cost 700 times P = 10 per update; the
    /// declared maximum is now 100, where the cost is documented (params::MAX_HORIZON).
    #[test]
    fn the_horizon_is_bounded_at_100() {
        let mut i = srths_fmi::Instance::<ControllerFmu>::new(
            "c",
            &srths_fmi::guid::<ControllerFmu>(),
            true,
            false,
        )
        .unwrap();
        i.enter_initialization_mode().unwrap();
        for p in [101, 200] {
            let e = i.set_integer(&[HORIZON.vr], &[p]).unwrap_err();
            assert!(
                e.message.contains("'P'") && e.message.contains("outside [1, 100]"),
                "{}",
                e.message
            );
        }
        i.set_integer(&[HORIZON.vr], &[100]).unwrap();
        i.exit_initialization_mode().unwrap();
        assert_eq!(i.model().unwrap().controller.params().horizon, 100);
    }

    #[test]
    fn start_values_are_the_nominal_parameters() {
        let values = Values::start(ControllerFmu::VARIABLES);
        let built = ControllerFmu::initialize(&values, &mut Messages::default()).unwrap();
        assert_eq!(built.controller.params(), &ControllerParams::NOMINAL);
    }
}
