//! C-ABI tests of the actuator + MR damper FMU (`libsrths_damper.so`), loaded with dlopen.

use srths_abi_tests::checks::Case;

pub const CASE: Case = Case {
    fmu: "damper",
    positive_parameters: &["actuator.b0", "actuator.a1", "actuator.a0"],
    // A 2 mm displacement command at 2 Hz.
    inputs: &[("u", 0.002, 2.0)],
    steps: 1024,
};

srths_abi_tests::abi_checks!(CASE);
