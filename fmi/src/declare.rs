//! Declaring a model's variables once: [`crate::variables!`] turns one line per variable into
//! the named constants the model code uses, their value references (the position in the table,
//! counted by the macro), `depends_on` given by name, the table `VARIABLES`, a compile-time check
//! of the table (a bad table fails `cargo build`), and optionally the parameter struct's
//! `from_values`.

use crate::values::Values;
use crate::variable::Variable;

/// A field type of a parameter struct read from one variable's value by a generated
/// `from_values`: `f64` from a Real, `i32` from an Integer (`u64` and `usize` from a
/// non-negative Integer, with `as`), `bool` from a Boolean, `String` from a String.
pub trait FromValue {
    /// The value of `var` in `values`.
    fn from_value(values: &Values, var: &Variable) -> Self;
}

impl FromValue for f64 {
    fn from_value(values: &Values, var: &Variable) -> Self {
        values.real(var)
    }
}

impl FromValue for i32 {
    fn from_value(values: &Values, var: &Variable) -> Self {
        values.integer(var)
    }
}

impl FromValue for u64 {
    fn from_value(values: &Values, var: &Variable) -> Self {
        values.integer(var) as u64
    }
}

impl FromValue for usize {
    fn from_value(values: &Values, var: &Variable) -> Self {
        values.integer(var) as usize
    }
}

impl FromValue for bool {
    fn from_value(values: &Values, var: &Variable) -> Self {
        values.boolean(var)
    }
}

impl FromValue for String {
    fn from_value(values: &Values, var: &Variable) -> Self {
        values.string(var).to_owned()
    }
}

/// `vars` with value references `first`, `first + 1`, ... (an array declared in
/// [`crate::variables!`]).
#[doc(hidden)]
pub const fn numbered<const N: usize>(mut vars: [Variable; N], first: u32) -> [Variable; N] {
    let mut i = 0;
    while i < N {
        vars[i].vr = first + i as u32;
        i += 1;
    }
    vars
}

/// The parts of a table one after the other; `N` is the sum of their lengths.
#[doc(hidden)]
pub const fn concat<const N: usize>(parts: &[&[Variable]]) -> [Variable; N] {
    let mut out = [Variable::boolean_output(0, "", ""); N];
    let (mut n, mut p) = (0, 0);
    while p < parts.len() {
        let mut i = 0;
        while i < parts[p].len() {
            out[n] = parts[p][i];
            n += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(n == N, "table length");
    out
}

/// Panics, at compile time in a `const` assertion, if the table breaks a rule of
/// [`crate::variable::check_table_const`]; the message names the variable and the rule.
#[doc(hidden)]
pub const fn assert_table(vars: &[Variable]) {
    if let Err((i, rule)) = crate::variable::check_table_const(vars) {
        let mut buf = [0u8; 256];
        let parts = ["variable '", vars[i].name, "': ", rule];
        let (mut n, mut p) = (0, 0);
        while p < parts.len() {
            let b = parts[p].as_bytes();
            let mut k = 0;
            while k < b.len() && n < buf.len() {
                buf[n] = b[k];
                n += 1;
                k += 1;
            }
            p += 1;
        }
        let (msg, _) = buf.split_at(n);
        match core::str::from_utf8(msg) {
            Ok(msg) => panic!("{}", msg),
            Err(_) => panic!("{}", rule),
        }
    }
}

/// Declares a model's variable table once.
///
/// Each entry is `NAME = constructor(arguments);` with a [`Variable`] constructor and its
/// arguments without the value reference, or `NAME = [constructor(...), ...];` for an array of
/// variables (`x[1]`, `x[2]`, ...). Entries may carry doc comments and a visibility. The value
/// references are the positions in the table, in the order written. An `output` names its
/// direct-feedthrough inputs in brackets, `output("a", Some("m"), [A_G, F], "...")` (an array
/// element as `X[0]`), so an unknown name does not compile. The macro defines the constants, `VARIABLES` (the whole table,
/// for [`crate::Model::VARIABLES`]), and a `const` assertion running
/// [`crate::variable::check_table_const`], so a bad table (a duplicate name, a dependency that
/// is not an input, a start value out of its range, an unknown unit) fails the build.
///
/// With a first line `params Type = base;`, a parameter entry may name the field it fills,
/// `NAME => field.path = parameter(...);`, and the macro writes `Type::from_values(&Values)`:
/// `base` with every named field read from its variable (see [`FromValue`]).
///
/// ```
/// use srths_fmi::Range;
/// #[derive(Debug, PartialEq)]
/// pub struct Lag { t: f64, k: f64 }
/// srths_fmi::variables! {
///     params Lag = Lag { t: 0.0, k: 0.0 };
///     /// Time constant (s).
///     pub T => t = parameter("T", 1.0, Some("s"), Range::Positive, "Time constant, s");
///     pub K => k = parameter("K", 2.0, None, Range::Any, "Gain");
///     pub U = input("u", 0.0, Some("m"), "Input, m");
///     pub Y = [output("y[1]", Some("m"), [U], "Output, m"), output("y[2]", Some("m"), [], "Output, m")];
/// }
/// assert_eq!((U.vr, Y[1].vr, VARIABLES.len()), (2, 4, 5));
/// assert_eq!(Y[0].depends_on, &[2]);
/// let values = srths_fmi::Values::start(VARIABLES);
/// assert_eq!(Lag::from_values(&values), Lag { t: 1.0, k: 2.0 });
/// ```
#[macro_export]
macro_rules! variables {
    (@munch [$($p:tt)*] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*]
        $(#[$m:meta])* $vis:vis $name:ident $(=> $($field:ident).+)? = $ctor:ident ( $($args:tt)* );
        $($rest:tt)*) => {
        $(#[$m])*
        $vis const $name: $crate::Variable = $crate::__variable!($ctor, $vr; $($args)*);
        $crate::variables!(@munch [$($p)*] [$name.vr + 1] [$($parts)* [&[$name]]]
            [$($fields)* $( ($name, $($field).+) )?] $($rest)*);
    };
    (@munch [$($p:tt)*] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*]
        $(#[$m:meta])* $vis:vis $name:ident = [ $( $ctor:ident ( $($args:tt)* ) ),+ $(,)? ];
        $($rest:tt)*) => {
        $(#[$m])*
        $vis const $name: [$crate::Variable; [$(stringify!($ctor)),+].len()] =
            $crate::declare::numbered([$( $crate::__variable!($ctor, 0; $($args)*) ),+], $vr);
        $crate::variables!(@munch [$($p)*] [$name[$name.len() - 1].vr + 1] [$($parts)* [&$name]]
            [$($fields)*] $($rest)*);
    };
    (@munch [] [$vr:expr] [$([$part:expr])*] []) => {
        $crate::__variables_table!($($part)*);
    };
    (@munch [$P:ty = $base:expr] [$vr:expr] [$([$part:expr])*]
        [$( ($fname:ident, $($field:ident).+) )*]) => {
        $crate::__variables_table!($($part)*);
        impl $P {
            /// The parameters from the values of their variables (generated by
            /// `srths_fmi::variables!` from the variable table).
            pub fn from_values(values: &$crate::Values) -> Self {
                let mut p: $P = $base;
                $( p.$($field).+ = $crate::declare::FromValue::from_value(values, &$fname); )*
                p
            }
        }
    };
    (params $P:ty = $base:expr; $($body:tt)*) => {
        $crate::variables!(@munch [$P = $base] [0u32] [] [] $($body)*);
    };
    ($($body:tt)*) => {
        $crate::variables!(@munch [] [0u32] [] [] $($body)*);
    };
}

/// One variable of [`crate::variables!`]: the constructor with the value reference inserted,
/// and an output's dependencies turned from names into value references.
#[doc(hidden)]
#[macro_export]
macro_rules! __variable {
    (output, $vr:expr; $name:expr, $unit:expr, [$($dep:expr),* $(,)?], $desc:expr $(,)?) => {
        $crate::Variable::output($vr, $name, $unit, &[$($dep.vr),*], $desc)
    };
    (output, $($rest:tt)*) => {
        compile_error!("an output names its direct-feedthrough inputs in brackets: [A_G, F]")
    };
    ($ctor:ident, $vr:expr; $($arg:expr),* $(,)?) => {
        $crate::Variable::$ctor($vr, $($arg),*)
    };
}

/// The table and its compile-time check, for [`crate::variables!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_table {
    ($($part:expr)*) => {
        /// The variable table, value reference = position (generated by `srths_fmi::variables!`).
        pub const VARIABLES: &[$crate::Variable] =
            &$crate::declare::concat::<{ 0 $(+ $part.len())* }>(&[$($part),*]);
        const _: () = $crate::declare::assert_table(VARIABLES);
    };
}
