//! Reads a `modelDescription.xml` (the facts a host needs: GUID, variables by name, model
//! structure) and checks the basic FMI 2.0 rules on it.

use std::collections::HashMap;

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

/// The type element of a ScalarVariable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    /// `<Real>`.
    Real,
    /// `<Integer>`.
    Integer,
    /// `<Boolean>`.
    Boolean,
    /// `<String>`.
    String,
}

/// One ScalarVariable.
#[derive(Clone, Debug, Default)]
pub struct ScalarVariable {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub vr: u32,
    /// `causality` (default `local`).
    pub causality: String,
    /// `variability` (default `continuous`).
    pub variability: String,
    /// `initial`, if given.
    pub initial: Option<String>,
    /// The type element.
    pub ty: Option<VarType>,
    /// The type element's attributes (`start`, `min`, `max`, `unit`, ...).
    pub attrs: HashMap<String, String>,
    /// The number in the `<!-- index N -->` comment before it, if there is one.
    pub index_comment: Option<usize>,
}

impl ScalarVariable {
    /// The start value as a Real, if the variable has one.
    pub fn real_start(&self) -> Option<f64> {
        self.attrs.get("start").map(|s| {
            s.parse()
                .unwrap_or_else(|e| panic!("{}: bad start {s}: {e}", self.name))
        })
    }
}

/// One `<Unknown>` of the ModelStructure.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unknown {
    /// 1-based index into ModelVariables.
    pub index: usize,
    /// `dependencies`; `None` when the attribute is absent (depends on everything).
    pub dependencies: Option<Vec<usize>>,
}

/// The parts of a model description the tests use.
#[derive(Clone, Debug, Default)]
pub struct ModelDescription {
    /// `fmiVersion`.
    pub fmi_version: String,
    /// `guid`.
    pub guid: String,
    /// `modelName`.
    pub model_name: String,
    /// The attributes of `<CoSimulation>` (modelIdentifier, capability flags).
    pub co_simulation: HashMap<String, String>,
    /// `DefaultExperiment stepSize`, if given.
    pub default_step: Option<f64>,
    /// The names of the LogCategories.
    pub log_categories: Vec<String>,
    /// ModelVariables in order (index = position + 1).
    pub variables: Vec<ScalarVariable>,
    /// ModelStructure/Outputs.
    pub outputs: Vec<Unknown>,
    /// ModelStructure/InitialUnknowns.
    pub initial_unknowns: Vec<Unknown>,
    /// Whether a `<ModelStructure>` element is present.
    pub has_model_structure: bool,
}

fn attrs(e: &BytesStart) -> Result<HashMap<String, String>, String> {
    let mut m = HashMap::new();
    for a in e.attributes() {
        let a = a.map_err(|err| format!("bad attribute: {err}"))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .unescape_value()
            .map_err(|err| format!("bad value of {key}: {err}"))?;
        m.insert(key, value.into_owned());
    }
    Ok(m)
}

fn parse_unknown(a: &HashMap<String, String>) -> Result<Unknown, String> {
    let index = a
        .get("index")
        .ok_or("Unknown without index")?
        .parse()
        .map_err(|e| format!("bad Unknown index: {e}"))?;
    let dependencies = match a.get("dependencies") {
        None => None,
        Some(d) => Some(
            d.split_whitespace()
                .map(|x| x.parse().map_err(|e| format!("bad dependency {x}: {e}")))
                .collect::<Result<Vec<usize>, String>>()?,
        ),
    };
    Ok(Unknown {
        index,
        dependencies,
    })
}

impl ModelDescription {
    /// Parses the XML text.
    pub fn parse(xml: &str) -> Result<ModelDescription, String> {
        let mut reader = Reader::from_str(xml);
        reader.config_mut().trim_text(true);
        let mut md = ModelDescription::default();
        let mut path: Vec<String> = Vec::new();
        let mut pending_index: Option<usize> = None;
        loop {
            let event = reader
                .read_event()
                .map_err(|e| format!("XML error at byte {}: {e}", reader.buffer_position()))?;
            let (e, empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => {
                    path.pop();
                    continue;
                }
                Event::Comment(c) => {
                    let text = String::from_utf8_lossy(c.as_ref()).trim().to_owned();
                    if let Some(n) = text.strip_prefix("index ") {
                        pending_index = n.trim().parse().ok();
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
            let a = attrs(e)?;
            let parent = path.last().map(String::as_str).unwrap_or("");
            match (parent, name.as_str()) {
                ("", "fmiModelDescription") => {
                    md.fmi_version = a.get("fmiVersion").cloned().unwrap_or_default();
                    md.guid = a.get("guid").cloned().ok_or("no guid")?;
                    md.model_name = a.get("modelName").cloned().unwrap_or_default();
                }
                ("fmiModelDescription", "CoSimulation") => md.co_simulation = a,
                ("fmiModelDescription", "DefaultExperiment") => {
                    md.default_step = a.get("stepSize").and_then(|s| s.parse().ok());
                }
                ("fmiModelDescription", "ModelStructure") => md.has_model_structure = true,
                ("LogCategories", "Category") => {
                    md.log_categories
                        .push(a.get("name").cloned().ok_or("Category without name")?);
                }
                ("ModelVariables", "ScalarVariable") => {
                    let vr = a
                        .get("valueReference")
                        .ok_or("ScalarVariable without valueReference")?;
                    md.variables.push(ScalarVariable {
                        name: a
                            .get("name")
                            .cloned()
                            .ok_or("ScalarVariable without name")?,
                        vr: vr
                            .parse()
                            .map_err(|e| format!("bad valueReference {vr}: {e}"))?,
                        causality: a.get("causality").cloned().unwrap_or("local".into()),
                        variability: a.get("variability").cloned().unwrap_or("continuous".into()),
                        initial: a.get("initial").cloned(),
                        ty: None,
                        attrs: HashMap::new(),
                        index_comment: pending_index.take(),
                    });
                }
                ("ScalarVariable", t @ ("Real" | "Integer" | "Boolean" | "String")) => {
                    let v = md.variables.last_mut().ok_or("type outside a variable")?;
                    v.ty = Some(match t {
                        "Real" => VarType::Real,
                        "Integer" => VarType::Integer,
                        "Boolean" => VarType::Boolean,
                        _ => VarType::String,
                    });
                    v.attrs = a;
                }
                ("Outputs", "Unknown") => md.outputs.push(parse_unknown(&a)?),
                ("InitialUnknowns", "Unknown") => md.initial_unknowns.push(parse_unknown(&a)?),
                _ => {}
            }
            if !empty {
                path.push(name);
            }
        }
        if md.guid.is_empty() {
            return Err("not an fmiModelDescription".into());
        }
        Ok(md)
    }

    /// `modelIdentifier` of the CoSimulation element.
    pub fn model_identifier(&self) -> &str {
        self.co_simulation
            .get("modelIdentifier")
            .map(String::as_str)
            .unwrap_or("")
    }

    /// The variable with this name; panics naming the model if there is none.
    pub fn variable(&self, name: &str) -> &ScalarVariable {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable named {name}", self.model_name))
    }

    /// The value reference of the variable with this name.
    pub fn vr(&self, name: &str) -> u32 {
        self.variable(name).vr
    }

    /// The variables of one causality and type, in order.
    pub fn select(&self, causality: &str, ty: VarType) -> Vec<&ScalarVariable> {
        self.variables
            .iter()
            .filter(|v| v.causality == causality && v.ty == Some(ty))
            .collect()
    }

    /// One past the largest value reference: a value reference no variable has.
    pub fn unknown_vr(&self) -> u32 {
        self.variables
            .iter()
            .map(|v| v.vr)
            .max()
            .map_or(0, |m| m + 1)
    }

    /// Checks the basic FMI 2.0 rules: version, unique names, unique value references per
    /// type, a type element for every variable, `index` comments matching positions, allowed
    /// causality/variability/initial combinations with start values where required, the
    /// Outputs list holding exactly the outputs in index order with dependencies on inputs
    /// only, and InitialUnknowns holding exactly the calculated outputs and calculated
    /// parameters in index order.
    pub fn check_fmi_rules(&self) -> Result<(), String> {
        if self.fmi_version != "2.0" {
            return Err(format!("fmiVersion is {:?}, not 2.0", self.fmi_version));
        }
        if self.model_identifier().is_empty() {
            return Err("no CoSimulation modelIdentifier".into());
        }
        for (i, v) in self.variables.iter().enumerate() {
            let at = |m: &str| format!("variable {} ({}): {m}", i + 1, v.name);
            let ty = v.ty.ok_or_else(|| at("no type element"))?;
            if self.variables[..i].iter().any(|w| w.name == v.name) {
                return Err(at("duplicate name"));
            }
            if self.variables[..i]
                .iter()
                .any(|w| w.vr == v.vr && w.ty == v.ty)
            {
                return Err(at("value reference used twice for one type"));
            }
            if let Some(n) = v.index_comment
                && n != i + 1
            {
                return Err(at(&format!("index comment says {n}")));
            }
            let start = v.attrs.contains_key("start");
            let ok = match (v.causality.as_str(), v.variability.as_str()) {
                ("parameter", "fixed" | "tunable") => {
                    v.initial.as_deref().unwrap_or("exact") == "exact" && start
                }
                ("calculatedParameter", "fixed" | "tunable") => {
                    matches!(v.initial.as_deref(), None | Some("calculated" | "approx"))
                        && !(v.initial.is_none() && start)
                }
                ("input", "continuous" | "discrete") => v.initial.is_none() && start,
                ("output", "continuous" | "discrete") => match v.initial.as_deref() {
                    Some("exact") => start,
                    Some("calculated") | None => !start,
                    Some("approx") => start,
                    Some(_) => false,
                },
                ("local", _) | ("independent", "continuous") => true,
                _ => false,
            };
            if !ok {
                return Err(at(
                    "causality/variability/initial/start not allowed by FMI 2.0",
                ));
            }
            if v.variability == "continuous" && ty != VarType::Real {
                return Err(at("only Real variables can be continuous"));
            }
        }
        let index_of = |pred: &dyn Fn(&ScalarVariable) -> bool| -> Vec<usize> {
            (0..self.variables.len())
                .filter(|&i| pred(&self.variables[i]))
                .map(|i| i + 1)
                .collect()
        };
        let outputs = index_of(&|v| v.causality == "output");
        let listed: Vec<usize> = self.outputs.iter().map(|u| u.index).collect();
        if !outputs.is_empty() && !self.has_model_structure {
            return Err("no ModelStructure".into());
        }
        if listed != outputs {
            return Err(format!(
                "ModelStructure/Outputs lists {listed:?}, the outputs are {outputs:?}"
            ));
        }
        for u in &self.outputs {
            for &d in u.dependencies.iter().flatten() {
                match self.variables.get(d.wrapping_sub(1)) {
                    Some(w) if w.causality == "input" => {}
                    _ => return Err(format!("output {} depends on {d}, not an input", u.index)),
                }
            }
        }
        let initial = index_of(&|v| {
            (v.causality == "output" && v.initial.as_deref() != Some("exact"))
                || v.causality == "calculatedParameter"
        });
        let listed: Vec<usize> = self.initial_unknowns.iter().map(|u| u.index).collect();
        if listed != initial {
            return Err(format!(
                "ModelStructure/InitialUnknowns lists {listed:?}, expected {initial:?}"
            ));
        }
        Ok(())
    }
}
