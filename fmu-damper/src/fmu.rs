//! The damper substructure as an FMI 2.0 Co-Simulation model: its variable table (the single
//! source of the model description) and the [`Model`](srths_fmi::Model) implementation. The C exports are in the
//! thin `fmu-damper/fmu` crate.

use serde::{Deserialize, Serialize};
use srths_fmi::{Messages, Model, ModelInfo, Range, Values, Variable};
use srths_numerics::{SIM_STEP, substeps};

use crate::actuator::ActuatorModel;
use crate::{Damper, DamperParams};

const N: DamperParams = DamperParams::NOMINAL;

/// Physical range of the actuator gain b0 and stiffness coefficient a0 of
/// G(s) = b0/(s^2 + a1 s + a0): 1e-3 to 1e8 1/s^2 (natural frequencies sqrt(a0) up to
/// 1e4 rad/s). Shared with the controller's prediction model.
pub const ACTUATOR_SQUARE_RANGE: Range = Range::Between(1e-3, 1e8);
/// Physical range of the actuator damping coefficient a1: 1e-3 to 1e4 1/s. With a0 in
/// [`ACTUATOR_SQUARE_RANGE`] every pole of G has |s| <= 1e4 rad/s, so |s| h <= 2.44 at the
/// internal step h = 1/4096 s, inside the RK4 stability region (which holds |z| <= 2.6 in the
/// whole left half plane): no actuator in range makes the integration unstable.
pub const ACTUATOR_DAMPING_RANGE: Range = Range::Between(1e-3, 1e4);
/// Physical range of the viscous coefficients k_xa (N s/m) and k_xb (N s/(m V)), of the Dahl
/// forces k_wa (N) and k_wb (N/V): 0 to 1e7 (large-scale MR dampers reach 2e5 N). The
/// campaigns' lognormal k_xa and k_wa (CV 20 %) are truncated at more than 40 standard
/// deviations of their logarithm.
pub const FORCE_COEFFICIENT_RANGE: Range = Range::Between(0.0, 1e7);
/// Physical range of the Dahl shape parameter rho: 0 to 1e7 1/m (the paper's is 4795 1/m).
pub const RHO_RANGE: Range = Range::Between(0.0, 1e7);
/// Physical range of the coil voltages V_min, V_max: 0 to 100 V (MR damper coils run at up to
/// 24 V; the shipped campaigns draw V_max in [1.5, 3] V).
pub const VOLTAGE_RANGE: Range = Range::Between(0.0, 100.0);
/// Physical range of the load-cell noise standard deviation sigma_f: 0 to 1e6 N.
pub const NOISE_RANGE: Range = Range::Between(0.0, 1e6);

srths_fmi::variables! {
    params DamperParams;
    /// The actuator G(s) = b0/(s^2 + a1 s + a0).
    actuator: ActuatorModel {
        /// Actuator numerator gain b0 (1/s^2).
        pub B0 => b0 = parameter("actuator.b0", N.actuator.b0, Some("1/s2"), ACTUATOR_SQUARE_RANGE,
            "Actuator G(s) = b0/(s^2 + a1 s + a0): numerator gain b0, 1/s^2");
        /// Actuator damping coefficient a1 (1/s).
        pub A1 => a1 = parameter("actuator.a1", N.actuator.a1, Some("1/s"), ACTUATOR_DAMPING_RANGE,
            "Actuator G(s): coefficient a1, 1/s");
        /// Actuator stiffness coefficient a0 (1/s^2).
        pub A0 => a0 = parameter("actuator.a0", N.actuator.a0, Some("1/s2"), ACTUATOR_SQUARE_RANGE,
            "Actuator G(s): coefficient a0, 1/s^2");
    }
    /// Passive viscous coefficient k_xa (N s/m).
    pub K_XA => k_xa = parameter("k_xa", N.k_xa, Some("N.s/m"), FORCE_COEFFICIENT_RANGE,
        "MR damper viscous coefficient, passive part, N s/m (paper: 9.78 N s/cm)");
    /// Voltage-dependent viscous coefficient k_xb (N s/(m V)).
    pub K_XB => k_xb = parameter("k_xb", N.k_xb, Some("N.s/(m.V)"), FORCE_COEFFICIENT_RANGE,
        "MR damper viscous coefficient per volt, N s/(m V) (paper: 40.75 N s/(cm V))");
    /// Passive Dahl force k_wa (N).
    pub K_WA => k_wa = parameter("k_wa", N.k_wa, Some("N"), FORCE_COEFFICIENT_RANGE,
        "MR damper Dahl (dry-friction) force, passive part, N");
    /// Voltage-dependent Dahl force k_wb (N/V).
    pub K_WB => k_wb = parameter("k_wb", N.k_wb, Some("N/V"), FORCE_COEFFICIENT_RANGE,
        "MR damper Dahl force per volt, N/V");
    /// Dahl shape parameter rho (1/m).
    pub RHO => rho = parameter("rho", N.rho, Some("1/m"), RHO_RANGE,
        "Dahl model shape parameter, 1/m (paper: 47.95 1/cm)");
    /// Low voltage of the bang-bang rule (V).
    pub V_MIN => v_min = parameter("V_min", N.v_min, Some("V"), VOLTAGE_RANGE,
        "Bang-bang low voltage, V (decision: 0 V; the paper gives no range)");
    /// High voltage of the bang-bang rule (V).
    pub V_MAX => v_max = parameter("V_max", N.v_max, Some("V"), VOLTAGE_RANGE,
        "Bang-bang high voltage, V (decision: 2.25 V; the paper gives no range)");
    /// Load-cell noise standard deviation (N).
    pub SIGMA_F => sigma_f = parameter("sigma_f", N.sigma_f, Some("N"), NOISE_RANGE,
        "Load-cell noise standard deviation, N (decision: 2.18 N, the benchmark's noise power 1.16e-3 at 4096 Hz)");
    /// Seed of the load-cell noise generator.
    pub NOISE_SEED => noise_seed = integer_parameter("noise_seed", N.noise_seed as i32, Range::NonNegative,
        "Seed of the load-cell noise generator (ChaCha8); the same seed gives the same run bit for bit");
    /// Whether the load-cell noise is added.
    pub NOISE_ON => noise_on = boolean_parameter("noise_on", N.noise_on,
        "Add the load-cell noise to the measured force (draws advance either way)");
    /// Actuator command u (m).
    pub U = input("u", 0.0, Some("m"), "Actuator command, m, held over the step");
    /// Piston displacement x_m (m).
    pub X_M = output("x_m", Some("m"), [], "Piston (damper) displacement, m");
    /// Piston velocity (m/s).
    pub V_M = output("v_m", Some("m/s"), [],
        "Piston (damper) velocity from the actuator state, m/s");
    /// Damper force generated (N).
    pub F = output("f", Some("N"), [], "Force generated by the MR damper, N");
    /// Force reported by the load cell (N).
    pub F_MEASURED = output("f_measured", Some("N"), [],
        "Force reported by the load cell: f plus noise, N");
    /// Applied voltage (V).
    pub VOLTAGE = output("voltage", Some("V"), [],
        "Voltage applied over the last internal step by the bang-bang rule, V");
    /// Dahl state w.
    pub W = output("w", None, [], "Dahl hysteresis state w, dimensionless, |w| <= 1");
}

/// The damper FMU model.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DamperFmu {
    /// The actuator, damper and load cell.
    pub damper: Damper,
}

impl Model for DamperFmu {
    const INFO: ModelInfo = ModelInfo {
        model_name: "srths.Damper",
        model_identifier: "srths_damper",
        description: "Virtual physical substructure of srths: servo-hydraulic actuator in series with a viscous + Dahl MR damper, bang-bang voltage, noisy load cell",
        version: env!("CARGO_PKG_VERSION"),
        documentation: include_str!("../doc/index.html"),
        default_step: SIM_STEP,
    };

    const VARIABLES: &'static [Variable] = VARIABLES;

    fn initialize(values: &Values, _msg: &mut Messages) -> Result<Self, String> {
        let p = DamperParams::from_values(values);
        Ok(DamperFmu {
            damper: Damper::new(&p)?,
        })
    }

    fn calculate(&self, values: &mut Values) {
        let d = &self.damper;
        values.set_real(X_M, d.displacement());
        values.set_real(V_M, d.velocity());
        values.set_real(F, d.force());
        values.set_real(F_MEASURED, d.measured_force());
        values.set_real(VOLTAGE, d.voltage());
        values.set_real(W, d.dahl_state());
    }

    fn internal_steps(&self, h: f64) -> f64 {
        substeps(h, SIM_STEP).0 as f64
    }

    fn do_step(
        &mut self,
        values: &Values,
        _t: f64,
        h: f64,
        _msg: &mut Messages,
    ) -> Result<(), String> {
        self.damper.step(values.real(U), h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variable_table_and_committed_model_description_agree() {
        srths_fmi::description::assert_model_consistent::<DamperFmu>(env!("CARGO_MANIFEST_DIR"));
    }

    #[test]
    fn start_values_are_the_nominal_parameters() {
        let values = Values::start(DamperFmu::VARIABLES);
        let built = DamperFmu::initialize(&values, &mut Messages::default()).unwrap();
        assert_eq!(built.damper.params(), &DamperParams::NOMINAL);
    }
}
