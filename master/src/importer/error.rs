//! The importer's error type and the FMI status codes.

use std::fmt;
use std::path::PathBuf;

/// `fmi2Status`, the return code of most FMI 2.0 functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
}

impl Status {
    /// Decodes a C status; an out-of-range code is treated as `Fatal` (the FMU broke the ABI).
    pub fn from_raw(raw: i32) -> Status {
        match raw {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            5 => Status::Pending,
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
    #[error("FMU {fmu}: {context}: {source}")]
    Io {
        fmu: String,
        context: String,
        #[source]
        source: std::io::Error,
    },
    #[error("FMU {fmu}: not a valid FMU archive: {source}")]
    Archive {
        fmu: String,
        #[source]
        source: zip::result::ZipError,
    },
    #[error("FMU {fmu}: modelDescription.xml: {message}")]
    ModelDescription { fmu: String, message: String },
    #[error("FMU {fmu}: fmiVersion is \"{found}\"; this importer supports FMI 2.0 only")]
    UnsupportedVersion { fmu: String, found: String },
    #[error(
        "FMU {fmu}: modelDescription.xml has no <CoSimulation> element; this importer supports \
         FMI 2.0 Co-Simulation FMUs only"
    )]
    NotCoSimulation { fmu: String },
    #[error("FMU {fmu}: no binary for this platform: {path} does not exist")]
    MissingBinary { fmu: String, path: PathBuf },
    #[error("FMU {fmu}: cannot load {path}: {message}")]
    Load {
        fmu: String,
        path: PathBuf,
        message: String,
    },
    #[error("FMU {fmu}: symbol {symbol} missing in {path}")]
    MissingSymbol {
        fmu: String,
        symbol: &'static str,
        path: PathBuf,
    },
    #[error("FMU {fmu}: no variable named \"{name}\"")]
    UnknownVariable { fmu: String, name: String },
    #[error("FMU {fmu}: variable \"{name}\" is of type {found}, not {expected}")]
    WrongType {
        fmu: String,
        name: String,
        expected: &'static str,
        found: &'static str,
    },
    #[error("FMU {fmu}: {reason}")]
    Unsupported { fmu: String, reason: String },
    #[error("FMU {fmu}: fmi2Instantiate of instance \"{instance}\" failed; {messages}")]
    Instantiate {
        fmu: String,
        instance: String,
        messages: LoggedMessages,
    },
    #[error("instance \"{instance}\": {function} returned {status}; {messages}")]
    Call {
        instance: String,
        function: &'static str,
        status: Status,
        messages: LoggedMessages,
    },
    #[error("instance \"{instance}\": {function}: {message}")]
    Argument {
        instance: String,
        function: &'static str,
        message: String,
    },
    #[error(
        "instance \"{instance}\": cannot call {function}: an earlier call returned fmi2Fatal, the \
         FMU may not be called again"
    )]
    AfterFatal {
        instance: String,
        function: &'static str,
    },
}
