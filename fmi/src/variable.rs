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
        if self.contains(x) {
            Ok(())
        } else {
            Err(self.violation(x))
        }
    }

    /// Whether `x` lies in the range ([`Range::interval`]), in a `const fn`.
    #[inline]
    pub const fn contains(&self, x: f64) -> bool {
        let (lo, hi) = self.interval();
        lo <= x && x <= hi
    }

    /// The closed interval [lo, hi] of accepted values, all finite: NaN and the infinities fall
    /// outside every range.
    pub const fn interval(&self) -> (f64, f64) {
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
    /// Value reference; the layer requires it to equal the variable's position in the table
    /// ([`crate::variables!`] counts it).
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
///
/// The error names the variable and the rule; the same check runs at compile time for a table
/// declared with [`crate::variables!`] (see [`check_table_const`]).
pub fn check_table(vars: &[Variable]) -> Result<(), String> {
    check_table_const(vars).map_err(|(i, rule)| {
        let v = &vars[i];
        let detail = match (rule, v.kind, v.unit) {
            (START_OUT_OF_RANGE, Kind::Real(Some(x)), _) => v.range.check(x).err(),
            (START_OUT_OF_RANGE, Kind::Integer(Some(x)), _) => v.range.check(x as f64).err(),
            (UNKNOWN_UNIT, _, Some(u)) => Some(format!("'{u}'")),
            _ => None,
        };
        match detail {
            Some(d) => format!("variable '{}' (vr {}): {rule}: {d}", v.name, v.vr),
            None => format!("variable '{}' (vr {}): {rule}", v.name, v.vr),
        }
    })
}

const START_OUT_OF_RANGE: &str = "start value outside its range";
const UNKNOWN_UNIT: &str = "unit is not in the unit table";

/// [`check_table`] as a `const fn`, for a compile-time assertion over a table: the error is the
/// position of the first offending variable and the rule it breaks.
pub const fn check_table_const(vars: &[Variable]) -> Result<(), (usize, &'static str)> {
    use Causality as C;
    use Variability as V;
    let mut i = 0;
    while i < vars.len() {
        let v = &vars[i];
        if v.vr as usize != i {
            return Err((i, "value reference must equal its table position"));
        }
        if !structured_name_ok(v.name) {
            return Err((i, "not a valid structured name"));
        }
        let mut j = 0;
        while j < i {
            if str_eq(vars[j].name, v.name) {
                return Err((i, "duplicate name"));
            }
            j += 1;
        }
        let has_start = match v.kind {
            Kind::Real(s) => s.is_some(),
            Kind::Integer(s) => s.is_some(),
            Kind::Boolean(s) => s.is_some(),
            Kind::String(s) => s.is_some(),
        };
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
            return Err((
                i,
                "causality/variability/initial/start combination not allowed by FMI 2.0",
            ));
        }
        let start_ok = match v.kind {
            Kind::Real(Some(x)) => v.range.contains(x),
            Kind::Integer(Some(x)) => v.range.contains(x as f64),
            _ => true,
        };
        if !start_ok {
            return Err((i, START_OUT_OF_RANGE));
        }
        if let Some(u) = v.unit {
            if !matches!(v.kind, Kind::Real(_)) {
                return Err((i, "only Real variables carry a unit"));
            }
            if crate::units::index(u).is_none() {
                return Err((i, UNKNOWN_UNIT));
            }
        }
        if !v.depends_on.is_empty() && !matches!(v.causality, C::Output) {
            return Err((i, "only outputs declare dependencies"));
        }
        let mut k = 0;
        while k < v.depends_on.len() {
            let d = v.depends_on[k] as usize;
            if d >= vars.len() || !matches!(vars[d].causality, C::Input) {
                return Err((i, "a dependency is not an input"));
            }
            if k > 0 && v.depends_on[k - 1] >= v.depends_on[k] {
                return Err((i, "dependencies must be strictly ascending"));
            }
            k += 1;
        }
        i += 1;
    }
    Ok(())
}

/// Whether two strings are equal, in a `const fn`.
pub(crate) const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// FMI 2.0 structured naming, as far as these models use it: identifiers (letters, digits,
/// `_`) joined by `.`, each optionally followed by one or more `[n]` array subscripts.
const fn structured_name_ok(name: &str) -> bool {
    let b = name.as_bytes();
    let mut i = 0;
    loop {
        // An identifier: a letter or `_`, then letters, digits and `_`.
        if i >= b.len() || !(b[i].is_ascii_alphabetic() || b[i] == b'_') {
            return false;
        }
        while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
            i += 1;
        }
        // Its subscripts: `[`, one or more digits, `]`.
        while i < b.len() && b[i] == b'[' {
            i += 1;
            let digits = i;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            if i == digits || i >= b.len() || b[i] != b']' {
                return false;
            }
            i += 1;
        }
        if i == b.len() {
            return true;
        }
        if b[i] != b'.' {
            return false;
        }
        i += 1;
    }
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
        assert!(
            check_table(&bad)
                .unwrap_err()
                .contains("unit table: 'furlong'")
        );
        let mut bad = good;
        bad[3].name = "L";
        assert!(check_table(&bad).unwrap_err().contains("duplicate"));
        let mut bad = good;
        bad[2].depends_on = &[1, 1];
        assert!(
            check_table(&bad)
                .unwrap_err()
                .contains("strictly ascending")
        );
        let mut bad = good;
        bad[1].name = "u y";
        assert!(check_table(&bad).unwrap_err().contains("structured name"));
    }
}
