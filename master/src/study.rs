//! The study file: a hybrid model and what to do with it, as data a user writes (TOML).
//!
//! One file states the system (units, their FMU files and parameter values, the connections,
//! the communication step), the excitation (record, intensity, tail, duration and the inputs it
//! drives), the recorded signals and the quantities of interest, the uncertain inputs of a
//! campaign (any FMU parameter or excitation parameter, each with a distribution), the design,
//! and the surrogate settings. The format is documented in `studies/README.md`; the paper's
//! study, `studies/paper.toml`, is built in and is the default of every command.
//!
//! This module reads and checks the file on its own (syntax, types, names, distributions,
//! references between its sections). What needs the FMUs (variables, causalities, types,
//! declared ranges) is checked by [`crate::system`]. Every error names the file, the line and
//! column, and the key.

use crate::record::{AccelUnit, RecordFormat};
use anyhow::{Result, anyhow, bail};
use serde::{Deserialize, Serialize};
use srths_uq::Distribution;
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// The paper's study (docs/model.md), built into the binary: the default.
pub const DEFAULT_STUDY_TEXT: &str = include_str!("../../studies/paper.toml");
/// Name under which the built-in study is reported.
pub const DEFAULT_STUDY_NAME: &str = "studies/paper.toml (built in)";
/// The name of the excitation's own unit: output `a_g` (m/s^2), parameters `intensity` (1),
/// `tail` (s) and `duration` (s).
pub const EXCITATION: &str = "excitation";
/// The name of the built-in El Centro 1940 N-S record in a study's `excitation.record` (also the
/// ground-motion FMU's default `record`).
pub use crate::record::BUILT_IN_RECORD;
/// Parameters of the excitation unit that a campaign or `--set` may change.
pub const EXCITATION_PARAMETERS: [&str; 3] = ["intensity", "tail", "duration"];
/// Placeholder in a unit's `fmu` path for the FMU folder (`--fmu-dir`, `$SRTHS_FMU_DIR`, or
/// `build/fmus` of the workspace).
pub const FMU_DIR_PLACEHOLDER: &str = "{fmu_dir}";

// ---------------------------------------------------------------------------------------------
// The file as written (serde), with spans.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    title: Option<String>,
    system: RawSystem,
    #[serde(default)]
    excitation: Option<RawExcitation>,
    output: RawOutput,
    #[serde(default)]
    campaign: Option<RawCampaign>,
    #[serde(default)]
    surrogate: Option<RawSurrogate>,
    #[serde(default)]
    realtime: Option<RawRealtime>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRealtime {
    enabled: Option<bool>,
    cpu: Option<usize>,
    priority: Option<Spanned<i32>>,
    on_miss: Option<crate::realtime::OnMiss>,
    #[serde(default)]
    intervals: BTreeMap<Spanned<String>, Spanned<usize>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSystem {
    step: Option<Spanned<f64>>,
    units: Vec<RawUnit>,
    #[serde(default)]
    connections: Vec<Spanned<String>>,
    #[serde(default)]
    overrides: Vec<RawOverride>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOverride {
    input: Spanned<String>,
    value: Spanned<f64>,
    from: Spanned<f64>,
    until: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUnit {
    name: Spanned<String>,
    fmu: Spanned<String>,
    #[serde(default)]
    parameters: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
    decimation: Option<Spanned<u32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExcitation {
    record: Option<Spanned<String>>,
    format: Option<Spanned<String>>,
    units: Option<Spanned<String>>,
    column: Option<Spanned<usize>>,
    intensity: Option<Spanned<f64>>,
    tail: Option<Spanned<f64>>,
    duration: Option<Spanned<f64>>,
    #[serde(default)]
    drives: Vec<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    signals: Vec<RawSignal>,
    #[serde(default)]
    qoi: Vec<RawQoi>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSignal {
    column: Spanned<String>,
    from: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawQoi {
    column: Spanned<String>,
    stat: Spanned<Stat>,
    signal: Option<Spanned<String>>,
    target: Option<Spanned<String>>,
    measured: Option<Spanned<String>>,
    window: Option<Spanned<Window>>,
    label: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCampaign {
    design: Option<Spanned<Design>>,
    samples: Spanned<i64>,
    seed: Spanned<i64>,
    inputs: Vec<RawInput>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInput {
    target: Spanned<String>,
    column: Option<Spanned<String>>,
    distribution: Spanned<Distribution>,
    label: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSurrogate {
    train_fraction: Option<Spanned<f64>>,
    seed: Option<Spanned<i64>>,
    qois: Option<Vec<Spanned<String>>>,
    reference: Option<RawReference>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReference {
    label: String,
    total: BTreeMap<Spanned<String>, Spanned<f64>>,
}

// ---------------------------------------------------------------------------------------------
// The checked study.

/// Where a fact was written: file, line, column and key, for messages.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Loc(String);

impl Loc {
    /// A place outside any file (a command-line option, say).
    pub fn cli(what: &str) -> Loc {
        Loc(what.to_string())
    }
    /// An error at this place.
    pub fn error(&self, msg: impl fmt::Display) -> anyhow::Error {
        anyhow!("{}: {msg}", self.0)
    }
}

impl fmt::Display for Loc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// A variable of a unit: `unit.var` (the variable name may itself contain dots and brackets,
/// `actuator.b0`, `x[1]`; the unit name may not contain a dot).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Port {
    /// Unit name.
    pub unit: String,
    /// Variable name in the unit (its model description name).
    pub var: String,
}

impl Port {
    /// A port from its parts.
    pub fn new(unit: &str, var: &str) -> Port {
        Port {
            unit: unit.to_string(),
            var: var.to_string(),
        }
    }

    /// Parses `unit.var`.
    pub fn parse(text: &str) -> Result<Port, String> {
        let t = text.trim();
        match t.split_once('.') {
            Some((u, v)) if !u.is_empty() && !v.is_empty() && !u.contains(char::is_whitespace) => {
                Ok(Port::new(u, v))
            }
            _ => Err(format!("{text:?} is not of the form \"unit.variable\"")),
        }
    }
}

impl fmt::Display for Port {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}", self.unit, self.var)
    }
}

/// One connection: the value of `from` at t is set into `to` for the step t -> t + h.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Connection {
    /// Source output.
    pub from: Port,
    /// Destination input.
    pub to: Port,
}

/// A parameter value as written (typed against the model description later).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A boolean.
    Bool(bool),
    /// An integer (also accepted by Real parameters).
    Integer(i64),
    /// A floating-point number.
    Real(f64),
    /// A string.
    String(String),
}

impl ParamValue {
    /// The value as a Real, if it is a number.
    pub fn as_real(&self) -> Option<f64> {
        match *self {
            ParamValue::Real(x) => Some(x),
            ParamValue::Integer(i) => Some(i as f64),
            _ => None,
        }
    }

    fn from_toml(v: &toml::Value) -> Result<ParamValue, String> {
        Ok(match v {
            toml::Value::Boolean(b) => ParamValue::Bool(*b),
            toml::Value::Integer(i) => ParamValue::Integer(*i),
            toml::Value::Float(x) => ParamValue::Real(*x),
            toml::Value::String(s) => ParamValue::String(s.clone()),
            other => {
                let t = other.type_str();
                let a = if t.starts_with(['a', 'i']) { "an" } else { "a" };
                return Err(format!(
                    "a parameter value must be a number, a boolean or a string, got {a} {t}"
                ));
            }
        })
    }

    /// Parses the value of a `--set` option: a TOML value (`0.5`, `3`, `true`, `"text"`), or
    /// else the text itself as a string.
    pub fn parse_cli(text: &str) -> ParamValue {
        let t = text.trim();
        match toml::from_str::<BTreeMap<String, toml::Value>>(&format!("v = {t}")) {
            Ok(m) => m
                .get("v")
                .and_then(|v| ParamValue::from_toml(v).ok())
                .unwrap_or_else(|| ParamValue::String(t.to_string())),
            Err(_) => ParamValue::String(t.to_string()),
        }
    }
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Bool(b) => write!(f, "{b}"),
            ParamValue::Integer(i) => write!(f, "{i}"),
            ParamValue::Real(x) => write!(f, "{x:?}"),
            ParamValue::String(s) => write!(f, "{s:?}"),
        }
    }
}

/// A parameter assignment of a unit, applied before initialisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Variable name.
    pub var: String,
    /// Value.
    pub value: ParamValue,
    /// Where it was written.
    pub at: Loc,
}

/// A unit of the system: an FMU and its parameter values.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitSpec {
    /// Unique name in the study.
    pub name: String,
    /// The FMU file.
    pub fmu: PathBuf,
    /// Parameter values set before initialisation, in file order, `--set` values last (a later
    /// value of the same parameter replaces an earlier one).
    pub parameters: Vec<Parameter>,
    /// The unit is stepped every `decimation` communication steps, with steps of
    /// `decimation * step` (1: every step).
    pub decimation: u32,
    /// Where the unit was written.
    pub at: Loc,
}

/// A scheduled override (`[[system.overrides]]`): a connected Real input held at `value` at
/// every communication point t_k with `from <= t_k < until`, in place of what its connection
/// carries (a sensor fault, a cut cable).
#[derive(Clone, Debug, PartialEq)]
pub struct OverrideSpec {
    /// The input.
    pub input: Port,
    /// The value it is held at (the input's unit).
    pub value: f64,
    /// Start of the window (s).
    pub from: f64,
    /// End of the window (s, excluded).
    pub until: f64,
    /// Where it was written.
    pub at: Loc,
}

impl OverrideSpec {
    /// The override in ticks of the communication step `step` (s): the first tick at or
    /// after `from` up to the first at or after `until`.
    pub fn scheduled(&self, step: f64) -> crate::coupling::ScheduledOverride {
        let tick = |t: f64| (t / step).ceil() as crate::coupling::Tick;
        crate::coupling::ScheduledOverride {
            input: self.input.clone(),
            value: self.value,
            from: tick(self.from),
            until: tick(self.until),
        }
    }
}

/// Where the ground motion comes from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum RecordSource {
    /// The built-in El Centro 1940 N-S record.
    BuiltIn,
    /// A record file.
    File(PathBuf),
}

/// The excitation: a record, scaled, with a zero tail, driving inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct ExcitationSpec {
    /// The record.
    pub record: RecordSource,
    /// File format of a record file.
    pub format: RecordFormat,
    /// Acceleration unit of a text record.
    pub units: AccelUnit,
    /// 0-based acceleration column of a text record.
    pub column: usize,
    /// Scale factor on the record (1).
    pub intensity: f64,
    /// Zero tail after the record (s).
    pub tail: f64,
    /// Use only the first `duration` seconds of the record (s); `None`: all of it.
    pub duration: Option<f64>,
    /// The inputs driven by the ground acceleration `excitation.a_g` (m/s^2).
    pub drives: Vec<Port>,
    /// Where the excitation section was written.
    pub at: Loc,
}

/// A recorded signal: a column of the time series and the variable it samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Signal {
    /// Column name.
    pub column: String,
    /// The variable.
    pub port: Port,
    /// Where it was written.
    #[serde(skip, default = "no_loc")]
    pub at: Loc,
}

fn no_loc() -> Loc {
    Loc::cli("campaign.json")
}

/// The statistic a QoI takes of its signal(s).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stat {
    /// Mean of |s| over the window (unit of s).
    MeanAbs,
    /// Peak of |s| over the window (unit of s).
    PeakAbs,
    /// Root mean square of s over the window (unit of s).
    Rms,
    /// J1: delay of the measured behind the target signal maximising their cross-correlation
    /// (s), docs/model.md section 7.
    J1,
    /// J2: normalised RMS error 100 std(m - t) / std(t) (%).
    J2,
    /// J3: normalised peak error 100 max|m - t| / max|t| (%).
    J3,
}

impl Stat {
    /// True for the tracking metrics of a (target, measured) pair.
    pub fn is_tracking(self) -> bool {
        matches!(self, Stat::J1 | Stat::J2 | Stat::J3)
    }
    /// The name used in the study file.
    pub fn name(self) -> &'static str {
        match self {
            Stat::MeanAbs => "mean_abs",
            Stat::PeakAbs => "peak_abs",
            Stat::Rms => "rms",
            Stat::J1 => "j1",
            Stat::J2 => "j2",
            Stat::J3 => "j3",
        }
    }
}

/// The samples a QoI is taken over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Window {
    /// Every recorded sample, t = 0 to the end of the zero tail (the default: the response
    /// decays in the tail, and the paper's QoIs are time averages over the whole simulation).
    #[default]
    Run,
    /// The samples up to the end of the record (t <= record end), without the tail.
    Record,
}

/// A quantity of interest of a run: one column of a campaign's results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QoiSpec {
    /// Column name in the results file.
    pub column: String,
    /// The statistic.
    pub stat: Stat,
    /// The signal (column of [`Signal`]); for the tracking metrics, the measured signal.
    pub signal: String,
    /// For the tracking metrics: the target signal.
    pub target: Option<String>,
    /// The samples it is taken over.
    pub window: Window,
    /// Human-readable label for figures.
    pub label: String,
    /// Where it was written.
    #[serde(skip, default = "no_loc")]
    pub at: Loc,
}

/// The campaign design.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// Seeded Latin Hypercube (`srths_uq::latin_hypercube`), mapped by inverse CDFs.
    #[default]
    Lhs,
    /// Seeded plain Monte Carlo (`srths_uq::lhs::monte_carlo`), mapped by inverse CDFs.
    MonteCarlo,
}

/// An uncertain input: a distribution on an FMU parameter or an excitation parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct UncertainInput {
    /// Column name in the results file.
    pub column: String,
    /// The parameter it sets (`unit.parameter` or `excitation.intensity`).
    pub target: Port,
    /// Its distribution (SI, the parameter's unit).
    pub distribution: Distribution,
    /// Human-readable label (default: the variable's description).
    pub label: Option<String>,
    /// Where it was written.
    pub at: Loc,
}

/// The campaign: design, size, seed and uncertain inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct CampaignStudy {
    /// Latin Hypercube or Monte Carlo.
    pub design: Design,
    /// Number of samples.
    pub samples: usize,
    /// Seed of the design.
    pub seed: u64,
    /// The uncertain inputs, in results-file order.
    pub inputs: Vec<UncertainInput>,
}

/// A published set of total Sobol' indices to print beside the surrogate's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// What it is ("paper (both QoIs)").
    pub label: String,
    /// (input column, total index).
    pub total: Vec<(String, f64)>,
}

/// Surrogate settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SurrogateStudy {
    /// Fraction of the successful runs used for training.
    pub train_fraction: f64,
    /// Seed of the split, the Kriging optimiser and the surrogate samples.
    pub seed: u64,
    /// The QoI columns to fit.
    pub qois: Vec<String>,
    /// Published indices to compare with.
    pub reference: Option<Reference>,
}

/// A checked study.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// The file it came from (or the built-in name).
    pub source: String,
    /// Title.
    pub title: String,
    /// Communication step (s).
    pub step: f64,
    /// The units.
    pub units: Vec<UnitSpec>,
    /// The connections between units (the excitation's are in [`ExcitationSpec::drives`]).
    pub connections: Vec<Connection>,
    /// Where each connection was written.
    pub connection_locs: Vec<Loc>,
    /// Scheduled overrides of connected inputs.
    pub overrides: Vec<OverrideSpec>,
    /// The excitation.
    pub excitation: ExcitationSpec,
    /// The recorded signals of `srths run`.
    pub signals: Vec<Signal>,
    /// The QoIs.
    pub qois: Vec<QoiSpec>,
    /// The campaign, if the study has one.
    pub campaign: Option<CampaignStudy>,
    /// The surrogate settings.
    pub surrogate: SurrogateStudy,
    /// `srths run` paced to the wall clock (`[realtime] enabled`, or `--realtime`).
    pub realtime: bool,
    /// The real-time options.
    pub realtime_options: crate::realtime::RealtimeOptions,
}

// ---------------------------------------------------------------------------------------------
// Reading.

/// Turns byte offsets into `file:line:column: key` places.
struct Locator<'a> {
    file: &'a str,
    text: &'a str,
}

impl Locator<'_> {
    fn line_col(&self, offset: usize) -> (usize, usize) {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let col = before.len() - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
        (line, col)
    }
    fn at<T>(&self, s: &Spanned<T>, key: &str) -> Loc {
        let (l, c) = self.line_col(s.span().start);
        Loc(format!("{}:{l}:{c}: {key}", self.file))
    }
    fn section(&self, key: &str) -> Loc {
        // A section without a span of its own: its header line, if it is written.
        let header = format!("[{key}]");
        match self.text.find(&header) {
            Some(i) => {
                let (l, c) = self.line_col(i);
                Loc(format!("{}:{l}:{c}: {key}", self.file))
            }
            None => Loc(format!("{}: {key}", self.file)),
        }
    }
}

/// The document as a tree of spanned keys and values, read only to name the key a serde error
/// of the typed reading points at (`toml::de::Error` has a span and a message, no key).
enum Node {
    Table(Vec<(Spanned<String>, Spanned<Node>)>),
    Array(Vec<Spanned<Node>>),
    Leaf,
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Node, D::Error> {
        use serde::de::{MapAccess, SeqAccess, Visitor};
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Node;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a TOML value")
            }
            fn visit_bool<E>(self, _: bool) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_i64<E>(self, _: i64) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_u64<E>(self, _: u64) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_f64<E>(self, _: f64) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_str<E>(self, _: &str) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut a: A) -> Result<Node, A::Error> {
                let mut items = Vec::new();
                while let Some(x) = a.next_element()? {
                    items.push(x);
                }
                Ok(Node::Array(items))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Node, A::Error> {
                let mut items = Vec::new();
                while let Some(k) = a.next_key()? {
                    items.push((k, a.next_value()?));
                }
                Ok(Node::Table(items))
            }
        }
        d.deserialize_any(V)
    }
}

impl Node {
    /// Every key and value below this node: (span, dotted key).
    fn places(&self, key: &str, out: &mut Vec<(std::ops::Range<usize>, String)>) {
        match self {
            Node::Table(items) => {
                for (k, v) in items {
                    let key = match key {
                        "" => k.get_ref().clone(),
                        _ => format!("{key}.{}", k.get_ref()),
                    };
                    out.push((k.span(), key.clone()));
                    out.push((v.span(), key.clone()));
                    v.get_ref().places(&key, out);
                }
            }
            Node::Array(items) => {
                for (i, v) in items.iter().enumerate() {
                    let key = format!("{key}[{i}]");
                    out.push((v.span(), key.clone()));
                    v.get_ref().places(&key, out);
                }
            }
            Node::Leaf => {}
        }
    }
}

/// Where a serde error of the typed reading points: the innermost key or value of the
/// document whose span holds `offset` (for "unknown field `x`", the key `x` inside it), as
/// (offset, dotted key); `None` if no key or value holds `offset`.
fn key_at(root: &Node, offset: usize, message: &str) -> Option<(usize, String)> {
    let mut places = Vec::new();
    root.places("", &mut places);
    let holds = |s: &std::ops::Range<usize>| s.start <= offset && offset < s.end.max(s.start + 1);
    let (span, key) = places
        .iter()
        .filter(|(s, _)| holds(s))
        .min_by_key(|(s, k)| (s.end - s.start, usize::MAX - k.len()))?;
    let unknown = message
        .strip_prefix("unknown field `")
        .and_then(|m| m.split_once('`'))
        .map(|(name, _)| format!("{key}.{name}"));
    match unknown.and_then(|u| places.iter().find(|(_, k)| *k == u)) {
        Some((s, k)) => Some((s.start, k.clone())),
        None => Some((span.start, key.clone())),
    }
}

/// A serde message in the words of a study file (keys and tables, numbers and arrays).
fn plain_message(message: &str) -> String {
    let mut m = message.trim_end().replace('\n', ": ");
    for (from, to) in [
        ("unknown field", "unknown key"),
        ("missing field", "missing key"),
        ("unknown variant", "unknown value"),
        ("expected f64", "expected a number"),
        ("expected i64", "expected an integer"),
        ("expected usize", "expected an integer >= 0"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected a table"),
        (
            "expected internally tagged enum Distribution",
            "expected a table",
        ),
    ] {
        m = m.replace(from, to);
    }
    if let Some(i) = m.find("expected struct Raw") {
        m.truncate(i);
        m.push_str("expected a table");
    }
    m
}

fn parse_port(loc: &Loc, text: &str) -> Result<Port> {
    Port::parse(text).map_err(|e| loc.error(e))
}

fn positive(loc: &Loc, what: &str, x: f64) -> Result<f64> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(loc.error(format!("{what} must be finite and > 0, got {x}")))
    }
}

fn non_negative(loc: &Loc, what: &str, x: f64) -> Result<f64> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(loc.error(format!("{what} must be finite and >= 0, got {x}")))
    }
}

fn choice<T: Copy>(loc: &Loc, what: &str, text: &str, options: &[(&str, T)]) -> Result<T> {
    options
        .iter()
        .find(|(n, _)| *n == text)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
            loc.error(format!(
                "unknown {what} {text:?}, expected one of {names:?}"
            ))
        })
}

impl Study {
    /// The built-in paper study.
    pub fn default_study(fmu_dir: &Path) -> Result<Study> {
        Study::parse(
            DEFAULT_STUDY_NAME,
            DEFAULT_STUDY_TEXT,
            Path::new("."),
            fmu_dir,
        )
    }

    /// Reads a study file; relative paths in it are relative to its folder, and
    /// [`FMU_DIR_PLACEHOLDER`] is replaced by `fmu_dir`.
    pub fn read(path: &Path, fmu_dir: &Path) -> Result<Study> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow!("cannot read study file {}: {e}", path.display()))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Study::parse(&path.display().to_string(), &text, dir, fmu_dir)
    }

    /// Parses and checks a study from its text; `name` names it in errors, `dir` anchors its
    /// relative paths.
    pub fn parse(name: &str, text: &str, dir: &Path, fmu_dir: &Path) -> Result<Study> {
        let loc = Locator { file: name, text };
        let raw: RawStudy = toml::from_str(text).map_err(|e| {
            let message = plain_message(e.message());
            let Some(span) = e.span() else {
                return anyhow!("{name}: {message}");
            };
            let (l, c) = loc.line_col(span.start);
            match toml::from_str::<Node>(text) {
                Ok(root) => match key_at(&root, span.start, e.message()) {
                    Some((at, key)) => {
                        let (l, c) = loc.line_col(at);
                        anyhow!("{name}:{l}:{c}: {key}: {message}")
                    }
                    None => anyhow!("{name}:{l}:{c}: {message}"),
                },
                Err(g) if g.message() == e.message() => {
                    anyhow!("{name}:{l}:{c}: TOML syntax error: {message}")
                }
                Err(_) => anyhow!("{name}:{l}:{c}: {message}"),
            }
        })?;
        let path_of = |s: &str| -> PathBuf {
            let expanded = s.replace(FMU_DIR_PLACEHOLDER, &fmu_dir.display().to_string());
            let p = PathBuf::from(expanded);
            if p.is_absolute() || s.starts_with(FMU_DIR_PLACEHOLDER) {
                p
            } else {
                dir.join(p)
            }
        };

        // The system.
        let step = match &raw.system.step {
            Some(s) => positive(&loc.at(s, "system.step"), "the step (s)", *s.get_ref())?,
            None => srths_numerics::SIM_STEP,
        };
        if raw.system.units.is_empty() {
            bail!("{}: a study needs at least one unit", loc.section("system"));
        }
        let mut units: Vec<UnitSpec> = Vec::new();
        for (i, u) in raw.system.units.iter().enumerate() {
            let key = format!("system.units[{i}]");
            let at = loc.at(&u.name, &format!("{key}.name"));
            let n = u.name.get_ref();
            if n.is_empty() || n.contains('.') || n.contains(char::is_whitespace) {
                return Err(at.error(format!(
                    "unit name {n:?} must be non-empty, without dots or spaces"
                )));
            }
            if n == EXCITATION {
                return Err(at.error(format!(
                    "unit name {EXCITATION:?} is reserved for the excitation"
                )));
            }
            if let Some(first) = units.iter().find(|v| &v.name == n) {
                return Err(at.error(format!(
                    "unit {n:?} is defined twice (first at {})",
                    first.at
                )));
            }
            let mut parameters = Vec::new();
            for (k, v) in &u.parameters {
                let pat = loc.at(k, &format!("{key}.parameters.{}", k.get_ref()));
                let value = ParamValue::from_toml(v.get_ref()).map_err(|e| pat.error(e))?;
                parameters.push(Parameter {
                    var: k.get_ref().clone(),
                    value,
                    at: pat,
                });
            }
            let decimation = match &u.decimation {
                None => 1,
                Some(d) if *d.get_ref() >= 1 => *d.get_ref(),
                Some(d) => {
                    return Err(loc
                        .at(d, &format!("{key}.decimation"))
                        .error("the decimation is a whole number of steps, at least 1"));
                }
            };
            units.push(UnitSpec {
                name: n.clone(),
                fmu: path_of(u.fmu.get_ref()),
                parameters,
                decimation,
                at,
            });
        }
        let unit_names: Vec<&str> = units.iter().map(|u| u.name.as_str()).collect();
        let known_unit = |at: &Loc, p: &Port| -> Result<()> {
            if p.unit == EXCITATION || unit_names.contains(&p.unit.as_str()) {
                Ok(())
            } else {
                Err(at.error(format!(
                    "unknown unit {:?} in {p} (the units are {unit_names:?} and {EXCITATION:?})",
                    p.unit
                )))
            }
        };
        let mut connections = Vec::new();
        let mut connection_locs = Vec::new();
        for (i, c) in raw.system.connections.iter().enumerate() {
            let at = loc.at(c, &format!("system.connections[{i}]"));
            let Some((a, b)) = c.get_ref().split_once("->") else {
                return Err(at.error(format!(
                    "{:?} is not a connection \"unit.output -> unit.input\"",
                    c.get_ref()
                )));
            };
            let (from, to) = (parse_port(&at, a)?, parse_port(&at, b)?);
            known_unit(&at, &from)?;
            known_unit(&at, &to)?;
            connections.push(Connection { from, to });
            connection_locs.push(at);
        }
        let mut overrides = Vec::new();
        for (i, o) in raw.system.overrides.iter().enumerate() {
            let key = format!("system.overrides[{i}]");
            let at = loc.at(&o.input, &format!("{key}.input"));
            let input = parse_port(&at, o.input.get_ref())?;
            known_unit(&at, &input)?;
            if !connections.iter().any(|c| c.to == input) {
                return Err(at.error(format!(
                    "{input} is not fed by a connection, so there is nothing to override"
                )));
            }
            let value = *o.value.get_ref();
            if !value.is_finite() {
                return Err(loc
                    .at(&o.value, &format!("{key}.value"))
                    .error("the value must be finite"));
            }
            let from = non_negative(
                &loc.at(&o.from, &format!("{key}.from")),
                "from (s)",
                *o.from.get_ref(),
            )?;
            let until_at = loc.at(&o.until, &format!("{key}.until"));
            let until = *o.until.get_ref();
            if !until.is_finite() || until <= from {
                return Err(until_at.error(format!(
                    "until ({until} s) must be finite and after from ({from} s)"
                )));
            }
            overrides.push(OverrideSpec {
                input,
                value,
                from,
                until,
                at,
            });
        }

        // The excitation.
        let ex = raw.excitation.as_ref();
        let ex_at = loc.section("excitation");
        let record = match ex.and_then(|e| e.record.as_ref()) {
            None => RecordSource::BuiltIn,
            Some(r) if r.get_ref() == BUILT_IN_RECORD => RecordSource::BuiltIn,
            Some(r) if r.get_ref().starts_with("builtin:") => {
                return Err(loc.at(r, "excitation.record").error(format!(
                    "unknown built-in record {:?} (the built-in record is {BUILT_IN_RECORD:?}; \
                     anything else is a file path)",
                    r.get_ref()
                )));
            }
            Some(r) => RecordSource::File(path_of(r.get_ref())),
        };
        let format = match ex.and_then(|e| e.format.as_ref()) {
            None => RecordFormat::Auto,
            Some(f) => choice(
                &loc.at(f, "excitation.format"),
                "record format",
                f.get_ref(),
                &[
                    ("auto", RecordFormat::Auto),
                    ("text", RecordFormat::Text),
                    ("at2", RecordFormat::At2),
                ],
            )?,
        };
        let accel_units = match ex.and_then(|e| e.units.as_ref()) {
            None => AccelUnit::G,
            Some(u) => choice(
                &loc.at(u, "excitation.units"),
                "acceleration unit",
                u.get_ref(),
                &[
                    ("g", AccelUnit::G),
                    ("m/s2", AccelUnit::MPerS2),
                    ("cm/s2", AccelUnit::CmPerS2),
                ],
            )?,
        };
        let column = match ex.and_then(|e| e.column.as_ref()) {
            None => 1,
            Some(c) if *c.get_ref() >= 1 => *c.get_ref(),
            Some(c) => {
                return Err(loc
                    .at(c, "excitation.column")
                    .error("the acceleration column must be >= 1 (column 0 is time)"));
            }
        };
        let intensity = match ex.and_then(|e| e.intensity.as_ref()) {
            None => 1.0,
            Some(s) => non_negative(
                &loc.at(s, "excitation.intensity"),
                "the intensity",
                *s.get_ref(),
            )?,
        };
        let tail = match ex.and_then(|e| e.tail.as_ref()) {
            None => 0.0,
            Some(s) => non_negative(&loc.at(s, "excitation.tail"), "the tail (s)", *s.get_ref())?,
        };
        let duration = match ex.and_then(|e| e.duration.as_ref()) {
            None => None,
            Some(s) => Some(positive(
                &loc.at(s, "excitation.duration"),
                "the duration (s)",
                *s.get_ref(),
            )?),
        };
        let mut drives = Vec::new();
        for (i, d) in ex
            .map(|e| e.drives.as_slice())
            .unwrap_or(&[])
            .iter()
            .enumerate()
        {
            let at = loc.at(d, &format!("excitation.drives[{i}]"));
            let p = parse_port(&at, d.get_ref())?;
            if p.unit == EXCITATION {
                return Err(at.error("the excitation cannot drive itself"));
            }
            known_unit(&at, &p)?;
            connections.push(Connection {
                from: Port::new(EXCITATION, "a_g"),
                to: p.clone(),
            });
            connection_locs.push(at);
            drives.push(p);
        }
        let excitation = ExcitationSpec {
            record,
            format,
            units: accel_units,
            column,
            intensity,
            tail,
            duration,
            drives,
            at: ex_at,
        };

        // Signals and QoIs.
        let mut signals: Vec<Signal> = Vec::new();
        for (i, s) in raw.output.signals.iter().enumerate() {
            let key = format!("output.signals[{i}]");
            let at = loc.at(&s.column, &format!("{key}.column"));
            let c = s.column.get_ref();
            if c.is_empty() || c == "t_s" || signals.iter().any(|o| &o.column == c) {
                return Err(at.error(format!(
                    "signal column {c:?} is empty, reserved (t_s) or used twice"
                )));
            }
            let fat = loc.at(&s.from, &format!("{key}.from"));
            let port = parse_port(&fat, s.from.get_ref())?;
            known_unit(&fat, &port)?;
            signals.push(Signal {
                column: c.clone(),
                port,
                at: fat,
            });
        }
        let recorded = |at: &Loc, name: &str| -> Result<String> {
            if signals.iter().any(|s| s.column == name) {
                Ok(name.to_string())
            } else {
                let names: Vec<&str> = signals.iter().map(|s| s.column.as_str()).collect();
                Err(at.error(format!(
                    "signal {name:?} is not recorded (the recorded signals are {names:?})"
                )))
            }
        };
        let mut qois: Vec<QoiSpec> = Vec::new();
        for (i, q) in raw.output.qoi.iter().enumerate() {
            let key = format!("output.qoi[{i}]");
            let at = loc.at(&q.column, &format!("{key}.column"));
            let c = q.column.get_ref();
            if c.is_empty() || ["sample", "status", "error"].contains(&c.as_str()) {
                return Err(at.error(format!("QoI column {c:?} is empty or reserved")));
            }
            if let Some(first) = qois.iter().find(|o| &o.column == c) {
                return Err(at.error(format!(
                    "QoI column {c:?} is used twice (first at {})",
                    first.at
                )));
            }
            let stat = *q.stat.get_ref();
            let sat = loc.at(&q.stat, &format!("{key}.stat"));
            let (signal, target) = if stat.is_tracking() {
                let (Some(t), Some(m)) = (&q.target, &q.measured) else {
                    return Err(sat.error(format!(
                        "{} needs `target` and `measured` signals",
                        stat.name()
                    )));
                };
                if q.signal.is_some() {
                    return Err(sat.error(format!(
                        "{} takes `target` and `measured`, not `signal`",
                        stat.name()
                    )));
                }
                let t = recorded(&loc.at(t, &format!("{key}.target")), t.get_ref())?;
                let m = recorded(&loc.at(m, &format!("{key}.measured")), m.get_ref())?;
                (m, Some(t))
            } else {
                let Some(s) = &q.signal else {
                    return Err(sat.error(format!("{} needs a `signal`", stat.name())));
                };
                if q.target.is_some() || q.measured.is_some() {
                    return Err(sat.error(format!(
                        "{} takes one `signal`, not `target`/`measured`",
                        stat.name()
                    )));
                }
                (
                    recorded(&loc.at(s, &format!("{key}.signal")), s.get_ref())?,
                    None,
                )
            };
            let label = q.label.clone().unwrap_or_else(|| match &target {
                Some(t) => format!("{} of {signal} vs {t}", stat.name().to_uppercase()),
                None => format!("{} of {signal}", stat.name()),
            });
            qois.push(QoiSpec {
                column: c.clone(),
                stat,
                signal,
                target,
                window: q.window.as_ref().map(|w| *w.get_ref()).unwrap_or_default(),
                label,
                at,
            });
        }

        // The campaign.
        let campaign = match &raw.campaign {
            None => None,
            Some(c) => {
                let at = loc.at(&c.samples, "campaign.samples");
                let samples = *c.samples.get_ref();
                if samples < 1 {
                    return Err(
                        at.error(format!("the number of samples must be >= 1, got {samples}"))
                    );
                }
                let seed = *c.seed.get_ref();
                if seed < 0 {
                    return Err(loc
                        .at(&c.seed, "campaign.seed")
                        .error(format!("the seed must be >= 0, got {seed}")));
                }
                if c.inputs.is_empty() {
                    bail!(
                        "{}: a campaign needs at least one input",
                        loc.section("campaign")
                    );
                }
                let mut inputs: Vec<UncertainInput> = Vec::new();
                for (i, inp) in c.inputs.iter().enumerate() {
                    let key = format!("campaign.inputs[{i}]");
                    let tat = loc.at(&inp.target, &format!("{key}.target"));
                    let target = parse_port(&tat, inp.target.get_ref())?;
                    known_unit(&tat, &target)?;
                    if target.unit == EXCITATION
                        && !EXCITATION_PARAMETERS.contains(&target.var.as_str())
                    {
                        return Err(tat.error(format!(
                            "the excitation's parameters are {EXCITATION_PARAMETERS:?}, not {:?}",
                            target.var
                        )));
                    }
                    if let Some(first) = inputs.iter().find(|o| o.target == target) {
                        return Err(tat.error(format!(
                            "{target} is an uncertain input twice (first at {})",
                            first.at
                        )));
                    }
                    let (column, cat) = match &inp.column {
                        Some(col) => (col.get_ref().clone(), loc.at(col, &format!("{key}.column"))),
                        None => (target.var.clone(), tat.clone()),
                    };
                    let taken = if column.is_empty() {
                        Some("empty".to_string())
                    } else if ["sample", "status", "error"].contains(&column.as_str()) {
                        Some("reserved (sample, status, error)".to_string())
                    } else if let Some(o) = inputs.iter().find(|o| o.column == column) {
                        Some(format!("already the column of the input at {}", o.at))
                    } else {
                        qois.iter()
                            .find(|q| q.column == column)
                            .map(|q| format!("already the column of the QoI at {}", q.at))
                    };
                    if let Some(why) = taken {
                        return Err(cat.error(format!(
                            "results column {column:?} is {why}; each input needs a column of its own"
                        )));
                    }
                    let dat = loc.at(&inp.distribution, &format!("{key}.distribution"));
                    let distribution = *inp.distribution.get_ref();
                    distribution.validate().map_err(|e| dat.error(e))?;
                    inputs.push(UncertainInput {
                        column,
                        target,
                        distribution,
                        label: inp.label.clone(),
                        at: tat,
                    });
                }
                Some(CampaignStudy {
                    design: c.design.as_ref().map(|d| *d.get_ref()).unwrap_or_default(),
                    samples: samples as usize,
                    seed: seed as u64,
                    inputs,
                })
            }
        };

        // The surrogate.
        let rs = raw.surrogate.as_ref();
        let train_fraction = match rs.and_then(|s| s.train_fraction.as_ref()) {
            None => 0.8,
            Some(f) if *f.get_ref() > 0.0 && *f.get_ref() < 1.0 => *f.get_ref(),
            Some(f) => {
                return Err(loc.at(f, "surrogate.train_fraction").error(format!(
                    "the train fraction must be in (0, 1), got {}",
                    f.get_ref()
                )));
            }
        };
        let seed = match rs.and_then(|s| s.seed.as_ref()) {
            None => 2024,
            Some(s) if *s.get_ref() >= 0 => *s.get_ref() as u64,
            Some(s) => {
                return Err(loc
                    .at(s, "surrogate.seed")
                    .error(format!("the seed must be >= 0, got {}", s.get_ref())));
            }
        };
        let sq = match rs.and_then(|s| s.qois.as_ref()) {
            None => qois
                .iter()
                .filter(|q| !q.stat.is_tracking())
                .map(|q| q.column.clone())
                .collect(),
            Some(list) => {
                let mut out = Vec::new();
                for (i, s) in list.iter().enumerate() {
                    if !qois.iter().any(|q| &q.column == s.get_ref()) {
                        let names: Vec<&str> = qois.iter().map(|q| q.column.as_str()).collect();
                        return Err(loc.at(s, &format!("surrogate.qois[{i}]")).error(format!(
                            "{:?} is not a QoI (the QoIs are {names:?})",
                            s.get_ref()
                        )));
                    }
                    out.push(s.get_ref().clone());
                }
                out
            }
        };
        let reference = match rs.and_then(|s| s.reference.as_ref()) {
            None => None,
            Some(r) => {
                let mut total = Vec::new();
                for (k, v) in &r.total {
                    let known = campaign
                        .as_ref()
                        .is_some_and(|c| c.inputs.iter().any(|i| &i.column == k.get_ref()));
                    if !known {
                        let names: Vec<&str> = campaign
                            .iter()
                            .flat_map(|c| &c.inputs)
                            .map(|i| i.column.as_str())
                            .collect();
                        return Err(loc
                            .at(k, &format!("surrogate.reference.total.{}", k.get_ref()))
                            .error(format!(
                                "{:?} is not an input column of the campaign (the input columns are {names:?})",
                                k.get_ref()
                            )));
                    }
                    total.push((k.get_ref().clone(), *v.get_ref()));
                }
                Some(Reference {
                    label: r.label.clone(),
                    total,
                })
            }
        };

        // Real time.
        let rt = raw.realtime.as_ref();
        let mut realtime_options = crate::realtime::RealtimeOptions {
            cpu: rt.and_then(|r| r.cpu),
            priority: Some(crate::realtime::DEFAULT_PRIORITY),
            on_miss: rt.and_then(|r| r.on_miss).unwrap_or_default(),
            intervals: Vec::new(),
        };
        if let Some(p) = rt.and_then(|r| r.priority.as_ref()) {
            if !(1..=99).contains(p.get_ref()) {
                return Err(loc.at(p, "realtime.priority").error(format!(
                    "a SCHED_FIFO priority is 1 to 99, got {}",
                    p.get_ref()
                )));
            }
            realtime_options.priority = Some(*p.get_ref());
        }
        for (k, v) in rt.map(|r| &r.intervals).into_iter().flatten() {
            let at = loc.at(k, &format!("realtime.intervals.{}", k.get_ref()));
            if !units.iter().any(|u| &u.name == k.get_ref()) {
                return Err(at.error(format!(
                    "unknown unit {:?} (the units are {unit_names:?})",
                    k.get_ref()
                )));
            }
            if *v.get_ref() == 0 {
                return Err(at.error("an interval is at least 1 step"));
            }
            realtime_options
                .intervals
                .push((k.get_ref().clone(), *v.get_ref()));
        }

        Ok(Study {
            realtime: rt.and_then(|r| r.enabled).unwrap_or(false),
            realtime_options,
            source: name.to_string(),
            title: raw.title.clone().unwrap_or_else(|| name.to_string()),
            step,
            units,
            connections,
            connection_locs,
            overrides,
            excitation,
            signals,
            qois,
            campaign,
            surrogate: SurrogateStudy {
                train_fraction,
                seed,
                qois: sq,
                reference,
            },
        })
    }

    /// Applies `--set unit.parameter=value` options: FMU parameters are appended to the unit's
    /// assignments (the last one wins), excitation parameters replace the study's values.
    pub fn apply_sets(&mut self, sets: &[String]) -> Result<()> {
        for s in sets {
            let at = Loc::cli(&format!("--set {s}"));
            let Some((lhs, rhs)) = s.split_once('=') else {
                return Err(at.error("expected unit.parameter=value"));
            };
            let port = parse_port(&at, lhs)?;
            let value = ParamValue::parse_cli(rhs);
            if port.unit == EXCITATION {
                let x = value.as_real().ok_or_else(|| {
                    at.error(format!(
                        "excitation.{} takes a number, got {value}",
                        port.var
                    ))
                })?;
                let e = &mut self.excitation;
                match port.var.as_str() {
                    "intensity" => e.intensity = non_negative(&at, "the intensity", x)?,
                    "tail" => e.tail = non_negative(&at, "the tail (s)", x)?,
                    "duration" => e.duration = Some(positive(&at, "the duration (s)", x)?),
                    other => {
                        return Err(at.error(format!(
                            "the excitation's parameters are {EXCITATION_PARAMETERS:?}, not {other:?}"
                        )));
                    }
                }
                continue;
            }
            let names: Vec<String> = self.units.iter().map(|u| u.name.clone()).collect();
            let Some(unit) = self.units.iter_mut().find(|u| u.name == port.unit) else {
                return Err(at.error(format!(
                    "unknown unit {:?} (the units are {names:?} and {EXCITATION:?})",
                    port.unit
                )));
            };
            unit.parameters.push(Parameter {
                var: port.var,
                value,
                at,
            });
        }
        Ok(())
    }

    /// The campaign, or an error saying the study has none.
    pub fn campaign(&self) -> Result<&CampaignStudy> {
        self.campaign
            .as_ref()
            .ok_or_else(|| anyhow!("study {} has no [campaign] section", self.source))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ports_and_cli_values_parse() {
        assert_eq!(
            Port::parse(" structure.x[1] ").unwrap(),
            Port::new("structure", "x[1]")
        );
        assert_eq!(
            Port::parse("damper.actuator.b0").unwrap(),
            Port::new("damper", "actuator.b0")
        );
        assert!(Port::parse("nodot").is_err());
        assert_eq!(ParamValue::parse_cli("0.5"), ParamValue::Real(0.5));
        assert_eq!(ParamValue::parse_cli("3"), ParamValue::Integer(3));
        assert_eq!(ParamValue::parse_cli("true"), ParamValue::Bool(true));
        assert_eq!(
            ParamValue::parse_cli("\"a b\""),
            ParamValue::String("a b".into())
        );
        assert_eq!(
            ParamValue::parse_cli("file.txt"),
            ParamValue::String("file.txt".into())
        );
    }

    #[test]
    fn the_built_in_study_is_the_paper_campaign() {
        let s = Study::default_study(Path::new("/fmus")).unwrap();
        assert_eq!(s.step, 1.0 / 4096.0);
        assert_eq!(s.units.len(), 3);
        assert_eq!(s.units[0].fmu, PathBuf::from("/fmus/srths_structure.fmu"));
        let c = s.campaign().unwrap();
        assert_eq!((c.samples, c.seed, c.design), (200, 20240, Design::Lhs));
        let cols: Vec<&str> = c.inputs.iter().map(|i| i.column.as_str()).collect();
        assert_eq!(cols, ["L_b", "L_c", "M", "Z", "K_xa", "K_wa"]);
        let q: Vec<&str> = s.qois.iter().map(|q| q.column.as_str()).collect();
        assert_eq!(q, ["qoi_mean_abs_x1", "qoi_mean_abs_f", "J1", "J2", "J3"]);
        assert_eq!(s.surrogate.qois, ["qoi_mean_abs_x1", "qoi_mean_abs_f"]);
        assert_eq!((s.excitation.intensity, s.excitation.tail), (0.4, 10.0));
    }
}
