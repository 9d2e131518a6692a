//! C-ABI tests of the structure FMU (`libsrths_structure.so`), loaded with dlopen like any
//! FMI host loads it. The checks are generic (see `srths_abi_tests::checks`).

use srths_abi_tests::checks::{self, Case};
use srths_abi_tests::{Instance, VarType};

pub const CASE: Case = Case {
    fmu: "structure",
    positive_parameters: &["L_b", "L_c", "m", "zeta"],
    // 2 m/s^2 ground acceleration at 1.5 Hz and a 200 N damper force at 4 Hz.
    inputs: &[("a_g", 2.0, 1.5), ("f", 200.0, 4.0)],
    steps: 1024,
};

srths_abi_tests::abi_checks!(CASE);

#[test]
fn no_string_variables_and_get_string_rejects_a_real() {
    let f = CASE.fmu();
    assert!(f.md.variables.iter().all(|v| v.ty != Some(VarType::String)));
    let inst = Instance::new(f);
    checks::initialize(&inst, &[]);
    inst.take_log();
    checks::get_string_rejects_a_real(&inst, inst.vr("x[1]"), "x[1]");
}
