//! The tracking controller of the hybrid model (docs/model.md section 4): polynomial extrapolation of
//! the reference, a steady-state Kalman filter with an output-disturbance state, and a
//! model-predictive controller solved as a condensed QP (closed-form fast path; when a constraint
//! is active, a Goldfarb-Idnani active-set method with clarabel as its fallback). Plain Rust,
//! serde-serialisable, no FMI code.
//!
//! - [`params`]: [`ControllerParams`] (SI units) with the nominal design;
//! - [`controller`]: [`Controller`], stepped once per communication step (timing rules there);
//! - [`metrics`]: the benchmark's tracking metrics J1, J2, J3 (from srths-numerics, shared with the
//!   master's QoIs);
//! - building blocks: [`discrete_model`], [`extrapolation`], [`kalman`], [`mpc`], [`qp`].

pub mod controller;
pub mod discrete_model;
pub mod extrapolation;
pub mod kalman;
pub use srths_numerics::metrics;
pub mod mpc;
pub mod params;
pub mod qp;

pub use controller::{ConstrainedSolver, Controller, ControllerState};
pub use metrics::TrackingMetrics;
pub use params::ControllerParams;

/// The FMI 2.0 Co-Simulation model of the controller (variable table and Model impl).
pub mod fmu;
