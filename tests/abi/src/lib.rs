//! The ABI test host of srths: loads a built FMU binary with `dlopen`/`dlsym` exactly as any
//! FMI 2.0 host does (all 34 functions by name), logs through a real variadic C logger
//! (the importer's `fmi-import/csrc/logger.c`, formatting with vsnprintf), reads the committed model description
//! for the GUID and the value references (by name), and offers generic checks ([`checks`])
//! that each FMU's test file runs with a few lines.

pub mod cases;
pub mod checks;
pub mod description;
pub mod ffi;
pub mod fmu;
pub mod logger;

pub use description::{BaseType, Causality, HostLookups, ModelDescription, Variable};
pub use ffi::{CallbackFunctions, Component, FmuState, Library};
pub use fmu::{FMUS, Fmu, Instance, Options, exported_symbols, fmu, workspace_root};
pub use logger::{LogEnv, LogRecord, abi_host_fmi2_logger, assert_escaped, assert_one_error};

/// Resident set size of this process in bytes (VmRSS of /proc/self/status).
pub fn resident_bytes() -> u64 {
    let s = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let line = s
        .lines()
        .find(|l| l.starts_with("VmRSS:"))
        .expect("VmRSS line");
    let kb: u64 = line
        .split_whitespace()
        .nth(1)
        .and_then(|x| x.parse().ok())
        .expect("VmRSS in kB");
    kb * 1024
}
