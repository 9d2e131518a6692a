//! C-ABI tests of the MPC controller FMU (`libsrths_controller.so`), loaded with dlopen.

use srths_abi_tests::checks::Case;

const CASE: Case = srths_abi_tests::cases::CONTROLLER;

srths_abi_tests::abi_checks!(CASE);
