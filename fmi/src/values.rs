//! The current values of all variables of one instance, indexed by value reference.

use serde::{Deserialize, Serialize};

use crate::variable::{Kind, Variable};

/// One variable's current value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    /// fmi2Real.
    Real(f64),
    /// fmi2Integer.
    Integer(i32),
    /// fmi2Boolean.
    Boolean(bool),
    /// fmi2String.
    String(String),
}

/// The values of every variable of a model, indexed by value reference (which the layer
/// requires to equal the position in the variable table). Calculated variables start at zero.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values(Vec<Value>);

impl Values {
    /// The start values of a variable table.
    pub fn start(vars: &[Variable]) -> Values {
        Values(
            vars.iter()
                .map(|v| match v.kind {
                    Kind::Real(s) => Value::Real(s.unwrap_or(0.0)),
                    Kind::Integer(s) => Value::Integer(s.unwrap_or(0)),
                    Kind::Boolean(s) => Value::Boolean(s.unwrap_or(false)),
                    Kind::String(s) => Value::String(s.unwrap_or("").to_owned()),
                })
                .collect(),
        )
    }

    /// The value at a value reference, if there is one.
    pub fn get(&self, vr: u32) -> Option<&Value> {
        self.0.get(vr as usize)
    }

    /// Mutable access to the value at a value reference.
    pub fn get_mut(&mut self, vr: u32) -> Option<&mut Value> {
        self.0.get_mut(vr as usize)
    }

    /// The Real value of `var`. Panics if `var` is not a Real of this table (a programming
    /// error of the model; the layer turns the panic into fmi2Fatal).
    pub fn real(&self, var: &Variable) -> f64 {
        match self.0[var.vr as usize] {
            Value::Real(x) => x,
            ref other => panic!("variable {} is not Real but {other:?}", var.name),
        }
    }

    /// Sets the Real value of `var` (see [`Values::real`] for the contract).
    pub fn set_real(&mut self, var: &Variable, x: f64) {
        match &mut self.0[var.vr as usize] {
            Value::Real(slot) => *slot = x,
            other => panic!("variable {} is not Real but {other:?}", var.name),
        }
    }

    /// The Integer value of `var`.
    pub fn integer(&self, var: &Variable) -> i32 {
        match self.0[var.vr as usize] {
            Value::Integer(x) => x,
            ref other => panic!("variable {} is not Integer but {other:?}", var.name),
        }
    }

    /// Sets the Integer value of `var`.
    pub fn set_integer(&mut self, var: &Variable, x: i32) {
        match &mut self.0[var.vr as usize] {
            Value::Integer(slot) => *slot = x,
            other => panic!("variable {} is not Integer but {other:?}", var.name),
        }
    }

    /// The Boolean value of `var`.
    pub fn boolean(&self, var: &Variable) -> bool {
        match self.0[var.vr as usize] {
            Value::Boolean(x) => x,
            ref other => panic!("variable {} is not Boolean but {other:?}", var.name),
        }
    }

    /// Sets the Boolean value of `var`.
    pub fn set_boolean(&mut self, var: &Variable, x: bool) {
        match &mut self.0[var.vr as usize] {
            Value::Boolean(slot) => *slot = x,
            other => panic!("variable {} is not Boolean but {other:?}", var.name),
        }
    }
}
