//! Generates a model's `modelDescription.xml` from its Rust variable table, so the two cannot
//! drift apart: the table becomes a value of the FMI 2.0 schema (`srths-fmi-schema`), which is
//! serialised. The GUID is derived from the rest of the description: any change of the
//! interface (a name, a value reference, a start value, a unit, a flag) changes it.

use sha2::{Digest, Sha256};
use srths_fmi_schema::fmi2::{self as schema, IndexList, Value, xml};

use crate::core::LOG_CATEGORIES;
use crate::model::Model;
use crate::units;
use crate::variable::{Causality, Initial, Kind, Variability, Variable};

const GUID_PLACEHOLDER: &str = "@GUID@";

impl From<Causality> for schema::Causality {
    fn from(c: Causality) -> Self {
        match c {
            Causality::Parameter => schema::Causality::Parameter,
            Causality::CalculatedParameter => schema::Causality::CalculatedParameter,
            Causality::Input => schema::Causality::Input,
            Causality::Output => schema::Causality::Output,
        }
    }
}

impl From<Variability> for schema::Variability {
    fn from(v: Variability) -> Self {
        match v {
            Variability::Fixed => schema::Variability::Fixed,
            Variability::Discrete => schema::Variability::Discrete,
            Variability::Continuous => schema::Variability::Continuous,
        }
    }
}

impl From<Initial> for schema::Initial {
    fn from(i: Initial) -> Self {
        match i {
            Initial::Exact => schema::Initial::Exact,
            Initial::Calculated => schema::Initial::Calculated,
        }
    }
}

/// An attribute value from a typed one.
fn attr<T: schema::Lexical>(value: T) -> Option<Value<T>> {
    Some(Value::from(value))
}

/// The `<CoSimulation>` element: the model identifier and the layer's capabilities.
fn co_simulation(model_identifier: &str) -> xml::CoSimulation {
    let c = crate::capabilities::CAPABILITIES;
    xml::CoSimulation {
        model_identifier: Some(model_identifier.to_owned()),
        needs_execution_tool: attr(c.needs_execution_tool),
        can_handle_variable_communication_step_size: attr(
            c.can_handle_variable_communication_step_size,
        ),
        can_interpolate_inputs: attr(c.can_interpolate_inputs),
        max_output_derivative_order: attr(c.max_output_derivative_order),
        can_run_asynchronuously: attr(c.can_run_asynchronuously),
        can_be_instantiated_only_once_per_process: attr(
            c.can_be_instantiated_only_once_per_process,
        ),
        can_not_use_memory_management_functions: attr(c.can_not_use_memory_management_functions),
        can_get_and_set_fmu_state: attr(c.can_get_and_set_fmu_state),
        can_serialize_fmu_state: attr(c.can_serialize_fmu_state),
        provides_directional_derivative: attr(c.provides_directional_derivative),
    }
}

/// `<UnitDefinitions>`: every unit the table uses, sorted by name, with its SI exponents.
fn unit_definitions(vars: &[Variable]) -> Option<xml::UnitDefinitions> {
    let mut used: Vec<&str> = vars.iter().filter_map(|v| v.unit).collect();
    used.sort_unstable();
    used.dedup();
    let exponent = |e: i32| (e != 0).then(|| Value::from(e));
    let units: Vec<xml::Unit> = used
        .into_iter()
        .map(|u| {
            let b = units::lookup(u).expect("check_table verified every unit");
            xml::Unit {
                name: Some(u.to_owned()),
                base_unit: Some(xml::BaseUnit {
                    kg: exponent(b.kg),
                    m: exponent(b.m),
                    s: exponent(b.s),
                    a: exponent(b.a),
                    rad: exponent(b.rad),
                    ..Default::default()
                }),
            }
        })
        .collect();
    (!units.is_empty()).then_some(xml::UnitDefinitions { units })
}

/// A `<ScalarVariable>` with its type element: unit, range (the table's [`crate::Range`] as
/// inclusive `min`/`max`) and start value.
fn scalar_variable(v: &Variable) -> xml::ScalarVariable {
    let (lo, hi) = v.range.xml_bounds();
    let mut sv = xml::ScalarVariable {
        name: Some(v.name.to_owned()),
        value_reference: attr(v.vr),
        description: Some(v.description.to_owned()),
        causality: attr(v.causality.into()),
        variability: attr(v.variability.into()),
        initial: v.initial.map(|i| Value::from(schema::Initial::from(i))),
        ..Default::default()
    };
    match v.kind {
        Kind::Real(start) => {
            sv.real = Some(xml::Real {
                unit: v.unit.map(str::to_owned),
                min: lo.map(Value::from),
                max: hi.map(Value::from),
                start: start.map(Value::from),
                ..Default::default()
            })
        }
        Kind::Integer(start) => {
            sv.integer = Some(xml::Integer {
                min: lo.map(|lo| Value::from(lo.ceil() as i32)),
                max: hi.map(|hi| Value::from(hi.floor() as i32)),
                start: start.map(Value::from),
                ..Default::default()
            })
        }
        Kind::Boolean(start) => {
            sv.boolean = Some(xml::Boolean {
                start: start.map(Value::from),
                ..Default::default()
            })
        }
        Kind::String(start) => {
            sv.string = Some(xml::StringType {
                start: start.map(str::to_owned),
                ..Default::default()
            })
        }
    }
    sv
}

/// `<ModelStructure>`: every output with its direct feedthrough (indices are 1-based table
/// positions), and the initial unknowns (FMI 2.0, 2.2.8): the outputs and calculated parameters
/// with initial="calculated"; their dependencies on the knowns are not declared (all knowns).
fn model_structure(vars: &[Variable]) -> xml::ModelStructure {
    let index = |vr: u32| vars.iter().position(|v| v.vr == vr).expect("checked") + 1;
    let unknowns =
        |list: Vec<xml::Unknown>| (!list.is_empty()).then_some(xml::Unknowns { unknowns: list });
    let outputs = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| xml::Unknown {
            index: attr(i + 1),
            dependencies: Some(IndexList(
                v.depends_on
                    .iter()
                    .map(|&d| Value::from(index(d)))
                    .collect(),
            )),
            dependencies_kind: None,
        })
        .collect();
    let initial = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            ) && v.initial == Some(Initial::Calculated)
        })
        .map(|(i, _)| xml::Unknown {
            index: attr(i + 1),
            ..Default::default()
        })
        .collect();
    xml::ModelStructure {
        outputs: unknowns(outputs),
        derivatives: None,
        initial_unknowns: unknowns(initial),
    }
}

/// The model description of `M` as a schema value, with the given GUID.
pub fn document<M: Model>(guid: &str) -> xml::FmiModelDescription {
    let info = M::INFO;
    let vars = M::VARIABLES;
    xml::FmiModelDescription {
        fmi_version: Some("2.0".to_owned()),
        model_name: Some(info.model_name.to_owned()),
        guid: Some(guid.to_owned()),
        description: Some(info.description.to_owned()),
        author: Some("srths developers".to_owned()),
        version: Some(info.version.to_owned()),
        license: Some("MIT OR Apache-2.0".to_owned()),
        generation_tool: Some(concat!("srths-fmi ", env!("CARGO_PKG_VERSION")).to_owned()),
        variable_naming_convention: attr(schema::NamingConvention::Structured),
        number_of_event_indicators: attr(0),
        co_simulation: Some(co_simulation(info.model_identifier)),
        unit_definitions: unit_definitions(vars),
        log_categories: Some(xml::LogCategories {
            categories: LOG_CATEGORIES
                .iter()
                .map(|&(name, description)| xml::Category {
                    name: Some(name.to_owned()),
                    description: Some(description.to_owned()),
                })
                .collect(),
        }),
        default_experiment: Some(xml::DefaultExperiment {
            start_time: attr(0.0),
            step_size: attr(info.default_step),
            ..Default::default()
        }),
        model_variables: Some(xml::ModelVariables {
            variables: vars.iter().map(scalar_variable).collect(),
        }),
        model_structure: Some(model_structure(vars)),
        ..Default::default()
    }
}

fn body<M: Model>(guid: &str) -> String {
    document::<M>(guid).to_xml()
}

/// The model's GUID: a UUID-formatted SHA-256 digest of its model description (GUID excluded).
pub fn guid<M: Model>() -> String {
    let d = Sha256::digest(body::<M>(GUID_PLACEHOLDER).as_bytes());
    let h: String = d[..16].iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// The complete `modelDescription.xml` of a model.
pub fn model_description<M: Model>() -> String {
    body::<M>(&guid::<M>())
}

/// Test helper for model crates: the variable table obeys the FMI rules, the generated
/// description reads back through the schema as the value written and passes its validation
/// and exporter rules, and the committed
/// `modelDescription/<modelIdentifier>/modelDescription.xml` (found from the model crate's
/// manifest folder, `env!("CARGO_MANIFEST_DIR")`) equals the generated one.
pub fn assert_model_consistent<M: Model>(crate_dir: &str) {
    let name = M::INFO.model_name;
    if let Err(e) = crate::variable::check_table(M::VARIABLES) {
        panic!("{name}: {e}");
    }
    let written = document::<M>(&guid::<M>());
    let read = xml::FmiModelDescription::from_xml(&written.to_xml(), name)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        read == written,
        "{name}: the description does not read back as written"
    );
    read.validate(name)
        .and_then(|md| md.check_fmi_rules())
        .unwrap_or_else(|e| panic!("{e}"));
    let path = std::path::Path::new(crate_dir)
        .join("../modelDescription")
        .join(M::INFO.model_identifier)
        .join("modelDescription.xml");
    assert_committed_description::<M>(&path);
}

/// Test helper for model crates: asserts that the committed model description at `path`
/// equals the generated one. With `SRTHS_BLESS=1` in the environment it rewrites the file
/// instead (then the test still fails, so a bless cannot pass silently in CI).
pub fn assert_committed_description<M: Model>(path: &std::path::Path) {
    let generated = model_description::<M>();
    if std::env::var_os("SRTHS_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().expect("a file path")).expect("create folder");
        std::fs::write(path, &generated).expect("write model description");
        panic!("wrote {}; rerun without SRTHS_BLESS", path.display());
    }
    let committed = std::fs::read_to_string(path).unwrap_or_else(|e| {
        panic!(
            "cannot read {}: {e} (run with SRTHS_BLESS=1 once)",
            path.display()
        )
    });
    assert!(
        committed == generated,
        "{} is out of date with the Rust variable table; regenerate it with SRTHS_BLESS=1",
        path.display()
    );
}
