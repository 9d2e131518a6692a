//! The unit table: every unit an srths model may declare, with its SI base-unit exponents, so
//! the model descriptions carry full `UnitDefinitions`.

/// Exponents of the SI base units (kg, m, s, A) and rad for one unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BaseUnit {
    /// Exponent of kilogram.
    pub kg: i32,
    /// Exponent of metre.
    pub m: i32,
    /// Exponent of second.
    pub s: i32,
    /// Exponent of ampere.
    pub a: i32,
    /// Exponent of radian.
    pub rad: i32,
}

const fn b(kg: i32, m: i32, s: i32, a: i32, rad: i32) -> BaseUnit {
    BaseUnit { kg, m, s, a, rad }
}

/// Known units: name as written in the model description, and its base units.
pub const UNITS: &[(&str, BaseUnit)] = &[
    ("m", b(0, 1, 0, 0, 0)),
    ("m/s", b(0, 1, -1, 0, 0)),
    ("m/s2", b(0, 1, -2, 0, 0)),
    ("kg", b(1, 0, 0, 0, 0)),
    ("s", b(0, 0, 1, 0, 0)),
    ("N", b(1, 1, -2, 0, 0)),
    ("Pa", b(1, -1, -2, 0, 0)),
    ("m4", b(0, 4, 0, 0, 0)),
    ("rad/s", b(0, 0, -1, 0, 1)),
    ("1/s", b(0, 0, -1, 0, 0)),
    ("1/s2", b(0, 0, -2, 0, 0)),
    ("1/m", b(0, -1, 0, 0, 0)),
    ("N.s/m", b(1, 0, -1, 0, 0)),
    // V = kg m2 s-3 A-1, so N.s/(m.V) = m-2 s2 A and N/V = m-1 s A.
    ("N.s/(m.V)", b(0, -2, 2, 1, 0)),
    ("N/V", b(0, -1, 1, 1, 0)),
    ("V", b(1, 2, -3, -1, 0)),
    ("N2", b(2, 2, -4, 0, 0)),
    ("m2", b(0, 2, 0, 0, 0)),
    ("1/m2", b(0, -2, 0, 0, 0)),
];

/// The base units of a unit name, if the table knows it.
pub fn lookup(name: &str) -> Option<BaseUnit> {
    index(name).map(|i| UNITS[i].1)
}

/// The position of a unit name in [`UNITS`], in a `const fn` (for the compile-time table check).
pub const fn index(name: &str) -> Option<usize> {
    let mut i = 0;
    while i < UNITS.len() {
        if crate::variable::str_eq(UNITS[i].0, name) {
            return Some(i);
        }
        i += 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_units_are_consistent() {
        // N.s/(m.V) times V times m/s must be N; N/V times V must be N.
        let mul = |x: BaseUnit, y: BaseUnit| {
            b(x.kg + y.kg, x.m + y.m, x.s + y.s, x.a + y.a, x.rad + y.rad)
        };
        let [n, v, ms, nsmv, nv] =
            ["N", "V", "m/s", "N.s/(m.V)", "N/V"].map(|u| lookup(u).unwrap());
        assert_eq!(mul(mul(nsmv, v), ms), n);
        assert_eq!(mul(nv, v), n);
        assert_eq!(mul(lookup("N.s/m").unwrap(), ms), n);
        let names: Vec<_> = UNITS.iter().map(|(n, _)| n).collect();
        for (i, n) in names.iter().enumerate() {
            assert!(!names[..i].contains(n), "duplicate unit {n}");
        }
    }
}
