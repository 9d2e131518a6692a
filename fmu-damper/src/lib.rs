//! The virtual physical substructure of the hybrid model: a servo-hydraulic actuator in series
//! with a magnetorheological damper and a noisy load cell (docs/model.md section 3). Plain Rust,
//! usable without the FMI layer; SI units throughout.
//!
//! - [`actuator`]: G(s) = b0 / (s^2 + a1 s + a0) from command to piston displacement.
//! - [`params`]: [`DamperParams`] and the paper's constants converted to SI once.
//! - [`dahl`]: the viscous + Dahl force and Dahl state rate, driven by a given velocity.
//! - [`voltage`]: the bang-bang voltage rule.
//! - [`noise`]: the seeded load-cell noise.
//! - [`damper`]: [`Damper`], the stepped substructure the FMU wraps.

pub mod actuator;
pub mod dahl;
pub mod damper;
pub mod noise;
pub mod params;
pub mod voltage;

pub use damper::Damper;
pub use params::DamperParams;

/// The FMI 2.0 Co-Simulation model of the damper (variable table and Model impl).
pub mod fmu;
