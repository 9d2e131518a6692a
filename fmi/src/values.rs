//! The current values of all variables of one instance, indexed by value reference.
//!
//! Storage is one typed array per FMI type, each as long as the variable table and indexed by
//! value reference (which the layer requires to equal the table position), so that a model's
//! read or write is a single indexed load or store on the 4096 Hz hot path.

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

/// The values of every variable of a model. Calculated variables start at zero (or false, or
/// the empty string); the slots of the other types at a value reference are unused.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values {
    pub(crate) reals: Vec<f64>,
    pub(crate) integers: Vec<i32>,
    pub(crate) booleans: Vec<bool>,
    pub(crate) strings: Vec<String>,
}

impl Values {
    /// The start values of a variable table.
    pub fn start(vars: &[Variable]) -> Values {
        let n = vars.len();
        let mut v = Values {
            reals: vec![0.0; n],
            integers: vec![0; n],
            booleans: vec![false; n],
            strings: vec![String::new(); n],
        };
        for (i, var) in vars.iter().enumerate() {
            match var.kind {
                Kind::Real(s) => v.reals[i] = s.unwrap_or(0.0),
                Kind::Integer(s) => v.integers[i] = s.unwrap_or(0),
                Kind::Boolean(s) => v.booleans[i] = s.unwrap_or(false),
                Kind::String(s) => v.strings[i] = s.unwrap_or("").to_owned(),
            }
        }
        v
    }

    /// The value of `var`, typed by the variable's kind.
    pub fn get(&self, var: &Variable) -> Value {
        let i = var.vr as usize;
        match var.kind {
            Kind::Real(_) => Value::Real(self.reals[i]),
            Kind::Integer(_) => Value::Integer(self.integers[i]),
            Kind::Boolean(_) => Value::Boolean(self.booleans[i]),
            Kind::String(_) => Value::String(self.strings[i].clone()),
        }
    }

    /// The Real value of `var` (a Real of this model's table).
    #[inline]
    pub fn real(&self, var: &Variable) -> f64 {
        debug_assert!(
            matches!(var.kind, Kind::Real(_)),
            "{} is not Real",
            var.name
        );
        self.reals[var.vr as usize]
    }

    /// Sets the Real value of `var`.
    #[inline]
    pub fn set_real(&mut self, var: &Variable, x: f64) {
        debug_assert!(
            matches!(var.kind, Kind::Real(_)),
            "{} is not Real",
            var.name
        );
        self.reals[var.vr as usize] = x;
    }

    /// The Integer value of `var`.
    #[inline]
    pub fn integer(&self, var: &Variable) -> i32 {
        debug_assert!(
            matches!(var.kind, Kind::Integer(_)),
            "{} is not Integer",
            var.name
        );
        self.integers[var.vr as usize]
    }

    /// Sets the Integer value of `var`.
    #[inline]
    pub fn set_integer(&mut self, var: &Variable, x: i32) {
        debug_assert!(
            matches!(var.kind, Kind::Integer(_)),
            "{} is not Integer",
            var.name
        );
        self.integers[var.vr as usize] = x;
    }

    /// The Boolean value of `var`.
    #[inline]
    pub fn boolean(&self, var: &Variable) -> bool {
        debug_assert!(
            matches!(var.kind, Kind::Boolean(_)),
            "{} is not Boolean",
            var.name
        );
        self.booleans[var.vr as usize]
    }

    /// Sets the Boolean value of `var`.
    #[inline]
    pub fn set_boolean(&mut self, var: &Variable, x: bool) {
        debug_assert!(
            matches!(var.kind, Kind::Boolean(_)),
            "{} is not Boolean",
            var.name
        );
        self.booleans[var.vr as usize] = x;
    }

    /// The String value of `var`.
    pub fn string(&self, var: &Variable) -> &str {
        debug_assert!(
            matches!(var.kind, Kind::String(_)),
            "{} is not String",
            var.name
        );
        &self.strings[var.vr as usize]
    }

    /// Sets the String value of `var`.
    pub fn set_string(&mut self, var: &Variable, x: &str) {
        debug_assert!(
            matches!(var.kind, Kind::String(_)),
            "{} is not String",
            var.name
        );
        x.clone_into(&mut self.strings[var.vr as usize]);
    }
}
