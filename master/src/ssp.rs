//! The System Structure and Parameterization (SSP 1.0) form of a study: `srths export-ssp`
//! writes one, `srths run --system` (and `srths campaign --system`) reads one.
//!
//! An exported archive holds
//! - `SystemStructure.ssd`: one component per unit of the study (its FMU in `resources/`), the
//!   unit's inputs, outputs, parameters and calculated parameters as connectors with their types
//!   and units, the study's connections, the default experiment (start 0 s, stop at the end of
//!   the run) with the OSP `FixedStepAlgorithm` annotation that libcosim reads (the study's step,
//!   written in shortest round-trip form: 0.000244140625 for 1/4096 s), and an
//!   `org.srths.study` annotation with the study's other sections (excitation, output, campaign,
//!   surrogate, real time) as TOML, so that srths runs the archive alone;
//! - `resources/<fmu>`: the units' FMUs, unchanged;
//! - `resources/<unit>.ssv`: the study's parameter values of each unit (one parameter set per
//!   component, as libcosim applies a set's names to the component it is bound to).
//!
//! Reading accepts any SSP 1.0 system of FMU components with plain connections: archives
//! (unpacked with the FMU importer's unpacker) or folders. Parameter bindings are read from
//! `.ssv` files or inline parameter sets. Without the srths annotation, every Real output is
//! recorded and the run ends at the default experiment's stop time. Every error names the file,
//! the line and the element.
//!
//! The master's own excitation is not an FMU: a study in which it drives an input is refused by
//! the exporter (use the ground-motion unit, `srths_ground_motion.fmu`, in the study instead).

use crate::Session;
use crate::backend::Backend;
use crate::importer::{Causality, ModelDescription, Variable, VariableType};
use crate::study::{Connection, EXCITATION, Loc, ParamValue, Parameter, Port, RecordSource, Study};
use crate::system::TypedValue;
use anyhow::{Context, Result, anyhow, bail};
use quick_xml::escape::escape;
use quick_xml::events::Event;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Component, Path, PathBuf};

/// The system structure file of an archive.
pub const SSD_FILE: &str = "SystemStructure.ssd";
/// The annotation type of the Open Simulation Platform (libcosim): the co-simulation algorithm.
pub const OSP_ANNOTATION: &str = "com.opensimulationplatform";
/// The annotation type holding the study's sections other than `[system]` (TOML text).
pub const STUDY_ANNOTATION: &str = "org.srths.study";
const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
const NS_SRTHS: &str = "https://github.com/srths/srths/ssp/study";
/// Largest `.ssd` or `.ssv` file read (bytes).
const MAX_XML_BYTES: u64 = 16 << 20;

// ---------------------------------------------------------------------------------------------
// Export.

/// What an export wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Exported {
    /// Components (units).
    pub components: usize,
    /// Connections.
    pub connections: usize,
    /// Parameter values in the `.ssv` files.
    pub parameters: usize,
    /// Stop time of the default experiment (s).
    pub stop_time: f64,
}

fn causality_kind(c: Causality) -> Option<&'static str> {
    match c {
        Causality::Input => Some("input"),
        Causality::Output => Some("output"),
        Causality::Parameter => Some("parameter"),
        Causality::CalculatedParameter => Some("calculatedParameter"),
        Causality::Local | Causality::Independent => None,
    }
}

/// The `ssc:` type element of a variable (None: Enumerations, which srths never connects).
fn type_element(v: &Variable, defined: &[&str]) -> Option<String> {
    Some(match &v.variable_type {
        VariableType::Real { unit, .. } => match unit {
            Some(u) if defined.contains(&u.as_str()) => {
                format!("<ssc:Real unit=\"{}\"/>", escape(u.as_str()))
            }
            _ => "<ssc:Real/>".into(),
        },
        VariableType::Integer { .. } => "<ssc:Integer/>".into(),
        VariableType::Boolean { .. } => "<ssc:Boolean/>".into(),
        VariableType::String { .. } => "<ssc:String/>".into(),
        VariableType::Enumeration { .. } => return None,
    })
}

/// One `<ssv:Parameter>`.
fn ssv_parameter(name: &str, value: &TypedValue, unit: Option<&str>) -> String {
    let name = escape(name);
    let unit = unit
        .map(|u| format!(" unit=\"{}\"", escape(u)))
        .unwrap_or_default();
    let body = match value {
        // `{:?}` is the shortest text that reads back to the same f64 (an xs:double).
        TypedValue::Real(x) => format!("<ssv:Real value=\"{x:?}\"{unit}/>"),
        TypedValue::Integer(i) => format!("<ssv:Integer value=\"{i}\"/>"),
        TypedValue::Boolean(b) => format!("<ssv:Boolean value=\"{b}\"/>"),
        TypedValue::String(s) => format!("<ssv:String value=\"{}\"/>", escape(s.as_str())),
    };
    format!("      <ssv:Parameter name=\"{name}\">{body}</ssv:Parameter>\n")
}

/// The study's TOML without `[system]` (which the `.ssd` holds), with the excitation's values as
/// the study holds them (after `--set`) and a record file renamed to `record` (its place in the
/// archive, relative to the archive's root).
fn study_annotation(study: &Study, text: &str, record: Option<&str>) -> Result<String> {
    let mut table: toml::Table =
        toml::from_str(text).with_context(|| format!("study {}", study.source))?;
    table.remove("system");
    let e = &study.excitation;
    let ex = table
        .entry("excitation")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let toml::Value::Table(ex) = ex else {
        bail!("study {}: [excitation] is not a table", study.source);
    };
    ex.insert("intensity".into(), toml::Value::Float(e.intensity));
    ex.insert("tail".into(), toml::Value::Float(e.tail));
    if let Some(d) = e.duration {
        ex.insert("duration".into(), toml::Value::Float(d));
    }
    if let Some(r) = record {
        ex.insert("record".into(), toml::Value::String(r.into()));
    }
    Ok(toml::to_string(&table)?)
}

/// Writes the study of `session` as an SSP 1.0 archive at `out`. `study_text` is the study's
/// TOML (its sections other than `[system]` go into the `org.srths.study` annotation).
pub fn export(session: &Session, study_text: &str, out: &Path) -> Result<Exported> {
    let system = &session.system;
    let study = &system.study;
    let backend = session.backend.as_ref();
    if let Some((c, at)) = study
        .connections
        .iter()
        .zip(&study.connection_locs)
        .find(|(c, _)| c.from.unit == EXCITATION)
    {
        bail!(
            "{at}: the master's excitation drives {}, but it is not an FMU and an SSP holds FMUs only; \
             use the ground-motion FMU (srths_ground_motion.fmu, output a_g) as a unit of the study \
             and connect its a_g instead (see the SSP section of studies/README.md)",
            c.to
        );
    }
    let excitation =
        crate::excitation::Excitation::new(&session.record, &system.excitation_for(None))?;
    let stop_time = excitation.duration();

    let mds: Vec<&ModelDescription> = system
        .units
        .iter()
        .map(|u| {
            backend
                .model_description(u)
                .ok_or_else(|| anyhow!("the back end has no unit {u:?}"))
        })
        .collect::<Result<_>>()?;

    // The files of the archive: (name in the archive, source file or contents).
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut fmu_names: Vec<(PathBuf, String)> = Vec::new();
    for u in &study.units {
        if fmu_names.iter().any(|(p, _)| *p == u.fmu) {
            continue;
        }
        let base = u
            .fmu
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| format!("{}.fmu", u.name));
        let name = if fmu_names
            .iter()
            .any(|(_, n)| *n == format!("resources/{base}"))
        {
            format!("resources/{}_{base}", u.name)
        } else {
            format!("resources/{base}")
        };
        let bytes = std::fs::read(&u.fmu)
            .with_context(|| format!("unit {}: cannot read {}", u.name, u.fmu.display()))?;
        files.push((name.clone(), bytes));
        fmu_names.push((u.fmu.clone(), name));
    }
    let record = match &study.excitation.record {
        RecordSource::BuiltIn => None,
        RecordSource::File(p) => {
            let base = p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "record.txt".into());
            let name = format!("resources/record/{base}");
            let bytes = std::fs::read(p).with_context(|| {
                format!(
                    "{}: cannot read record {}",
                    study.excitation.at,
                    p.display()
                )
            })?;
            files.push((name.clone(), bytes));
            Some(name)
        }
    };
    let annotation = study_annotation(study, study_text, record.as_deref())?;

    // Units used by the connectors, defined once (the first FMU's definition).
    let mut units: Vec<&crate::importer::Unit> = Vec::new();
    for md in &mds {
        for u in &md.unit_definitions {
            if !units.iter().any(|d| d.name == u.name) && u.base_unit.is_some() {
                units.push(u);
            }
        }
    }
    let defined: Vec<&str> = units.iter().map(|u| u.name.as_str()).collect();

    let mut ssd = String::new();
    let _ = writeln!(ssd, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        ssd,
        r#"<ssd:SystemStructureDescription xmlns:ssd="{NS_SSD}" xmlns:ssc="{NS_SSC}" xmlns:ssv="{NS_SSV}" xmlns:osp="{NS_OSP}" version="1.0" name="{}" generationTool="srths {}">"#,
        escape(study.title.as_str()),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(ssd, r#"  <ssd:System name="system">"#);
    let _ = writeln!(ssd, "    <ssd:Elements>");
    let mut n_parameters = 0;
    for (u, spec) in study.units.iter().enumerate() {
        let md = mds[u];
        let source = &fmu_names
            .iter()
            .find(|(p, _)| *p == spec.fmu)
            .expect("every unit's FMU is in the archive")
            .1;
        let _ = writeln!(
            ssd,
            r#"      <ssd:Component name="{}" source="{}">"#,
            escape(spec.name.as_str()),
            escape(source.as_str())
        );
        let _ = writeln!(ssd, "        <ssd:Connectors>");
        for v in &md.variables {
            let (Some(kind), Some(ty)) = (causality_kind(v.causality), type_element(v, &defined))
            else {
                continue;
            };
            let _ = writeln!(
                ssd,
                r#"          <ssd:Connector name="{}" kind="{kind}">{ty}</ssd:Connector>"#,
                escape(v.name.as_str())
            );
        }
        let _ = writeln!(ssd, "        </ssd:Connectors>");
        // The unit's values: the last assignment of each variable, typed as the system set it.
        let mut names: Vec<&str> = Vec::new();
        for p in spec.parameters.iter().rev() {
            if !names.contains(&p.var.as_str()) {
                names.push(&p.var);
            }
        }
        names.reverse();
        if !names.is_empty() {
            let mut ssv = String::new();
            let _ = writeln!(ssv, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
            let _ = writeln!(
                ssv,
                r#"<ssv:ParameterSet xmlns:ssv="{NS_SSV}" version="1.0" name="{}">"#,
                escape(spec.name.as_str())
            );
            let _ = writeln!(ssv, "  <ssv:Parameters>");
            for name in names {
                let v = md.variable(name)?;
                let value = system
                    .parameters
                    .iter()
                    .find(|a| {
                        a.unit == u
                            && a.vr == v.value_reference
                            && matches!(
                                (&a.value, &v.variable_type),
                                (TypedValue::Real(_), VariableType::Real { .. })
                                    | (
                                        TypedValue::Integer(_),
                                        VariableType::Integer { .. }
                                            | VariableType::Enumeration { .. }
                                    )
                                    | (TypedValue::Boolean(_), VariableType::Boolean { .. })
                                    | (TypedValue::String(_), VariableType::String { .. })
                            )
                    })
                    .map(|a| &a.value)
                    .with_context(|| format!("unit {}: no value for {name}", spec.name))?;
                ssv.push_str(&ssv_parameter(name, value, v.unit()));
                n_parameters += 1;
            }
            let _ = writeln!(ssv, "  </ssv:Parameters>");
            let _ = writeln!(ssv, "</ssv:ParameterSet>");
            let file = format!("resources/{}.ssv", spec.name);
            let _ = writeln!(
                ssd,
                r#"        <ssd:ParameterBindings><ssd:ParameterBinding source="{}"/></ssd:ParameterBindings>"#,
                escape(file.as_str())
            );
            files.push((file, ssv.into_bytes()));
        }
        let _ = writeln!(ssd, "      </ssd:Component>");
    }
    let _ = writeln!(ssd, "    </ssd:Elements>");
    if !study.connections.is_empty() {
        let _ = writeln!(ssd, "    <ssd:Connections>");
        for Connection { from, to } in &study.connections {
            let _ = writeln!(
                ssd,
                r#"      <ssd:Connection startElement="{}" startConnector="{}" endElement="{}" endConnector="{}"/>"#,
                escape(from.unit.as_str()),
                escape(from.var.as_str()),
                escape(to.unit.as_str()),
                escape(to.var.as_str())
            );
        }
        let _ = writeln!(ssd, "    </ssd:Connections>");
    }
    let _ = writeln!(ssd, "  </ssd:System>");
    if !units.is_empty() {
        let _ = writeln!(ssd, "  <ssd:Units>");
        for u in &units {
            let b = u.base_unit.as_ref().expect("only units with a base unit");
            let mut attrs = String::new();
            for (k, e) in [
                ("kg", b.kg),
                ("m", b.m),
                ("s", b.s),
                ("A", b.a),
                ("K", b.k),
                ("mol", b.mol),
                ("cd", b.cd),
                ("rad", b.rad),
            ] {
                if e != 0 {
                    let _ = write!(attrs, r#" {k}="{e}""#);
                }
            }
            if b.factor != 1.0 {
                let _ = write!(attrs, r#" factor="{:?}""#, b.factor);
            }
            if b.offset != 0.0 {
                let _ = write!(attrs, r#" offset="{:?}""#, b.offset);
            }
            let _ = writeln!(
                ssd,
                r#"    <ssc:Unit name="{}"><ssc:BaseUnit{attrs}/></ssc:Unit>"#,
                escape(u.name.as_str())
            );
        }
        let _ = writeln!(ssd, "  </ssd:Units>");
    }
    // The step in its shortest round-trip decimal form, which for 2^-12 s is 0.000244140625.
    let _ = writeln!(
        ssd,
        r#"  <ssd:DefaultExperiment startTime="0" stopTime="{}">"#,
        stop_time
    );
    let _ = writeln!(
        ssd,
        r#"    <ssd:Annotations><ssc:Annotation type="{OSP_ANNOTATION}"><osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="{}"/></osp:Algorithm></ssc:Annotation></ssd:Annotations>"#,
        study.step
    );
    let _ = writeln!(ssd, "  </ssd:DefaultExperiment>");
    let _ = writeln!(ssd, "  <ssd:Annotations>");
    let _ = writeln!(
        ssd,
        r#"    <ssc:Annotation type="{STUDY_ANNOTATION}"><srths:Study xmlns:srths="{NS_SRTHS}">"#
    );
    ssd.push_str(&quick_xml::escape::partial_escape(annotation.as_str()));
    let _ = writeln!(ssd, "</srths:Study></ssc:Annotation>");
    let _ = writeln!(ssd, "  </ssd:Annotations>");
    let _ = writeln!(ssd, "</ssd:SystemStructureDescription>");
    files.insert(0, (SSD_FILE.to_string(), ssd.into_bytes()));

    write_archive(out, &files)?;
    Ok(Exported {
        components: study.units.len(),
        connections: study.connections.len(),
        parameters: n_parameters,
        stop_time,
    })
}

/// Writes `files` as a zip archive at `out` (through a temporary file beside it, so that a
/// failed export leaves no half archive), with fixed timestamps: the same study gives the same
/// bytes. FMUs (zip archives themselves) are stored, the XML deflated.
fn write_archive(out: &Path, files: &[(String, Vec<u8>)]) -> Result<()> {
    use zip::write::SimpleFileOptions;
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let tmp = tempfile::NamedTempFile::new_in(dir)
        .with_context(|| format!("cannot create a file in {}", dir.display()))?;
    let mut zip = zip::ZipWriter::new(tmp.as_file());
    for (name, bytes) in files {
        let method = if name.ends_with(".fmu") {
            zip::CompressionMethod::Stored
        } else {
            zip::CompressionMethod::Deflated
        };
        let options = SimpleFileOptions::default()
            .compression_method(method)
            .last_modified_time(zip::DateTime::default())
            .unix_permissions(0o644);
        zip.start_file(name.as_str(), options)?;
        zip.write_all(bytes)?;
    }
    zip.finish()?;
    tmp.persist(out)
        .with_context(|| format!("cannot write {}", out.display()))?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// A small element tree with line numbers.

/// An XML element: local name, attributes, children, text, and the line of its start tag.
#[derive(Debug)]
struct Element {
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<Element>,
    text: String,
    line: usize,
}

impl Element {
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
    fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }
    fn children<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
    /// `<Component name="structure">`, for messages.
    fn tag(&self) -> String {
        match self.attr("name") {
            Some(n) => format!("<{} name={n:?}>", self.name),
            None => format!("<{}>", self.name),
        }
    }
}

/// A file of the archive, as messages name it (`model.ssp/resources/structure.ssv`).
#[derive(Clone, Debug)]
struct XmlFile {
    label: String,
}

impl XmlFile {
    /// An error at the element `e` of this file.
    fn at(&self, e: &Element) -> String {
        format!("{}:{}: {}", self.label, e.line, e.tag())
    }
    fn error(&self, e: &Element, msg: impl std::fmt::Display) -> anyhow::Error {
        anyhow!("{}: {msg}", self.at(e))
    }
    fn required<'a>(&self, e: &'a Element, attr: &str) -> Result<&'a str> {
        e.attr(attr)
            .ok_or_else(|| self.error(e, format!("attribute {attr:?} is missing")))
    }
}

/// Reads and parses an XML file of at most [`MAX_XML_BYTES`].
fn read_xml(path: &Path, label: &str) -> Result<Element> {
    let size = std::fs::metadata(path)
        .with_context(|| format!("{label}: cannot read {}", path.display()))?
        .len();
    if size > MAX_XML_BYTES {
        bail!("{label}: {size} bytes, more than the {MAX_XML_BYTES} this reader accepts");
    }
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{label}: cannot read {}", path.display()))?;
    parse_xml(&text, label)
}

fn parse_xml(text: &str, label: &str) -> Result<Element> {
    let line_of = |pos: usize| text[..pos.min(text.len())].matches('\n').count() + 1;
    let mut reader = quick_xml::Reader::from_str(text);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let event = reader.read_event().map_err(|e| {
            anyhow!(
                "{label}:{}: not well-formed XML: {e}",
                line_of(reader.error_position() as usize)
            )
        })?;
        let end = reader.buffer_position() as usize;
        let start_of_tag = || text[..end.min(text.len())].rfind('<').unwrap_or(0);
        match event {
            Event::Start(ref s) | Event::Empty(ref s) => {
                let mut attrs = Vec::new();
                for a in s.attributes() {
                    let a = a.map_err(|e| {
                        anyhow!("{label}:{}: bad attribute: {e}", line_of(start_of_tag()))
                    })?;
                    let key = a.key;
                    if key.as_ref() == b"xmlns" || key.as_ref().starts_with(b"xmlns:") {
                        continue;
                    }
                    let value = a.unescape_value().map_err(|e| {
                        anyhow!(
                            "{label}:{}: bad attribute value: {e}",
                            line_of(start_of_tag())
                        )
                    })?;
                    attrs.push((
                        String::from_utf8_lossy(key.local_name().as_ref()).into_owned(),
                        value.into_owned(),
                    ));
                }
                let e = Element {
                    name: String::from_utf8_lossy(s.local_name().as_ref()).into_owned(),
                    attrs,
                    children: Vec::new(),
                    text: String::new(),
                    line: line_of(start_of_tag()),
                };
                if matches!(event, Event::Start(_)) {
                    stack.push(e);
                } else if let Some(parent) = stack.last_mut() {
                    parent.children.push(e);
                } else if root.is_none() {
                    root = Some(e);
                }
            }
            Event::End(_) => {
                let e = stack.pop().expect("quick-xml checks that end tags match");
                match stack.last_mut() {
                    Some(parent) => parent.children.push(e),
                    None if root.is_none() => root = Some(e),
                    None => {}
                }
            }
            Event::Text(t) => {
                if let Some(e) = stack.last_mut() {
                    let t = t
                        .unescape()
                        .map_err(|err| anyhow!("{label}:{}: bad text: {err}", line_of(end)))?;
                    e.text.push_str(&t);
                }
            }
            Event::CData(t) => {
                if let Some(e) = stack.last_mut() {
                    e.text.push_str(&String::from_utf8_lossy(&t));
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !stack.is_empty() {
        bail!(
            "{label}: not well-formed XML: the file ends inside <{}>",
            stack[0].name
        );
    }
    root.ok_or_else(|| anyhow!("{label}: no XML element"))
}

// ---------------------------------------------------------------------------------------------
// Import.

/// A connector the `.ssd` declares, checked against the FMU once it is open.
#[derive(Debug, Clone)]
struct Declared {
    unit: String,
    name: String,
    kind: String,
    /// `Real`, `Integer`, `Boolean`, `String`, `Enumeration`, `Binary`, or None (not given).
    type_name: Option<String>,
    at: String,
}

/// An SSP archive or folder read as a study: keeps the unpacked files while the study runs.
pub struct SspSystem {
    connectors: Vec<Declared>,
    /// The archive's (or folder's) root on disk, and its name in messages.
    root: PathBuf,
    name: String,
    _unpacked: Option<tempfile::TempDir>,
    _generated: Option<tempfile::TempDir>,
}

/// A relative path inside the archive (no root, no `..`).
fn inside(root: &Path, file: &XmlFile, e: &Element, uri: &str) -> Result<PathBuf> {
    let rel = uri.strip_prefix("./").unwrap_or(uri);
    let p = Path::new(rel);
    if rel.is_empty()
        || rel.contains(':')
        || p.components().any(|c| !matches!(c, Component::Normal(_)))
    {
        return Err(file.error(
            e,
            format!(
                "{uri:?} is not a relative path inside the archive (no scheme, no root, no ..)"
            ),
        ));
    }
    let full = root.join(p);
    // Also through symbolic links (an archive can hold them).
    let within = match (full.canonicalize(), root.canonicalize()) {
        (Ok(f), Ok(r)) => f.starts_with(r) && f.is_file(),
        _ => false,
    };
    if !within {
        return Err(file.error(e, format!("{uri:?} is not a file in the archive")));
    }
    Ok(full)
}

/// The parameter values of one `<ParameterSet>` (`prefix` removed from the names).
fn parameter_set(file: &XmlFile, set: &Element, prefix: &str) -> Result<Vec<Parameter>> {
    if set.name != "ParameterSet" {
        return Err(file.error(set, "expected an <ssv:ParameterSet>"));
    }
    let mut out = Vec::new();
    let Some(params) = set.child("Parameters") else {
        return Err(file.error(set, "<ssv:Parameters> is missing"));
    };
    for p in params.children("Parameter") {
        let name = file.required(p, "name")?;
        let Some(var) = name.strip_prefix(prefix) else {
            return Err(file.error(
                p,
                format!("the name does not begin with the binding's prefix {prefix:?}"),
            ));
        };
        let Some(v) = p.children.iter().find(|c| c.name != "Annotations") else {
            return Err(file.error(p, "the parameter has no value element"));
        };
        let text = file.required(v, "value")?;
        let bad = |what: &str| {
            anyhow!(
                "{}:{}: <ssv:{}> of parameter {name:?}: {text:?} is not {what}",
                file.label,
                v.line,
                v.name
            )
        };
        let value = match v.name.as_str() {
            "Real" => {
                ParamValue::Real(parse_double(text).ok_or_else(|| bad("a number (xs:double)"))?)
            }
            "Integer" => ParamValue::Integer(
                text.trim()
                    .parse::<i32>()
                    .map_err(|_| bad("a 32-bit integer (xs:int)"))?
                    .into(),
            ),
            "Boolean" => ParamValue::Bool(match text.trim() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad("a boolean (true, false, 1, 0)")),
            }),
            "String" => ParamValue::String(text.to_string()),
            other => {
                return Err(file.error(
                    p,
                    format!(
                        "<ssv:{other}> values are not supported (Real, Integer, Boolean, String)"
                    ),
                ));
            }
        };
        out.push(Parameter {
            var: var.to_string(),
            value,
            at: Loc::cli(&format!("{}:{}: parameter {name:?}", file.label, p.line)),
        });
    }
    Ok(out)
}

/// An xs:double (`INF`, `-INF` and `NaN` included; Rust's own spellings not).
fn parse_double(text: &str) -> Option<f64> {
    let t = text.trim();
    match t {
        "INF" | "+INF" => Some(f64::INFINITY),
        "-INF" => Some(f64::NEG_INFINITY),
        "NaN" => Some(f64::NAN),
        _ if t.chars().all(|c| c.is_ascii_digit() || "+-.eE".contains(c)) => t.parse().ok(),
        _ => None,
    }
}

/// `<Connector>` elements of a component.
fn connectors(file: &XmlFile, unit: &str, c: &Element) -> Result<Vec<Declared>> {
    let mut out: Vec<Declared> = Vec::new();
    for k in c
        .child("Connectors")
        .into_iter()
        .flat_map(|cs| cs.children("Connector"))
    {
        let name = file.required(k, "name")?;
        let kind = file.required(k, "kind")?;
        if ![
            "input",
            "output",
            "parameter",
            "calculatedParameter",
            "inout",
        ]
        .contains(&kind)
        {
            return Err(file.error(k, format!("unknown connector kind {kind:?}")));
        }
        if out.iter().any(|d| d.name == name) {
            return Err(file.error(k, "the component declares this connector twice"));
        }
        let type_name = k
            .children
            .iter()
            .find(|t| {
                [
                    "Real",
                    "Integer",
                    "Boolean",
                    "String",
                    "Enumeration",
                    "Binary",
                ]
                .contains(&t.name.as_str())
            })
            .map(|t| t.name.clone());
        out.push(Declared {
            unit: unit.to_string(),
            name: name.to_string(),
            kind: kind.to_string(),
            type_name,
            at: file.at(k),
        });
    }
    Ok(out)
}

/// The study's other sections when the `.ssd` has no srths annotation: the run ends at the
/// stop time (a zero record in `dir`), and every Real output connector is recorded.
fn default_sections(
    file: &XmlFile,
    ssd: &Element,
    stop: Option<(f64, &Element)>,
    declared: &[Declared],
    dir: &Path,
) -> Result<String> {
    let Some((stop, _)) = stop else {
        let at = ssd.child("DefaultExperiment").unwrap_or(ssd);
        return Err(file.error(
            at,
            format!(
                "without an {STUDY_ANNOTATION:?} annotation, the run length is the stopTime of \
                 <DefaultExperiment>, which is missing"
            ),
        ));
    };
    let record = dir.join("zero-record.txt");
    std::fs::write(&record, format!("0 0\n{stop:?} 0\n"))
        .with_context(|| format!("cannot write {}", record.display()))?;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "title = {}",
        toml::Value::String(ssd.attr("name").unwrap_or("SSP").into())
    );
    let _ = writeln!(t, "[excitation]");
    let _ = writeln!(
        t,
        "record = {}",
        toml::Value::String(record.display().to_string())
    );
    let _ = writeln!(t, "units = \"m/s2\"\ntail = 0.0\nintensity = 0.0");
    let _ = writeln!(t, "[output]\nsignals = [");
    for d in declared
        .iter()
        .filter(|d| d.kind == "output" && d.type_name.as_deref().unwrap_or("Real") == "Real")
    {
        let p = toml::Value::String(format!("{}.{}", d.unit, d.name));
        let _ = writeln!(t, "  {{ column = {p}, from = {p} }},");
    }
    let _ = writeln!(t, "]");
    Ok(t)
}

impl SspSystem {
    /// Reads an SSP archive (`.ssp`, a zip) or an unpacked SSP folder as a study (relative
    /// paths and `{fmu_dir}` in its annotation stand for the archive's root).
    pub fn read(path: &Path) -> Result<(Study, SspSystem)> {
        let (root, unpacked, name) = if path.is_dir() {
            (path.to_path_buf(), None, path.display().to_string())
        } else {
            let name = path.display().to_string();
            let dir =
                crate::importer::unpack(path, &name, &crate::importer::ArchiveLimits::DEFAULT)
                    .map_err(|e| anyhow::Error::new(e).context(format!("SSP {name}")))?;
            (dir.path().to_path_buf(), Some(dir), name)
        };
        let ssd_path = root.join(SSD_FILE);
        let file = XmlFile {
            label: format!("{name}/{SSD_FILE}"),
        };
        if !ssd_path.is_file() {
            bail!(
                "{}: missing (an SSP holds its system in {SSD_FILE})",
                file.label
            );
        }
        let ssd = read_xml(&ssd_path, &file.label)?;
        if ssd.name != "SystemStructureDescription" {
            return Err(file.error(&ssd, "expected <ssd:SystemStructureDescription>"));
        }
        match ssd.attr("version") {
            Some("1.0") => {}
            v => return Err(file.error(&ssd, format!("version {v:?}: this reader reads SSP 1.0"))),
        }
        let Some(system) = ssd.child("System") else {
            return Err(file.error(&ssd, "<ssd:System> is missing"));
        };

        // Components.
        struct Comp<'a> {
            name: String,
            fmu: PathBuf,
            params: Vec<Parameter>,
            el: &'a Element,
        }
        let mut comps: Vec<Comp> = Vec::new();
        let mut declared: Vec<Declared> = Vec::new();
        let elements = system.child("Elements");
        for e in elements.iter().flat_map(|es| es.children.iter()) {
            if e.name != "Component" {
                return Err(file.error(
                    e,
                    "only <ssd:Component> elements are supported (no nested systems or signal dictionaries)",
                ));
            }
            let name = file.required(e, "name")?;
            if name.is_empty() || name.contains('.') || name.contains(char::is_whitespace) {
                return Err(file.error(
                    e,
                    "a component name must be non-empty, without dots or spaces",
                ));
            }
            if name == EXCITATION {
                return Err(file.error(
                    e,
                    format!("{EXCITATION:?} is reserved for the master's excitation"),
                ));
            }
            if let Some(first) = comps.iter().find(|c| c.name == name) {
                return Err(file.error(
                    e,
                    format!("component defined twice (first on line {})", first.el.line),
                ));
            }
            match e.attr("type") {
                None | Some("application/x-fmu-sharedlibrary") => {}
                Some(t) => return Err(file.error(e, format!("component type {t:?}: only FMUs (application/x-fmu-sharedlibrary) are supported"))),
            }
            let fmu = inside(&root, &file, e, file.required(e, "source")?)?;
            let mut params = Vec::new();
            for b in e
                .child("ParameterBindings")
                .into_iter()
                .flat_map(|bs| bs.children("ParameterBinding"))
            {
                match b.attr("type") {
                    None | Some("application/x-ssp-parameter-set") => {}
                    Some(t) => {
                        return Err(file.error(
                            b,
                            format!("binding type {t:?}: only SSP parameter sets are supported"),
                        ));
                    }
                }
                if b.child("ParameterMapping").is_some() {
                    return Err(file.error(b, "parameter mappings are not supported"));
                }
                let prefix = b.attr("prefix").unwrap_or("");
                match b.attr("source") {
                    Some(src) => {
                        if b.attr("sourceBase").is_some_and(|s| s != "SSD") {
                            return Err(file.error(b, "only sourceBase=\"SSD\" is supported"));
                        }
                        let path = inside(&root, &file, b, src)?;
                        let ssv = XmlFile {
                            label: format!("{name}/{src}", name = name_of(&file)),
                        };
                        let set = read_xml(&path, &ssv.label)?;
                        params.extend(parameter_set(&ssv, &set, prefix)?);
                    }
                    None => {
                        let Some(set) = b
                            .child("ParameterValues")
                            .and_then(|v| v.child("ParameterSet"))
                        else {
                            return Err(file.error(b, "neither a source nor <ssd:ParameterValues>"));
                        };
                        params.extend(parameter_set(&file, set, prefix)?);
                    }
                }
            }
            declared.extend(connectors(&file, name, e)?);
            comps.push(Comp {
                name: name.to_string(),
                fmu,
                params,
                el: e,
            });
        }
        if comps.is_empty() {
            return Err(file.error(system, "the system has no component"));
        }

        // Connections.
        let mut connections = Vec::new();
        let mut connection_locs = Vec::new();
        for c in system
            .child("Connections")
            .into_iter()
            .flat_map(|cs| cs.children("Connection"))
        {
            let end = |element: &str, connector: &str| -> Result<Port> {
                let Some(unit) = c.attr(element) else {
                    return Err(file.error(c, format!("{element} is missing (connectors of the system itself are not supported)")));
                };
                let var = file.required(c, connector)?;
                if !comps.iter().any(|k| k.name == unit) {
                    let names: Vec<&str> = comps.iter().map(|k| k.name.as_str()).collect();
                    return Err(file.error(
                        c,
                        format!(
                            "{element} {unit:?} is not a component (the components are {names:?})"
                        ),
                    ));
                }
                if !declared.iter().any(|d| d.unit == unit && d.name == var) {
                    let near = crate::system::closest(
                        var,
                        declared
                            .iter()
                            .filter(|d| d.unit == unit)
                            .map(|d| d.name.as_str()),
                    );
                    return Err(file.error(
                        c,
                        format!(
                            "{connector} {var:?} is not a connector of component {unit:?}{}",
                            if near.is_empty() {
                                String::new()
                            } else {
                                format!(" (closest: {near:?})")
                            }
                        ),
                    ));
                }
                Ok(Port::new(unit, var))
            };
            let from = end("startElement", "startConnector")?;
            let to = end("endElement", "endConnector")?;
            if let Some(t) = c
                .children
                .iter()
                .find(|t| t.name.ends_with("Transformation"))
            {
                return Err(file.error(
                    c,
                    format!(
                        "<ssc:{}> is not supported (srths connections pass values unchanged)",
                        t.name
                    ),
                ));
            }
            connections.push(Connection { from, to });
            connection_locs.push(Loc::cli(&file.at(c)));
        }

        // The experiment: start 0 s, the fixed step of the OSP annotation.
        let mut step = None;
        let mut stop = None;
        if let Some(x) = ssd.child("DefaultExperiment") {
            if let Some(t) = x.attr("startTime")
                && parse_double(t) != Some(0.0)
            {
                return Err(file.error(x, format!("startTime {t:?}: srths runs start at 0 s")));
            }
            if let Some(t) = x.attr("stopTime") {
                let s = parse_double(t)
                    .filter(|s| s.is_finite() && *s > 0.0)
                    .ok_or_else(|| {
                        file.error(x, format!("stopTime {t:?} is not a positive number"))
                    })?;
                stop = Some((s, x));
            }
            for a in x
                .child("Annotations")
                .into_iter()
                .flat_map(|a| a.children("Annotation"))
            {
                if a.attr("type") != Some(OSP_ANNOTATION) {
                    continue;
                }
                for alg in a
                    .child("Algorithm")
                    .into_iter()
                    .flat_map(|g| g.children.iter())
                {
                    if alg.name != "FixedStepAlgorithm" {
                        return Err(file.error(alg, "only the OSP FixedStepAlgorithm is supported"));
                    }
                    let t = file.required(alg, "baseStepSize")?;
                    let h = parse_double(t)
                        .filter(|h| h.is_finite() && *h > 0.0)
                        .ok_or_else(|| {
                            file.error(alg, format!("baseStepSize {t:?} is not a positive number"))
                        })?;
                    step = Some(h);
                }
            }
        }
        let Some(step) = step else {
            let at = ssd.child("DefaultExperiment").unwrap_or(&ssd);
            return Err(file.error(at, format!(
                "no fixed step: srths needs <osp:FixedStepAlgorithm baseStepSize=...> in a {OSP_ANNOTATION:?} annotation of <ssd:DefaultExperiment>"
            )));
        };

        // The study's other sections.
        let annotation = ssd
            .child("Annotations")
            .into_iter()
            .flat_map(|a| a.children("Annotation"))
            .find(|a| a.attr("type") == Some(STUDY_ANNOTATION));
        let mut generated = None;
        let (mut text, source) = match annotation {
            Some(a) => {
                let body = a
                    .children
                    .first()
                    .map(|s| s.text.clone())
                    .unwrap_or_default();
                (
                    body,
                    format!(
                        "{} (annotation {STUDY_ANNOTATION} on line {})",
                        file.label, a.line
                    ),
                )
            }
            None => {
                let dir = tempfile::tempdir().context("cannot create a temporary folder")?;
                let t = default_sections(&file, &ssd, stop, &declared, dir.path())?;
                generated = Some(dir);
                (t, file.label.clone())
            }
        };
        // [system] after the annotation's text, so that its lines keep their numbers.
        let _ = write!(text, "\n[system]\nstep = {step:?}\n");
        for c in &comps {
            let _ = write!(
                text,
                "[[system.units]]\nname = {}\nfmu = {}\n",
                toml::Value::String(c.name.clone()),
                toml::Value::String(c.fmu.display().to_string())
            );
        }
        let mut study = Study::parse(&source, &text, &root, &root)?;
        for (u, c) in study.units.iter_mut().zip(comps) {
            u.at = Loc::cli(&file.at(c.el));
            u.parameters = c.params;
        }
        // The annotation's excitation drives (none in an exported archive) come after.
        connections.append(&mut study.connections);
        connection_locs.append(&mut study.connection_locs);
        study.connections = connections;
        study.connection_locs = connection_locs;
        Ok((
            study,
            SspSystem {
                connectors: declared,
                root,
                name,
                _unpacked: unpacked,
                _generated: generated,
            },
        ))
    }

    /// Completes a session opened on the study [`SspSystem::read`] gave: checks the declared
    /// connectors against the FMUs ([`SspSystem::check_connectors`]) and names a record read
    /// from the archive by its place in it (`model.ssp/resources/record/x.txt`, not the
    /// temporary folder), so that summaries name it and a campaign over the archive resumes.
    pub fn finish(&self, session: &mut Session) -> Result<()> {
        self.check_connectors(session.backend.as_ref())?;
        if let RecordSource::File(p) = &session.system.study.excitation.record
            && let Ok(rel) = p.strip_prefix(&self.root)
        {
            session.record.name = format!("{}/{}", self.name, rel.display());
        }
        Ok(())
    }

    /// Checks every declared connector against its FMU: the variable exists, with the kind
    /// (causality) and type declared. All problems at once, one per line.
    pub fn check_connectors(&self, backend: &dyn Backend) -> Result<()> {
        let mut errors = Vec::new();
        for d in &self.connectors {
            let Some(md) = backend.model_description(&d.unit) else {
                continue;
            };
            let Ok(v) = md.variable(&d.name) else {
                let near =
                    crate::system::closest(&d.name, md.variables.iter().map(|v| v.name.as_str()));
                errors.push(format!(
                    "{}: the FMU of component {:?} ({}) has no variable {:?}{}",
                    d.at,
                    d.unit,
                    md.source(),
                    d.name,
                    if near.is_empty() {
                        String::new()
                    } else {
                        format!(" (closest: {near:?})")
                    }
                ));
                continue;
            };
            let kind = causality_kind(v.causality).unwrap_or("local");
            if d.kind != kind
                && !(d.kind == "inout"
                    && matches!(v.causality, Causality::Input | Causality::Output))
            {
                errors.push(format!(
                    "{}: kind {:?}, but the FMU's variable is {kind}",
                    d.at, d.kind
                ));
            }
            if let Some(t) = &d.type_name
                && t != v.variable_type.name()
            {
                errors.push(format!(
                    "{}: type {t}, but the FMU's variable is {}",
                    d.at,
                    v.variable_type.name()
                ));
            }
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(anyhow!("{}", errors.join("\n")))
        }
    }
}

/// The archive's name in a label `model.ssp/SystemStructure.ssd`.
fn name_of(file: &XmlFile) -> &str {
    file.label
        .strip_suffix(&format!("/{SSD_FILE}"))
        .unwrap_or(&file.label)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_carry_their_start_line() {
        let x = parse_xml("<a>\n <b\n  name=\"x\"/>\n <c>t&amp;u</c>\n</a>\n", "f").unwrap();
        assert_eq!((x.name.as_str(), x.line), ("a", 1));
        assert_eq!(
            (x.children[0].line, x.children[0].attr("name")),
            (2, Some("x"))
        );
        assert_eq!(
            (x.children[1].line, x.children[1].text.as_str()),
            (4, "t&u")
        );
        let e = parse_xml("<a>\n<b></c>\n</a>", "f")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("f:2: not well-formed"), "{e}");
    }

    #[test]
    fn xs_double_values() {
        assert_eq!(parse_double(" 0.000244140625 "), Some(1.0 / 4096.0));
        assert_eq!(parse_double("1e-5"), Some(1e-5));
        assert_eq!(parse_double("-INF"), Some(f64::NEG_INFINITY));
        assert_eq!(parse_double("inf"), None);
        assert_eq!(parse_double("abc"), None);
        // The exporter's format reads back to the same bits.
        for x in [0.1, 1.0 / 3.0, 978.0, 6.02e23, 1e-300] {
            assert_eq!(parse_double(&format!("{x:?}")), Some(x));
        }
    }
}
