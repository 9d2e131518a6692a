//! Ground-motion records as read from disk: the reader of the `srths-record` crate, shared with
//! the ground-motion FMU.

pub use srths_record::record::*;
