//! FMI 2.0 Co-Simulation model descriptions.
//!
//! - [`xml`]: the document as serde types, both directions; every attribute keeps its text, so a
//!   bad value reaches the validation pass instead of failing deserialisation anonymously.
//! - [`xml::FmiModelDescription::validate`]: the rules of FMI 2.0 section 2.2 a host relies on,
//!   giving the checked [`ModelDescription`] or an [`Error`] naming the FMU, the element, the
//!   attribute and the text at fault.
//! - [`ModelDescription::check_fmi_rules`]: the stricter rules an exporter must meet (allowed
//!   causality/variability/initial combinations, complete ModelStructure lists), which the ABI
//!   tests apply to srths's own FMUs; an importer does not refuse third-party FMUs for them.

use std::fmt;
use std::str::FromStr;

mod error;
mod model;
mod rules;
mod validate;
mod value;
pub mod xml;

pub use error::Error;
pub use model::{
    BaseType, BaseUnit, Capabilities, CoSimulation, DefaultExperiment, LogCategory,
    ModelDescription, ModelStructure, Unit, Unknown, ValueReference, Variable, VariableType,
};
pub use value::{IndexList, Lexical, Value};

/// Declares a fieldless enum of an XML attribute with its spellings, `FromStr` and `Display`.
macro_rules! attribute_enum {
    (
        $(#[$meta:meta])*
        $name:ident { $($(#[$vmeta:meta])* $variant:ident = $text:literal,)* }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[$vmeta])* $variant,)*
        }

        impl $name {
            /// The spelling in the model description.
            pub fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)*
                }
            }
        }

        impl FromStr for $name {
            type Err = ();
            fn from_str(s: &str) -> Result<Self, ()> {
                match s {
                    $($text => Ok($name::$variant),)*
                    _ => Err(()),
                }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

attribute_enum! {
    /// FMI 2.0 `causality` of a variable.
    #[derive(Default)]
    Causality {
        /// `parameter`: set by the environment before initialisation.
        Parameter = "parameter",
        /// `calculatedParameter`: computed by the FMU from the parameters.
        CalculatedParameter = "calculatedParameter",
        /// `input`: set by the environment at communication points.
        Input = "input",
        /// `output`: computed by the FMU, may be read by the environment.
        Output = "output",
        /// `local` (the default): internal, readable for inspection only.
        #[default]
        Local = "local",
        /// `independent`: the independent variable (time).
        Independent = "independent",
    }
}

attribute_enum! {
    /// FMI 2.0 `variability` of a variable.
    #[derive(Default)]
    Variability {
        /// `constant`: never changes.
        Constant = "constant",
        /// `fixed`: fixed after initialisation.
        Fixed = "fixed",
        /// `tunable`: may change between steps, by the environment.
        Tunable = "tunable",
        /// `discrete`: changes only at events / communication points.
        Discrete = "discrete",
        /// `continuous` (the default): only Real variables.
        #[default]
        Continuous = "continuous",
    }
}

attribute_enum! {
    /// FMI 2.0 `initial` attribute: how the start value is used.
    Initial {
        /// `exact`: initialised with the start value.
        Exact = "exact",
        /// `approx`: the start value is an iteration start.
        Approx = "approx",
        /// `calculated`: computed by the FMU during initialisation.
        Calculated = "calculated",
    }
}

attribute_enum! {
    /// `variableNamingConvention`: how variable names are formed.
    #[derive(Default)]
    NamingConvention {
        /// `flat` (the default): a name is any string.
        #[default]
        Flat = "flat",
        /// `structured`: names follow the FMI 2.0 structured-name grammar (`a.b[1]`).
        Structured = "structured",
    }
}

#[cfg(test)]
mod tests;
