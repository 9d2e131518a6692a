//! Time integration of the frame under ground acceleration and the damper force.
//!
//! Equation of motion (docs/model.md section 2, the paper's Eq. 4 sign), in floor displacements x
//! relative to the ground:
//!
//! M x'' + C x' + K x = -M 1 a_g - e1 f,
//!
//! with a_g the ground acceleration (m/s^2) and f the damper force (N) acting between the ground
//! and floor 1 and opposing floor 1's motion. State z = [x; x'], integrated with classic RK4 at an
//! internal step of at most [`SIM_STEP`], inputs held over each communication step.

use nalgebra::{Matrix3, Vector3, Vector6};
use serde::{Deserialize, Serialize};
use srths_numerics::{SIM_STEP, rk4_step, substeps};

use crate::frame::FrameMatrices;
use crate::params::StructureParams;

/// The numerical substructure: frame matrices, the precomputed state-equation coefficients and
/// the state.
///
/// Serialising a `Structure` captures everything needed to resume a run bit for bit (an FMU
/// state snapshot).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Structure {
    params: StructureParams,
    matrices: FrameMatrices,
    /// M^-1 K (1/s^2).
    minv_k: Matrix3<f64>,
    /// M^-1 C (1/s).
    minv_c: Matrix3<f64>,
    /// M^-1 e1, the floor accelerations per newton of damper force (1/kg).
    minv_e1: Vector3<f64>,
    /// State [x1, x2, x3 (m), x1', x2', x3' (m/s)], relative to the ground.
    z: Vector6<f64>,
}

impl Structure {
    /// A frame at rest built from `params`; fails (naming the parameter) on invalid parameters.
    pub fn new(params: &StructureParams) -> Result<Structure, String> {
        let matrices = FrameMatrices::new(params)?;
        let minv = matrices
            .mass
            .try_inverse()
            .ok_or("mass matrix is singular")?;
        Ok(Structure {
            params: *params,
            minv_k: minv * matrices.stiffness,
            minv_c: minv * matrices.damping,
            minv_e1: minv.column(0).into_owned(),
            matrices,
            z: Vector6::zeros(),
        })
    }

    /// The parameters the structure was built from.
    pub fn params(&self) -> &StructureParams {
        &self.params
    }

    /// Mass, stiffness, damping matrices and modes.
    pub fn matrices(&self) -> &FrameMatrices {
        &self.matrices
    }

    /// Floor displacements relative to the ground (m).
    pub fn displacements(&self) -> [f64; 3] {
        [self.z[0], self.z[1], self.z[2]]
    }

    /// Floor velocities relative to the ground (m/s).
    pub fn velocities(&self) -> [f64; 3] {
        [self.z[3], self.z[4], self.z[5]]
    }

    /// Floor accelerations relative to the ground (m/s^2) at the current state under the ground
    /// acceleration `a_g` (m/s^2) and the damper force `f` (N).
    pub fn accelerations(&self, a_g: f64, f: f64) -> [f64; 3] {
        let d = self.derivative(&self.z, &self.load(a_g, f));
        [d[3], d[4], d[5]]
    }

    /// The state [x (m); x' (m/s)], relative to the ground.
    pub fn state(&self) -> Vector6<f64> {
        self.z
    }

    /// Replaces the state [x (m); x' (m/s)], relative to the ground.
    pub fn set_state(&mut self, z: Vector6<f64>) {
        self.z = z;
    }

    /// Mechanical energy of the relative motion (J): kinetic 1/2 x'^T M x' plus strain
    /// 1/2 x^T K x.
    pub fn mechanical_energy(&self) -> f64 {
        let x = self.z.fixed_rows::<3>(0);
        let v = self.z.fixed_rows::<3>(3);
        0.5 * (v.dot(&(self.matrices.mass * v)) + x.dot(&(self.matrices.stiffness * x)))
    }

    /// Advances the state by the communication step `h` (s, positive and finite: the FMI layer
    /// checks it) with the ground acceleration `a_g` (m/s^2) and the damper force `f` (N) held,
    /// in equal RK4 steps of at most [`SIM_STEP`].
    pub fn step(&mut self, a_g: f64, f: f64, h: f64) {
        let (n, dt) = substeps(h, SIM_STEP);
        let load = self.load(a_g, f);
        for _ in 0..n {
            self.z = rk4_step(|z| self.derivative(z, &load), &self.z, dt);
        }
    }

    /// [`Structure::step`] with its inputs checked first: `h` finite and positive, `a_g` and `f`
    /// finite. The state is untouched on error.
    pub fn checked_step(&mut self, a_g: f64, f: f64, h: f64) -> Result<(), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "communication step h must be finite and positive, got {h} s"
            ));
        }
        if !a_g.is_finite() {
            return Err(format!(
                "ground acceleration a_g must be finite, got {a_g} m/s^2"
            ));
        }
        if !f.is_finite() {
            return Err(format!("damper force f must be finite, got {f} N"));
        }
        self.step(a_g, f, h);
        Ok(())
    }

    /// The input term of x'' = -M^-1 (K x + C x') - 1 a_g - M^-1 e1 f (m/s^2).
    fn load(&self, a_g: f64, f: f64) -> Vector3<f64> {
        -Vector3::repeat(a_g) - self.minv_e1 * f
    }

    /// dz/dt for the state `z` and the input term `load` (m/s^2).
    #[inline(always)]
    fn derivative(&self, z: &Vector6<f64>, load: &Vector3<f64>) -> Vector6<f64> {
        let x = z.fixed_rows::<3>(0);
        let v = z.fixed_rows::<3>(3);
        let acc = load - self.minv_k * x - self.minv_c * v;
        Vector6::new(v[0], v[1], v[2], acc[0], acc[1], acc[2])
    }
}
