//! Design parameters of the tracking controller (docs/model.md section 4), in SI units.

use fmu_damper::actuator::ActuatorModel;
use serde::{Deserialize, Serialize};

/// The nominal control interval, 1/1024 s (every 4th step of the 4096 Hz hybrid loop).
pub const CONTROL_INTERVAL: f64 = 1.0 / 1024.0;

/// The longest prediction horizon P accepted (control intervals), 100 (200 before issue 12).
///
/// The cost of an update grows with P. Measured (thread CPU time, one core of the shared
/// build machine, nominal parameters otherwise, paper actuator as the plant): per
/// unconstrained update (El Centro at 40 %) 0.12 us at P = 10, 0.26 us at 50, 0.41 us at 100,
/// 0.66 us at 200; per constrained update (a 50 mm 2 Hz sine that keeps the velocity limit
/// active in every update) 5.2 us at P = 10, 43 us at 25, 273 us at 50, 2.3 ms at 100, 8.0 ms at
/// 150 and more than 20 ms at 200. The real-time budget is one control interval (977 us at
/// 1024 Hz): constrained updates keep it up to P of about 60, P = 100 needs a control interval
/// of at least 1/400 s for real time, and offline a fully constrained 90 s record at P = 100
/// takes about 3.5 min (at P = 200 it took hours, hence the bound).
pub const MAX_HORIZON: usize = 100;

/// Design parameters of the tracking controller. All values are SI; the controller converts to
/// millimetres internally (the paper's constraint units).
///
/// Parameters marked *(decision)* are this project's choices where the paper is silent
/// (docs/model.md section 4); they are overridable.
///
/// Tuning record (closed loop with the paper's actuator, Jacobi timing at 4096 Hz, J2 / J1 for the
/// first 15 s of El Centro S00E at 40 % and for a 3 mm 3.6 Hz sine over 4 s):
///
/// | Td (intervals) | command_delay 0 | command_delay 1/4096 s (nominal) |
/// |---|---|---|
/// | 1 | 3.14 % / 1.46 ms; 3.34 % | 3.65 % / 1.71 ms; 3.89 % |
/// | 2 | 1.08 % / 0.49 ms; 1.18 % | 1.59 % / 0.73 ms; 1.71 % |
/// | 3 | 0.99 % / 0; 1.17 % | **0.48 % / 0; 0.71 %** |
/// | 4 | 3.05 % / 0; 3.30 % | 2.54 % / 0; 2.77 % |
///
/// The Kalman covariances hardly matter here (J2 identical to 3 digits over four decades of each):
/// the prediction model is exact up to RK4 error and the measurement is noise-free, so the
/// estimate stays on the plant once it has converged. They set how fast a wrong initial estimate
/// converges: with one displacement measurement an output disturbance and the actuator's slow pole
/// (0.988 per interval) are nearly indistinguishable, and the slowest error mode of the filter is
/// 0.9924 per interval (time constant 0.13 s) at the nominal values (disturbance / command variance
/// ratio 1e-4; the best ratio, 3e-4, gives 0.9903).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    /// Control interval T (s): a new command every T, held in between (paper: 1/1024 s).
    pub control_interval: f64,
    /// Prediction horizon P (number of control intervals, also the number of future commands).
    pub horizon: usize,
    /// Output weight w on the tracking error (1/mm, the cost is in mm; paper: 64.072).
    pub output_weight: f64,
    /// Move-suppression weight on the command increments, per mm^2 of increment *(decision: 0.1)*.
    pub move_weight: f64,
    /// Stroke limit on the predicted actuator displacement |x_m| (m; paper: 0.25).
    pub stroke_limit: f64,
    /// Velocity limit on the predicted actuator velocity |x_m'| (m/s; paper: 0.1).
    pub velocity_limit: f64,
    /// Extrapolation delay Td of the paper's Eq. 10, docs/model.md section 4.3 (s): the reference is extrapolated one Td ahead
    /// from samples Td apart. Must be a positive multiple of the control interval
    /// *(decision: 3 control intervals, the best of 1 to 4 in the tuning record above)*.
    pub extrapolation_delay: f64,
    /// Delay between a control instant and the moment the actuator starts applying the command
    /// computed there (s): one communication step of the Jacobi loop (1/4096 s), as the command
    /// output after a step is applied during the next one. Enters the zero-order-hold prediction
    /// model exactly. Must lie in [0, control_interval) *(decision: 1/4096 s)*.
    pub command_delay: f64,
    /// Kalman filter process noise: variance of a white disturbance on the command, per control
    /// interval (m^2) *(decision: 1e-8, a 0.1 mm command disturbance)*.
    pub process_noise: f64,
    /// Kalman filter measurement noise: variance of the displacement measurement (m^2)
    /// *(decision: 1e-12, 1 um; the model has no displacement-sensor noise)*.
    pub measurement_noise: f64,
    /// Kalman filter disturbance noise: variance of the per-interval increment of the
    /// output-disturbance random walk (m^2) *(decision: 1e-12, 1 um per interval)*.
    pub disturbance_noise: f64,
    /// Actuator transfer function used for prediction and estimation (paper: G(s) =
    /// 3060 / (s^2 + 267 s + 3060)).
    pub actuator: ActuatorModel,
}

impl ControllerParams {
    /// The nominal controller of docs/model.md section 4.
    pub const NOMINAL: ControllerParams = ControllerParams {
        control_interval: CONTROL_INTERVAL,
        horizon: 10,
        output_weight: 64.072,
        move_weight: 0.1,
        stroke_limit: 0.25,
        velocity_limit: 0.1,
        extrapolation_delay: 3.0 * CONTROL_INTERVAL,
        command_delay: 1.0 / 4096.0,
        process_noise: 1e-8,
        measurement_noise: 1e-12,
        disturbance_noise: 1e-12,
        actuator: ActuatorModel::PAPER,
    };

    /// The extrapolation delay as a whole number of control intervals (validated parameters only).
    pub fn extrapolation_intervals(&self) -> usize {
        (self.extrapolation_delay / self.control_interval).round() as usize
    }

    /// Checks every parameter; the error names the offending one.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |name: &str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be positive and finite, got {value}"))
            }
        };
        let non_negative = |name: &str, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(format!(
                    "{name} must be non-negative and finite, got {value}"
                ))
            }
        };
        positive("control_interval", self.control_interval)?;
        if self.horizon == 0 || self.horizon > MAX_HORIZON {
            return Err(format!(
                "horizon must be between 1 and {MAX_HORIZON} control intervals, got {}",
                self.horizon
            ));
        }
        positive("output_weight", self.output_weight)?;
        positive("move_weight", self.move_weight)?;
        positive("stroke_limit", self.stroke_limit)?;
        positive("velocity_limit", self.velocity_limit)?;
        positive("extrapolation_delay", self.extrapolation_delay)?;
        let ratio = self.extrapolation_delay / self.control_interval;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-9 * ratio.max(1.0) {
            return Err(format!(
                "extrapolation_delay must be a positive multiple of control_interval \
                 ({} s), got {} s",
                self.control_interval, self.extrapolation_delay
            ));
        }
        if ratio > 1000.0 {
            return Err(format!(
                "extrapolation_delay must be at most 1000 control intervals, got {ratio}"
            ));
        }
        non_negative("command_delay", self.command_delay)?;
        if self.command_delay >= self.control_interval {
            return Err(format!(
                "command_delay must be shorter than control_interval ({} s), got {} s",
                self.control_interval, self.command_delay
            ));
        }
        non_negative("process_noise", self.process_noise)?;
        positive("measurement_noise", self.measurement_noise)?;
        positive("disturbance_noise", self.disturbance_noise)?;
        let a = &self.actuator;
        positive("actuator.b0", a.b0)?;
        positive("actuator.a1", a.a1)?;
        positive("actuator.a0", a.a0)?;
        Ok(())
    }
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self::NOMINAL
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_is_valid_and_matches_model_md() {
        let p = ControllerParams::NOMINAL;
        p.validate().unwrap();
        assert_eq!(p.control_interval, 1.0 / 1024.0);
        assert_eq!(p.extrapolation_intervals(), 3);
        assert_eq!(p.actuator, ActuatorModel::PAPER);
        assert_eq!(ControllerParams::default(), p);
    }

    #[test]
    fn bad_parameters_are_named() {
        let check = |p: ControllerParams, name: &str| {
            let err = p.validate().unwrap_err();
            assert!(err.contains(name), "{err}");
        };
        let n = ControllerParams::NOMINAL;
        check(
            ControllerParams {
                extrapolation_delay: 2.5 * CONTROL_INTERVAL,
                ..n
            },
            "extrapolation_delay",
        );
        check(
            ControllerParams {
                extrapolation_delay: 0.0,
                ..n
            },
            "extrapolation_delay",
        );
        check(ControllerParams { horizon: 0, ..n }, "horizon");
        check(
            ControllerParams {
                horizon: MAX_HORIZON + 1,
                ..n
            },
            "horizon",
        );
        check(
            ControllerParams {
                move_weight: 0.0,
                ..n
            },
            "move_weight",
        );
        check(
            ControllerParams {
                velocity_limit: f64::NAN,
                ..n
            },
            "velocity_limit",
        );
        check(
            ControllerParams {
                command_delay: CONTROL_INTERVAL,
                ..n
            },
            "command_delay",
        );
        check(
            ControllerParams {
                measurement_noise: -1.0,
                ..n
            },
            "measurement_noise",
        );
        check(
            ControllerParams {
                actuator: ActuatorModel {
                    a1: 0.0,
                    ..n.actuator
                },
                ..n
            },
            "actuator.a1",
        );
    }
}
