//! The interface the coupling engine drives: a unit with named inputs and outputs (Real,
//! Integer or Boolean) that advances by communication steps. Back ends: FMU instances
//! ([`crate::fmu_backend`]), the models in-process ([`crate::rust_backend`]) and the
//! ground-motion source ([`GroundMotionUnit`]).

use crate::importer::{Causality, ModelDescription, VariableType};
use crate::study::EXCITATION;
use anyhow::{Result, anyhow, bail};
use std::sync::Arc;

/// The type of a value the coupling moves between units.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    /// fmi2Real (f64).
    Real,
    /// fmi2Integer (i32), also an Enumeration.
    Integer,
    /// fmi2Boolean.
    Boolean,
}

/// Which side of a unit a variable is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// An input (causality `input`).
    Input,
    /// Something the coupling can read (causality `output` or `calculatedParameter`).
    Output,
}

/// Resolves `var` of unit `unit` in a model description: its value reference and type. The
/// error names the unit, the variable, and what it is instead.
pub fn resolve_variable(
    md: &ModelDescription,
    unit: &str,
    var: &str,
    dir: Direction,
) -> Result<(VarHandle, ValueType)> {
    let v = md.variable(var).map_err(|e| anyhow!("unit {unit}: {e}"))?;
    let allowed: &[Causality] = match dir {
        Direction::Input => &[Causality::Input],
        Direction::Output => &[Causality::Output, Causality::CalculatedParameter],
    };
    if !allowed.contains(&v.causality) {
        bail!(
            "unit {unit}: variable {var:?} has causality {:?}, expected one of {allowed:?}",
            v.causality
        );
    }
    let ty = match v.variable_type {
        VariableType::Real { .. } => ValueType::Real,
        VariableType::Integer { .. } | VariableType::Enumeration { .. } => ValueType::Integer,
        VariableType::Boolean { .. } => ValueType::Boolean,
        _ => bail!("unit {unit}: variable {var:?} is a String, which the coupling does not move"),
    };
    Ok((VarHandle(v.value_reference), ty))
}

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

/// [`resolve_variable`] for a Real variable (what [`Substructure::input`] and
/// [`Substructure::output`] resolve).
pub fn resolve_real(
    md: &ModelDescription,
    unit: &str,
    var: &str,
    dir: Direction,
) -> Result<VarHandle> {
    match resolve_variable(md, unit, var, dir)? {
        (h, ValueType::Real) => Ok(h),
        (_, ty) => bail!("unit {unit}: variable {var:?} is {ty:?}, not Real"),
    }
}

/// A coupled unit. Values are SI as declared by the unit's variables.
pub trait Substructure: Send {
    /// The unit's name in the study.
    fn name(&self) -> &str;
    /// Resolves a Real input variable by name.
    fn input(&self, var: &str) -> Result<VarHandle>;
    /// Resolves a Real output variable by name.
    fn output(&self, var: &str) -> Result<VarHandle>;
    /// Resolves a variable of any type the coupling moves: its handle and type. A unit with
    /// Real variables only keeps this default.
    fn variable(&self, var: &str, dir: Direction) -> Result<(VarHandle, ValueType)> {
        let h = match dir {
            Direction::Input => self.input(var)?,
            Direction::Output => self.output(var)?,
        };
        Ok((h, ValueType::Real))
    }
    /// Sets Real inputs (`handles[i]` to `values[i]`), held over the next step.
    fn set_inputs(&mut self, handles: &[VarHandle], values: &[f64]) -> Result<()>;
    /// Reads Real outputs at the current time into `values`.
    fn get_outputs(&mut self, handles: &[VarHandle], values: &mut [f64]) -> Result<()>;
    /// Sets Integer inputs.
    fn set_integers(&mut self, _handles: &[VarHandle], _values: &[i32]) -> Result<()> {
        bail!("unit {} has no Integer inputs", self.name())
    }
    /// Reads Integer outputs.
    fn get_integers(&mut self, _handles: &[VarHandle], _values: &mut [i32]) -> Result<()> {
        bail!("unit {} has no Integer outputs", self.name())
    }
    /// Sets Boolean inputs.
    fn set_booleans(&mut self, _handles: &[VarHandle], _values: &[bool]) -> Result<()> {
        bail!("unit {} has no Boolean inputs", self.name())
    }
    /// Reads Boolean outputs.
    fn get_booleans(&mut self, _handles: &[VarHandle], _values: &mut [bool]) -> Result<()> {
        bail!("unit {} has no Boolean outputs", self.name())
    }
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
