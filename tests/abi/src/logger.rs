//! The host's logger: the importer's C shim (`srths_fmi_import::srths_fmi2_logger`, from
//! `fmi-import/csrc/logger.c`) formats each message with vsnprintf and hands the format string
//! as received and the formatted text to [`LogEnv`]'s sink, which records them per
//! componentEnvironment.

use std::ffi::{CStr, c_char, c_int, c_void};
use std::sync::Mutex;

use crate::ffi::Status;

/// The variadic fmi2CallbackLogger of the test host: the importer's C shim. Its
/// componentEnvironment must be a [`LogEnv`].
pub use srths_fmi_import::srths_fmi2_logger as abi_host_fmi2_logger;

/// One message the FMU passed to the logger.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogRecord {
    /// The instanceName argument, verbatim.
    pub instance: String,
    /// The status argument.
    pub status: Status,
    /// The category argument.
    pub category: String,
    /// The message argument as received (a printf format); `None` if it was NULL.
    pub format: Option<String>,
    /// What vsnprintf made of it; `None` if it was NULL or not a valid format.
    pub text: Option<String>,
}

impl LogRecord {
    /// The formatted text, or an empty string.
    pub fn text(&self) -> &str {
        self.text.as_deref().unwrap_or("")
    }
}

/// The componentEnvironment of one instance: the sink the C shim calls (first member, as
/// the shim expects) and the records collected so far.
#[repr(C)]
pub struct LogEnv {
    sink: srths_fmi_import::LogSink,
    records: Mutex<Vec<LogRecord>>,
}

fn lossy(p: *const c_char) -> Option<String> {
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

extern "C" fn sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    formatted: *const c_char,
) {
    let env = unsafe { &*(env as *const LogEnv) };
    let record = LogRecord {
        instance: lossy(instance).unwrap_or_else(|| "<NULL>".into()),
        status,
        category: lossy(category).unwrap_or_else(|| "<NULL>".into()),
        format: lossy(format),
        text: lossy(formatted),
    };
    if let Ok(mut r) = env.records.lock() {
        r.push(record);
    }
}

impl LogEnv {
    /// A new, empty environment (boxed: its address is handed to the FMU).
    pub fn new() -> Box<LogEnv> {
        Box::new(LogEnv {
            sink,
            records: Mutex::new(Vec::new()),
        })
    }

    /// The pointer to pass as componentEnvironment.
    pub fn as_env_ptr(&self) -> *mut c_void {
        self as *const LogEnv as *mut c_void
    }

    /// Takes the records collected so far.
    pub fn take(&self) -> Vec<LogRecord> {
        std::mem::take(&mut *self.records.lock().expect("log lock"))
    }
}

/// Asserts that `log` holds exactly one error record (status fmi2Error, category
/// logStatusError) and that its text contains every one of `needles`; returns its text.
pub fn assert_one_error(log: &[LogRecord], needles: &[&str]) -> String {
    let errors: Vec<&LogRecord> = log.iter().filter(|r| r.status != 0).collect();
    assert_eq!(
        errors.len(),
        1,
        "expected exactly one error message, got {log:#?}"
    );
    let e = errors[0];
    assert_eq!(e.status, crate::ffi::ERROR, "{e:?}");
    assert_eq!(e.category, "logStatusError", "{e:?}");
    for n in needles {
        assert!(e.text().contains(n), "message {:?} lacks {n:?}", e.text());
    }
    e.text().to_owned()
}

/// Every record: the format has only `%%` escapes and vsnprintf gives back the text with
/// single `%`.
pub fn assert_escaped(log: &[LogRecord]) {
    for r in log {
        let format = r.format.as_deref().expect("a message");
        let mut rest = format;
        while let Some(i) = rest.find('%') {
            assert!(rest[i..].starts_with("%%"), "unescaped % in {format:?}");
            rest = &rest[i + 2..];
        }
        assert_eq!(
            r.text.as_deref(),
            Some(format.replace("%%", "%").as_str()),
            "{r:?}"
        );
    }
}
