//! The C exports of the ground-motion FMU (modelIdentifier `srths_ground_motion`).
srths_fmi::export_fmu!(fmu_ground_motion::fmu::GroundMotionFmu);
