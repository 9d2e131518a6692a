//! C-ABI tests of the actuator + MR damper FMU (`libsrths_damper.so`), loaded with dlopen.

use srths_abi_tests::checks::Case;

const CASE: Case = srths_abi_tests::cases::DAMPER;

srths_abi_tests::abi_checks!(CASE);
