//! A generic FMI 2.0 Co-Simulation FMU importer (the srths master uses it as `srths::importer`).
//!
//! Works for any FMI 2.0 CS FMU with a binary for the running platform: [`Fmu::open`] unpacks the
//! archive into a temporary folder, checks `modelDescription.xml` ([`ModelDescription`]) and loads
//! `binaries/<platform>/<modelIdentifier>.so`; [`UnpackedFmu`] unpacks once for several loads
//! (parallel workers). The archive is untrusted: regular files only, within the caps of
//! [`ArchiveLimits`], the binary's ELF header checked before dlopen (`docs/security.md`).
//! [`Fmu::instantiate`] makes an [`Instance`] with the safe life cycle (setup, initialization, get/set, do_step, terminate, reset, FMU states).
//! Variables are always resolved by name (`real_ref`, `integer_ref`, ...): no value reference is
//! assumed anywhere.
//!
//! Call order: each instance tracks its FMI 2.0 CS state ([`InstanceState`]) and refuses, with
//! [`ImportError::CallOrder`] and without calling the FMU, a call the standard forbids in it; the
//! table of allowed calls is [`Call`]. Call trace: `SRTHS_FMI_TRACE=1` ([`TRACE_VAR`]) writes
//! every FMI call with its arguments, status and the state after it to stderr, or the `log`
//! target [`TRACE_TARGET`] at level trace; off by default.
//!
//! Logging: the FMU's messages go through the `log` facade, target `srths::fmu` (the binary
//! chooses the backend, e.g. env_logger); the last messages of each instance also end up in the
//! errors of failing calls. Status policy: see [`instance`].

#![deny(missing_docs)]

mod archive;
mod elf;
mod error;
mod ffi;
mod fmu;
pub mod instance;
mod library;
mod logger;
mod state;
mod trace;

pub use archive::unpack;
pub use archive::{ArchiveLimits, MAX_ENTRIES, MAX_MODEL_DESCRIPTION_BYTES, MAX_UNPACKED_BYTES};
pub use error::{ImportError, LoggedMessages, Status};
pub use fmu::{Fmu, UnpackedFmu};
pub use instance::{FmuState, Instance, StatusKind};
pub use logger::{LOG_TARGET, LogSink, srths_fmi2_logger};
/// The model-description types are the schema crate's (`srths-fmi-schema`), shared with the
/// exporter and the ABI test host.
pub use srths_fmi_schema::fmi2::{
    BaseUnit, Capabilities, Causality, CoSimulation, DefaultExperiment, Initial, LogCategory,
    ModelDescription, ModelStructure, NamingConvention, Unit, Unknown, ValueReference, Variability,
    Variable, VariableType,
};
pub use state::{Call, InstanceState};
pub use trace::{TRACE_TARGET, TRACE_VAR};
