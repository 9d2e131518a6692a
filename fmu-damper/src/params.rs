//! Parameters of the virtual physical substructure (actuator + MR damper + load cell), in SI.
//!
//! The paper gives the damper's viscous coefficients and the Dahl stiffness parameter per
//! centimetre. They are converted to SI here, once, through named constants; a test pins the SI
//! values to the paper's (a forgotten cm/m factor drops the mean damper force about 20 times and
//! nothing else would notice).

use crate::actuator::ActuatorModel;
use serde::{Deserialize, Serialize};

/// Centimetres per metre: a coefficient given per cm is multiplied by this to get it per m
/// (1 Ns/cm = 100 Ns/m, 1 1/cm = 100 1/m).
pub const CM_PER_M: f64 = 100.0;

/// The damper constants as the paper prints them, in the paper's units.
pub mod paper {
    /// Viscous coefficient k_xa, 9.78 Ns/cm.
    pub const K_XA_NS_PER_CM: f64 = 9.78;
    /// Voltage-dependent viscous coefficient k_xb, 40.75 Ns/(cm V).
    pub const K_XB_NS_PER_CM_V: f64 = 40.75;
    /// Dahl (dry-friction) force k_wa, 60.11 N.
    pub const K_WA_N: f64 = 60.11;
    /// Voltage-dependent Dahl force k_wb, 344.78 N/V.
    pub const K_WB_N_PER_V: f64 = 344.78;
    /// Dahl stiffness parameter rho, 47.95 1/cm.
    pub const RHO_PER_CM: f64 = 47.95;
}

/// k_xa in SI: 978 Ns/m.
pub const K_XA: f64 = paper::K_XA_NS_PER_CM * CM_PER_M;
/// k_xb in SI: 4075 Ns/(m V).
pub const K_XB: f64 = paper::K_XB_NS_PER_CM_V * CM_PER_M;
/// k_wa in SI: 60.11 N (no length unit, no conversion).
pub const K_WA: f64 = paper::K_WA_N;
/// k_wb in SI: 344.78 N/V (no length unit, no conversion).
pub const K_WB: f64 = paper::K_WB_N_PER_V;
/// rho in SI: 4795 1/m.
pub const RHO: f64 = paper::RHO_PER_CM * CM_PER_M;
/// Lowest coil voltage of the bang-bang rule, 0 V (decision: the paper gives no range).
pub const V_MIN: f64 = 0.0;
/// Highest coil voltage of the bang-bang rule, 2.25 V (decision: the paper gives no range).
pub const V_MAX: f64 = 2.25;
/// Load-cell noise standard deviation, 2.18 N (decision: the benchmark's force-transducer noise
/// power 1.16e-3 at 4096 Hz).
pub const SIGMA_F: f64 = 2.18;
/// Default seed of the load-cell noise generator: 1940, the year of the El Centro record. Any
/// value is as good; it is recorded in [`DamperParams::noise_seed`] with every run.
pub const DEFAULT_NOISE_SEED: u64 = 1940;

/// Everything that defines the actuator + MR damper + load cell, in SI units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamperParams {
    /// Servo-hydraulic actuator G(s) = b0 / (s^2 + a1 s + a0) from command u (m) to x_m (m).
    pub actuator: ActuatorModel,
    /// Viscous coefficient at 0 V, k_xa (Ns/m).
    pub k_xa: f64,
    /// Viscous coefficient per volt, k_xb (Ns/(m V)).
    pub k_xb: f64,
    /// Dahl force at 0 V, k_wa (N).
    pub k_wa: f64,
    /// Dahl force per volt, k_wb (N/V).
    pub k_wb: f64,
    /// Dahl stiffness parameter rho (1/m): w relaxes to sign(v_d) over a stroke of about 1/rho.
    pub rho: f64,
    /// Coil voltage when the piston moves toward the centre, V_min (V).
    pub v_min: f64,
    /// Coil voltage when the piston moves away from the centre, V_max (V).
    pub v_max: f64,
    /// Standard deviation of the white load-cell noise added to the reported force, sigma_f (N).
    pub sigma_f: f64,
    /// Seed of the load-cell noise generator (default [`DEFAULT_NOISE_SEED`] = 1940).
    pub noise_seed: u64,
    /// Whether the reported (measured) force carries the load-cell noise.
    pub noise_on: bool,
}

impl DamperParams {
    /// The nominal substructure: the paper's actuator and damper constants in SI, the bang-bang
    /// range 0 .. 2.25 V and sigma_f = 2.18 N (decisions), noise on with seed 1940.
    pub const NOMINAL: DamperParams = DamperParams {
        actuator: ActuatorModel::PAPER,
        k_xa: K_XA,
        k_xb: K_XB,
        k_wa: K_WA,
        k_wb: K_WB,
        rho: RHO,
        v_min: V_MIN,
        v_max: V_MAX,
        sigma_f: SIGMA_F,
        noise_seed: DEFAULT_NOISE_SEED,
        noise_on: true,
    };

    /// Checks the parameters; the error names the offending parameter.
    ///
    /// Rejected: any non-finite value; negative k_xa, k_xb, k_wa, k_wb, rho or sigma_f; an
    /// actuator coefficient b0, a1 or a0 that is not positive; a negative v_min (the model is
    /// fitted for non-negative coil voltages, and a negative one could make the damper active);
    /// v_max < v_min.
    pub fn validate(&self) -> Result<(), String> {
        self.actuator.validate()?;
        let non_negative = [
            ("k_xa", self.k_xa),
            ("k_xb", self.k_xb),
            ("k_wa", self.k_wa),
            ("k_wb", self.k_wb),
            ("rho", self.rho),
            ("v_min", self.v_min),
            ("v_max", self.v_max),
            ("sigma_f", self.sigma_f),
        ];
        for (name, value) in non_negative {
            if !value.is_finite() {
                return Err(format!(
                    "damper parameter {name} must be finite, got {value}"
                ));
            }
            if value < 0.0 {
                return Err(format!(
                    "damper parameter {name} must not be negative, got {value}"
                ));
            }
        }
        if self.v_max < self.v_min {
            return Err(format!(
                "damper parameter v_max ({} V) must not be below v_min ({} V)",
                self.v_max, self.v_min
            ));
        }
        Ok(())
    }
}

impl Default for DamperParams {
    fn default() -> Self {
        Self::NOMINAL
    }
}
