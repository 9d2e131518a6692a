//! Declaring a model's variables once: [`crate::variables!`] turns one line per variable into
//! the named constants the model code uses, their value references (the position in the table,
//! counted by the macro), `depends_on` given by name, the table `VARIABLES`, a compile-time check
//! of the table (a bad table fails `cargo build`), and optionally the parameter struct's
//! `from_values`.

use crate::values::{Handle, ValueType, Values};
use crate::variable::Variable;

/// A field type of a parameter struct read from one variable's value by a generated
/// `from_values`: `f64` from a Real, `i32` from an Integer (`u64` and `usize` from a
/// non-negative Integer, with `as`), `bool` from a Boolean, `String` from a String. A field of
/// another type than its variable's (an `f64` field named on an `integer_parameter`) does not
/// compile.
pub trait FromValue<T: ValueType>: Sized {
    /// The value of `var` in `values`.
    fn from_value(values: &Values, var: Handle<T>) -> Self;
}

impl FromValue<f64> for f64 {
    fn from_value(values: &Values, var: Handle<f64>) -> Self {
        values.real(var)
    }
}

impl FromValue<i32> for i32 {
    fn from_value(values: &Values, var: Handle<i32>) -> Self {
        values.integer(var)
    }
}

impl FromValue<i32> for u64 {
    fn from_value(values: &Values, var: Handle<i32>) -> Self {
        values.integer(var) as u64
    }
}

impl FromValue<i32> for usize {
    fn from_value(values: &Values, var: Handle<i32>) -> Self {
        values.integer(var) as usize
    }
}

impl FromValue<bool> for bool {
    fn from_value(values: &Values, var: Handle<bool>) -> Self {
        values.boolean(var)
    }
}

impl FromValue<String> for String {
    fn from_value(values: &Values, var: Handle<String>) -> Self {
        values.string(var).to_owned()
    }
}

/// A variable that only fills arrays before they are written.
#[doc(hidden)]
pub const PLACEHOLDER: Variable = Variable::boolean_output(0, "", "");

/// Writes `parts` one after the other into `buf` (cut at its end) and returns the length
/// written, in a `const fn` (for compile-time panic messages).
pub(crate) const fn join(buf: &mut [u8], parts: &[&str]) -> usize {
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
    n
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
    let mut out = [PLACEHOLDER; N];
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
        let n = join(&mut buf, &["variable '", vars[i].name, "': ", rule]);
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
/// element as `X[0]`), so an unknown name does not compile.
///
/// Each `NAME` is a typed [`Handle`] (an array of them for an array entry), its type given by
/// the constructor: [`crate::values::Real`] for `parameter`, `calculated_parameter`, `input`
/// and `output`, [`crate::values::Integer`] for `integer_parameter` and `integer_output`,
/// [`crate::values::Boolean`] for `boolean_parameter` and `boolean_output`,
/// [`crate::values::Str`] for `string_parameter`. The model reads and writes its values through
/// them (`values.real(U)`, `values.set_integer(N, 3)`), so reading an Integer as a Real does not
/// compile. The macro also defines `VARIABLES` (the whole table, for
/// [`crate::Model::VARIABLES`]) and a `const` assertion running
/// [`crate::variable::check_table_const`], so a bad table (a duplicate name, a dependency that
/// is not an input, a start value out of its range, an unknown unit) fails the build.
///
/// With a first line `params Type;`, every parameter entry names the field of `Type` it fills,
/// `NAME => field = parameter(...);`, or says that it fills none, `NAME => _ = ...;`; a parameter
/// without either does not compile. A field that is itself a struct is a group,
/// `field: FieldType { entries }`, whose entries name the fields of `FieldType`. The macro
/// writes `Type::from_values(&Values)` as one struct literal of every named field read from its
/// variable (see [`FromValue`]), without a base value: a field of `Type` that no entry names, a
/// field named twice, or a field of another type than its variable's does not compile.
///
/// ```
/// use srths_fmi::Range;
/// #[derive(Debug, PartialEq)]
/// pub struct Gains { k: f64, n: i32 }
/// #[derive(Debug, PartialEq)]
/// pub struct Lag { t: f64, gains: Gains }
/// srths_fmi::variables! {
///     params Lag;
///     /// Time constant (s).
///     pub T => t = parameter("T", 1.0, Some("s"), Range::Positive, "Time constant, s");
///     gains: Gains {
///         pub K => k = parameter("gains.k", 2.0, None, Range::Any, "Gain");
///         pub N => n = integer_parameter("gains.n", 3, Range::Any, "Order");
///     }
///     pub U = input("u", 0.0, Some("m"), "Input, m");
///     pub Y = [output("y[1]", Some("m"), [U], "Output, m"), output("y[2]", Some("m"), [], "Output, m")];
/// }
/// assert_eq!((U.vr, Y[1].vr, VARIABLES.len()), (3, 5, 6));
/// assert_eq!(Y[0].depends_on, &[3]);
/// let mut values = srths_fmi::Values::start(VARIABLES);
/// assert_eq!(Lag::from_values(&values), Lag { t: 1.0, gains: Gains { k: 2.0, n: 3 } });
/// values.set_real(Y[1], 4.0);
/// assert_eq!((values.real(Y[1]), values.integer(N)), (4.0, 3));
/// ```
///
/// Reading an Integer through a Real accessor does not compile:
///
/// ```compile_fail
/// srths_fmi::variables! {
///     pub N = integer_parameter("n", 3, srths_fmi::Range::Any, "Order");
/// }
/// let values = srths_fmi::Values::start(VARIABLES);
/// let n: f64 = values.real(N);
/// ```
#[macro_export]
macro_rules! variables {
    // The end of a group: its fields become one field of the enclosing struct.
    (@munch [$($p:tt)*] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*]
        [($f:ident [$($T:tt)+] [$($outer:tt)*]) $($stack:tt)*] @end $($rest:tt)*) => {
        $crate::variables!(@munch [$($p)*] [$vr] [$($parts)*]
            [$($outer)* ($f [$($T)+] { $($fields)* })]
            [$($stack)*] $($rest)*);
    };
    // A group: a field of the params struct that is a struct itself.
    (@munch [$($P:tt)+] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*] [$($stack:tt)*]
        $(#[$gm:meta])* $f:ident : $($T:ident)::+ { $($inner:tt)* } $($rest:tt)*) => {
        $crate::variables!(@munch [$($P)+] [$vr] [$($parts)*] []
            [($f [$($T)::+] [$($fields)*]) $($stack)*] $($inner)* @end $($rest)*);
    };
    (@munch [] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*] [$($stack:tt)*]
        $(#[$gm:meta])* $f:ident : $($T:ident)::+ { $($inner:tt)* } $($rest:tt)*) => {
        compile_error!("a group `field: Type { ... }` needs a first line `params Type;`");
    };
    // A variable that fills a field of the params struct.
    (@munch [$($P:tt)+] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*] [$($stack:tt)*]
        $(#[$m:meta])* $vis:vis $name:ident => $field:ident = $ctor:ident ( $($args:tt)* );
        $($rest:tt)*) => {
        $crate::__handle!($(#[$m])* $vis $name, $ctor, $vr; $($args)*);
        $crate::variables!(@munch [$($P)+] [$name.vr() + 1] [$($parts)* [&[*$name.variable()]]]
            [$($fields)* ($field = $name)] [$($stack)*] $($rest)*);
    };
    // A parameter deliberately not in the params struct.
    (@munch [$($P:tt)+] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*] [$($stack:tt)*]
        $(#[$m:meta])* $vis:vis $name:ident => _ = $ctor:ident ( $($args:tt)* );
        $($rest:tt)*) => {
        $crate::__handle!($(#[$m])* $vis $name, $ctor, $vr; $($args)*);
        $crate::variables!(@munch [$($P)+] [$name.vr() + 1] [$($parts)* [&[*$name.variable()]]]
            [$($fields)*] [$($stack)*] $($rest)*);
    };
    (@munch [] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*] [$($stack:tt)*]
        $(#[$m:meta])* $vis:vis $name:ident => $($rest:tt)*) => {
        compile_error!(concat!(
            "`", stringify!($name), " => ...` names a field: it needs a first line `params Type;`"
        ));
    };
    // A variable.
    (@munch [$($p:tt)*] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*] [$($stack:tt)*]
        $(#[$m:meta])* $vis:vis $name:ident = $ctor:ident ( $($args:tt)* );
        $($rest:tt)*) => {
        $crate::__unread_parameter!([$($p)*] $name: $ctor);
        $crate::__handle!($(#[$m])* $vis $name, $ctor, $vr; $($args)*);
        $crate::variables!(@munch [$($p)*] [$name.vr() + 1] [$($parts)* [&[*$name.variable()]]]
            [$($fields)*] [$($stack)*] $($rest)*);
    };
    // An array of variables.
    (@munch [$($p:tt)*] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*] [$($stack:tt)*]
        $(#[$m:meta])* $vis:vis $name:ident = [ $( $ctor:ident ( $($args:tt)* ) ),+ $(,)? ];
        $($rest:tt)*) => {
        $crate::__unread_parameter!([$($p)*] $name: $($ctor)+);
        $(#[$m])*
        $vis const $name: [$crate::__handle_type!($($ctor)+); [$(stringify!($ctor)),+].len()] =
            $crate::Handle::array($crate::declare::numbered(
                [$( $crate::__variable!($ctor, 0; $($args)*) ),+],
                $vr,
            ));
        $crate::variables!(@munch [$($p)*] [$name[$name.len() - 1].vr() + 1]
            [$($parts)* [&$crate::Handle::variables(&$name)]] [$($fields)*] [$($stack)*]
            $($rest)*);
    };
    (@munch [] [$vr:expr] [$([$part:expr])*] [] []) => {
        $crate::__variables_table!($($part)*);
    };
    (@munch [$($P:tt)+] [$vr:expr] [$([$part:expr])*] [$($fields:tt)*] []) => {
        $crate::__variables_table!($($part)*);
        impl $($P)+ {
            /// The parameters from the values of their variables (generated by
            /// `srths_fmi::variables!` from the variable table).
            pub fn from_values(values: &$crate::Values) -> Self {
                $crate::__params_literal!(values; [$($P)+] { $($fields)* })
            }
        }
    };
    (@munch [$($p:tt)*] [$vr:expr] [$($parts:tt)*] [$($fields:tt)*] [$($stack:tt)*]
        $($rest:tt)*) => {
        compile_error!(concat!(
            "srths_fmi::variables!: expected an entry `NAME = constructor(...);`, \
             `NAME => field = constructor(...);`, `NAME = [constructor(...), ...];` or a group \
             `field: Type { ... }`, at: ",
            stringify!($($rest)*)
        ));
    };
    (params $($P:ident)::+; $($body:tt)*) => {
        $crate::variables!(@munch [$($P)::+] [0u32] [] [] [] $($body)*);
    };
    ($($body:tt)*) => {
        $crate::variables!(@munch [] [0u32] [] [] [] $($body)*);
    };
}

/// One typed handle of [`crate::variables!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __handle {
    ($(#[$m:meta])* $vis:vis $name:ident, $ctor:ident, $vr:expr; $($args:tt)*) => {
        $(#[$m])*
        $vis const $name: $crate::__handle_type!($ctor) =
            $crate::Handle::new($crate::__variable!($ctor, $vr; $($args)*));
    };
}

/// The handle type of a [`Variable`] constructor (of the first of several), for
/// [`crate::variables!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __handle_type {
    (parameter $($more:ident)*) => {
        $crate::values::Real
    };
    (calculated_parameter $($more:ident)*) => {
        $crate::values::Real
    };
    (input $($more:ident)*) => {
        $crate::values::Real
    };
    (output $($more:ident)*) => {
        $crate::values::Real
    };
    (integer_parameter $($more:ident)*) => {
        $crate::values::Integer
    };
    (integer_output $($more:ident)*) => {
        $crate::values::Integer
    };
    (boolean_parameter $($more:ident)*) => {
        $crate::values::Boolean
    };
    (boolean_output $($more:ident)*) => {
        $crate::values::Boolean
    };
    (string_parameter $($more:ident)*) => {
        $crate::values::Str
    };
}

/// A compile error for a parameter without `=> field` (or `=> _`) in a table with a params
/// struct, for [`crate::variables!`]: its value would never reach the model.
#[doc(hidden)]
#[macro_export]
macro_rules! __unread_parameter {
    ([$($p:tt)+] $name:ident: parameter $($more:ident)*) => {
        $crate::__unread_parameter!(@error $name);
    };
    ([$($p:tt)+] $name:ident: integer_parameter $($more:ident)*) => {
        $crate::__unread_parameter!(@error $name);
    };
    ([$($p:tt)+] $name:ident: boolean_parameter $($more:ident)*) => {
        $crate::__unread_parameter!(@error $name);
    };
    ([$($p:tt)+] $name:ident: string_parameter $($more:ident)*) => {
        $crate::__unread_parameter!(@error $name);
    };
    ([$($p:tt)+] $name:ident: $other:ident $($more:ident)*) => {
        $crate::__unread_parameter!([$($p)+] $name: $($more)*);
    };
    (@error $name:ident) => {
        compile_error!(concat!(
            "parameter ", stringify!($name), " fills no field of the params struct, so setting it \
             would have no effect: name its field (`", stringify!($name), " => field = ...`) or \
             write `", stringify!($name), " => _ = ...` if it is read otherwise"
        ));
    };
    ([$($p:tt)*] $name:ident: $($ctors:ident)*) => {};
}

/// The struct literal of a generated `from_values`, for [`crate::variables!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __params_literal {
    ($values:ident; [$($T:tt)+] { $( ($f:ident $($v:tt)*) )* }) => {
        $($T)+ { $( $f: $crate::__params_literal!(@value $values; $($v)*) ),* }
    };
    (@value $values:ident; = $name:ident) => {
        $crate::declare::FromValue::from_value($values, $name)
    };
    (@value $values:ident; [$($T:tt)+] { $($sub:tt)* }) => {
        $crate::__params_literal!($values; [$($T)+] { $($sub)* })
    };
}

/// One variable of [`crate::variables!`]: the constructor with the value reference inserted,
/// and an output's dependencies turned from names into value references.
#[doc(hidden)]
#[macro_export]
macro_rules! __variable {
    (output, $vr:expr; $name:expr, $unit:expr, [$($dep:expr),* $(,)?], $desc:expr $(,)?) => {
        $crate::Variable::output($vr, $name, $unit, &[$($dep.vr()),*], $desc)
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
