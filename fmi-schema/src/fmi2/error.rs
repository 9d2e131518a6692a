//! What the validation pass and the by-name look-ups refuse. Every variant names the FMU.

use std::fmt;

/// A model description that cannot be used, or a look-up that fails. The `Display` text is the
/// one the importer reports (`FMU <fmu>: modelDescription.xml: <message>`, ...).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Error {
    /// `modelDescription.xml` is malformed or breaks an FMI 2.0 rule; the message names the
    /// element, the attribute and the text at fault.
    Invalid {
        /// The FMU (its file, or what the caller named it).
        fmu: String,
        /// What is wrong.
        message: String,
    },
    /// `fmiVersion` is not 2.0.
    UnsupportedVersion {
        /// The FMU.
        fmu: String,
        /// The `fmiVersion` found.
        found: String,
    },
    /// There is no `<CoSimulation>` element (a Model Exchange only FMU).
    NotCoSimulation {
        /// The FMU.
        fmu: String,
    },
    /// A variable name that is not in the model description.
    UnknownVariable {
        /// The FMU.
        fmu: String,
        /// The name asked for.
        name: String,
    },
    /// A variable used with another type than the one it is declared with.
    WrongType {
        /// The FMU.
        fmu: String,
        /// The variable.
        name: String,
        /// The type asked for (`Real`, `Integer`, ...).
        expected: &'static str,
        /// The declared type.
        found: &'static str,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Invalid { fmu, message } => {
                write!(f, "FMU {fmu}: modelDescription.xml: {message}")
            }
            Error::UnsupportedVersion { fmu, found } => write!(
                f,
                "FMU {fmu}: fmiVersion is \"{found}\"; this importer supports FMI 2.0 only"
            ),
            Error::NotCoSimulation { fmu } => write!(
                f,
                "FMU {fmu}: modelDescription.xml has no <CoSimulation> element; this importer \
                 supports FMI 2.0 Co-Simulation FMUs only"
            ),
            Error::UnknownVariable { fmu, name } => {
                write!(f, "FMU {fmu}: no variable named \"{name}\"")
            }
            Error::WrongType {
                fmu,
                name,
                expected,
                found,
            } => write!(
                f,
                "FMU {fmu}: variable \"{name}\" is of type {found}, not {expected}"
            ),
        }
    }
}

impl std::error::Error for Error {}
