//! The importer's error type and the FMI status codes.

use std::fmt;
use std::path::PathBuf;

use srths_fmi_sys as sys;

/// `fmi2Status`, the return code of most FMI 2.0 functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// fmi2OK.
    Ok,
    /// fmi2Warning: the call succeeded, something is worth a look.
    Warning,
    /// fmi2Discard: the call's result is not usable (e.g. a step the FMU could not finish).
    Discard,
    /// fmi2Error: the call failed; the instance may still be reset or freed.
    Error,
    /// fmi2Fatal, or a code outside the standard's: the FMU may not be called again.
    Fatal,
    /// fmi2Pending: an asynchronous step is still running.
    Pending,
}

impl Status {
    /// Decodes a C status; an out-of-range code is treated as `Fatal` (the FMU broke the ABI).
    pub fn from_raw(raw: i32) -> Status {
        match raw {
            sys::fmi2OK => Status::Ok,
            sys::fmi2Warning => Status::Warning,
            sys::fmi2Discard => Status::Discard,
            sys::fmi2Error => Status::Error,
            sys::fmi2Pending => Status::Pending,
            _ => Status::Fatal,
        }
    }

    /// The C name of the status, as in the FMI standard.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Messages the FMU logged during a failed call (oldest first), for error reports.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoggedMessages(pub Vec<String>);

impl fmt::Display for LoggedMessages {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            f.write_str("the FMU logged no message")
        } else {
            write!(f, "FMU log: {}", self.0.join(" | "))
        }
    }
}

/// Everything that can go wrong while importing or running an FMU. Every variant names the FMU
/// (its file) or the instance, so that a campaign's error report is self-explanatory.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// Reading or unpacking the FMU's files failed (the I/O error is the `source`, not repeated
    /// in the message: `{:#}` of an `anyhow::Error` prints the chain once).
    #[error("FMU {fmu}: {context}")]
    Io {
        /// The FMU (its file).
        fmu: String,
        /// What was being done.
        context: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a readable zip archive (the zip error is the `source`).
    #[error("FMU {fmu}: not a valid FMU archive")]
    Archive {
        /// The FMU (its file).
        fmu: String,
        /// The zip error.
        #[source]
        source: zip::result::ZipError,
    },
    /// The archive breaks a rule for untrusted archives: an entry that is not a regular file or
    /// folder, a path outside the unpack folder, a cap exceeded (see `docs/security.md`).
    #[error("FMU {fmu}: {message}")]
    Refused {
        /// The FMU (its file).
        fmu: String,
        /// What is refused, naming the entry.
        message: String,
    },
    /// `modelDescription.xml` is missing, malformed or breaks an FMI 2.0 rule.
    #[error("FMU {fmu}: modelDescription.xml: {message}")]
    ModelDescription {
        /// The FMU (its file).
        fmu: String,
        /// What is wrong.
        message: String,
    },
    /// The model description's `fmiVersion` is not 2.0.
    #[error("FMU {fmu}: fmiVersion is \"{found}\"; this importer supports FMI 2.0 only")]
    UnsupportedVersion {
        /// The FMU (its file).
        fmu: String,
        /// The `fmiVersion` found.
        found: String,
    },
    /// The FMU is not a Co-Simulation FMU (Model Exchange only).
    #[error(
        "FMU {fmu}: modelDescription.xml has no <CoSimulation> element; this importer supports \
         FMI 2.0 Co-Simulation FMUs only"
    )]
    NotCoSimulation {
        /// The FMU (its file).
        fmu: String,
    },
    /// The archive has no shared library for the running platform.
    #[error("FMU {fmu}: no binary for this platform: {path} does not exist")]
    MissingBinary {
        /// The FMU (its file).
        fmu: String,
        /// The path looked for, `binaries/<platform>/<modelIdentifier>.so`.
        path: PathBuf,
    },
    /// The dynamic loader refused the shared library.
    #[error("FMU {fmu}: cannot load {path}: {message}")]
    Load {
        /// The FMU (its file).
        fmu: String,
        /// The shared library.
        path: PathBuf,
        /// The loader's message.
        message: String,
    },
    /// The shared library lacks an FMI 2.0 Co-Simulation function.
    #[error("FMU {fmu}: symbol {symbol} missing in {path}")]
    MissingSymbol {
        /// The FMU (its file).
        fmu: String,
        /// The missing C symbol (`fmi2DoStep`, ...).
        symbol: &'static str,
        /// The shared library.
        path: PathBuf,
    },
    /// A variable name that is not in the model description.
    #[error("FMU {fmu}: no variable named \"{name}\"")]
    UnknownVariable {
        /// The FMU (its file).
        fmu: String,
        /// The name asked for.
        name: String,
    },
    /// A variable used with another type than the one it is declared with.
    #[error("FMU {fmu}: variable \"{name}\" is of type {found}, not {expected}")]
    WrongType {
        /// The FMU (its file).
        fmu: String,
        /// The variable.
        name: String,
        /// The type the caller asked for (`Real`, `Integer`, ...).
        expected: &'static str,
        /// The declared type.
        found: &'static str,
    },
    /// The FMU needs something this importer does not do.
    #[error("FMU {fmu}: {reason}")]
    Unsupported {
        /// The FMU (its file).
        fmu: String,
        /// What is not supported.
        reason: String,
    },
    /// fmi2Instantiate returned no instance.
    #[error("FMU {fmu}: fmi2Instantiate of instance \"{instance}\" failed; {messages}")]
    Instantiate {
        /// The FMU (its file).
        fmu: String,
        /// The instance name passed.
        instance: String,
        /// What the FMU logged during the call.
        messages: LoggedMessages,
    },
    /// An FMI call returned fmi2Discard, fmi2Error, fmi2Fatal or fmi2Pending (see the status
    /// policy in [`super::instance`]).
    #[error("instance \"{instance}\": {function} returned {status}; {messages}")]
    Call {
        /// The instance name.
        instance: String,
        /// The FMI function called.
        function: &'static str,
        /// The status it returned.
        status: Status,
        /// What the FMU logged during the call.
        messages: LoggedMessages,
    },
    /// The caller's arguments were rejected before the FMU was called (e.g. slices of
    /// different lengths, a string with a NUL byte).
    #[error("instance \"{instance}\": {function}: {message}")]
    Argument {
        /// The instance name.
        instance: String,
        /// The FMI function called.
        function: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A call the FMI 2.0 CS state machine forbids in the instance's state (e.g. fmi2DoStep
    /// before fmi2ExitInitializationMode): refused without calling the FMU.
    #[error(
        "instance \"{instance}\": {function} is not allowed in state {state} (FMI 2.0 CS allows \
         it in: {allowed}); the FMU was not called",
        function = call.name(),
        allowed = call.allowed_states()
    )]
    CallOrder {
        /// The instance name.
        instance: String,
        /// The FMI function that was not called.
        call: crate::state::Call,
        /// The state the instance is in.
        state: crate::state::InstanceState,
    },
    /// A call after an earlier one returned fmi2Fatal: refused without calling the FMU.
    #[error(
        "instance \"{instance}\": cannot call {function}: an earlier call returned fmi2Fatal, the \
         FMU may not be called again"
    )]
    AfterFatal {
        /// The instance name.
        instance: String,
        /// The FMI function that was not called.
        function: &'static str,
    },
}

impl From<srths_fmi_schema::fmi2::Error> for ImportError {
    /// The schema's validation and look-up errors, as the importer's variants with the same text.
    fn from(e: srths_fmi_schema::fmi2::Error) -> Self {
        use srths_fmi_schema::fmi2::Error as E;
        match e {
            E::Invalid { fmu, message } => ImportError::ModelDescription { fmu, message },
            E::UnsupportedVersion { fmu, found } => ImportError::UnsupportedVersion { fmu, found },
            E::NotCoSimulation { fmu } => ImportError::NotCoSimulation { fmu },
            E::UnknownVariable { fmu, name } => ImportError::UnknownVariable { fmu, name },
            E::WrongType {
                fmu,
                name,
                expected,
                found,
            } => ImportError::WrongType {
                fmu,
                name,
                expected,
                found,
            },
        }
    }
}
