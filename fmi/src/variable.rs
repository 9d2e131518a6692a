//! The variable table of a model: every fact about a variable (name, value reference, type,
//! causality, variability, initial, start value, unit, physical range) written once, in Rust.
//! The model description XML is generated from this table (see [`crate::description`]).

/// FMI 2.0 causality of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// A value set by the environment before initialisation.
    Parameter,
    /// A value the FMU computes from the parameters at initialisation.
    CalculatedParameter,
    /// A value set by the environment at communication points.
    Input,
    /// A value the FMU computes at communication points.
    Output,
}

/// FMI 2.0 variability of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialisation.
    Fixed,
    /// Changes only at communication points (Integer and Boolean outputs).
    Discrete,
    /// A continuous-time Real.
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// The start value is used as given.
    Exact,
    /// The FMU computes the value during initialisation.
    Calculated,
}

/// The type of a variable and its start value (if it has one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// fmi2Real, with an optional start value.
    Real(Option<f64>),
    /// fmi2Integer, with an optional start value.
    Integer(Option<i32>),
    /// fmi2Boolean, with an optional start value.
    Boolean(Option<bool>),
    /// fmi2String, with an optional start value.
    String(Option<&'static str>),
}

impl Kind {
    /// The FMI 2.0 type name (`Real`, `Integer`, `Boolean`, `String`).
    pub fn type_name(&self) -> &'static str {
        match self {
            Kind::Real(_) => "Real",
            Kind::Integer(_) => "Integer",
            Kind::Boolean(_) => "Boolean",
            Kind::String(_) => "String",
        }
    }
}

/// The physical range a parameter must lie in; checked whenever the value is set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Any finite value.
    Any,
    /// Finite and strictly greater than zero (lengths, masses, damping ratios, ...).
    Positive,
    /// Finite and not negative.
    NonNegative,
    /// Finite and within `[min, max]`, both inclusive.
    Between(f64, f64),
}

impl Range {
    /// Checks a value against the range (inside [`Range::interval`]); the error names the
    /// violated bound.
    #[inline]
    pub fn check(&self, x: f64) -> Result<(), String> {
        let (lo, hi) = self.interval();
        if lo <= x && x <= hi {
            Ok(())
        } else {
            Err(self.violation(x))
        }
    }

    /// The closed interval [lo, hi] of accepted values, all finite: NaN and the infinities fall
    /// outside every range.
    pub fn interval(&self) -> (f64, f64) {
        match *self {
            Range::Any => (f64::MIN, f64::MAX),
            // The smallest positive subnormal: x >= it is x > 0.
            Range::Positive => (f64::from_bits(1), f64::MAX),
            Range::NonNegative => (0.0, f64::MAX),
            Range::Between(lo, hi) => (lo.max(f64::MIN), hi.min(f64::MAX)),
        }
    }

    /// Why `x` is outside the range.
    #[cold]
    fn violation(&self, x: f64) -> String {
        match *self {
            Range::Positive if x.is_finite() => format!("{x} is not positive (must be > 0)"),
            Range::NonNegative if x.is_finite() => format!("{x} is negative (must be >= 0)"),
            Range::Between(lo, hi) if x.is_finite() => format!("{x} is outside [{lo}, {hi}]"),
            _ => format!("{x} is not a finite number"),
        }
    }

    /// The inclusive bounds this range states in a model description (`min`, `max`), so that
    /// hosts check what the FMU checks: [`Range::Positive`] gives `min` = the smallest positive
    /// double, 5e-324 (FMI's `min` is inclusive, and 0 is refused); a side without a bound
    /// (`Any`, the top of `Positive` and `NonNegative`) is left out.
    pub fn xml_bounds(&self) -> (Option<f64>, Option<f64>) {
        match *self {
            Range::Any => (None, None),
            Range::Positive => (Some(self.interval().0), None),
            Range::NonNegative => (Some(0.0), None),
            Range::Between(lo, hi) => (Some(lo), Some(hi)),
        }
    }
}

/// One scalar variable of a model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    /// Structured name (`x[1]`, `actuator.b0`).
    pub name: &'static str,
    /// Value reference; the layer requires it to equal the variable's position in the table.
    pub vr: u32,
    /// Type and start value.
    pub kind: Kind,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// FMI `initial`, where the standard allows one.
    pub initial: Option<Initial>,
    /// Unit name, one of [`crate::units::UNITS`]; `None` for dimensionless values.
    pub unit: Option<&'static str>,
    /// Physical range, checked on every set.
    pub range: Range,
    /// Human-readable description, stating the unit.
    pub description: &'static str,
    /// For outputs: the value references of the inputs the output depends on directly at a
    /// communication point (direct feedthrough). Empty for no direct dependence.
    pub depends_on: &'static [u32],
}

impl Variable {
    const fn base(vr: u32, name: &'static str, kind: Kind, description: &'static str) -> Self {
        Variable {
            name,
            vr,
            kind,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            unit: None,
            range: Range::Any,
            description,
            depends_on: &[],
        }
    }

    /// A fixed Real parameter with its start value, unit and physical range.
    pub const fn parameter(
        vr: u32,
        name: &'static str,
        start: f64,
        unit: Option<&'static str>,
        range: Range,
        description: &'static str,
    ) -> Self {
        let mut v = Self::base(vr, name, Kind::Real(Some(start)), description);
        v.unit = unit;
        v.range = range;
        v
    }

    /// A fixed Integer parameter.
    pub const fn integer_parameter(
        vr: u32,
        name: &'static str,
        start: i32,
        range: Range,
        description: &'static str,
    ) -> Self {
        let mut v = Self::base(vr, name, Kind::Integer(Some(start)), description);
        v.range = range;
        v
    }

    /// A fixed Boolean parameter.
    pub const fn boolean_parameter(
        vr: u32,
        name: &'static str,
        start: bool,
        description: &'static str,
    ) -> Self {
        Self::base(vr, name, Kind::Boolean(Some(start)), description)
    }

    /// A fixed String parameter (a file name, a choice among names); the model checks its value
    /// at initialisation.
    pub const fn string_parameter(
        vr: u32,
        name: &'static str,
        start: &'static str,
        description: &'static str,
    ) -> Self {
        Self::base(vr, name, Kind::String(Some(start)), description)
    }

    /// A Real parameter the FMU calculates from the other parameters at initialisation.
    pub const fn calculated_parameter(
        vr: u32,
        name: &'static str,
        unit: Option<&'static str>,
        description: &'static str,
    ) -> Self {
        let mut v = Self::base(vr, name, Kind::Real(None), description);
        v.causality = Causality::CalculatedParameter;
        v.initial = Some(Initial::Calculated);
        v.unit = unit;
        v
    }

    /// A continuous Real input with its start value (held until the environment sets it).
    pub const fn input(
        vr: u32,
        name: &'static str,
        start: f64,
        unit: Option<&'static str>,
        description: &'static str,
    ) -> Self {
        let mut v = Self::base(vr, name, Kind::Real(Some(start)), description);
        v.causality = Causality::Input;
        v.variability = Variability::Continuous;
        v.initial = None;
        v.unit = unit;
        v
    }

    /// A continuous Real output, computed by the FMU; `depends_on` lists the inputs with
    /// direct feedthrough.
    pub const fn output(
        vr: u32,
        name: &'static str,
        unit: Option<&'static str>,
        depends_on: &'static [u32],
        description: &'static str,
    ) -> Self {
        let mut v = Self::base(vr, name, Kind::Real(None), description);
        v.causality = Causality::Output;
        v.variability = Variability::Continuous;
        v.initial = Some(Initial::Calculated);
        v.unit = unit;
        v.depends_on = depends_on;
        v
    }

    /// A discrete Integer output (a counter), without direct feedthrough.
    pub const fn integer_output(vr: u32, name: &'static str, description: &'static str) -> Self {
        let mut v = Self::base(vr, name, Kind::Integer(None), description);
        v.causality = Causality::Output;
        v.variability = Variability::Discrete;
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A discrete Boolean output (a flag), without direct feedthrough.
    pub const fn boolean_output(vr: u32, name: &'static str, description: &'static str) -> Self {
        let mut v = Self::base(vr, name, Kind::Boolean(None), description);
        v.causality = Causality::Output;
        v.variability = Variability::Discrete;
        v.initial = Some(Initial::Calculated);
        v
    }

    /// The FMI 2.0 type name of the variable (`Real`, `Integer`, `Boolean`, `String`).
    pub fn type_name(&self) -> &'static str {
        self.kind.type_name()
    }

    /// Whether the environment may set this variable in the given phase (FMI 2.0, section 4.2.4):
    /// before and during initialisation every variable with `initial="exact"` or causality input;
    /// afterwards inputs only (no parameter of these models is tunable).
    pub fn settable(&self, initialized: bool) -> bool {
        match self.causality {
            Causality::Input => true,
            Causality::Parameter => !initialized,
            Causality::CalculatedParameter | Causality::Output => false,
        }
    }
}

/// Checks a variable table against the FMI 2.0 rules and this layer's conventions: value
/// references equal table positions, names are unique and structured, causality, variability
/// and initial form one of the combinations the standard allows, start values are given exactly
/// where required and lie in their range, units are known, dependencies point at inputs.
pub fn check_table(vars: &[Variable]) -> Result<(), String> {
    for (i, v) in vars.iter().enumerate() {
        let at = |msg: &str| format!("variable '{}' (vr {}): {msg}", v.name, v.vr);
        if v.vr as usize != i {
            return Err(at(&format!(
                "value reference must equal its table position {i}"
            )));
        }
        if v.name.is_empty() || !structured_name_ok(v.name) {
            return Err(at("not a valid structured name"));
        }
        if vars[..i].iter().any(|w| w.name == v.name) {
            return Err(at("duplicate name"));
        }
        let has_start = match v.kind {
            Kind::Real(s) => s.is_some(),
            Kind::Integer(s) => s.is_some(),
            Kind::Boolean(s) => s.is_some(),
            Kind::String(s) => s.is_some(),
        };
        use Causality as C;
        use Variability as V;
        let ok = match (v.causality, v.variability, v.initial) {
            (C::Parameter, V::Fixed, Some(Initial::Exact)) => has_start,
            (C::CalculatedParameter, V::Fixed, Some(Initial::Calculated)) => !has_start,
            (C::Input, V::Continuous, None) => matches!(v.kind, Kind::Real(Some(_))),
            (C::Input, V::Discrete, None) => has_start && !matches!(v.kind, Kind::Real(_)),
            (C::Output, V::Continuous, Some(Initial::Calculated)) => {
                matches!(v.kind, Kind::Real(None))
            }
            (C::Output, V::Discrete, Some(Initial::Calculated)) => !has_start,
            _ => false,
        };
        if !ok {
            return Err(at(
                "causality/variability/initial/start combination not allowed by FMI 2.0",
            ));
        }
        if let Kind::Real(Some(x)) = v.kind {
            v.range
                .check(x)
                .map_err(|e| at(&format!("start value {e}")))?;
        }
        if let Kind::Integer(Some(x)) = v.kind {
            v.range
                .check(x as f64)
                .map_err(|e| at(&format!("start value {e}")))?;
        }
        if let Some(u) = v.unit {
            if !matches!(v.kind, Kind::Real(_)) {
                return Err(at("only Real variables carry a unit"));
            }
            if crate::units::lookup(u).is_none() {
                return Err(at(&format!("unit '{u}' is not in the unit table")));
            }
        }
        if !v.depends_on.is_empty() && v.causality != C::Output {
            return Err(at("only outputs declare dependencies"));
        }
        for &d in v.depends_on {
            match vars.get(d as usize) {
                Some(w) if w.causality == C::Input => {}
                _ => return Err(at(&format!("dependency {d} is not an input"))),
            }
        }
        if v.depends_on.windows(2).any(|w| w[0] >= w[1]) {
            return Err(at("dependencies must be strictly ascending"));
        }
    }
    Ok(())
}

/// FMI 2.0 structured naming, as far as these models use it: identifiers (letters, digits,
/// `_`) joined by `.`, each optionally followed by one or more `[n]` array subscripts.
fn structured_name_ok(name: &str) -> bool {
    name.split('.').all(|part| {
        let (ident, rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        let ident_ok = ident
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && ident.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        let mut rest = rest;
        while !rest.is_empty() {
            let Some(end) = rest.find(']') else {
                return false;
            };
            let digits = &rest[1..end];
            if !rest.starts_with('[')
                || digits.is_empty()
                || !digits.bytes().all(|b| b.is_ascii_digit())
            {
                return false;
            }
            rest = &rest[end + 1..];
        }
        ident_ok
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_accept_exactly_their_definitions() {
        let tiny = f64::from_bits(1);
        let xs = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            -1.0,
            -tiny,
            -0.0,
            0.0,
            tiny,
            f64::MIN_POSITIVE,
            0.5,
            1.0,
            2.0,
            3.0,
        ];
        let ranges = [
            Range::Any,
            Range::Positive,
            Range::NonNegative,
            Range::Between(0.5, 2.0),
            Range::Between(-1.0, 0.0),
            Range::Between(f64::NEG_INFINITY, f64::INFINITY),
        ];
        for r in ranges {
            for x in xs {
                let defined = x.is_finite()
                    && match r {
                        Range::Any => true,
                        Range::Positive => x > 0.0,
                        Range::NonNegative => x >= 0.0,
                        Range::Between(lo, hi) => lo <= x && x <= hi,
                    };
                assert_eq!(r.check(x).is_ok(), defined, "{r:?} at {x}");
            }
        }
    }

    #[test]
    fn structured_names() {
        for ok in ["x", "x[1]", "actuator.b0", "a_g", "m[1][2]", "kalman.q_x"] {
            assert!(structured_name_ok(ok), "{ok}");
        }
        for bad in ["", "1x", "x[]", "x[a]", "x..y", "x[1", "x y", "x]"] {
            assert!(!structured_name_ok(bad), "{bad}");
        }
    }

    #[test]
    fn ranges() {
        assert!(Range::Positive.check(1e-300).is_ok());
        assert!(Range::Positive.check(0.0).is_err());
        assert!(Range::NonNegative.check(0.0).is_ok());
        assert!(Range::NonNegative.check(-1e-300).is_err());
        assert!(Range::Any.check(f64::NAN).is_err());
        assert!(Range::Any.check(f64::INFINITY).is_err());
        assert!(Range::Between(1.0, 2.0).check(2.0).is_ok());
        assert!(Range::Between(1.0, 2.0).check(2.5).is_err());
    }

    #[test]
    fn table_rules() {
        let good = [
            Variable::parameter(0, "L", 1.0, Some("m"), Range::Positive, "length (m)"),
            Variable::input(1, "u", 0.0, Some("m"), "input (m)"),
            Variable::output(2, "y", Some("m"), &[1], "output (m)"),
            Variable::calculated_parameter(3, "w", Some("rad/s"), "frequency (rad/s)"),
            Variable::integer_output(4, "n", "count"),
        ];
        check_table(&good).unwrap();
        let mut bad = good;
        bad[1].vr = 7;
        assert!(check_table(&bad).unwrap_err().contains("table position"));
        let mut bad = good;
        bad[0].kind = Kind::Real(Some(-1.0));
        assert!(check_table(&bad).unwrap_err().contains("not positive"));
        let mut bad = good;
        bad[2].depends_on = &[0];
        assert!(check_table(&bad).unwrap_err().contains("not an input"));
        let mut bad = good;
        bad[0].unit = Some("furlong");
        assert!(check_table(&bad).unwrap_err().contains("unit table"));
        let mut bad = good;
        bad[3].name = "L";
        assert!(check_table(&bad).unwrap_err().contains("duplicate"));
    }
}
