//! The stricter FMI 2.0 rules an exporter must meet (sections 2.2.7 and 2.2.8), beyond what the
//! validation pass needs to use a model description. The ABI tests hold srths's own FMUs to
//! them; the importer does not refuse a third-party FMU for them.

use super::model::{BaseType, ModelDescription, Variable};
use super::{Causality as C, Error, Initial, Variability as V};

impl ModelDescription {
    /// Checks: value references unique per base type; causality, variability and initial in
    /// one of the combinations the standard allows, with a start value exactly where it is
    /// required or allowed; only Reals continuous; ModelStructure/Outputs listing exactly the
    /// outputs in index order with dependencies on inputs only; InitialUnknowns listing exactly
    /// the outputs without `initial="exact"` and the calculated parameters, in index order.
    ///
    /// The error names the variable by its 1-based index and name, or the ModelStructure list.
    pub fn check_fmi_rules(&self) -> Result<(), Error> {
        let error = |message: String| Error::Invalid {
            fmu: self.source.clone(),
            message,
        };
        for (i, v) in self.variables.iter().enumerate() {
            let at = |m: &str| error(format!("variable {} ({}): {m}", i + 1, v.name));
            let base = v.variable_type.base_type();
            if self.variables[..i]
                .iter()
                .any(|w| w.value_reference == v.value_reference && same_kind(w, base))
            {
                return Err(at("value reference used twice for one type"));
            }
            if !combination_allowed(v) {
                return Err(at(
                    "causality/variability/initial/start not allowed by FMI 2.0",
                ));
            }
            if v.variability == V::Continuous && base != BaseType::Real {
                return Err(at("only Real variables can be continuous"));
            }
        }
        let indices = |pred: &dyn Fn(&Variable) -> bool| -> Vec<usize> {
            (0..self.variables.len())
                .filter(|&i| pred(&self.variables[i]))
                .map(|i| i + 1)
                .collect()
        };
        let outputs = indices(&|v| v.causality == C::Output);
        let s = &self.model_structure;
        let listed: Vec<usize> = s.outputs.iter().map(|u| u.variable + 1).collect();
        if listed != outputs {
            return Err(error(format!(
                "ModelStructure/Outputs lists {listed:?}, the outputs are {outputs:?}"
            )));
        }
        for u in &s.outputs {
            for &d in u.dependencies.iter().flatten() {
                if self.variables[d].causality != C::Input {
                    return Err(error(format!(
                        "output {} depends on {}, not an input",
                        u.variable + 1,
                        d + 1
                    )));
                }
            }
        }
        let initial = indices(&|v| {
            (v.causality == C::Output && v.initial != Some(Initial::Exact))
                || v.causality == C::CalculatedParameter
        });
        let listed: Vec<usize> = s.initial_unknowns.iter().map(|u| u.variable + 1).collect();
        if listed != initial {
            return Err(error(format!(
                "ModelStructure/InitialUnknowns lists {listed:?}, expected {initial:?}"
            )));
        }
        Ok(())
    }
}

/// Whether `w` has base type `base` for value-reference purposes (an Enumeration is an
/// Integer).
fn same_kind(w: &Variable, base: BaseType) -> bool {
    let integer = |b| matches!(b, BaseType::Integer | BaseType::Enumeration);
    let b = w.variable_type.base_type();
    b == base || (integer(b) && integer(base))
}

/// FMI 2.0 section 2.2.7: the allowed causality/variability/initial combinations and when a
/// start value is required (`initial` exact or approx) or forbidden (calculated).
fn combination_allowed(v: &Variable) -> bool {
    let start = has_start(v);
    match (v.causality, v.variability) {
        (C::Parameter, V::Fixed | V::Tunable) => {
            v.initial.unwrap_or(Initial::Exact) == Initial::Exact && start
        }
        (C::CalculatedParameter, V::Fixed | V::Tunable) => {
            matches!(
                v.initial,
                None | Some(Initial::Calculated | Initial::Approx)
            ) && !(v.initial.is_none() && start)
        }
        (C::Input, V::Continuous | V::Discrete) => v.initial.is_none() && start,
        (C::Output, V::Continuous | V::Discrete) => match v.initial {
            Some(Initial::Exact | Initial::Approx) => start,
            Some(Initial::Calculated) | None => !start,
        },
        (C::Local, _) | (C::Independent, V::Continuous) => true,
        _ => false,
    }
}

fn has_start(v: &Variable) -> bool {
    use super::model::VariableType as T;
    match &v.variable_type {
        T::Real { start, .. } => start.is_some(),
        T::Integer { start, .. } | T::Enumeration { start, .. } => start.is_some(),
        T::Boolean { start, .. } => start.is_some(),
        T::String { start, .. } => start.is_some(),
    }
}
