//! The model description as the test host reads it: the schema crate's type and validation pass
//! (`srths-fmi-schema`, the same the importer uses), plus look-ups that panic naming the model,
//! as a test wants. The FMI rules the FMUs must meet are
//! [`ModelDescription::check_fmi_rules`].

pub use srths_fmi_schema::fmi2::{BaseType, Causality, ModelDescription, Variable};

/// The test host's look-ups on a model description.
pub trait HostLookups {
    /// The variable with this name; panics naming the model if there is none.
    fn var(&self, name: &str) -> &Variable;
    /// The value reference of the variable with this name.
    fn vr(&self, name: &str) -> u32;
    /// The variables of one causality and base type, in order.
    fn select(&self, causality: Causality, ty: BaseType) -> Vec<&Variable>;
    /// One past the largest value reference: a value reference no variable has.
    fn unknown_vr(&self) -> u32;
    /// The DefaultExperiment step size (s), if given.
    fn default_step(&self) -> Option<f64>;
}

impl HostLookups for ModelDescription {
    fn var(&self, name: &str) -> &Variable {
        self.variable(name).unwrap_or_else(|e| panic!("{e}"))
    }

    fn vr(&self, name: &str) -> u32 {
        self.var(name).value_reference
    }

    fn select(&self, causality: Causality, ty: BaseType) -> Vec<&Variable> {
        self.variables
            .iter()
            .filter(|v| v.causality == causality && v.variable_type.base_type() == ty)
            .collect()
    }

    fn unknown_vr(&self) -> u32 {
        self.variables
            .iter()
            .map(|v| v.value_reference)
            .max()
            .map_or(0, |m| m + 1)
    }

    fn default_step(&self) -> Option<f64> {
        self.default_experiment.and_then(|d| d.step_size)
    }
}
