//! The FMI model-description schema of srths, written once: the exporter (`srths-fmi`) builds a
//! [`fmi2::xml::FmiModelDescription`] from its variable table and serialises it, the importer
//! (`srths-fmi-import`) and the ABI test host (`tests/abi`) deserialise the same type and run the
//! same validation pass, [`fmi2::xml::FmiModelDescription::validate`], which gives the typed,
//! checked [`fmi2::ModelDescription`].
//!
//! Only FMI 2.0 Co-Simulation is described today (`fmi2`); an FMI 3 schema would be a sibling
//! module.

#![deny(missing_docs)]

pub mod fmi2;
