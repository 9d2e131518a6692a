//! The interface the coupling engine drives: a unit with named real inputs and outputs that
//! advances by fixed communication steps. Back ends: FMU instances ([`crate::fmu_backend`]),
//! the models in-process ([`crate::rust_backend`]) and the ground-motion source
//! ([`GroundMotionUnit`]).

use crate::study::EXCITATION;
use anyhow::{Result, bail};
use std::sync::Arc;

/// A resolved variable of a unit (its value reference).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(transparent)]
pub struct VarHandle(pub u32);

impl VarHandle {
    /// The handles as plain `u32`s (the value-reference array), without a copy.
    pub fn as_u32s(handles: &[VarHandle]) -> &[u32] {
        // SAFETY: VarHandle is repr(transparent) over u32, so the slices have the same layout.
        unsafe { std::slice::from_raw_parts(handles.as_ptr().cast::<u32>(), handles.len()) }
    }
}

/// A coupled unit. Values are SI as declared by the unit's variables.
pub trait Substructure: Send {
    /// The unit's name in the study.
    fn name(&self) -> &str;
    /// Resolves an input variable by name.
    fn input(&self, var: &str) -> Result<VarHandle>;
    /// Resolves an output variable by name.
    fn output(&self, var: &str) -> Result<VarHandle>;
    /// Sets inputs (`handles[i]` to `values[i]`), held over the next step.
    fn set_inputs(&mut self, handles: &[VarHandle], values: &[f64]) -> Result<()>;
    /// Reads outputs at the current time into `values`.
    fn get_outputs(&mut self, handles: &[VarHandle], values: &mut [f64]) -> Result<()>;
    /// Advances from `t` to `t + h` (s).
    fn step(&mut self, t: f64, h: f64) -> Result<()>;
}

/// Resolves `var` in a fixed list of names; the error names the unit, the variable and the
/// choices.
pub fn resolve(unit: &str, kind: &str, names: &[&str], var: &str) -> Result<VarHandle> {
    match names.iter().position(|n| *n == var) {
        Some(i) => Ok(VarHandle(i as u32)),
        None => bail!("unit {unit} has no {kind} {var:?} (it has {names:?})"),
    }
}

/// The ground motion as a unit without inputs, called [`EXCITATION`]: output `a_g` (m/s^2) is
/// the excitation sample at the current step.
pub struct GroundMotionUnit {
    accel: Arc<Vec<f64>>,
    k: usize,
}

impl GroundMotionUnit {
    /// A source that plays `accel` (samples at the communication step) from step 0.
    pub fn new(accel: Arc<Vec<f64>>) -> Self {
        GroundMotionUnit { accel, k: 0 }
    }
}

impl Substructure for GroundMotionUnit {
    fn name(&self) -> &str {
        EXCITATION
    }
    fn input(&self, var: &str) -> Result<VarHandle> {
        resolve(EXCITATION, "input", &[], var)
    }
    fn output(&self, var: &str) -> Result<VarHandle> {
        resolve(EXCITATION, "output", &["a_g"], var)
    }
    fn set_inputs(&mut self, _: &[VarHandle], _: &[f64]) -> Result<()> {
        Ok(())
    }
    fn get_outputs(&mut self, handles: &[VarHandle], values: &mut [f64]) -> Result<()> {
        let Some(&a) = self.accel.get(self.k) else {
            bail!("the ground motion ends at step {}", self.accel.len() - 1);
        };
        values[..handles.len()].fill(a);
        Ok(())
    }
    fn step(&mut self, _t: f64, _h: f64) -> Result<()> {
        self.k += 1;
        Ok(())
    }
}
