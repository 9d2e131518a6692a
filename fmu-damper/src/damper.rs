//! The virtual physical substructure: the actuator drives the MR damper's piston, and a load cell
//! reports the damper force with white noise.

use crate::actuator::ActuatorModel;
use crate::dahl::{dahl_rate, force};
use crate::noise::LoadCellNoise;
use crate::params::DamperParams;
use crate::voltage::bang_bang;
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};
use srths_numerics::{SIM_STEP, rk4_step, substeps};

/// Actuator + MR damper + load cell, stepped once per communication step.
///
/// State [x_m (m), x_m' (m/s), w (dimensionless Dahl state)], integrated together with classic
/// RK4 at an internal step of at most [`SIM_STEP`]; the command u (m) is held over the
/// communication step. The piston velocity seen by the damper, v_d, is the actuator's x_m'
/// (never a numerical derivative).
///
/// Voltage: at the start of each internal step the bang-bang rule
/// ([`crate::voltage::bang_bang`]) reads the signs of x_m and v_d and sets V_max if the piston
/// moves away from the centre (sign(x_m) = sign(v_d), both non-zero), V_min otherwise (so at
/// x_m = 0 or v_d = 0: V_min); the voltage is held over that internal step. [`Damper::voltage`]
/// is the one applied in the last internal step (before the first step: the rule applied to the
/// initial state), and [`Damper::force`] is evaluated with it: at a switching instant the
/// reported force is the left limit, the new voltage acting from the next step on, as with a
/// sampled voltage controller. The voltage does not feed back into the state (the actuator is
/// position controlled): it only sets the force coefficients.
///
/// Load cell: one noise draw per communication step, at its end, for the measured force
/// reported at the new time; one more is drawn at construction for t = 0. The serde form holds
/// the generator's position, so a restored damper replays the same draws bit for bit
/// (serde_json needs its `float_roundtrip` feature for that; postcard is exact as it is).
/// Deserialisation checks the parameters, that the state is finite with |w| <= 1 and that the
/// voltage is v_min or v_max.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "DamperSnapshot")]
pub struct Damper {
    params: DamperParams,
    state: Vector3<f64>,
    voltage: f64,
    noise: LoadCellNoise,
}

/// The serde form of [`Damper`] before its checks.
#[derive(Deserialize)]
struct DamperSnapshot {
    params: DamperParams,
    state: Vector3<f64>,
    voltage: f64,
    noise: LoadCellNoise,
}

impl TryFrom<DamperSnapshot> for Damper {
    type Error = String;

    fn try_from(s: DamperSnapshot) -> Result<Self, String> {
        s.params.validate()?;
        if !(s.state.iter().all(|x| x.is_finite()) && s.state[2].abs() <= 1.0) {
            return Err(format!(
                "damper state [x_m, x_m', w] must be finite with |w| <= 1, got {:?}",
                s.state.as_slice()
            ));
        }
        if s.voltage != s.params.v_min && s.voltage != s.params.v_max {
            return Err(format!(
                "damper voltage must be v_min or v_max, got {} V",
                s.voltage
            ));
        }
        Ok(Damper {
            params: s.params,
            state: s.state,
            voltage: s.voltage,
            noise: s.noise,
        })
    }
}

/// Rate of the state [x_m, x_m', w] under the held command `u` (m): the actuator's, and the Dahl
/// state's driven by v_d = x_m'. The voltage does not enter: the actuator is position controlled
/// and the voltage only scales the force.
#[inline]
fn rate(actuator: &ActuatorModel, rho: f64, z: &Vector3<f64>, u: f64) -> Vector3<f64> {
    let piston = actuator.derivative(&Vector2::new(z[0], z[1]), u);
    Vector3::new(piston[0], piston[1], dahl_rate(rho, z[1], z[2]))
}

impl Damper {
    /// A damper at rest (x_m = 0, x_m' = 0, w = 0) after checking `params`.
    pub fn new(params: &DamperParams) -> Result<Self, String> {
        params.validate()?;
        let state = Vector3::zeros();
        Ok(Damper {
            params: *params,
            voltage: bang_bang(state[0], state[1], params.v_min, params.v_max),
            state,
            noise: LoadCellNoise::new(params.noise_seed, params.sigma_f, params.noise_on),
        })
    }

    /// Advances by one communication step of `h` seconds with the command `u` (m) held, then draws
    /// the load-cell noise for the new time. `h` must be positive and finite and `u` finite;
    /// otherwise the state is left unchanged and the error names the argument. A state that is
    /// no longer finite after the step is an error naming the state variable.
    pub fn step(&mut self, u: f64, h: f64) -> Result<(), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "communication step h must be positive and finite, got {h} s"
            ));
        }
        if !u.is_finite() {
            return Err(format!("actuator command u must be finite, got {u} m"));
        }
        let (n, dt) = substeps(h, SIM_STEP);
        let DamperParams {
            actuator,
            rho,
            v_min,
            v_max,
            ..
        } = self.params;
        for _ in 0..n {
            self.voltage = bang_bang(self.state[0], self.state[1], v_min, v_max);
            self.state = rk4_step(|z| rate(&actuator, rho, z, u), &self.state, dt);
        }
        self.noise.advance();
        if let Some(i) = self.state.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "the damper's state {} is {}, not finite (the model left its domain)",
                ["x_m", "v_m", "w"][i],
                self.state[i]
            ));
        }
        Ok(())
    }

    /// The parameters the damper was built with.
    pub fn params(&self) -> &DamperParams {
        &self.params
    }

    /// Piston displacement x_m (m).
    pub fn displacement(&self) -> f64 {
        self.state[0]
    }

    /// Piston velocity v_d = x_m' (m/s).
    pub fn velocity(&self) -> f64 {
        self.state[1]
    }

    /// Dahl state w (dimensionless, |w| <= 1).
    pub fn dahl_state(&self) -> f64 {
        self.state[2]
    }

    /// Coil voltage (V) applied in the last internal step (before any step: the bang-bang rule
    /// applied to the initial state).
    pub fn voltage(&self) -> f64 {
        self.voltage
    }

    /// Force (N) the damper generates at the current state with [`Damper::voltage`].
    pub fn force(&self) -> f64 {
        force(&self.params, self.state[1], self.state[2], self.voltage)
    }

    /// Force reported by the load cell (N): [`Damper::force`] plus the current noise sample;
    /// exactly [`Damper::force`] when the noise is off.
    pub fn measured_force(&self) -> f64 {
        if self.noise.is_on() {
            self.force() + self.noise.sample()
        } else {
            self.force()
        }
    }

    /// The current load-cell noise sample (N; 0 when the noise is off).
    pub fn noise_sample(&self) -> f64 {
        self.noise.sample()
    }
}
