//! The structure as an FMI 2.0 Co-Simulation model: its variable table (the single source of
//! the model description) and the [`Model`](srths_fmi::Model) implementation. The C exports are in the thin
//! `fmu-structure/fmu` crate.

use serde::{Deserialize, Serialize};
use srths_fmi::{Messages, Model, ModelInfo, Range, Values, Variable};
use srths_numerics::{SIM_STEP, substeps};

use crate::{Structure, StructureParams};

const N: StructureParams = StructureParams::NOMINAL;

/// Physical range of the beam and column lengths L_b, L_c: 5 cm to 50 m (m). The paper's
/// campaigns draw them lognormal (unbounded above): the range truncates the distribution at
/// more than 20 standard deviations of its logarithm from the nominal value on either side.
pub const LENGTH_RANGE: Range = Range::Between(0.05, 50.0);
/// Physical range of the floor mass m: 1 kg to 1e8 kg (100,000 t) per floor (kg). The
/// campaigns' lognormal m (mean 1000 kg, CV 20 %) is truncated at more than 30 standard
/// deviations of its logarithm.
pub const MASS_RANGE: Range = Range::Between(1.0, 1e8);
/// Physical range of the modal damping ratio zeta: 1e-4 to 1 (critical damping). The
/// campaigns' lognormal zeta (mean 0.05, CV 20 %) is truncated at more than 15 standard
/// deviations of its logarithm.
pub const DAMPING_RANGE: Range = Range::Between(1e-4, 1.0);
/// Physical range of Young's modulus E: 1 MPa (soft polymers) to 10 TPa (beyond diamond) (Pa).
pub const MODULUS_RANGE: Range = Range::Between(1e6, 1e13);
/// Physical range of the second moments of area I_c, I_b: 1e-12 to 10 m^4.
pub const AREA_MOMENT_RANGE: Range = Range::Between(1e-12, 10.0);

srths_fmi::variables! {
    params StructureParams;
    /// Beam length L_b (m).
    pub L_B => l_b = parameter("L_b", N.l_b, Some("m"), LENGTH_RANGE, "Beam length (bay width), m");
    /// Column length L_c (m).
    pub L_C => l_c = parameter("L_c", N.l_c, Some("m"), LENGTH_RANGE,
        "Column length (story height), m");
    /// Floor mass m (kg).
    pub M => m = parameter("m", N.m, Some("kg"), MASS_RANGE, "Mass of each floor, kg");
    /// Modal damping ratio zeta.
    pub ZETA => zeta = parameter("zeta", N.zeta, None, DAMPING_RANGE,
        "Modal damping ratio, the same in all three modes (classical modal damping), dimensionless");
    /// Young's modulus E (Pa).
    pub E => e = parameter("E", N.e, Some("Pa"), MODULUS_RANGE, "Young's modulus of the steel, Pa");
    /// Column second moment of area I_c (m^4).
    pub I_C => i_c = parameter("I_c", N.i_c, Some("m4"), AREA_MOMENT_RANGE,
        "Second moment of area of a column, m^4");
    /// Beam second moment of area I_b (m^4).
    pub I_B => i_b = parameter("I_b", N.i_b, Some("m4"), AREA_MOMENT_RANGE,
        "Second moment of area of a beam, m^4");
    /// Ground acceleration a_g (m/s^2).
    pub A_G = input("a_g", 0.0, Some("m/s2"), "Ground acceleration, m/s^2, held over the step");
    /// Damper force f (N).
    pub F = input("f", 0.0, Some("N"),
        "Damper force between ground and floor 1, opposing floor 1's motion, N, held over the step");
    /// Floor displacements x[1..3] (m).
    pub X = [
        output("x[1]", Some("m"), [], "Floor 1 displacement relative to the ground, m"),
        output("x[2]", Some("m"), [], "Floor 2 displacement relative to the ground, m"),
        output("x[3]", Some("m"), [], "Floor 3 displacement relative to the ground, m"),
    ];
    /// Floor velocities v[1..3] (m/s).
    pub V = [
        output("v[1]", Some("m/s"), [], "Floor 1 velocity relative to the ground, m/s"),
        output("v[2]", Some("m/s"), [], "Floor 2 velocity relative to the ground, m/s"),
        output("v[3]", Some("m/s"), [], "Floor 3 velocity relative to the ground, m/s"),
    ];
    /// Relative floor accelerations a[1..3] (m/s^2): direct feedthrough from a_g and f.
    pub A = [
        output("a[1]", Some("m/s2"), [A_G, F],
            "Floor 1 acceleration relative to the ground, m/s^2"),
        output("a[2]", Some("m/s2"), [A_G, F],
            "Floor 2 acceleration relative to the ground, m/s^2"),
        output("a[3]", Some("m/s2"), [A_G, F],
            "Floor 3 acceleration relative to the ground, m/s^2"),
    ];
    /// Natural circular frequencies omega[1..3] (rad/s), ascending.
    pub OMEGA = [
        calculated_parameter("omega[1]", Some("rad/s"), "First natural circular frequency, rad/s"),
        calculated_parameter("omega[2]", Some("rad/s"), "Second natural circular frequency, rad/s"),
        calculated_parameter("omega[3]", Some("rad/s"), "Third natural circular frequency, rad/s"),
    ];
}

/// The structure FMU model.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StructureFmu {
    /// The frame and its state.
    pub structure: Structure,
}

impl Model for StructureFmu {
    const INFO: ModelInfo = ModelInfo {
        model_name: "srths.Structure",
        model_identifier: "srths_structure",
        description: "Numerical substructure of srths: 3-story, 2-bay steel moment frame (benchmark frame), RK4 at 1/4096 s",
        version: env!("CARGO_PKG_VERSION"),
        documentation: include_str!("../doc/index.html"),
        default_step: SIM_STEP,
    };

    const VARIABLES: &'static [Variable] = VARIABLES;

    fn initialize(values: &Values, msg: &mut Messages) -> Result<Self, String> {
        let p = StructureParams::from_values(values);
        let structure = Structure::new(&p)?;
        let w = structure.matrices().omega;
        msg.event(format!(
            "natural frequencies {:.4}, {:.4}, {:.4} rad/s",
            w[0], w[1], w[2]
        ));
        Ok(StructureFmu { structure })
    }

    fn calculate(&self, values: &mut Values) {
        let s = &self.structure;
        let (x, v) = (s.displacements(), s.velocities());
        let a = s.accelerations(values.real(A_G), values.real(F));
        let w = s.matrices().omega;
        for i in 0..3 {
            values.set_real(X[i], x[i]);
            values.set_real(V[i], v[i]);
            values.set_real(A[i], a[i]);
            values.set_real(OMEGA[i], w[i]);
        }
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
        self.structure.step(values.real(A_G), values.real(F), h);
        let z = self.structure.state();
        match z.iter().position(|z| !z.is_finite()) {
            Some(i) => Err(format!(
                "the structure's state {} is {}, not finite (the frame left its domain)",
                if i < 3 { X[i].name } else { V[i - 3].name },
                z[i]
            )),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variable_table_and_committed_model_description_agree() {
        srths_fmi::description::assert_model_consistent::<StructureFmu>(env!("CARGO_MANIFEST_DIR"));
    }

    #[test]
    fn start_values_are_the_nominal_parameters() {
        let values = Values::start(StructureFmu::VARIABLES);
        assert_eq!(
            StructureParams::from_values(&values),
            StructureParams::NOMINAL
        );
    }
}
