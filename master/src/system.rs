//! A study resolved against its units' model descriptions: every unit, variable, causality,
//! type and declared range checked, every input fed exactly once, every distribution valid;
//! the parameter assignments typed and given their value references. What a run and a
//! campaign need, and what `srths study check` prints.

use crate::backend::Backend;
use crate::importer::{Causality, ModelDescription, Variable, VariableType};
use crate::study::{
    Connection, EXCITATION, Loc, ParamValue, Port, QoiSpec, Signal, Study, UncertainInput,
};
use anyhow::{Result, anyhow};
use srths_uq::Distribution;
use std::fmt::Write as _;

/// A typed value for a variable of a unit.
#[derive(Clone, Debug, PartialEq)]
pub enum TypedValue {
    /// fmi2Real.
    Real(f64),
    /// fmi2Integer (and Enumeration).
    Integer(i32),
    /// fmi2Boolean.
    Boolean(bool),
    /// fmi2String.
    String(String),
}

/// A parameter value set before initialisation: unit (index into [`System::units`]), value
/// reference, value.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    /// Index of the unit in [`System::units`].
    pub unit: usize,
    /// The variable's value reference.
    pub vr: u32,
    /// The value.
    pub value: TypedValue,
}

/// An excitation parameter a campaign input sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExcitationParameter {
    /// Scale factor on the record (1).
    Intensity,
    /// Zero tail (s).
    Tail,
    /// Length of the record used (s).
    Duration,
}

/// What an uncertain input sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputTarget {
    /// A Real parameter of a unit: (unit index, value reference).
    Unit(usize, u32),
    /// A parameter of the excitation.
    Excitation(ExcitationParameter),
}

/// An uncertain input with its target resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedInput {
    /// The study's input.
    pub spec: UncertainInput,
    /// What it sets.
    pub target: InputTarget,
    /// The unit of the parameter (from the model description; "1" for a dimensionless one).
    pub unit: String,
    /// Label for figures: the study's, else the variable's description.
    pub label: String,
    /// The value the parameter takes in a nominal run (the study's or `--set` value, else the
    /// start value).
    pub nominal: f64,
}

/// A checked system.
pub struct System {
    /// The study it was resolved from.
    pub study: Study,
    /// Unit names, in study order.
    pub units: Vec<String>,
    /// The parameter values of the study and of `--set`, typed.
    pub parameters: Vec<Assignment>,
    /// The uncertain inputs of the campaign (empty without one).
    pub inputs: Vec<ResolvedInput>,
    /// The unit of each QoI, in study order.
    pub qoi_units: Vec<String>,
    /// Every parameter of every unit as it will be set: (unit.parameter, value, unit, declared
    /// range, "study", "--set" or "start value"), for `srths study check`.
    pub parameter_table: Vec<[String; 5]>,
    /// Things that are allowed but worth saying (a normal distribution on a bounded
    /// parameter, say).
    pub warnings: Vec<String>,
}

/// The closest names to `name` among `names`, best first (at most three).
pub fn closest<'a>(name: &str, names: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    // Also without case and punctuation, so that "ag" finds "a_g" and "x1" finds "x[1]".
    let plain = |s: &str| -> String {
        s.chars()
            .filter(|c| c.is_alphanumeric())
            .flat_map(char::to_lowercase)
            .collect()
    };
    let score = |n: &str| {
        strsim::jaro_winkler(&name.to_lowercase(), &n.to_lowercase())
            .max(strsim::jaro_winkler(&plain(name), &plain(n)))
    };
    let mut scored: Vec<(f64, &str)> = names
        .map(|n| (score(n), n))
        .filter(|(s, _)| *s >= 0.7)
        .collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    scored.into_iter().take(3).map(|(_, n)| n).collect()
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

/// The declared [min, max] of a Real or Integer variable (either may be absent).
pub fn declared_range(v: &Variable) -> (Option<f64>, Option<f64>) {
    match &v.variable_type {
        VariableType::Real { min, max, .. } => (*min, *max),
        VariableType::Integer { min, max, .. } => (min.map(f64::from), max.map(f64::from)),
        _ => (None, None),
    }
}

fn range_text(lo: Option<f64>, hi: Option<f64>) -> String {
    let lo = lo.map(|x| x.to_string()).unwrap_or_else(|| "-inf".into());
    let hi = hi.map(|x| x.to_string()).unwrap_or_else(|| "inf".into());
    format!("[{lo}, {hi}]")
}

/// A start value as text.
fn start_text(v: &Variable) -> String {
    match &v.variable_type {
        VariableType::Real { start, .. } => start.map(|x| format!("{x:?}")),
        VariableType::Integer { start, .. } | VariableType::Enumeration { start, .. } => {
            start.map(|x| x.to_string())
        }
        VariableType::Boolean { start, .. } => start.map(|x| x.to_string()),
        VariableType::String { start, .. } => start.as_ref().map(|x| format!("{x:?}")),
    }
    .unwrap_or_else(|| "(none)".into())
}

/// `lognormal(mean 0.762, std 0.1524)`.
pub fn distribution_text(d: &Distribution) -> String {
    let v = serde_json::to_value(d).unwrap_or_default();
    let kind = v["kind"].as_str().unwrap_or("?").to_string();
    let args: Vec<String> = v
        .as_object()
        .into_iter()
        .flatten()
        .filter(|(k, _)| k.as_str() != "kind")
        .map(|(k, x)| format!("{k} {x}"))
        .collect();
    format!("{kind}({})", args.join(", "))
}

/// The excitation's own variables, as a unit would declare them.
fn excitation_parameter(var: &str) -> Option<(ExcitationParameter, &'static str, f64)> {
    match var {
        "intensity" => Some((ExcitationParameter::Intensity, "1", 0.0)),
        "tail" => Some((ExcitationParameter::Tail, "s", 0.0)),
        "duration" => Some((ExcitationParameter::Duration, "s", 0.0)),
        _ => None,
    }
}

struct Resolver<'a> {
    study: &'a Study,
    mds: Vec<&'a ModelDescription>,
    errors: Vec<String>,
}

impl<'a> Resolver<'a> {
    fn unit(&self, name: &str) -> Option<usize> {
        self.study.units.iter().position(|u| u.name == name)
    }

    /// The variable `port` of a unit (not the excitation), or an error naming the closest
    /// (or, when none is close, the variables of the causalities `wanted`).
    fn variable(
        &mut self,
        at: &Loc,
        port: &Port,
        wanted: &[Causality],
    ) -> Option<(usize, &'a Variable)> {
        let u = self.unit(&port.unit)?;
        let md = self.mds[u];
        match md.variable(&port.var) {
            Ok(v) => Some((u, v)),
            Err(_) => {
                let near = closest(&port.var, md.variables.iter().map(|v| v.name.as_str()));
                let hint = if near.is_empty() {
                    let kinds: Vec<&str> = wanted.iter().map(|c| causality_name(*c)).collect();
                    let names: Vec<String> = md
                        .variables
                        .iter()
                        .filter(|v| wanted.contains(&v.causality))
                        .map(|v| format!("{:?}", v.name))
                        .collect();
                    format!("its {}s are {}", kinds.join("s and "), names.join(", "))
                } else {
                    format!(
                        "closest: {}",
                        near.iter()
                            .map(|n| format!("{n:?}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                self.errors.push(format!(
                    "{at}: unit {} has no variable {:?} ({hint})",
                    port.unit, port.var
                ));
                None
            }
        }
    }

    fn expect(
        &mut self,
        at: &Loc,
        port: &Port,
        v: &Variable,
        allowed: &[Causality],
        role: &str,
    ) -> bool {
        if allowed.contains(&v.causality) {
            return true;
        }
        let with_article = |c: Causality| {
            let a = match c {
                Causality::Input | Causality::Output | Causality::Independent => "an",
                _ => "a",
            };
            format!("{a} {}", causality_name(c))
        };
        let names: Vec<String> = allowed.iter().map(|c| with_article(*c)).collect();
        self.errors.push(format!(
            "{at}: {port} is {}, but {role} must be {}",
            with_article(v.causality),
            names.join(" or ")
        ));
        false
    }

    fn expect_real(&mut self, at: &Loc, port: &Port, v: &Variable, role: &str) -> bool {
        if matches!(v.variable_type, VariableType::Real { .. }) {
            return true;
        }
        self.errors.push(format!(
            "{at}: {port} is of type {}, but {role} must be Real",
            v.variable_type.name()
        ));
        false
    }

    fn typed(
        &mut self,
        at: &Loc,
        port: &Port,
        v: &Variable,
        value: &ParamValue,
    ) -> Option<TypedValue> {
        let bad = |want: &str| format!("{at}: {port} is {want}, got {value}");
        let out = match (&v.variable_type, value) {
            (VariableType::Real { .. }, _) if value.as_real().is_some() => {
                TypedValue::Real(value.as_real().expect("a number"))
            }
            (
                VariableType::Integer { .. } | VariableType::Enumeration { .. },
                ParamValue::Integer(i),
            ) => match i32::try_from(*i) {
                Ok(i) => TypedValue::Integer(i),
                Err(_) => {
                    self.errors.push(bad("an Integer (32 bits)"));
                    return None;
                }
            },
            (VariableType::Boolean { .. }, ParamValue::Bool(b)) => TypedValue::Boolean(*b),
            (VariableType::String { .. }, ParamValue::String(s)) => TypedValue::String(s.clone()),
            (t, _) => {
                let takes = match t {
                    VariableType::Real { .. } => "a number",
                    VariableType::Integer { .. } | VariableType::Enumeration { .. } => "an integer",
                    VariableType::Boolean { .. } => "true or false",
                    VariableType::String { .. } => "a string",
                };
                self.errors
                    .push(bad(&format!("of type {} and takes {takes}", t.name())));
                return None;
            }
        };
        let x = match out {
            TypedValue::Real(x) => Some(x),
            TypedValue::Integer(i) => Some(f64::from(i)),
            _ => None,
        };
        if let Some(x) = x {
            let (lo, hi) = declared_range(v);
            if !x.is_finite() || lo.is_some_and(|lo| x < lo) || hi.is_some_and(|hi| x > hi) {
                self.errors.push(format!(
                    "{at}: {x} is outside the declared range {} of {port}",
                    range_text(lo, hi)
                ));
                return None;
            }
        }
        Some(out)
    }

    /// Checks a distribution's support against a declared range: a bounded side outside it is
    /// an error, an unbounded one a warning with the probability of a sample outside. A side
    /// whose tail outside the range has a probability below f64::EPSILON (the lognormal inputs
    /// of the shipped studies against the physical ranges of the FMUs: their tails beyond 12
    /// standard deviations) is neither: a sampler's uniform draws do not resolve it.
    fn support(
        &mut self,
        at: &Loc,
        port: &Port,
        d: &Distribution,
        lo: Option<f64>,
        hi: Option<f64>,
        warnings: &mut Vec<String>,
    ) {
        let (s_lo, s_hi) = (d.inv_cdf(0.0), d.inv_cdf(1.0));
        let p_below = lo.filter(|&lo| s_lo < lo).map_or(0.0, |lo| d.cdf(lo));
        let p_above = hi.filter(|&hi| s_hi > hi).map_or(0.0, |hi| 1.0 - d.cdf(hi));
        let below = p_below >= f64::EPSILON;
        let above = p_above >= f64::EPSILON;
        if !(below || above) {
            return;
        }
        if (below && s_lo.is_finite()) || (above && s_hi.is_finite()) {
            self.errors.push(format!(
                "{at}: the distribution's support [{s_lo}, {s_hi}] leaves the declared range {} of {port}",
                range_text(lo, hi)
            ));
            return;
        }
        let p = p_below + p_above;
        warnings.push(format!(
            "{at}: a sample falls outside the declared range {} of {port} with probability {p:.3e}; such runs fail",
            range_text(lo, hi)
        ));
    }
}

impl System {
    /// Resolves `study` against the model descriptions of `backend`'s units. All problems are
    /// reported at once, one per line, each naming the file, line, column and key.
    pub fn resolve(study: Study, backend: &dyn Backend) -> Result<System> {
        let mds: Vec<&ModelDescription> = study
            .units
            .iter()
            .map(|u| {
                backend
                    .model_description(&u.name)
                    .ok_or_else(|| anyhow!("the back end has no unit {:?}", u.name))
            })
            .collect::<Result<_>>()?;
        let mut r = Resolver {
            study: &study,
            mds,
            errors: Vec::new(),
        };
        let mut warnings = Vec::new();

        // Parameters (a later assignment of the same variable replaces an earlier one).
        let mut parameters: Vec<Assignment> = Vec::new();
        for (u, spec) in study.units.iter().enumerate() {
            for p in &spec.parameters {
                let port = Port::new(&spec.name, &p.var);
                let Some((_, v)) = r.variable(&p.at, &port, &[Causality::Parameter]) else {
                    continue;
                };
                if !r.expect(
                    &p.at,
                    &port,
                    v,
                    &[Causality::Parameter],
                    "a variable set by the study or --set",
                ) {
                    continue;
                }
                if let Some(value) = r.typed(&p.at, &port, v, &p.value) {
                    parameters.retain(|a| !(a.unit == u && a.vr == v.value_reference));
                    parameters.push(Assignment {
                        unit: u,
                        vr: v.value_reference,
                        value,
                    });
                }
            }
        }

        // Connections: output (or the excitation's a_g) to input, Real, each input fed once.
        let mut fed: Vec<(Port, &Loc)> = Vec::new();
        for (c, at) in study.connections.iter().zip(&study.connection_locs) {
            let Connection { from, to } = c;
            if from.unit == EXCITATION {
                if from.var != "a_g" {
                    r.errors.push(format!(
                        "{at}: the excitation's only output is a_g, not {:?}",
                        from.var
                    ));
                }
            } else if let Some((_, v)) = r.variable(at, from, &[Causality::Output])
                && r.expect(
                    at,
                    from,
                    v,
                    &[Causality::Output],
                    "the source of a connection",
                )
            {
                r.expect_real(at, from, v, "a connected variable");
            }
            if to.unit == EXCITATION {
                r.errors.push(format!("{at}: the excitation has no inputs"));
                continue;
            }
            if let Some((_, v)) = r.variable(at, to, &[Causality::Input])
                && r.expect(
                    at,
                    to,
                    v,
                    &[Causality::Input],
                    "the destination of a connection",
                )
            {
                r.expect_real(at, to, v, "a connected variable");
            }
            if let Some((_, first)) = fed.iter().find(|(p, _)| p == to) {
                r.errors
                    .push(format!("{at}: input {to} is fed twice (first at {first})"));
            } else {
                fed.push((to.clone(), at));
            }
        }
        for (u, spec) in study.units.iter().enumerate() {
            for v in r.mds[u]
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Input)
            {
                let port = Port::new(&spec.name, &v.name);
                if !fed.iter().any(|(p, _)| *p == port) {
                    r.errors.push(format!(
                        "{}: input {port} is not fed by any connection (each input must be fed exactly once)",
                        spec.at
                    ));
                }
            }
        }

        // Signals.
        for Signal { port, at, .. } in &study.signals {
            if port.unit == EXCITATION {
                if port.var != "a_g" {
                    r.errors.push(format!(
                        "{at}: the excitation's only signal is a_g, not {:?}",
                        port.var
                    ));
                }
            } else if let Some((_, v)) = r.variable(
                at,
                port,
                &[Causality::Output, Causality::CalculatedParameter],
            ) && r.expect(
                at,
                port,
                v,
                &[Causality::Output, Causality::CalculatedParameter],
                "a recorded signal",
            ) {
                r.expect_real(at, port, v, "a recorded signal");
            }
        }
        let signal_unit = |column: &str| -> String {
            let Some(s) = study.signals.iter().find(|s| s.column == column) else {
                return String::new();
            };
            if s.port.unit == EXCITATION {
                return "m/s2".into();
            }
            study
                .units
                .iter()
                .position(|u| u.name == s.port.unit)
                .and_then(|u| r.mds[u].variable(&s.port.var).ok())
                .and_then(|v| v.unit().map(String::from))
                .unwrap_or_else(|| "1".into())
        };
        let qoi_units: Vec<String> = study
            .qois
            .iter()
            .map(|q: &QoiSpec| match q.stat {
                crate::study::Stat::J1 => "s".into(),
                crate::study::Stat::J2 | crate::study::Stat::J3 => "%".into(),
                _ => signal_unit(&q.signal),
            })
            .collect();

        // Uncertain inputs.
        let mut inputs = Vec::new();
        for spec in study.campaign.iter().flat_map(|c| &c.inputs) {
            let (at, port, d) = (&spec.at, &spec.target, &spec.distribution);
            if port.unit == EXCITATION {
                let (which, unit, lo) =
                    excitation_parameter(&port.var).expect("checked by the study");
                r.support(at, port, d, Some(lo), None, &mut warnings);
                let e = &study.excitation;
                let nominal = match which {
                    ExcitationParameter::Intensity => e.intensity,
                    ExcitationParameter::Tail => e.tail,
                    ExcitationParameter::Duration => e.duration.unwrap_or(f64::INFINITY),
                };
                inputs.push(ResolvedInput {
                    spec: spec.clone(),
                    target: InputTarget::Excitation(which),
                    unit: unit.into(),
                    label: spec
                        .label
                        .clone()
                        .unwrap_or_else(|| format!("excitation {}", port.var)),
                    nominal,
                });
                continue;
            }
            let Some((u, v)) = r.variable(at, port, &[Causality::Parameter]) else {
                continue;
            };
            if !r.expect(at, port, v, &[Causality::Parameter], "an uncertain input") {
                continue;
            }
            if !r.expect_real(at, port, v, "an uncertain input") {
                continue;
            }
            let (lo, hi) = declared_range(v);
            r.support(at, port, d, lo, hi, &mut warnings);
            if let Some(p) = study.units[u]
                .parameters
                .iter()
                .rev()
                .find(|p| p.var == port.var)
            {
                warnings.push(format!(
                    "{}: {port} = {} holds in `srths run` only: in the campaign its input {:?} sets it per sample",
                    p.at, p.value, spec.column
                ));
            }
            let nominal = parameters
                .iter()
                .find(|a| a.unit == u && a.vr == v.value_reference)
                .and_then(|a| match a.value {
                    TypedValue::Real(x) => Some(x),
                    _ => None,
                })
                .or(v.real_start())
                .unwrap_or(f64::NAN);
            inputs.push(ResolvedInput {
                spec: spec.clone(),
                target: InputTarget::Unit(u, v.value_reference),
                unit: v.unit().unwrap_or("1").to_string(),
                label: spec
                    .label
                    .clone()
                    .or_else(|| v.description.clone())
                    .unwrap_or_else(|| port.to_string()),
                nominal,
            });
        }

        if !r.errors.is_empty() {
            return Err(anyhow!("{}", r.errors.join("\n")));
        }
        let mut parameter_table = Vec::new();
        for (u, spec) in study.units.iter().enumerate() {
            for v in r.mds[u]
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Parameter)
            {
                let set = spec.parameters.iter().rev().find(|p| p.var == v.name);
                let value = match set {
                    Some(p) => p.value.to_string(),
                    None => start_text(v),
                };
                let source = match set {
                    Some(p) if p.at.to_string().starts_with("--set") => "--set",
                    Some(_) => "study",
                    None => "start value",
                };
                let (lo, hi) = declared_range(v);
                parameter_table.push([
                    format!("{}.{}", spec.name, v.name),
                    value,
                    v.unit().unwrap_or("").to_string(),
                    if lo.is_some() || hi.is_some() {
                        range_text(lo, hi)
                    } else {
                        String::new()
                    },
                    source.to_string(),
                ]);
            }
        }
        let units = study.units.iter().map(|u| u.name.clone()).collect();
        Ok(System {
            study,
            units,
            parameters,
            inputs,
            qoi_units,
            parameter_table,
            warnings,
        })
    }

    /// The position of the QoI `column` in the study (and in a run's QoI values).
    pub fn qoi_index(&self, column: &str) -> Option<usize> {
        self.study.qois.iter().position(|q| q.column == column)
    }

    /// The parameter assignments of one campaign sample (`values` in input order) on top of
    /// the study's; excitation parameters are not among them (see [`System::excitation_for`]).
    pub fn assignments(&self, values: &[f64]) -> Vec<Assignment> {
        let mut out = self.parameters.clone();
        for (input, &x) in self.inputs.iter().zip(values) {
            if let InputTarget::Unit(unit, vr) = input.target {
                out.retain(|a| !(a.unit == unit && a.vr == vr));
                out.push(Assignment {
                    unit,
                    vr,
                    value: TypedValue::Real(x),
                });
            }
        }
        out
    }

    /// The excitation settings of one campaign sample (`None`: the study's values).
    pub fn excitation_for(&self, values: Option<&[f64]>) -> crate::excitation::ExcitationSettings {
        let e = &self.study.excitation;
        let mut s = crate::excitation::ExcitationSettings {
            intensity: e.intensity,
            tail: e.tail,
            max_duration: e.duration,
            step: self.study.step,
        };
        for (input, &x) in self.inputs.iter().zip(values.unwrap_or(&[])) {
            match input.target {
                InputTarget::Excitation(ExcitationParameter::Intensity) => s.intensity = x,
                InputTarget::Excitation(ExcitationParameter::Tail) => s.tail = x,
                InputTarget::Excitation(ExcitationParameter::Duration) => s.max_duration = Some(x),
                InputTarget::Unit(..) => {}
            }
        }
        s
    }

    /// True when a campaign input changes the excitation (so each sample builds its own).
    pub fn excitation_is_uncertain(&self) -> bool {
        self.inputs
            .iter()
            .any(|i| matches!(i.target, InputTarget::Excitation(_)))
    }

    /// The resolved wiring, parameters and inputs as a table (`srths study check`).
    pub fn table(&self) -> String {
        let s = &self.study;
        let mut t = String::new();
        let _ = writeln!(t, "study {} ({})", s.source, s.title);
        let _ = writeln!(t, "step {} s ({} Hz)", s.step, 1.0 / s.step);
        let _ = writeln!(t, "\nunits:");
        for u in &s.units {
            let rate = match u.decimation {
                1 => String::new(),
                d => format!("  (every {d} steps: {} Hz)", 1.0 / (f64::from(d) * s.step)),
            };
            let _ = writeln!(t, "  {:<12} {}{rate}", u.name, u.fmu.display());
        }
        let _ = writeln!(t, "\nconnections:");
        for c in &s.connections {
            let _ = writeln!(t, "  {:<28} -> {}", c.from.to_string(), c.to);
        }
        if !s.overrides.is_empty() {
            let _ = writeln!(t, "\noverrides:");
            for o in &s.overrides {
                let _ = writeln!(
                    t,
                    "  {:<28} = {} from {} s until {} s",
                    o.input.to_string(),
                    o.value,
                    o.from,
                    o.until
                );
            }
        }
        let _ = writeln!(t, "\nparameters:");
        for [name, value, unit, range, source] in &self.parameter_table {
            let _ = writeln!(
                t,
                "  {name:<36} = {value:<20} {unit:<10} {range:<12} {source}"
            );
        }
        let e = &s.excitation;
        let _ = writeln!(
            t,
            "\nexcitation: {} x {}, tail {} s{}, drives {}",
            match &e.record {
                crate::study::RecordSource::BuiltIn => "built-in El Centro 1940 N-S".to_string(),
                crate::study::RecordSource::File(p) => p.display().to_string(),
            },
            e.intensity,
            e.tail,
            e.duration
                .map(|d| format!(", first {d} s"))
                .unwrap_or_default(),
            e.drives
                .iter()
                .map(|p| p.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = writeln!(t, "\nsignals:");
        for sig in &s.signals {
            let _ = writeln!(t, "  {:<16} <- {}", sig.column, sig.port);
        }
        let _ = writeln!(t, "\nQoIs:");
        for (q, unit) in s.qois.iter().zip(&self.qoi_units) {
            let of = match &q.target {
                Some(tg) => format!("{} vs {tg}", q.signal),
                None => q.signal.clone(),
            };
            let _ = writeln!(
                t,
                "  {:<16} {:<8} of {:<20} over the {:<6} [{unit}]",
                q.column,
                q.stat.name(),
                of,
                match q.window {
                    crate::study::Window::Run => "run",
                    crate::study::Window::Record => "record",
                }
            );
        }
        if let Some(c) = &s.campaign {
            let _ = writeln!(
                t,
                "\ncampaign: {} samples, {} design, seed {}; inputs:",
                c.samples,
                match c.design {
                    crate::study::Design::Lhs => "Latin Hypercube",
                    crate::study::Design::MonteCarlo => "Monte Carlo",
                },
                c.seed
            );
            for i in &self.inputs {
                let _ = writeln!(
                    t,
                    "  {:<8} {:<24} {:<48} [{}] nominal {}",
                    i.spec.column,
                    i.spec.target.to_string(),
                    distribution_text(&i.spec.distribution),
                    i.unit,
                    i.nominal
                );
            }
        }
        for w in &self.warnings {
            let _ = writeln!(t, "\nwarning: {w}");
        }
        t
    }
}
