//! The srths master library.

pub mod importer;
