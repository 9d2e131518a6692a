//! The excitation of a hybrid run: the interpolation of the `srths-record` crate, shared with
//! the ground-motion FMU (docs/model.md sections 5 to 7).

pub use srths_record::excitation::*;
