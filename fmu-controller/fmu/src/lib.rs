//! The C exports of the controller FMU (modelIdentifier `srths_controller`).
srths_fmi::export_fmu!(fmu_controller::fmu::ControllerFmu);
