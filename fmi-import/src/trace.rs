//! The optional FMI call trace: every call of an instance into the FMU, with its arguments, the
//! status it returned and the instance state after it.
//!
//! Off by default. `SRTHS_FMI_TRACE=1` in the environment writes the trace to stderr; otherwise it
//! goes to the `log` target [`TRACE_TARGET`] at level trace when that target is enabled (e.g.
//! `RUST_LOG=srths::fmi_trace=trace`). Both are read once per instance, in
//! `Fmu::instantiate`: when off, a call costs one predictable branch and formats nothing.

use std::fmt;

use crate::error::Status;
use crate::state::{Call, InstanceState};

/// The environment variable that sends the call trace to stderr when set to `1`.
pub const TRACE_VAR: &str = "SRTHS_FMI_TRACE";

/// The `log` target of the call trace (level trace).
pub const TRACE_TARGET: &str = "srths::fmi_trace";

/// Where an instance's calls are traced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Trace {
    Off,
    Stderr,
    Log,
}

impl Trace {
    /// The destination chosen by the environment ([`TRACE_VAR`]) and the logger ([`TRACE_TARGET`]).
    pub(crate) fn from_environment() -> Trace {
        if std::env::var_os(TRACE_VAR).is_some_and(|value| value == "1") {
            Trace::Stderr
        } else if log::log_enabled!(target: TRACE_TARGET, log::Level::Trace) {
            Trace::Log
        } else {
            Trace::Off
        }
    }

    /// Writes one line: `instance "name": fmi2DoStep(arguments) -> fmi2OK, state stepComplete`.
    #[cold]
    #[inline(never)]
    pub(crate) fn emit(
        self,
        instance: &str,
        call: Call,
        arguments: &str,
        status: Status,
        state: InstanceState,
    ) {
        let line = Line {
            instance,
            call,
            arguments,
            status,
            state,
        };
        match self {
            Trace::Off => {}
            Trace::Stderr => eprintln!("srths fmi trace: {line}"),
            Trace::Log => log::trace!(target: TRACE_TARGET, "{line}"),
        }
    }
}

struct Line<'a> {
    instance: &'a str,
    call: Call,
    arguments: &'a str,
    status: Status,
    state: InstanceState,
}

impl fmt::Display for Line<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "instance \"{}\": {}({}) -> {}, state {}",
            self.instance,
            self.call.name(),
            self.arguments,
            self.status,
            self.state
        )
    }
}
