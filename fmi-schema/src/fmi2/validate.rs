//! The validation pass: from the document as written ([`xml`]) to the checked
//! [`ModelDescription`], with errors that name the FMU, the element, the attribute and the text.
//!
//! Rules (FMI 2.0, section 2.2): `fmiVersion` is 2.0; `modelName`, `guid`, `<CoSimulation>` and
//! its `modelIdentifier` (a plain file stem) are present; every value is a valid lexical form of
//! its type (xs:boolean, xs:double, 32-bit integers, unsigned value references, the enumerated
//! causality, variability, initial and naming convention); a ScalarVariable has a name, a value
//! reference and exactly one type element; names are unique; an Enumeration has a declaredType;
//! a Real min or max is finite; min <= max and min <= start <= max, each bound the variable's own
//! or its declaredType's; ModelStructure indices lie in 1..=number of variables.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::fmt;

use super::model::{
    BaseUnit, Capabilities, CoSimulation, DefaultExperiment, LogCategory, ModelDescription,
    ModelStructure, Unit, Unknown, ValueReference, Variable, VariableType,
};
use super::value::{Lexical, Value};
use super::{Causality, Error, NamingConvention, Variability, xml};

impl xml::FmiModelDescription {
    /// Checks the document and gives the typed description; `source` names the FMU in errors
    /// (and is kept in the result for the errors of its look-ups).
    pub fn validate(&self, source: &str) -> Result<ModelDescription, Error> {
        Checker { source }.model_description(self)
    }
}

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
    fn error(&self, message: String) -> Error {
        Error::Invalid {
            fmu: self.source.to_owned(),
            message,
        }
    }

    fn required(&self, value: &Option<String>, what: &str) -> Result<String, Error> {
        match value {
            Some(v) if !v.trim().is_empty() => Ok(v.clone()),
            _ => Err(self.error(format!("{what} is missing"))),
        }
    }

    /// The typed value of an optional attribute; `message` says what is wrong with its text
    /// when it does not parse.
    fn typed<T: Lexical + Clone>(
        &self,
        value: &Option<Value<T>>,
        message: impl Fn(&str) -> String,
    ) -> Result<Option<T>, Error> {
        value
            .as_ref()
            .map(|v| {
                v.value()
                    .cloned()
                    .ok_or_else(|| self.error(message(v.text())))
            })
            .transpose()
    }

    /// The typed value of an optional attribute; its text if it is not a `kind`.
    fn parse<T: Lexical + Clone>(
        &self,
        value: &Option<Value<T>>,
        what: &str,
        kind: &str,
    ) -> Result<Option<T>, Error> {
        self.typed(value, |text| format!("{what} = \"{text}\" is not {kind}"))
    }

    fn real(&self, value: &Option<Value<f64>>, what: &str) -> Result<Option<f64>, Error> {
        self.parse(value, what, "a real number")
    }

    fn int(&self, value: &Option<Value<i32>>, what: &str) -> Result<Option<i32>, Error> {
        self.parse(value, what, "a 32-bit integer")
    }

    fn boolean(&self, value: &Option<Value<bool>>, what: &str) -> Result<Option<bool>, Error> {
        self.parse(value, what, "a boolean")
    }

    fn flag(&self, value: &Option<Value<bool>>, what: &str) -> Result<bool, Error> {
        Ok(self.boolean(value, what)?.unwrap_or(false))
    }

    /// A Real min or max: a finite number (xs:double also allows INF, -INF and NaN, which make no
    /// sense as a bound and are refused).
    fn finite_real(&self, value: &Option<Value<f64>>, what: &str) -> Result<Option<f64>, Error> {
        match self.real(value, what)? {
            Some(x) if !x.is_finite() => Err(self.error(format!(
                "{what} = \"{}\" is not a finite real number",
                value.as_ref().map(Value::text).unwrap_or_default()
            ))),
            x => Ok(x),
        }
    }

    /// An enumerated attribute (`causality`, ...); `None` when absent.
    fn enumerated<T: Lexical + Clone>(
        &self,
        value: &Option<Value<T>>,
        what: &str,
    ) -> Result<Option<T>, Error> {
        self.typed(value, |text| format!("{what} = \"{text}\" is unknown"))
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
    ) -> Result<(Option<T>, Option<T>), Error> {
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

    fn model_description(&self, doc: &xml::FmiModelDescription) -> Result<ModelDescription, Error> {
        let fmi_version = self.required(&doc.fmi_version, "attribute fmiVersion")?;
        if fmi_version.trim() != "2.0" {
            return Err(Error::UnsupportedVersion {
                fmu: self.source.to_owned(),
                found: fmi_version,
            });
        }
        let model_name = self.required(&doc.model_name, "attribute modelName")?;
        let guid = self.required(&doc.guid, "attribute guid")?;
        let variable_naming_convention = match &doc.variable_naming_convention {
            None => NamingConvention::Flat,
            Some(v) => *v.value().ok_or_else(|| {
                self.error(format!(
                    "variableNamingConvention = \"{}\" is neither \"flat\" nor \"structured\"",
                    v.text()
                ))
            })?,
        };
        let co_simulation = match &doc.co_simulation {
            Some(cs) => self.co_simulation(cs)?,
            None => {
                return Err(Error::NotCoSimulation {
                    fmu: self.source.to_owned(),
                });
            }
        };
        let unit_definitions = doc
            .unit_definitions
            .iter()
            .flat_map(|u| &u.units)
            .map(|u| self.unit(u))
            .collect::<Result<Vec<_>, _>>()?;
        let declared_types = self.declared_types(doc.type_definitions.as_ref())?;
        let log_categories = doc
            .log_categories
            .iter()
            .flat_map(|c| &c.categories)
            .map(|c| {
                Ok(LogCategory {
                    name: self.required(&c.name, "LogCategories: Category attribute name")?,
                    description: c.description.clone(),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let default_experiment = doc
            .default_experiment
            .as_ref()
            .map(|d| self.default_experiment(d))
            .transpose()?;
        let doc_variables: &[xml::ScalarVariable] = match &doc.model_variables {
            Some(v) => &v.variables,
            None => &[],
        };
        let mut variables = Vec::with_capacity(doc_variables.len());
        let mut by_name = HashMap::with_capacity(doc_variables.len());
        for (i, doc_variable) in doc_variables.iter().enumerate() {
            let variable = self.variable(doc_variable, i, &declared_types)?;
            if by_name.insert(variable.name.clone(), i).is_some() {
                return Err(self.error(format!(
                    "two ScalarVariables are named \"{}\"",
                    variable.name
                )));
            }
            variables.push(variable);
        }
        let model_structure = match &doc.model_structure {
            Some(s) => self.model_structure(s, variables.len())?,
            None => ModelStructure::default(),
        };
        Ok(ModelDescription {
            fmi_version,
            model_name,
            guid,
            description: doc.description.clone(),
            generation_tool: doc.generation_tool.clone(),
            variable_naming_convention,
            co_simulation,
            unit_definitions,
            log_categories,
            default_experiment,
            variables,
            model_structure,
            source: self.source.to_owned(),
            by_name,
        })
    }

    fn co_simulation(&self, cs: &xml::CoSimulation) -> Result<CoSimulation, Error> {
        let model_identifier = self.required(
            &cs.model_identifier,
            "CoSimulation attribute modelIdentifier",
        )?;
        if model_identifier.contains(['/', '\\']) || model_identifier.starts_with('.') {
            return Err(self.error(format!(
                "CoSimulation modelIdentifier \"{model_identifier}\" is not a valid file stem"
            )));
        }
        let flag = |value: &Option<Value<bool>>, name: &str| {
            self.flag(value, &format!("CoSimulation attribute {name}"))
        };
        let capabilities = Capabilities {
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
        };
        Ok(CoSimulation {
            model_identifier,
            capabilities,
        })
    }

    fn unit(&self, unit: &xml::Unit) -> Result<Unit, Error> {
        let name = self.required(&unit.name, "Unit attribute name")?;
        let base_unit = match &unit.base_unit {
            None => None,
            Some(b) => {
                let what =
                    |attribute: &str| format!("BaseUnit attribute {attribute} of unit {name}");
                let exponent = |value: &Option<Value<i32>>, attribute: &str| {
                    Ok::<i32, Error>(self.int(value, &what(attribute))?.unwrap_or(0))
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
        doc: Option<&xml::TypeDefinitions>,
    ) -> Result<HashMap<String, DeclaredType>, Error> {
        let mut types = HashMap::new();
        for simple_type in doc.iter().flat_map(|t| &t.simple_types) {
            let Some(name) = &simple_type.name else {
                continue;
            };
            let owner = format!("SimpleType \"{name}\"");
            let declared = if let Some(real) = &simple_type.real {
                let own = (
                    self.finite_real(&real.min, &format!("Real min of {owner}"))?,
                    self.finite_real(&real.max, &format!("Real max of {owner}"))?,
                );
                let (min, max) = self.range("Real", &owner, own, None, None)?;
                DeclaredType::Real {
                    unit: real.unit.clone(),
                    min,
                    max,
                }
            } else if let Some(integer) = &simple_type.integer {
                let own = (
                    self.int(&integer.min, &format!("Integer min of {owner}"))?,
                    self.int(&integer.max, &format!("Integer max of {owner}"))?,
                );
                let (min, max) = self.range("Integer", &owner, own, None, None)?;
                DeclaredType::Integer { min, max }
            } else {
                continue;
            };
            types.insert(name.clone(), declared);
        }
        Ok(types)
    }

    fn default_experiment(&self, d: &xml::DefaultExperiment) -> Result<DefaultExperiment, Error> {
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
        doc: &xml::ScalarVariable,
        index: usize,
        declared_types: &HashMap<String, DeclaredType>,
    ) -> Result<Variable, Error> {
        let name = self.required(&doc.name, &format!("name of ScalarVariable #{}", index + 1))?;
        let what = |attribute: &str| format!("attribute {attribute} of variable \"{name}\"");
        let value_reference = self
            .parse::<ValueReference>(
                &doc.value_reference,
                &what("valueReference"),
                "an unsigned 32-bit integer",
            )?
            .ok_or_else(|| self.error(format!("{} is missing", what("valueReference"))))?;
        let causality = self
            .enumerated(&doc.causality, &what("causality"))?
            .unwrap_or(Causality::Local);
        let variability = self
            .enumerated(&doc.variability, &what("variability"))?
            .unwrap_or(Variability::Continuous);
        let initial = self.enumerated(&doc.initial, &what("initial"))?;
        let present = [
            doc.real.as_ref().map(|_| "Real"),
            doc.integer.as_ref().map(|_| "Integer"),
            doc.boolean.as_ref().map(|_| "Boolean"),
            doc.string.as_ref().map(|_| "String"),
            doc.enumeration.as_ref().map(|_| "Enumeration"),
        ];
        let mut present = present.into_iter().flatten();
        let kind = present.next().ok_or_else(|| {
            self.error(format!(
                "variable \"{name}\" has no Real, Integer, Boolean, String or Enumeration element"
            ))
        })?;
        if let Some(other) = present.next() {
            return Err(self.error(format!(
                "variable \"{name}\" has both a {kind} and a {other} element"
            )));
        }
        let owner = format!("variable \"{name}\"");
        let start = format!("{kind} start of {owner}");
        let min = format!("{kind} min of {owner}");
        let max = format!("{kind} max of {owner}");
        fn declared<'t>(
            declared_type: &'t Option<String>,
            types: &'t HashMap<String, DeclaredType>,
        ) -> Option<(&'t str, &'t DeclaredType)> {
            declared_type
                .as_deref()
                .and_then(|d| Some((d, types.get(d)?)))
        }
        let variable_type = if let Some(t) = &doc.real {
            let (declared_unit, declared_range) = match declared(&t.declared_type, declared_types) {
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
                unit: t.unit.clone().or(declared_unit),
                min,
                max,
                derivative: self.parse(
                    &t.derivative,
                    &format!("Real derivative of {owner}"),
                    "a variable index",
                )?,
                declared_type: t.declared_type.clone(),
            }
        } else if let Some(t) = &doc.integer {
            let declared_range = match declared(&t.declared_type, declared_types) {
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
                declared_type: t.declared_type.clone(),
            }
        } else if let Some(t) = &doc.boolean {
            VariableType::Boolean {
                start: self.boolean(&t.start, &start)?,
                declared_type: t.declared_type.clone(),
            }
        } else if let Some(t) = &doc.string {
            VariableType::String {
                start: t.start.clone(),
                declared_type: t.declared_type.clone(),
            }
        } else {
            let t = doc
                .enumeration
                .as_ref()
                .expect("one type element is present");
            VariableType::Enumeration {
                start: self.int(&t.start, &start)?,
                declared_type: self.required(
                    &t.declared_type,
                    &format!("Enumeration declaredType of variable \"{name}\""),
                )?,
            }
        };
        Ok(Variable {
            name,
            value_reference,
            description: doc.description.clone(),
            causality,
            variability,
            initial,
            variable_type,
        })
    }

    fn model_structure(
        &self,
        doc: &xml::ModelStructure,
        variable_count: usize,
    ) -> Result<ModelStructure, Error> {
        let list = |unknowns: &Option<xml::Unknowns>, section: &str| {
            unknowns
                .iter()
                .flat_map(|u| &u.unknowns)
                .map(|u| self.unknown(u, section, variable_count))
                .collect::<Result<Vec<_>, _>>()
        };
        Ok(ModelStructure {
            outputs: list(&doc.outputs, "Outputs")?,
            derivatives: list(&doc.derivatives, "Derivatives")?,
            initial_unknowns: list(&doc.initial_unknowns, "InitialUnknowns")?,
        })
    }

    fn unknown(
        &self,
        doc: &xml::Unknown,
        section: &str,
        variable_count: usize,
    ) -> Result<Unknown, Error> {
        let to_index = |index: &Value<usize>| -> Result<usize, Error> {
            match index.value() {
                Some(&i) if (1..=variable_count).contains(&i) => Ok(i - 1),
                _ => Err(self.error(format!(
                    "ModelStructure/{section}: index \"{}\" is not between 1 and {variable_count}",
                    index.text().trim()
                ))),
            }
        };
        let index = doc.index.as_ref().ok_or_else(|| {
            self.error(format!("ModelStructure/{section}: Unknown without index"))
        })?;
        let variable = to_index(index)?;
        let dependencies = doc
            .dependencies
            .as_ref()
            .map(|d| d.0.iter().map(to_index).collect::<Result<Vec<_>, _>>())
            .transpose()?;
        Ok(Unknown {
            variable,
            dependencies,
        })
    }
}
