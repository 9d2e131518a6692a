//! The C exports of the structure FMU (modelIdentifier `srths_structure`).
srths_fmi::export_fmu!(fmu_structure::fmu::StructureFmu);
