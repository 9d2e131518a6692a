//! The actuator model discretised with zero-order hold at the control interval, with the command
//! reaching the actuator a fixed delay after each control instant.
//!
//! Over one control interval [t_k, t_k + T] the actuator applies the previous command u_{k-1}
//! during the first `delay` seconds and the new command u_k afterwards, so the exact sampled model
//! of dz/dt = A z + B u is
//!
//! z_{k+1} = Ad z_k + B_new u_k + B_old u_{k-1},
//!
//! with Ad = e^{A T}, B_new = Gamma(T - delay), B_old = Gamma(T) - Gamma(T - delay) and
//! Gamma(tau) = int_0^tau e^{A s} ds B, all from one matrix exponential of the augmented matrix
//! [[A, B], [0, 0]] tau each. With delay = 0 this is the plain zero-order-hold model.
//! The model is linear, so it holds in any consistent unit (the controller uses mm).

use fmu_damper::actuator::ActuatorModel;
use nalgebra::{Matrix2, Matrix3, Vector2};

/// Sampled actuator model, state [x_m, x_m'] (any consistent length unit, per second).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteActuator {
    /// State transition over one control interval.
    pub ad: Matrix2<f64>,
    /// Input vector of the command computed at the current control instant.
    pub b_new: Vector2<f64>,
    /// Input vector of the command computed at the previous control instant (still applied during
    /// the first `delay` seconds of the interval).
    pub b_old: Vector2<f64>,
}

/// e^{A tau} and Gamma(tau) = int_0^tau e^{A s} ds B from the exponential of [[A, B], [0, 0]] tau.
fn zoh(a: &Matrix2<f64>, b: &Vector2<f64>, tau: f64) -> (Matrix2<f64>, Vector2<f64>) {
    let mut m = Matrix3::zeros();
    m.fixed_view_mut::<2, 2>(0, 0).copy_from(&(a * tau));
    m.fixed_view_mut::<2, 1>(0, 2).copy_from(&(b * tau));
    let e = m.exp();
    (
        e.fixed_view::<2, 2>(0, 0).into_owned(),
        e.fixed_view::<2, 1>(0, 2).into_owned(),
    )
}

impl DiscreteActuator {
    /// Discretises `model` at `interval` seconds with the command arriving `delay` seconds after
    /// each control instant (0 <= delay < interval, checked by the parameter validation).
    pub fn new(model: &ActuatorModel, interval: f64, delay: f64) -> Self {
        let (a, b) = model.state_space();
        let (ad, gamma_full) = zoh(&a, &b, interval);
        let (_, gamma_new) = zoh(&a, &b, interval - delay);
        DiscreteActuator {
            ad,
            b_new: gamma_new,
            b_old: gamma_full - gamma_new,
        }
    }

    /// One interval ahead: z_{k+1} from z_k, the new command `u` and the previous command `u_prev`.
    pub fn advance(&self, z: &Vector2<f64>, u: f64, u_prev: f64) -> Vector2<f64> {
        self.ad * z + self.b_new * u + self.b_old * u_prev
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_damper::actuator::Actuator;

    /// The sampled model agrees with a fine RK4 integration of the continuous actuator with the
    /// delayed command switch (independent implementation).
    #[test]
    fn sampled_model_matches_fine_integration() {
        let model = ActuatorModel::PAPER;
        let interval = 1.0 / 1024.0;
        let delay = 1.0 / 4096.0;
        let d = DiscreteActuator::new(&model, interval, delay);
        let (u_prev, u) = (0.7, -1.3);
        let z0 = Vector2::new(0.2, -3.0);
        let mut act = Actuator::new(model);
        act.state = z0;
        let n = 4096;
        let dt = interval / n as f64;
        for i in 0..n {
            let cmd = if (i as f64) < delay / dt { u_prev } else { u };
            act.step(cmd, dt);
        }
        let z1 = d.advance(&z0, u, u_prev);
        assert!((z1 - act.state).norm() < 1e-11, "{z1} vs {}", act.state);
    }

    #[test]
    fn zero_delay_is_plain_zoh_with_unit_dc_gain() {
        let d = DiscreteActuator::new(&ActuatorModel::PAPER, 1.0 / 1024.0, 0.0);
        assert_eq!(d.b_old, Vector2::zeros());
        // Steady state z = (I - Ad)^-1 B u: unit DC gain, zero velocity.
        let z = (Matrix2::identity() - d.ad).try_inverse().unwrap() * d.b_new;
        assert!((z[0] - 1.0).abs() < 1e-12 && z[1].abs() < 1e-9, "{z}");
    }
}
