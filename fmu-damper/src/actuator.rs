//! The servo-hydraulic actuator, G(s) = b0 / (s^2 + a1 s + a0), from the command u (m) to the
//! piston displacement x_m (m).

use nalgebra::{Complex, Matrix2, Vector2};
use serde::{Deserialize, Serialize};
use srths_numerics::rk4_step;

/// Coefficients of the actuator transfer function G(s) = b0 / (s^2 + a1 s + a0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActuatorModel {
    /// Numerator gain b0 (1/s^2).
    pub b0: f64,
    /// Damping coefficient a1 (1/s).
    pub a1: f64,
    /// Stiffness coefficient a0 (1/s^2).
    pub a0: f64,
}

impl ActuatorModel {
    /// The paper's actuator: b0 = 3060 1/s^2, a1 = 267 1/s, a0 = 3060 1/s^2 (unit DC gain).
    pub const PAPER: ActuatorModel = ActuatorModel {
        b0: 3060.0,
        a1: 267.0,
        a0: 3060.0,
    };

    /// Checks that b0, a1 and a0 are finite and positive (a stable, minimum-phase actuator with
    /// a positive gain); the error names the coefficient.
    pub fn validate(&self) -> Result<(), String> {
        for (name, value) in [("b0", self.b0), ("a1", self.a1), ("a0", self.a0)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!(
                    "actuator coefficient {name} must be finite and positive, got {value}"
                ));
            }
        }
        Ok(())
    }

    /// Static gain G(0) = b0 / a0 (dimensionless, m/m).
    pub fn dc_gain(&self) -> f64 {
        self.b0 / self.a0
    }

    /// The two poles of G (rad/s), the roots of s^2 + a1 s + a0, as complex numbers (the slower
    /// one first when they are real; the paper's actuator has about -12.0 and -255 rad/s).
    pub fn poles(&self) -> [Complex<f64>; 2] {
        let half = -0.5 * self.a1;
        let disc = half * half - self.a0;
        if disc >= 0.0 {
            // Vieta for the small root avoids the cancellation in half + sqrt(disc).
            let fast = half - disc.sqrt();
            [Complex::new(self.a0 / fast, 0.0), Complex::new(fast, 0.0)]
        } else {
            let im = (-disc).sqrt();
            [Complex::new(half, im), Complex::new(half, -im)]
        }
    }

    /// Frequency response G(j omega) at the angular frequency `omega` (rad/s).
    pub fn frequency_response(&self, omega: f64) -> Complex<f64> {
        Complex::new(self.b0, 0.0) / Complex::new(self.a0 - omega * omega, self.a1 * omega)
    }

    /// State-space form of G: state [x_m (m), x_m' (m/s)], dz/dt = A z + B u.
    pub fn state_space(&self) -> (Matrix2<f64>, Vector2<f64>) {
        (
            Matrix2::new(0.0, 1.0, -self.a0, -self.a1),
            Vector2::new(0.0, self.b0),
        )
    }

    /// Time derivative of the state [x_m (m), x_m' (m/s)] under the command `u` (m).
    pub fn derivative(&self, z: &Vector2<f64>, u: f64) -> Vector2<f64> {
        Vector2::new(z[1], self.b0 * u - self.a1 * z[1] - self.a0 * z[0])
    }
}

impl Default for ActuatorModel {
    fn default() -> Self {
        Self::PAPER
    }
}

/// An actuator integrated on its own with RK4 (the damper model integrates the actuator together
/// with the Dahl state; this standalone form serves the controller tests and tools).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Actuator {
    /// Transfer-function coefficients.
    pub model: ActuatorModel,
    /// State [x_m (m), x_m' (m/s)].
    pub state: Vector2<f64>,
}

impl Actuator {
    /// An actuator at rest at x_m = 0.
    pub fn new(model: ActuatorModel) -> Self {
        Actuator {
            model,
            state: Vector2::zeros(),
        }
    }

    /// Piston displacement x_m (m).
    pub fn displacement(&self) -> f64 {
        self.state[0]
    }

    /// Piston velocity x_m' (m/s).
    pub fn velocity(&self) -> f64 {
        self.state[1]
    }

    /// Advances the actuator by one RK4 step of `dt` seconds with the command `u` (m) held.
    pub fn step(&mut self, u: f64, dt: f64) {
        let model = self.model;
        self.state = rk4_step(|z| model.derivative(z, u), &self.state, dt);
    }
}
