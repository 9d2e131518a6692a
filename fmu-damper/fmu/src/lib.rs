//! The C exports of the damper FMU (modelIdentifier `srths_damper`).
srths_fmi::export_fmu!(fmu_damper::fmu::DamperFmu);
