//! The virtual physical substructure of the hybrid model: a servo-hydraulic actuator in series
//! with a magnetorheological damper (MODEL.md section 2). Plain Rust, usable without the FMI layer.

pub mod actuator;
