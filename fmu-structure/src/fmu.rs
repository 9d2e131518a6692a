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

/// Beam length L_b (m).
pub const L_B: Variable = Variable::parameter(
    0,
    "L_b",
    N.l_b,
    Some("m"),
    LENGTH_RANGE,
    "Beam length (bay width), m",
);
/// Column length L_c (m).
pub const L_C: Variable = Variable::parameter(
    1,
    "L_c",
    N.l_c,
    Some("m"),
    LENGTH_RANGE,
    "Column length (story height), m",
);
/// Floor mass m (kg).
pub const M: Variable = Variable::parameter(
    2,
    "m",
    N.m,
    Some("kg"),
    MASS_RANGE,
    "Mass of each floor, kg",
);
/// Modal damping ratio zeta.
pub const ZETA: Variable = Variable::parameter(
    3,
    "zeta",
    N.zeta,
    None,
    DAMPING_RANGE,
    "Modal damping ratio, the same in all three modes (classical modal damping), dimensionless",
);
/// Young's modulus E (Pa).
pub const E: Variable = Variable::parameter(
    4,
    "E",
    N.e,
    Some("Pa"),
    MODULUS_RANGE,
    "Young's modulus of the steel, Pa",
);
/// Column second moment of area I_c (m^4).
pub const I_C: Variable = Variable::parameter(
    5,
    "I_c",
    N.i_c,
    Some("m4"),
    AREA_MOMENT_RANGE,
    "Second moment of area of a column, m^4",
);
/// Beam second moment of area I_b (m^4).
pub const I_B: Variable = Variable::parameter(
    6,
    "I_b",
    N.i_b,
    Some("m4"),
    AREA_MOMENT_RANGE,
    "Second moment of area of a beam, m^4",
);
/// Ground acceleration a_g (m/s^2).
pub const A_G: Variable = Variable::input(
    7,
    "a_g",
    0.0,
    Some("m/s2"),
    "Ground acceleration, m/s^2, held over the step",
);
/// Damper force f (N).
pub const F: Variable = Variable::input(
    8,
    "f",
    0.0,
    Some("N"),
    "Damper force between ground and floor 1, opposing floor 1's motion, N, held over the step",
);
/// Floor displacements x[1..3] (m).
pub const X: [Variable; 3] = [
    Variable::output(
        9,
        "x[1]",
        Some("m"),
        &[],
        "Floor 1 displacement relative to the ground, m",
    ),
    Variable::output(
        10,
        "x[2]",
        Some("m"),
        &[],
        "Floor 2 displacement relative to the ground, m",
    ),
    Variable::output(
        11,
        "x[3]",
        Some("m"),
        &[],
        "Floor 3 displacement relative to the ground, m",
    ),
];
/// Floor velocities v[1..3] (m/s).
pub const V: [Variable; 3] = [
    Variable::output(
        12,
        "v[1]",
        Some("m/s"),
        &[],
        "Floor 1 velocity relative to the ground, m/s",
    ),
    Variable::output(
        13,
        "v[2]",
        Some("m/s"),
        &[],
        "Floor 2 velocity relative to the ground, m/s",
    ),
    Variable::output(
        14,
        "v[3]",
        Some("m/s"),
        &[],
        "Floor 3 velocity relative to the ground, m/s",
    ),
];
/// Relative floor accelerations a[1..3] (m/s^2): direct feedthrough from a_g and f.
pub const A: [Variable; 3] = [
    Variable::output(
        15,
        "a[1]",
        Some("m/s2"),
        &[7, 8],
        "Floor 1 acceleration relative to the ground, m/s^2",
    ),
    Variable::output(
        16,
        "a[2]",
        Some("m/s2"),
        &[7, 8],
        "Floor 2 acceleration relative to the ground, m/s^2",
    ),
    Variable::output(
        17,
        "a[3]",
        Some("m/s2"),
        &[7, 8],
        "Floor 3 acceleration relative to the ground, m/s^2",
    ),
];
/// Natural circular frequencies omega[1..3] (rad/s), ascending.
pub const OMEGA: [Variable; 3] = [
    Variable::calculated_parameter(
        18,
        "omega[1]",
        Some("rad/s"),
        "First natural circular frequency, rad/s",
    ),
    Variable::calculated_parameter(
        19,
        "omega[2]",
        Some("rad/s"),
        "Second natural circular frequency, rad/s",
    ),
    Variable::calculated_parameter(
        20,
        "omega[3]",
        Some("rad/s"),
        "Third natural circular frequency, rad/s",
    ),
];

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

    const VARIABLES: &'static [Variable] = &[
        L_B, L_C, M, ZETA, E, I_C, I_B, A_G, F, X[0], X[1], X[2], V[0], V[1], V[2], A[0], A[1],
        A[2], OMEGA[0], OMEGA[1], OMEGA[2],
    ];

    fn initialize(values: &Values, msg: &mut Messages) -> Result<Self, String> {
        let p = StructureParams {
            l_b: values.real(&L_B),
            l_c: values.real(&L_C),
            m: values.real(&M),
            zeta: values.real(&ZETA),
            e: values.real(&E),
            i_c: values.real(&I_C),
            i_b: values.real(&I_B),
        };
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
        let a = s.accelerations(values.real(&A_G), values.real(&F));
        let w = s.matrices().omega;
        for i in 0..3 {
            values.set_real(&X[i], x[i]);
            values.set_real(&V[i], v[i]);
            values.set_real(&A[i], a[i]);
            values.set_real(&OMEGA[i], w[i]);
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
        self.structure.step(values.real(&A_G), values.real(&F), h);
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
}
