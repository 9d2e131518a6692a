//! The current values of all variables of one instance, indexed by value reference.
//!
//! Storage is one typed array per FMI type, each as long as the variable table and indexed by
//! value reference (which the layer requires to equal the table position), so that a model's
//! read or write is a single indexed load or store on the 4096 Hz hot path.

use std::fmt;
use std::marker::PhantomData;
use std::ops::Deref;

use serde::{Deserialize, Serialize};

use crate::variable::{Kind, Variable};

/// One variable's current value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    /// fmi2Real.
    Real(f64),
    /// fmi2Integer.
    Integer(i32),
    /// fmi2Boolean.
    Boolean(bool),
    /// fmi2String.
    String(String),
}

/// The values of every variable of a model. Calculated variables start at zero (or false, or
/// the empty string); the slots of the other types at a value reference are unused.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values {
    pub(crate) reals: Vec<f64>,
    pub(crate) integers: Vec<i32>,
    pub(crate) booleans: Vec<bool>,
    pub(crate) strings: Vec<String>,
}

impl Values {
    /// The start values of a variable table.
    pub fn start(vars: &[Variable]) -> Values {
        let n = vars.len();
        let mut v = Values {
            reals: vec![0.0; n],
            integers: vec![0; n],
            booleans: vec![false; n],
            strings: vec![String::new(); n],
        };
        for (i, var) in vars.iter().enumerate() {
            match var.kind {
                Kind::Real(s) => v.reals[i] = s.unwrap_or(0.0),
                Kind::Integer(s) => v.integers[i] = s.unwrap_or(0),
                Kind::Boolean(s) => v.booleans[i] = s.unwrap_or(false),
                Kind::String(s) => v.strings[i] = s.unwrap_or("").to_owned(),
            }
        }
        v
    }

    /// The value of `var`, typed by the variable's kind.
    pub fn get(&self, var: &Variable) -> Value {
        let i = var.vr as usize;
        match var.kind {
            Kind::Real(_) => Value::Real(self.reals[i]),
            Kind::Integer(_) => Value::Integer(self.integers[i]),
            Kind::Boolean(_) => Value::Boolean(self.booleans[i]),
            Kind::String(_) => Value::String(self.strings[i].clone()),
        }
    }

    /// The Real value of `var`.
    #[inline]
    pub fn real(&self, var: Real) -> f64 {
        self.reals[var.index()]
    }

    /// Sets the Real value of `var`.
    #[inline]
    pub fn set_real(&mut self, var: Real, x: f64) {
        self.reals[var.index()] = x;
    }

    /// The Integer value of `var`.
    #[inline]
    pub fn integer(&self, var: Integer) -> i32 {
        self.integers[var.index()]
    }

    /// Sets the Integer value of `var`.
    #[inline]
    pub fn set_integer(&mut self, var: Integer, x: i32) {
        self.integers[var.index()] = x;
    }

    /// The Boolean value of `var`.
    #[inline]
    pub fn boolean(&self, var: Boolean) -> bool {
        self.booleans[var.index()]
    }

    /// Sets the Boolean value of `var`.
    #[inline]
    pub fn set_boolean(&mut self, var: Boolean, x: bool) {
        self.booleans[var.index()] = x;
    }

    /// The String value of `var`.
    pub fn string(&self, var: Str) -> &str {
        &self.strings[var.index()]
    }

    /// Sets the String value of `var`.
    pub fn set_string(&mut self, var: Str, x: &str) {
        x.clone_into(&mut self.strings[var.index()]);
    }
}

/// The FMI type a [`Handle`] reads and writes: `f64` (Real), `i32` (Integer), `bool` (Boolean)
/// or `String` (String). Sealed: these four are the FMI 2.0 types.
pub trait ValueType: sealed::Sealed + 'static {
    /// The FMI type.
    #[doc(hidden)]
    const KIND: KindTag;
}

mod sealed {
    pub trait Sealed {}
}

macro_rules! value_types {
    ($($t:ty => $kind:ident),*) => {
        $(
            impl sealed::Sealed for $t {}
            impl ValueType for $t {
                const KIND: KindTag = KindTag::$kind;
            }
        )*
    };
}

value_types!(f64 => Real, i32 => Integer, bool => Boolean, String => String);

/// The type of a [`Kind`] without its start value, comparable in a `const fn`.
#[doc(hidden)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KindTag {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
}

impl KindTag {
    const fn of(kind: &Kind) -> KindTag {
        match kind {
            Kind::Real(_) => KindTag::Real,
            Kind::Integer(_) => KindTag::Integer,
            Kind::Boolean(_) => KindTag::Boolean,
            Kind::String(_) => KindTag::String,
        }
    }

    /// The FMI 2.0 type name, as [`Kind::type_name`] gives it.
    const fn name(self) -> &'static str {
        match self {
            KindTag::Real => "Real",
            KindTag::Integer => "Integer",
            KindTag::Boolean => "Boolean",
            KindTag::String => "String",
        }
    }
}

/// A variable of a known FMI type, `T`: the model code reads and writes [`Values`] through
/// handles ([`Real`], [`Integer`], [`Boolean`], [`Str`]), so reading an Integer as a Real does
/// not compile. [`crate::variables!`] declares one per variable; [`Handle::new`] checks the
/// variable's type, at compile time in a `const`. A handle derefs to its [`Variable`] (`X.vr`,
/// `X.name`); reading a value through it is one indexed load, as by a bare value reference.
pub struct Handle<T: ValueType> {
    var: Variable,
    ty: PhantomData<fn() -> T>,
}

/// A handle on a Real variable (fmi2Real, `f64`).
pub type Real = Handle<f64>;
/// A handle on an Integer variable (fmi2Integer, `i32`).
pub type Integer = Handle<i32>;
/// A handle on a Boolean variable (fmi2Boolean, `bool`).
pub type Boolean = Handle<bool>;
/// A handle on a String variable (fmi2String).
pub type Str = Handle<String>;

impl<T: ValueType> Handle<T> {
    /// The handle on `var`. Panics (at compile time in a `const`) if `var` is not of type `T`.
    pub const fn new(var: Variable) -> Self {
        if KindTag::of(&var.kind) as u8 != T::KIND as u8 {
            wrong_type(var.name, T::KIND.name());
        }
        Handle {
            var,
            ty: PhantomData,
        }
    }

    /// The handles on the variables `vars`, each checked as [`Handle::new`] does.
    pub const fn array<const N: usize>(vars: [Variable; N]) -> [Self; N] {
        let mut out = [Handle {
            var: crate::declare::PLACEHOLDER,
            ty: PhantomData,
        }; N];
        let mut i = 0;
        while i < N {
            out[i] = Self::new(vars[i]);
            i += 1;
        }
        out
    }

    /// The variables of `handles`, in order (for a variable table).
    pub const fn variables<const N: usize>(handles: &[Self; N]) -> [Variable; N] {
        let mut out = [crate::declare::PLACEHOLDER; N];
        let mut i = 0;
        while i < N {
            out[i] = handles[i].var;
            i += 1;
        }
        out
    }

    /// The variable, in a `const` (elsewhere the handle derefs to it).
    pub const fn variable(&self) -> &Variable {
        &self.var
    }

    /// The value reference, in a `const` (elsewhere `handle.vr`).
    pub const fn vr(&self) -> u32 {
        self.var.vr
    }

    /// The slot of the variable in the typed arrays of [`Values`].
    #[inline(always)]
    fn index(self) -> usize {
        self.var.vr as usize
    }
}

/// Panics with "variable 'name' is not a T" (at compile time in a `const`).
#[cold]
const fn wrong_type(name: &str, ty: &str) -> ! {
    let mut buf = [0u8; 256];
    let n = crate::declare::join(&mut buf, &["variable '", name, "' is not a ", ty]);
    let (msg, _) = buf.split_at(n);
    match core::str::from_utf8(msg) {
        Ok(msg) => panic!("{}", msg),
        Err(_) => panic!("a handle's variable is not of its type"),
    }
}

impl<T: ValueType> Clone for Handle<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T: ValueType> Copy for Handle<T> {}

impl<T: ValueType> PartialEq for Handle<T> {
    fn eq(&self, other: &Self) -> bool {
        self.var == other.var
    }
}

impl<T: ValueType> fmt::Debug for Handle<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}({:?}, vr {})",
            T::KIND.name(),
            self.var.name,
            self.var.vr
        )
    }
}

impl<T: ValueType> Deref for Handle<T> {
    type Target = Variable;

    fn deref(&self) -> &Variable {
        &self.var
    }
}
