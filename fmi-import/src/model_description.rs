//! `modelDescription.xml` of an FMI 2.0 Co-Simulation FMU: parsed with quick-xml + serde into raw
//! attribute strings, then checked and converted into typed values with errors that name the
//! element, the attribute and the FMU.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::fmt;

use serde::Deserialize;

use super::error::ImportError;

/// `fmi2ValueReference`: the FMU's handle of a variable, unique per base type (aliases share one).
pub type ValueReference = u32;

/// The checked content of a `modelDescription.xml`.
#[derive(Debug, Clone)]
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
    /// The `<DefaultExperiment>`, if any.
    pub default_experiment: Option<DefaultExperiment>,
    /// In document order: index i is the ScalarVariable that ModelStructure calls i + 1.
    pub variables: Vec<Variable>,
    /// The `<ModelStructure>`.
    pub model_structure: ModelStructure,
    /// How errors name this FMU (its file name, or what the caller gave to `parse`).
    source: String,
    by_name: HashMap<String, usize>,
}

/// `variableNamingConvention`: how variable names are formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NamingConvention {
    /// `flat`: a name is any string.
    Flat,
    /// `structured`: names follow the FMI 2.0 structured-name grammar (`a.b[1]`).
    Structured,
}

/// The `<CoSimulation>` element: the model identifier and the capability flags (absent = false).
#[derive(Debug, Clone, PartialEq)]
pub struct CoSimulation {
    /// Stem of the binary: `binaries/<platform>/<model_identifier>.so`.
    pub model_identifier: String,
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

/// FMI 2.0 `causality` of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// `parameter`: set by the environment before initialisation.
    Parameter,
    /// `calculatedParameter`: computed by the FMU from the parameters.
    CalculatedParameter,
    /// `input`: set by the environment at communication points.
    Input,
    /// `output`: computed by the FMU, may be read by the environment.
    Output,
    /// `local` (the default): internal, readable for inspection only.
    Local,
    /// `independent`: the independent variable (time).
    Independent,
}

/// FMI 2.0 `variability` of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// `constant`: never changes.
    Constant,
    /// `fixed`: fixed after initialisation.
    Fixed,
    /// `tunable`: may change between steps, by the environment.
    Tunable,
    /// `discrete`: changes only at events / communication points.
    Discrete,
    /// `continuous` (the default): only Real variables.
    Continuous,
}

/// FMI 2.0 `initial` attribute: how the start value is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// `exact`: initialised with the start value.
    Exact,
    /// `approx`: the start value is an iteration start.
    Approx,
    /// `calculated`: computed by the FMU during initialisation.
    Calculated,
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

impl VariableType {
    /// The FMI type name: `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub fn name(&self) -> &'static str {
        match self {
            VariableType::Real { .. } => "Real",
            VariableType::Integer { .. } => "Integer",
            VariableType::Boolean { .. } => "Boolean",
            VariableType::String { .. } => "String",
            VariableType::Enumeration { .. } => "Enumeration",
        }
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
    /// Parses and checks a modelDescription.xml; `source` names the FMU in errors.
    pub fn parse(xml: &str, source: &str) -> Result<ModelDescription, ImportError> {
        let raw: RawModelDescription =
            quick_xml::de::from_str(xml).map_err(|e| ImportError::ModelDescription {
                fmu: source.to_owned(),
                message: format!("not a valid fmiModelDescription document: {e}"),
            })?;
        Checker { source }.model_description(raw)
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
    pub fn variable(&self, name: &str) -> Result<&Variable, ImportError> {
        self.by_name
            .get(name)
            .map(|&i| &self.variables[i])
            .ok_or_else(|| ImportError::UnknownVariable {
                fmu: self.source.clone(),
                name: name.to_owned(),
            })
    }

    /// The value reference of the Real variable `name`.
    pub fn real_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.typed_ref(name, "Real")
    }

    /// The value reference of the Integer variable `name` (Enumerations are not accepted).
    pub fn integer_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.typed_ref(name, "Integer")
    }

    /// The value reference of the Boolean variable `name`.
    pub fn boolean_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.typed_ref(name, "Boolean")
    }

    /// The value reference of the String variable `name`.
    pub fn string_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.typed_ref(name, "String")
    }

    /// The value reference of the Enumeration variable `name` (set and get as Integer).
    pub fn enumeration_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.typed_ref(name, "Enumeration")
    }

    fn typed_ref(&self, name: &str, expected: &'static str) -> Result<ValueReference, ImportError> {
        let variable = self.variable(name)?;
        let found = variable.variable_type.name();
        if found == expected {
            Ok(variable.value_reference)
        } else {
            Err(ImportError::WrongType {
                fmu: self.source.clone(),
                name: name.to_owned(),
                expected,
                found,
            })
        }
    }
}

// ---- raw serde structures: every attribute as an optional string, checked afterwards ----

#[derive(Deserialize)]
struct RawModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: Option<String>,
    #[serde(rename = "@modelName")]
    model_name: Option<String>,
    #[serde(rename = "@guid")]
    guid: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@generationTool")]
    generation_tool: Option<String>,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: Option<String>,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<RawCoSimulation>,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: Option<RawUnitDefinitions>,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: Option<RawTypeDefinitions>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<RawDefaultExperiment>,
    #[serde(rename = "ModelVariables")]
    model_variables: Option<RawModelVariables>,
    #[serde(rename = "ModelStructure")]
    model_structure: Option<RawModelStructure>,
}

#[derive(Deserialize)]
struct RawCoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: Option<String>,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: Option<String>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: Option<String>,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: Option<String>,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: Option<String>,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: Option<String>,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: Option<String>,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: Option<String>,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: Option<String>,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: Option<String>,
}

#[derive(Deserialize)]
struct RawUnitDefinitions {
    #[serde(rename = "Unit", default)]
    units: Vec<RawUnit>,
}

#[derive(Deserialize)]
struct RawUnit {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "BaseUnit")]
    base_unit: Option<RawBaseUnit>,
}

#[derive(Deserialize)]
struct RawBaseUnit {
    #[serde(rename = "@kg")]
    kg: Option<String>,
    #[serde(rename = "@m")]
    m: Option<String>,
    #[serde(rename = "@s")]
    s: Option<String>,
    #[serde(rename = "@A")]
    a: Option<String>,
    #[serde(rename = "@K")]
    k: Option<String>,
    #[serde(rename = "@mol")]
    mol: Option<String>,
    #[serde(rename = "@cd")]
    cd: Option<String>,
    #[serde(rename = "@rad")]
    rad: Option<String>,
    #[serde(rename = "@factor")]
    factor: Option<String>,
    #[serde(rename = "@offset")]
    offset: Option<String>,
}

#[derive(Deserialize)]
struct RawTypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    simple_types: Vec<RawSimpleType>,
}

#[derive(Deserialize)]
struct RawSimpleType {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "Real")]
    real: Option<RawTypeReal>,
    #[serde(rename = "Integer")]
    integer: Option<RawTypeInteger>,
}

#[derive(Deserialize)]
struct RawTypeReal {
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
}

#[derive(Deserialize)]
struct RawTypeInteger {
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
}

#[derive(Deserialize)]
struct RawDefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: Option<String>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<String>,
    #[serde(rename = "@tolerance")]
    tolerance: Option<String>,
    #[serde(rename = "@stepSize")]
    step_size: Option<String>,
}

#[derive(Deserialize)]
struct RawModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<RawScalarVariable>,
}

#[derive(Deserialize)]
struct RawScalarVariable {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@variability")]
    variability: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "Real")]
    real: Option<RawTyped>,
    #[serde(rename = "Integer")]
    integer: Option<RawTyped>,
    #[serde(rename = "Boolean")]
    boolean: Option<RawTyped>,
    #[serde(rename = "String")]
    string: Option<RawTyped>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<RawTyped>,
}

#[derive(Deserialize)]
struct RawTyped {
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    #[serde(rename = "@derivative")]
    derivative: Option<String>,
}

#[derive(Deserialize)]
struct RawModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Option<RawUnknowns>,
    #[serde(rename = "Derivatives")]
    derivatives: Option<RawUnknowns>,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Option<RawUnknowns>,
}

#[derive(Deserialize)]
struct RawUnknowns {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<RawUnknown>,
}

#[derive(Deserialize)]
struct RawUnknown {
    #[serde(rename = "@index")]
    index: Option<String>,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
}

// ---- checking and conversion ----

/// The checked attributes of a `<SimpleType>` that the variables declaring it inherit.
enum DeclaredType {
    Real {
        unit: Option<String>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
    },
}

/// A min or max in effect for a variable: its own, or inherited from its declaredType.
#[derive(Clone, Copy)]
struct Bound<'a, T> {
    attribute: &'static str,
    value: T,
    /// The declaredType it comes from; `None` if the variable (or SimpleType) states it.
    inherited_from: Option<&'a str>,
}

impl<T: fmt::Debug> fmt::Display for Bound<'_, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {:?}", self.attribute, self.value)?;
        match self.inherited_from {
            Some(declared_type) => write!(f, " (from declaredType \"{declared_type}\")"),
            None => Ok(()),
        }
    }
}

struct Checker<'a> {
    source: &'a str,
}

impl Checker<'_> {
    fn error(&self, message: String) -> ImportError {
        ImportError::ModelDescription {
            fmu: self.source.to_owned(),
            message,
        }
    }

    fn required(&self, value: Option<String>, what: &str) -> Result<String, ImportError> {
        match value {
            Some(v) if !v.trim().is_empty() => Ok(v),
            _ => Err(self.error(format!("{what} is missing"))),
        }
    }

    fn parse<T: std::str::FromStr>(
        &self,
        value: &Option<String>,
        what: &str,
        kind: &str,
    ) -> Result<Option<T>, ImportError> {
        value
            .as_deref()
            .map(|text| {
                text.trim()
                    .parse::<T>()
                    .map_err(|_| self.error(format!("{what} = \"{text}\" is not {kind}")))
            })
            .transpose()
    }

    fn real(&self, value: &Option<String>, what: &str) -> Result<Option<f64>, ImportError> {
        self.parse(value, what, "a real number")
    }

    fn int(&self, value: &Option<String>, what: &str) -> Result<Option<i32>, ImportError> {
        self.parse(value, what, "a 32-bit integer")
    }

    /// A Real min or max: a finite number (xs:double also allows INF, -INF and NaN, which make no
    /// sense as a bound and are refused).
    fn finite_real(&self, value: &Option<String>, what: &str) -> Result<Option<f64>, ImportError> {
        match self.real(value, what)? {
            Some(x) if !x.is_finite() => Err(self.error(format!(
                "{what} = \"{}\" is not a finite real number",
                value.as_deref().unwrap_or_default()
            ))),
            x => Ok(x),
        }
    }

    /// Resolves min and max of `owner` (a Real or Integer element, `kind`): each is the own bound
    /// or, failing that, the declared type's; checks min <= max and min <= start <= max.
    fn range<T: PartialOrd + Copy + fmt::Debug>(
        &self,
        kind: &str,
        owner: &str,
        own: (Option<T>, Option<T>),
        declared: Option<(&str, Option<T>, Option<T>)>,
        start: Option<T>,
    ) -> Result<(Option<T>, Option<T>), ImportError> {
        let (declared_name, declared_min, declared_max) = match declared {
            Some((name, min, max)) => (Some(name), min, max),
            None => (None, None, None),
        };
        let bound = |attribute, own: Option<T>, inherited: Option<T>| match own {
            Some(value) => Some(Bound {
                attribute,
                value,
                inherited_from: None,
            }),
            None => inherited.map(|value| Bound {
                attribute,
                value,
                inherited_from: declared_name,
            }),
        };
        let min = bound("min", own.0, declared_min);
        let max = bound("max", own.1, declared_max);
        if let Some((lo, hi)) = min.zip(max).filter(|(lo, hi)| lo.value > hi.value) {
            return Err(self.error(format!("{kind} {lo} of {owner} is greater than its {hi}")));
        }
        if let Some(start) = start {
            let check = |bound: Option<Bound<T>>, wrong: Ordering, relation: &str| match bound {
                None => Ok(()),
                Some(b) => match start.partial_cmp(&b.value) {
                    Some(order) if order != wrong => Ok(()),
                    _ => Err(self.error(format!(
                        "{kind} start {start:?} of {owner} is {relation} its {b}"
                    ))),
                },
            };
            check(min, Ordering::Less, "less than")?;
            check(max, Ordering::Greater, "greater than")?;
        }
        Ok((min.map(|b| b.value), max.map(|b| b.value)))
    }

    fn boolean(&self, value: &Option<String>, what: &str) -> Result<Option<bool>, ImportError> {
        value
            .as_deref()
            .map(|text| match text.trim() {
                "true" | "1" => Ok(true),
                "false" | "0" => Ok(false),
                _ => Err(self.error(format!("{what} = \"{text}\" is not a boolean"))),
            })
            .transpose()
    }

    fn flag(&self, value: &Option<String>, what: &str) -> Result<bool, ImportError> {
        Ok(self.boolean(value, what)?.unwrap_or(false))
    }

    fn model_description(&self, raw: RawModelDescription) -> Result<ModelDescription, ImportError> {
        let fmi_version = self.required(raw.fmi_version, "attribute fmiVersion")?;
        if fmi_version.trim() != "2.0" {
            return Err(ImportError::UnsupportedVersion {
                fmu: self.source.to_owned(),
                found: fmi_version,
            });
        }
        let model_name = self.required(raw.model_name, "attribute modelName")?;
        let guid = self.required(raw.guid, "attribute guid")?;
        let variable_naming_convention = match raw.variable_naming_convention.as_deref() {
            None | Some("flat") => NamingConvention::Flat,
            Some("structured") => NamingConvention::Structured,
            Some(other) => {
                return Err(self.error(format!(
                    "variableNamingConvention = \"{other}\" is neither \"flat\" nor \"structured\""
                )));
            }
        };
        let co_simulation = match raw.co_simulation {
            Some(cs) => self.co_simulation(cs)?,
            None => {
                return Err(ImportError::NotCoSimulation {
                    fmu: self.source.to_owned(),
                });
            }
        };
        let unit_definitions = raw
            .unit_definitions
            .map(|u| u.units)
            .unwrap_or_default()
            .into_iter()
            .map(|u| self.unit(u))
            .collect::<Result<Vec<_>, _>>()?;
        let declared_types = self.declared_types(raw.type_definitions)?;
        let default_experiment = raw
            .default_experiment
            .map(|d| self.default_experiment(d))
            .transpose()?;
        let raw_variables = raw.model_variables.map(|v| v.variables).unwrap_or_default();
        let mut variables = Vec::with_capacity(raw_variables.len());
        let mut by_name = HashMap::with_capacity(raw_variables.len());
        for (i, raw_variable) in raw_variables.into_iter().enumerate() {
            let variable = self.variable(raw_variable, i, &declared_types)?;
            if by_name.insert(variable.name.clone(), i).is_some() {
                return Err(self.error(format!(
                    "two ScalarVariables are named \"{}\"",
                    variable.name
                )));
            }
            variables.push(variable);
        }
        let model_structure = match raw.model_structure {
            Some(s) => self.model_structure(s, variables.len())?,
            None => ModelStructure::default(),
        };
        Ok(ModelDescription {
            fmi_version,
            model_name,
            guid,
            description: raw.description,
            generation_tool: raw.generation_tool,
            variable_naming_convention,
            co_simulation,
            unit_definitions,
            default_experiment,
            variables,
            model_structure,
            source: self.source.to_owned(),
            by_name,
        })
    }

    fn co_simulation(&self, cs: RawCoSimulation) -> Result<CoSimulation, ImportError> {
        let model_identifier = self.required(
            cs.model_identifier,
            "CoSimulation attribute modelIdentifier",
        )?;
        if model_identifier.contains(['/', '\\']) || model_identifier.starts_with('.') {
            return Err(self.error(format!(
                "CoSimulation modelIdentifier \"{model_identifier}\" is not a valid file stem"
            )));
        }
        let flag = |value: &Option<String>, name: &str| {
            self.flag(value, &format!("CoSimulation attribute {name}"))
        };
        Ok(CoSimulation {
            needs_execution_tool: flag(&cs.needs_execution_tool, "needsExecutionTool")?,
            can_handle_variable_communication_step_size: flag(
                &cs.can_handle_variable_communication_step_size,
                "canHandleVariableCommunicationStepSize",
            )?,
            can_interpolate_inputs: flag(&cs.can_interpolate_inputs, "canInterpolateInputs")?,
            max_output_derivative_order: self
                .parse(
                    &cs.max_output_derivative_order,
                    "CoSimulation attribute maxOutputDerivativeOrder",
                    "an unsigned integer",
                )?
                .unwrap_or(0),
            can_run_asynchronuously: flag(&cs.can_run_asynchronuously, "canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: flag(
                &cs.can_be_instantiated_only_once_per_process,
                "canBeInstantiatedOnlyOncePerProcess",
            )?,
            can_not_use_memory_management_functions: flag(
                &cs.can_not_use_memory_management_functions,
                "canNotUseMemoryManagementFunctions",
            )?,
            can_get_and_set_fmu_state: flag(&cs.can_get_and_set_fmu_state, "canGetAndSetFMUstate")?,
            can_serialize_fmu_state: flag(&cs.can_serialize_fmu_state, "canSerializeFMUstate")?,
            provides_directional_derivative: flag(
                &cs.provides_directional_derivative,
                "providesDirectionalDerivative",
            )?,
            model_identifier,
        })
    }

    fn unit(&self, unit: RawUnit) -> Result<Unit, ImportError> {
        let name = self.required(unit.name, "Unit attribute name")?;
        let base_unit = match unit.base_unit {
            None => None,
            Some(b) => {
                let what =
                    |attribute: &str| format!("BaseUnit attribute {attribute} of unit {name}");
                let exponent = |value: &Option<String>, attribute: &str| {
                    Ok::<i32, ImportError>(self.int(value, &what(attribute))?.unwrap_or(0))
                };
                Some(BaseUnit {
                    kg: exponent(&b.kg, "kg")?,
                    m: exponent(&b.m, "m")?,
                    s: exponent(&b.s, "s")?,
                    a: exponent(&b.a, "A")?,
                    k: exponent(&b.k, "K")?,
                    mol: exponent(&b.mol, "mol")?,
                    cd: exponent(&b.cd, "cd")?,
                    rad: exponent(&b.rad, "rad")?,
                    factor: self.real(&b.factor, &what("factor"))?.unwrap_or(1.0),
                    offset: self.real(&b.offset, &what("offset"))?.unwrap_or(0.0),
                })
            }
        };
        Ok(Unit { name, base_unit })
    }

    /// The Real and Integer `<SimpleType>`s by name, with their min and max checked (unnamed
    /// types, which no variable can declare, and other base types are skipped).
    fn declared_types(
        &self,
        raw: Option<RawTypeDefinitions>,
    ) -> Result<HashMap<String, DeclaredType>, ImportError> {
        let mut types = HashMap::new();
        for simple_type in raw.map(|t| t.simple_types).unwrap_or_default() {
            let Some(name) = simple_type.name else {
                continue;
            };
            let owner = format!("SimpleType \"{name}\"");
            let declared = if let Some(real) = simple_type.real {
                let own = (
                    self.finite_real(&real.min, &format!("Real min of {owner}"))?,
                    self.finite_real(&real.max, &format!("Real max of {owner}"))?,
                );
                let (min, max) = self.range("Real", &owner, own, None, None)?;
                DeclaredType::Real {
                    unit: real.unit,
                    min,
                    max,
                }
            } else if let Some(integer) = simple_type.integer {
                let own = (
                    self.int(&integer.min, &format!("Integer min of {owner}"))?,
                    self.int(&integer.max, &format!("Integer max of {owner}"))?,
                );
                let (min, max) = self.range("Integer", &owner, own, None, None)?;
                DeclaredType::Integer { min, max }
            } else {
                continue;
            };
            types.insert(name, declared);
        }
        Ok(types)
    }

    fn default_experiment(
        &self,
        d: RawDefaultExperiment,
    ) -> Result<DefaultExperiment, ImportError> {
        let what = |attribute: &str| format!("DefaultExperiment attribute {attribute}");
        Ok(DefaultExperiment {
            start_time: self.real(&d.start_time, &what("startTime"))?,
            stop_time: self.real(&d.stop_time, &what("stopTime"))?,
            tolerance: self.real(&d.tolerance, &what("tolerance"))?,
            step_size: self.real(&d.step_size, &what("stepSize"))?,
        })
    }

    fn variable(
        &self,
        raw: RawScalarVariable,
        index: usize,
        declared_types: &HashMap<String, DeclaredType>,
    ) -> Result<Variable, ImportError> {
        let name = self.required(raw.name, &format!("name of ScalarVariable #{}", index + 1))?;
        let what = |attribute: &str| format!("attribute {attribute} of variable \"{name}\"");
        let value_reference = self
            .parse::<ValueReference>(
                &raw.value_reference,
                &what("valueReference"),
                "an unsigned 32-bit integer",
            )?
            .ok_or_else(|| self.error(format!("{} is missing", what("valueReference"))))?;
        let causality = match raw.causality.as_deref() {
            None | Some("local") => Causality::Local,
            Some("parameter") => Causality::Parameter,
            Some("calculatedParameter") => Causality::CalculatedParameter,
            Some("input") => Causality::Input,
            Some("output") => Causality::Output,
            Some("independent") => Causality::Independent,
            Some(other) => {
                return Err(self.error(format!("{} = \"{other}\" is unknown", what("causality"))));
            }
        };
        let variability = match raw.variability.as_deref() {
            None | Some("continuous") => Variability::Continuous,
            Some("constant") => Variability::Constant,
            Some("fixed") => Variability::Fixed,
            Some("tunable") => Variability::Tunable,
            Some("discrete") => Variability::Discrete,
            Some(other) => {
                return Err(self.error(format!("{} = \"{other}\" is unknown", what("variability"))));
            }
        };
        let initial = match raw.initial.as_deref() {
            None => None,
            Some("exact") => Some(Initial::Exact),
            Some("approx") => Some(Initial::Approx),
            Some("calculated") => Some(Initial::Calculated),
            Some(other) => {
                return Err(self.error(format!("{} = \"{other}\" is unknown", what("initial"))));
            }
        };
        let typed = [
            raw.real.map(|t| ("Real", t)),
            raw.integer.map(|t| ("Integer", t)),
            raw.boolean.map(|t| ("Boolean", t)),
            raw.string.map(|t| ("String", t)),
            raw.enumeration.map(|t| ("Enumeration", t)),
        ];
        let mut present = typed.into_iter().flatten();
        let (kind, t) = present.next().ok_or_else(|| {
            self.error(format!(
                "variable \"{name}\" has no Real, Integer, Boolean, String or Enumeration element"
            ))
        })?;
        if let Some((other, _)) = present.next() {
            return Err(self.error(format!(
                "variable \"{name}\" has both a {kind} and a {other} element"
            )));
        }
        let owner = format!("variable \"{name}\"");
        let start = format!("{kind} start of {owner}");
        let min = format!("{kind} min of {owner}");
        let max = format!("{kind} max of {owner}");
        let declared = t
            .declared_type
            .as_deref()
            .and_then(|d| Some((d, declared_types.get(d)?)));
        let variable_type = match kind {
            "Real" => {
                let (declared_unit, declared_range) = match declared {
                    Some((d, DeclaredType::Real { unit, min, max })) => {
                        (unit.clone(), Some((d, *min, *max)))
                    }
                    _ => (None, None),
                };
                let start = self.real(&t.start, &start)?;
                let own = (
                    self.finite_real(&t.min, &min)?,
                    self.finite_real(&t.max, &max)?,
                );
                let (min, max) = self.range("Real", &owner, own, declared_range, start)?;
                VariableType::Real {
                    start,
                    unit: t.unit.or(declared_unit),
                    min,
                    max,
                    derivative: self.parse(
                        &t.derivative,
                        &format!("Real derivative of {owner}"),
                        "a variable index",
                    )?,
                    declared_type: t.declared_type,
                }
            }
            "Integer" => {
                let declared_range = match declared {
                    Some((d, DeclaredType::Integer { min, max })) => Some((d, *min, *max)),
                    _ => None,
                };
                let start = self.int(&t.start, &start)?;
                let own = (self.int(&t.min, &min)?, self.int(&t.max, &max)?);
                let (min, max) = self.range("Integer", &owner, own, declared_range, start)?;
                VariableType::Integer {
                    start,
                    min,
                    max,
                    declared_type: t.declared_type,
                }
            }
            "Boolean" => VariableType::Boolean {
                start: self.boolean(&t.start, &start)?,
                declared_type: t.declared_type,
            },
            "String" => VariableType::String {
                start: t.start,
                declared_type: t.declared_type,
            },
            _ => VariableType::Enumeration {
                start: self.int(&t.start, &start)?,
                declared_type: self.required(
                    t.declared_type,
                    &format!("Enumeration declaredType of variable \"{name}\""),
                )?,
            },
        };
        Ok(Variable {
            name,
            value_reference,
            description: raw.description,
            causality,
            variability,
            initial,
            variable_type,
        })
    }

    fn model_structure(
        &self,
        raw: RawModelStructure,
        variable_count: usize,
    ) -> Result<ModelStructure, ImportError> {
        let list = |unknowns: Option<RawUnknowns>, section: &str| {
            unknowns
                .map(|u| u.unknowns)
                .unwrap_or_default()
                .into_iter()
                .map(|u| self.unknown(u, section, variable_count))
                .collect::<Result<Vec<_>, _>>()
        };
        Ok(ModelStructure {
            outputs: list(raw.outputs, "Outputs")?,
            derivatives: list(raw.derivatives, "Derivatives")?,
            initial_unknowns: list(raw.initial_unknowns, "InitialUnknowns")?,
        })
    }

    fn unknown(
        &self,
        raw: RawUnknown,
        section: &str,
        variable_count: usize,
    ) -> Result<Unknown, ImportError> {
        let to_index = |text: &str| -> Result<usize, ImportError> {
            match text.parse::<usize>() {
                Ok(i) if (1..=variable_count).contains(&i) => Ok(i - 1),
                _ => Err(self.error(format!(
                    "ModelStructure/{section}: index \"{text}\" is not between 1 and {variable_count}"
                ))),
            }
        };
        let index = raw.index.ok_or_else(|| {
            self.error(format!("ModelStructure/{section}: Unknown without index"))
        })?;
        let variable = to_index(index.trim())?;
        let dependencies = raw
            .dependencies
            .map(|d| {
                d.split_whitespace()
                    .map(to_index)
                    .collect::<Result<Vec<_>, _>>()
            })
            .transpose()?;
        Ok(Unknown {
            variable,
            dependencies,
        })
    }
}

#[cfg(test)]
#[path = "model_description_tests.rs"]
mod tests;
