//! C-ABI tests particular to the structure FMU (`libsrths_structure.so`), loaded with dlopen
//! like any FMI host loads it; its generic checks run in generic.rs.

use srths_abi_tests::checks::{self, Case};
use srths_abi_tests::{BaseType, Instance};

const CASE: Case = srths_abi_tests::cases::STRUCTURE;

#[test]
fn no_string_variables_and_get_string_rejects_a_real() {
    let f = CASE.fmu();
    assert!(
        f.md.variables
            .iter()
            .all(|v| v.variable_type.base_type() != BaseType::String)
    );
    let inst = Instance::new(f);
    checks::initialize(&inst, &[]);
    inst.take_log();
    checks::get_string_rejects_a_real(&inst, inst.vr("x[1]"), "x[1]");
}
