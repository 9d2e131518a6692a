//! The checked model description: what [`super::xml::FmiModelDescription::validate`] gives, with
//! every required attribute present, every value parsed, defaults applied, declared types
//! resolved and ModelStructure indices 0-based.

use std::collections::HashMap;

use super::{Causality, Error, Initial, NamingConvention, Variability};

/// `fmi2ValueReference`: the FMU's handle of a variable, unique per base type (aliases share one).
pub type ValueReference = u32;

/// The checked content of a `modelDescription.xml`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// Always "2.0" (anything else is rejected).
    pub fmi_version: String,
    /// The `modelName` attribute.
    pub model_name: String,
    /// The `guid` attribute, passed back to fmi2Instantiate.
    pub guid: String,
    /// The `description` attribute, if any.
    pub description: Option<String>,
    /// The `generationTool` attribute, if any.
    pub generation_tool: Option<String>,
    /// The `variableNamingConvention` attribute (default `flat`).
    pub variable_naming_convention: NamingConvention,
    /// The `<CoSimulation>` element.
    pub co_simulation: CoSimulation,
    /// The `<UnitDefinitions>`, in document order.
    pub unit_definitions: Vec<Unit>,
    /// The `<LogCategories>`, in document order.
    pub log_categories: Vec<LogCategory>,
    /// The `<DefaultExperiment>`, if any.
    pub default_experiment: Option<DefaultExperiment>,
    /// In document order: index i is the ScalarVariable that ModelStructure calls i + 1.
    pub variables: Vec<Variable>,
    /// The `<ModelStructure>`.
    pub model_structure: ModelStructure,
    /// How errors name this FMU (its file name, or what the caller gave to `parse`).
    pub(super) source: String,
    pub(super) by_name: HashMap<String, usize>,
}

/// The `<CoSimulation>` element: the model identifier and the capability flags.
#[derive(Debug, Clone, PartialEq)]
pub struct CoSimulation {
    /// Stem of the binary: `binaries/<platform>/<model_identifier>.so`.
    pub model_identifier: String,
    /// The capability flags.
    pub capabilities: Capabilities,
}

/// The capability flags of `<CoSimulation>` (FMI 2.0, section 4.3.1; absent = false, and
/// `maxOutputDerivativeOrder` absent = 0): read by the importer, written by the exporter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capabilities {
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder` (absent = 0).
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (the standard's spelling).
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
}

impl Capabilities {
    /// Each attribute's name and value as the model description writes it, in the order of the
    /// standard's table.
    pub fn attributes(&self) -> [(&'static str, String); 10] {
        [
            ("needsExecutionTool", self.needs_execution_tool.to_string()),
            (
                "canHandleVariableCommunicationStepSize",
                self.can_handle_variable_communication_step_size.to_string(),
            ),
            (
                "canInterpolateInputs",
                self.can_interpolate_inputs.to_string(),
            ),
            (
                "maxOutputDerivativeOrder",
                self.max_output_derivative_order.to_string(),
            ),
            (
                "canRunAsynchronuously",
                self.can_run_asynchronuously.to_string(),
            ),
            (
                "canBeInstantiatedOnlyOncePerProcess",
                self.can_be_instantiated_only_once_per_process.to_string(),
            ),
            (
                "canNotUseMemoryManagementFunctions",
                self.can_not_use_memory_management_functions.to_string(),
            ),
            (
                "canGetAndSetFMUstate",
                self.can_get_and_set_fmu_state.to_string(),
            ),
            (
                "canSerializeFMUstate",
                self.can_serialize_fmu_state.to_string(),
            ),
            (
                "providesDirectionalDerivative",
                self.provides_directional_derivative.to_string(),
            ),
        ]
    }

    /// One attribute as XML, `name="value"` (for messages that cite a flag).
    ///
    /// # Panics
    /// If `name` is not one of [`Capabilities::attributes`] (a typo in the caller's source).
    pub fn xml_attribute(&self, name: &str) -> String {
        let (name, value) = self
            .attributes()
            .into_iter()
            .find(|(n, _)| *n == name)
            .unwrap_or_else(|| panic!("{name} is not a capability flag"));
        format!("{name}=\"{value}\"")
    }
}

/// A `<Category>` of `<LogCategories>`.
#[derive(Debug, Clone, PartialEq)]
pub struct LogCategory {
    /// The name passed to fmi2SetDebugLogging.
    pub name: String,
    /// The `description` attribute, if any.
    pub description: Option<String>,
}

/// A `<Unit>` of `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// The unit's name, as variables refer to it (`N.s/m`).
    pub name: String,
    /// Its `<BaseUnit>`, if given.
    pub base_unit: Option<BaseUnit>,
}

/// `<BaseUnit>`: value in SI = factor * value + offset, with the SI exponents given.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseUnit {
    /// Exponent of kilogram.
    pub kg: i32,
    /// Exponent of metre.
    pub m: i32,
    /// Exponent of second.
    pub s: i32,
    /// Exponent of ampere.
    pub a: i32,
    /// Exponent of kelvin.
    pub k: i32,
    /// Exponent of mole.
    pub mol: i32,
    /// Exponent of candela.
    pub cd: i32,
    /// Exponent of radian.
    pub rad: i32,
    /// Factor of the conversion to SI (default 1).
    pub factor: f64,
    /// Offset of the conversion to SI, in SI units (default 0).
    pub offset: f64,
}

/// `<DefaultExperiment>`; times in s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExperiment {
    /// `startTime` (s).
    pub start_time: Option<f64>,
    /// `stopTime` (s).
    pub stop_time: Option<f64>,
    /// `tolerance` (relative, dimensionless).
    pub tolerance: Option<f64>,
    /// `stepSize`: the suggested communication step (s).
    pub step_size: Option<f64>,
}

/// The base type of a variable with its type-specific attributes.
///
/// `unit`, `min` and `max` are each the variable's own or, failing that, its declaredType's
/// (each attribute separately: the variable's overrides the declared type's). The parser checks
/// that min <= max, that a Real min or max is a finite number, and that a start value lies within
/// [min, max] (FMI 2.0, section 2.2.7).
#[derive(Debug, Clone, PartialEq)]
pub enum VariableType {
    /// `<Real>`.
    Real {
        /// Start value, if given.
        start: Option<f64>,
        /// Unit, a name of `<UnitDefinitions>`.
        unit: Option<String>,
        /// Smallest allowed value (the unit's).
        min: Option<f64>,
        /// Largest allowed value (the unit's).
        max: Option<f64>,
        /// The `declaredType` (a `<TypeDefinitions>` name), if any.
        declared_type: Option<String>,
        /// 1-based index of the state this variable is the derivative of.
        derivative: Option<usize>,
    },
    /// `<Integer>`.
    Integer {
        /// Start value, if given.
        start: Option<i32>,
        /// Smallest allowed value.
        min: Option<i32>,
        /// Largest allowed value.
        max: Option<i32>,
        /// The `declaredType` (a `<TypeDefinitions>` name), if any.
        declared_type: Option<String>,
    },
    /// `<Boolean>`.
    Boolean {
        /// Start value, if given.
        start: Option<bool>,
        /// The `declaredType` (a `<TypeDefinitions>` name), if any.
        declared_type: Option<String>,
    },
    /// `<String>`.
    String {
        /// Start value, if given.
        start: Option<String>,
        /// The `declaredType` (a `<TypeDefinitions>` name), if any.
        declared_type: Option<String>,
    },
    /// `<Enumeration>` (its values are Integers).
    Enumeration {
        /// Start value, if given.
        start: Option<i32>,
        /// The `declaredType`, required for Enumerations.
        declared_type: String,
    },
}

/// The base type of a variable, without its attributes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
    /// An Enumeration (set and get as fmi2Integer).
    Enumeration,
}

impl BaseType {
    /// The FMI type name: `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
            BaseType::Enumeration => "Enumeration",
        }
    }
}

impl VariableType {
    /// The base type.
    pub fn base_type(&self) -> BaseType {
        match self {
            VariableType::Real { .. } => BaseType::Real,
            VariableType::Integer { .. } => BaseType::Integer,
            VariableType::Boolean { .. } => BaseType::Boolean,
            VariableType::String { .. } => BaseType::String,
            VariableType::Enumeration { .. } => BaseType::Enumeration,
        }
    }

    /// The FMI type name: `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub fn name(&self) -> &'static str {
        self.base_type().name()
    }
}

/// A `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The variable's name (unique in the model description).
    pub name: String,
    /// The `valueReference`.
    pub value_reference: ValueReference,
    /// The `description` attribute, if any.
    pub description: Option<String>,
    /// Default `local`.
    pub causality: Causality,
    /// Default `continuous`.
    pub variability: Variability,
    /// As written; `None` when the attribute is absent (the standard then implies a default).
    pub initial: Option<Initial>,
    /// Its base type, start value and type attributes.
    pub variable_type: VariableType,
}

impl Variable {
    /// The Real start value, if the variable is Real and has one.
    pub fn real_start(&self) -> Option<f64> {
        match self.variable_type {
            VariableType::Real { start, .. } => start,
            _ => None,
        }
    }

    /// The unit of a Real variable.
    pub fn unit(&self) -> Option<&str> {
        match &self.variable_type {
            VariableType::Real { unit, .. } => unit.as_deref(),
            _ => None,
        }
    }

    /// `(min, max)` of a Real variable (own or declared type's); `(None, None)` for other types.
    pub fn real_range(&self) -> (Option<f64>, Option<f64>) {
        match self.variable_type {
            VariableType::Real { min, max, .. } => (min, max),
            _ => (None, None),
        }
    }

    /// `(min, max)` of an Integer variable (own or declared type's); `(None, None)` for other
    /// types (Enumerations included).
    pub fn integer_range(&self) -> (Option<i32>, Option<i32>) {
        match self.variable_type {
            VariableType::Integer { min, max, .. } => (min, max),
            _ => (None, None),
        }
    }
}

/// `<ModelStructure>`: indices are 0-based positions in `ModelDescription::variables`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelStructure {
    /// `<Outputs>`: every output, with its dependencies.
    pub outputs: Vec<Unknown>,
    /// `<Derivatives>`: every state derivative.
    pub derivatives: Vec<Unknown>,
    /// `<InitialUnknowns>`: what initialisation computes.
    pub initial_unknowns: Vec<Unknown>,
}

/// An `<Unknown>`: a variable and (if given) the variables it depends on.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    /// The variable (0-based position in `ModelDescription::variables`).
    pub variable: usize,
    /// `None`: the attribute is absent (dependence on all knowns must be assumed).
    pub dependencies: Option<Vec<usize>>,
}

impl ModelDescription {
    /// Reads and validates a modelDescription.xml; `source` names the FMU in errors.
    pub fn parse(xml: &str, source: &str) -> Result<ModelDescription, Error> {
        super::xml::FmiModelDescription::from_xml(xml, source)?.validate(source)
    }

    /// The model identifier of the Co-Simulation interface (the binary's stem).
    pub fn model_identifier(&self) -> &str {
        &self.co_simulation.model_identifier
    }

    /// How errors name this FMU.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Result<&Variable, Error> {
        self.by_name
            .get(name)
            .map(|&i| &self.variables[i])
            .ok_or_else(|| Error::UnknownVariable {
                fmu: self.source.clone(),
                name: name.to_owned(),
            })
    }

    /// The value reference of the Real variable `name`.
    pub fn real_ref(&self, name: &str) -> Result<ValueReference, Error> {
        self.typed_ref(name, "Real")
    }

    /// The value reference of the Integer variable `name` (Enumerations are not accepted).
    pub fn integer_ref(&self, name: &str) -> Result<ValueReference, Error> {
        self.typed_ref(name, "Integer")
    }

    /// The value reference of the Boolean variable `name`.
    pub fn boolean_ref(&self, name: &str) -> Result<ValueReference, Error> {
        self.typed_ref(name, "Boolean")
    }

    /// The value reference of the String variable `name`.
    pub fn string_ref(&self, name: &str) -> Result<ValueReference, Error> {
        self.typed_ref(name, "String")
    }

    /// The value reference of the Enumeration variable `name` (set and get as Integer).
    pub fn enumeration_ref(&self, name: &str) -> Result<ValueReference, Error> {
        self.typed_ref(name, "Enumeration")
    }

    fn typed_ref(&self, name: &str, expected: &'static str) -> Result<ValueReference, Error> {
        let variable = self.variable(name)?;
        let found = variable.variable_type.name();
        if found == expected {
            Ok(variable.value_reference)
        } else {
            Err(Error::WrongType {
                fmu: self.source.clone(),
                name: name.to_owned(),
                expected,
                found,
            })
        }
    }
}
