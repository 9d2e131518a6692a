//! The ground motion of the hybrid model as a unit of its own: a record played as a_g (m/s^2)
//! with the master's reader and interpolation (crate `srths-record`), so that the FMU's samples
//! equal the master's excitation bit for bit. Plain Rust around [`srths_record`]; the FMI
//! variable table and the [`Model`](srths_fmi::Model) implementation are in [`fmu`], the C
//! exports in the thin `fmu-ground-motion/fmu` crate.

#![deny(missing_docs)]

/// The FMI 2.0 Co-Simulation model of the ground motion (variable table and Model impl).
pub mod fmu;
