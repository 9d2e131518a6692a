//! The `modelDescription.xml` document of FMI 2.0 as serde types, for reading and writing.
//!
//! Elements and attributes are named as in the standard (section 2.2); the field order is the
//! standard's, which is the attribute order written. Attributes are optional here (absent is
//! `None`, and `None` is not written) and keep their text ([`Value`]): what is required and what a value must be is the
//! job of [`FmiModelDescription::validate`]. Elements this schema does not model (ModelExchange,
//! VendorAnnotations, DisplayUnit, Annotations, ...) are skipped when reading.

use serde::{Deserialize, Serialize};

use super::value::{IndexList, Value};
use super::{Causality, Error, Initial, NamingConvention, Variability};

/// The root element, `<fmiModelDescription>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, rename = "fmiModelDescription")]
pub struct FmiModelDescription {
    /// `fmiVersion` ("2.0").
    #[serde(rename = "@fmiVersion", skip_serializing_if = "Option::is_none")]
    pub fmi_version: Option<String>,
    /// `modelName`.
    #[serde(rename = "@modelName", skip_serializing_if = "Option::is_none")]
    pub model_name: Option<String>,
    /// `guid`, passed back to fmi2Instantiate.
    #[serde(rename = "@guid", skip_serializing_if = "Option::is_none")]
    pub guid: Option<String>,
    /// `description`.
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// `author`.
    #[serde(rename = "@author", skip_serializing_if = "Option::is_none")]
    pub author: Option<String>,
    /// `version` (of the model).
    #[serde(rename = "@version", skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    /// `copyright`.
    #[serde(rename = "@copyright", skip_serializing_if = "Option::is_none")]
    pub copyright: Option<String>,
    /// `license`.
    #[serde(rename = "@license", skip_serializing_if = "Option::is_none")]
    pub license: Option<String>,
    /// `generationTool`.
    #[serde(rename = "@generationTool", skip_serializing_if = "Option::is_none")]
    pub generation_tool: Option<String>,
    /// `generationDateAndTime`.
    #[serde(
        rename = "@generationDateAndTime",
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention` (default `flat`).
    #[serde(
        rename = "@variableNamingConvention",
        skip_serializing_if = "Option::is_none"
    )]
    pub variable_naming_convention: Option<Value<NamingConvention>>,
    /// `numberOfEventIndicators`.
    #[serde(
        rename = "@numberOfEventIndicators",
        skip_serializing_if = "Option::is_none"
    )]
    pub number_of_event_indicators: Option<Value<u32>>,
    /// `<CoSimulation>`.
    #[serde(rename = "CoSimulation", skip_serializing_if = "Option::is_none")]
    pub co_simulation: Option<CoSimulation>,
    /// `<UnitDefinitions>`.
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    pub unit_definitions: Option<UnitDefinitions>,
    /// `<TypeDefinitions>`.
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    pub type_definitions: Option<TypeDefinitions>,
    /// `<LogCategories>`.
    #[serde(rename = "LogCategories", skip_serializing_if = "Option::is_none")]
    pub log_categories: Option<LogCategories>,
    /// `<DefaultExperiment>`.
    #[serde(rename = "DefaultExperiment", skip_serializing_if = "Option::is_none")]
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>`.
    #[serde(rename = "ModelVariables", skip_serializing_if = "Option::is_none")]
    pub model_variables: Option<ModelVariables>,
    /// `<ModelStructure>`.
    #[serde(rename = "ModelStructure", skip_serializing_if = "Option::is_none")]
    pub model_structure: Option<ModelStructure>,
}

/// `<CoSimulation>`: the model identifier and the capability flags (absent = false).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct CoSimulation {
    /// `modelIdentifier`: the binary's stem.
    #[serde(rename = "@modelIdentifier", skip_serializing_if = "Option::is_none")]
    pub model_identifier: Option<String>,
    /// `needsExecutionTool`.
    #[serde(
        rename = "@needsExecutionTool",
        skip_serializing_if = "Option::is_none"
    )]
    pub needs_execution_tool: Option<Value<bool>>,
    /// `canHandleVariableCommunicationStepSize`.
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_variable_communication_step_size: Option<Value<bool>>,
    /// `canInterpolateInputs`.
    #[serde(
        rename = "@canInterpolateInputs",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_interpolate_inputs: Option<Value<bool>>,
    /// `maxOutputDerivativeOrder`.
    #[serde(
        rename = "@maxOutputDerivativeOrder",
        skip_serializing_if = "Option::is_none"
    )]
    pub max_output_derivative_order: Option<Value<u32>>,
    /// `canRunAsynchronuously` (the standard's spelling).
    #[serde(
        rename = "@canRunAsynchronuously",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_run_asynchronuously: Option<Value<bool>>,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_be_instantiated_only_once_per_process: Option<Value<bool>>,
    /// `canNotUseMemoryManagementFunctions`.
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_not_use_memory_management_functions: Option<Value<bool>>,
    /// `canGetAndSetFMUstate`.
    #[serde(
        rename = "@canGetAndSetFMUstate",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_get_and_set_fmu_state: Option<Value<bool>>,
    /// `canSerializeFMUstate`.
    #[serde(
        rename = "@canSerializeFMUstate",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_serialize_fmu_state: Option<Value<bool>>,
    /// `providesDirectionalDerivative`.
    #[serde(
        rename = "@providesDirectionalDerivative",
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_directional_derivative: Option<Value<bool>>,
}

/// `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct UnitDefinitions {
    /// The `<Unit>`s, in document order.
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// `<Unit>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Unit {
    /// `name`, as variables refer to it (`N.s/m`).
    #[serde(rename = "@name", skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `<BaseUnit>`.
    #[serde(rename = "BaseUnit", skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
}

/// `<BaseUnit>`: SI exponents (absent = 0), value in SI = factor * value + offset.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct BaseUnit {
    /// Exponent of kilogram.
    #[serde(rename = "@kg", skip_serializing_if = "Option::is_none")]
    pub kg: Option<Value<i32>>,
    /// Exponent of metre.
    #[serde(rename = "@m", skip_serializing_if = "Option::is_none")]
    pub m: Option<Value<i32>>,
    /// Exponent of second.
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    pub s: Option<Value<i32>>,
    /// Exponent of ampere.
    #[serde(rename = "@A", skip_serializing_if = "Option::is_none")]
    pub a: Option<Value<i32>>,
    /// Exponent of kelvin.
    #[serde(rename = "@K", skip_serializing_if = "Option::is_none")]
    pub k: Option<Value<i32>>,
    /// Exponent of mole.
    #[serde(rename = "@mol", skip_serializing_if = "Option::is_none")]
    pub mol: Option<Value<i32>>,
    /// Exponent of candela.
    #[serde(rename = "@cd", skip_serializing_if = "Option::is_none")]
    pub cd: Option<Value<i32>>,
    /// Exponent of radian.
    #[serde(rename = "@rad", skip_serializing_if = "Option::is_none")]
    pub rad: Option<Value<i32>>,
    /// Factor of the conversion to SI (default 1).
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    pub factor: Option<Value<f64>>,
    /// Offset of the conversion to SI, in SI units (default 0).
    #[serde(rename = "@offset", skip_serializing_if = "Option::is_none")]
    pub offset: Option<Value<f64>>,
}

/// `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct TypeDefinitions {
    /// The `<SimpleType>`s.
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// `<SimpleType>`: a named type variables declare (`declaredType`); the Real and Integer kinds
/// are modelled (their unit and range are inherited), the others are skipped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct SimpleType {
    /// `name`.
    #[serde(rename = "@name", skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `description`.
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// `<Real>`.
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    pub real: Option<RealType>,
    /// `<Integer>`.
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    pub integer: Option<IntegerType>,
}

/// `<Real>` of a SimpleType.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RealType {
    /// `quantity`.
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `unit`.
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// `min` (in the unit).
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<Value<f64>>,
    /// `max` (in the unit).
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<Value<f64>>,
}

/// `<Integer>` of a SimpleType.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct IntegerType {
    /// `quantity`.
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<Value<i32>>,
    /// `max`.
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<Value<i32>>,
}

/// `<LogCategories>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct LogCategories {
    /// The `<Category>`s.
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

/// `<Category>` of LogCategories.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Category {
    /// `name`, as passed to fmi2SetDebugLogging.
    #[serde(rename = "@name", skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `description`.
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// `<DefaultExperiment>`; times in s.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct DefaultExperiment {
    /// `startTime` (s).
    #[serde(rename = "@startTime", skip_serializing_if = "Option::is_none")]
    pub start_time: Option<Value<f64>>,
    /// `stopTime` (s).
    #[serde(rename = "@stopTime", skip_serializing_if = "Option::is_none")]
    pub stop_time: Option<Value<f64>>,
    /// `tolerance` (relative, dimensionless).
    #[serde(rename = "@tolerance", skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<Value<f64>>,
    /// `stepSize`: the suggested communication step (s).
    #[serde(rename = "@stepSize", skip_serializing_if = "Option::is_none")]
    pub step_size: Option<Value<f64>>,
}

/// `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct ModelVariables {
    /// The `<ScalarVariable>`s; ModelStructure calls the one at position i index i + 1.
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// `<ScalarVariable>`: its attributes and exactly one type element (checked by validation).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct ScalarVariable {
    /// `name`.
    #[serde(rename = "@name", skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `valueReference`.
    #[serde(rename = "@valueReference", skip_serializing_if = "Option::is_none")]
    pub value_reference: Option<Value<u32>>,
    /// `description`.
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// `causality` (default `local`).
    #[serde(rename = "@causality", skip_serializing_if = "Option::is_none")]
    pub causality: Option<Value<Causality>>,
    /// `variability` (default `continuous`).
    #[serde(rename = "@variability", skip_serializing_if = "Option::is_none")]
    pub variability: Option<Value<Variability>>,
    /// `initial`.
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<Value<Initial>>,
    /// `<Real>`.
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    pub real: Option<Real>,
    /// `<Integer>`.
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    pub integer: Option<Integer>,
    /// `<Boolean>`.
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none")]
    pub boolean: Option<Boolean>,
    /// `<String>`.
    #[serde(rename = "String", skip_serializing_if = "Option::is_none")]
    pub string: Option<StringType>,
    /// `<Enumeration>`.
    #[serde(rename = "Enumeration", skip_serializing_if = "Option::is_none")]
    pub enumeration: Option<Enumeration>,
}

/// `<Real>` of a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Real {
    /// `declaredType`: a SimpleType name.
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    /// `unit`: a Unit name.
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// `min` (in the unit).
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<Value<f64>>,
    /// `max` (in the unit).
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<Value<f64>>,
    /// `start` (in the unit).
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<Value<f64>>,
    /// `derivative`: 1-based index of the state this is the derivative of.
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    pub derivative: Option<Value<usize>>,
}

/// `<Integer>` of a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Integer {
    /// `declaredType`.
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    /// `min`.
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<Value<i32>>,
    /// `max`.
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<Value<i32>>,
    /// `start`.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<Value<i32>>,
}

/// `<Boolean>` of a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Boolean {
    /// `declaredType`.
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<Value<bool>>,
}

/// `<String>` of a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct StringType {
    /// `declaredType`.
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// `<Enumeration>` of a ScalarVariable (its values are Integers).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Enumeration {
    /// `declaredType` (required for Enumerations).
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<Value<i32>>,
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct ModelStructure {
    /// `<Outputs>`.
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    pub outputs: Option<Unknowns>,
    /// `<Derivatives>`.
    #[serde(rename = "Derivatives", skip_serializing_if = "Option::is_none")]
    pub derivatives: Option<Unknowns>,
    /// `<InitialUnknowns>`.
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    pub initial_unknowns: Option<Unknowns>,
}

/// A list of `<Unknown>`s (Outputs, Derivatives, InitialUnknowns).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Unknowns {
    /// The `<Unknown>`s.
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

/// `<Unknown>`: a variable and the variables it depends on (1-based indices).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Unknown {
    /// `index`.
    #[serde(rename = "@index", skip_serializing_if = "Option::is_none")]
    pub index: Option<Value<usize>>,
    /// `dependencies`; absent: depends on all knowns.
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    pub dependencies: Option<IndexList>,
    /// `dependenciesKind`, kept as written.
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    pub dependencies_kind: Option<String>,
}

impl FmiModelDescription {
    /// Reads a document; `source` names the FMU in the error. Only the XML structure can fail
    /// here; values are checked by [`FmiModelDescription::validate`].
    pub fn from_xml(xml: &str, source: &str) -> Result<FmiModelDescription, Error> {
        quick_xml::de::from_str(xml).map_err(|e| Error::Invalid {
            fmu: source.to_owned(),
            message: format!("not a valid fmiModelDescription document: {e}"),
        })
    }

    /// Writes the document: an XML declaration, then the elements indented by two spaces, one
    /// per line, every special character of attribute values escaped, a final newline.
    pub fn to_xml(&self) -> String {
        let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let mut serializer = quick_xml::se::Serializer::new(&mut out);
        serializer.indent(' ', 2);
        serializer.set_quote_level(quick_xml::se::QuoteLevel::Full);
        self.serialize(serializer)
            .expect("a model description serialises (no map keys, no bare text)");
        out.push('\n');
        out
    }
}
