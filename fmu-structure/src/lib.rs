//! The numerical substructure: the 3-story, 2-bay steel moment frame (docs/model.md section 2).
//!
//! - [`StructureParams`]: geometry, mass, damping ratio and section constants (SI units).
//! - [`FrameMatrices`]: the condensed M, K, classical modal C and the modes.
//! - [`Structure`]: the state and its RK4 integration under ground acceleration and damper force.

pub mod frame;
pub mod params;
pub mod structure;

pub use frame::FrameMatrices;
pub use params::StructureParams;
pub use structure::Structure;

/// The FMI 2.0 Co-Simulation model of the structure (variable table and Model impl).
pub mod fmu;
