//! The parameters of the 3-story, 2-bay steel moment frame (docs/model.md section 2).

use serde::{Deserialize, Serialize};

/// Geometry, mass, damping and section constants of the frame, in SI units.
///
/// The stochastic campaign varies `l_b`, `l_c`, `m` and `zeta` (docs/model.md section 8); `e`, `i_c`
/// and `i_b` are the benchmark's fixed steel constants.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StructureParams {
    /// Beam length, i.e. bay width (m).
    pub l_b: f64,
    /// Column length, i.e. story height (m).
    pub l_c: f64,
    /// Mass of each floor (kg).
    pub m: f64,
    /// Modal damping ratio, the same in all three modes (dimensionless).
    pub zeta: f64,
    /// Young's modulus of the steel (Pa).
    pub e: f64,
    /// Second moment of area of a column (m^4).
    pub i_c: f64,
    /// Second moment of area of a beam (m^4).
    pub i_b: f64,
}

impl StructureParams {
    /// The benchmark's nominal frame: L_b = 0.762 m, L_c = 0.635 m, m = 1000 kg, zeta = 0.05,
    /// E = 200 GPa, I_c = 1.048901e-6 m^4 (2.520 in^4), I_b = 2.55267e-7 m^4 (255267 mm^4).
    pub const NOMINAL: StructureParams = StructureParams {
        l_b: 0.762,
        l_c: 0.635,
        m: 1000.0,
        zeta: 0.05,
        e: 200e9,
        i_c: 1.048901e-6,
        i_b: 2.55267e-7,
    };

    /// Checks that every parameter is finite and strictly positive; the error names the first
    /// offending parameter and its value.
    pub fn validate(&self) -> Result<(), String> {
        let named = [
            ("l_b (beam length, m)", self.l_b),
            ("l_c (column length, m)", self.l_c),
            ("m (floor mass, kg)", self.m),
            ("zeta (modal damping ratio)", self.zeta),
            ("e (Young's modulus, Pa)", self.e),
            ("i_c (column second moment of area, m^4)", self.i_c),
            ("i_b (beam second moment of area, m^4)", self.i_b),
        ];
        for (name, value) in named {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!(
                    "structure parameter {name} must be finite and strictly positive, got {value}"
                ));
            }
        }
        Ok(())
    }
}

impl Default for StructureParams {
    fn default() -> Self {
        Self::NOMINAL
    }
}
