//! The FMI 2.0 Co-Simulation export layer of srths.
//!
//! A model declares its variables once with [`variables!`] (typed handles, value references,
//! `depends_on` by name, the table, its compile-time check and the parameter struct's
//! `from_values`) and implements the safe [`Model`] trait (its variable table, initialise, calculate
//! outputs, do a step; its state is serde-serialisable); this crate owns everything else: the
//! instances (their values, checks and model life cycle in the version-neutral [`core`], the FMI
//! 2.0 state machine and its call rules in [`instance`], the FMU-state bytes in
//! [`state_codec`]), the C API with its pointer checks and
//! panic barrier ([`abi`]), and the model description generated from the variable table
//! ([`description`]). A model crate stays a plain Rust library; a thin `cdylib` crate per FMU
//! calls [`export_fmu!`] to emit the 34 C symbols, so the master can link all models at once.
//!
//! A complete minimal model to start a new FMU from (a first-order lag: parameters, an input,
//! outputs, the variable table, the [`Model`] impl, the cdylib with [`export_fmu!`], packaging,
//! a doctest that runs it through [`Instance`], and an fmpy-validated test) is the workspace
//! member `examples/minimal-fmu/` (crate `example-lag`).

#![deny(missing_docs)]
// Every unsafe operation sits in abi::ffi with a contract; each unsafe block says why it holds.
#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

pub mod abi;
pub mod capabilities;
pub mod core;
pub mod declare;
pub mod description;
pub mod instance;
pub mod model;
pub mod resources;
pub mod state_codec;
pub mod units;
pub mod values;
pub mod variable;

pub use description::{guid, model_description};
pub use instance::{FmiError, Instance, Phase, Status};
pub use model::{MAX_INTERNAL_STEPS, Messages, Model, ModelInfo};
pub use values::{Boolean, Handle, Integer, Real, Str, Value, ValueType, Values};
pub use variable::{Causality, Initial, Kind, Range, Variability, Variable};
