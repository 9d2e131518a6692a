//! C-ABI tests of the structure FMU (`libsrths_structure.so`), loaded with dlopen like any
//! FMI host loads it. The checks are generic (see `srths_abi_tests::checks`).

use srths_abi_tests::checks::{self, Case};
use srths_abi_tests::{Instance, VarType};

const CASE: Case = Case {
    fmu: "structure",
    positive_parameters: &["L_b", "L_c", "m", "zeta"],
    // 2 m/s^2 ground acceleration at 1.5 Hz and a 200 N damper force at 4 Hz.
    inputs: &[("a_g", 2.0, 1.5), ("f", 200.0, 4.0)],
    steps: 1024,
};

#[test]
fn model_description_obeys_fmi_rules() {
    let md = &CASE.fmu().md;
    md.check_fmi_rules().unwrap();
    assert_eq!(md.model_identifier(), "srths_structure");
}

#[test]
fn life_cycle() {
    checks::life_cycle(&CASE);
}

#[test]
fn exports_exactly_the_34_fmi2_cs_functions() {
    checks::exports_exactly_fmi2_cs(&CASE);
}

#[test]
fn illegal_calls_are_rejected() {
    checks::illegal_calls_are_rejected(&CASE);
}

#[test]
fn unknown_value_references_are_rejected() {
    checks::unknown_value_references_are_rejected(&CASE);
}

#[test]
fn wrong_types_are_rejected() {
    checks::wrong_types_are_rejected(&CASE);
}

#[test]
fn null_pointers_are_rejected() {
    checks::null_pointers_are_rejected(&CASE);
}

#[test]
fn fixed_parameters_cannot_change_after_init() {
    checks::fixed_parameters_cannot_change_after_init(&CASE);
}

#[test]
fn non_finite_values_are_rejected() {
    checks::non_finite_values_are_rejected(&CASE);
}

#[test]
fn out_of_range_parameters_are_rejected() {
    checks::out_of_range_parameters_are_rejected(&CASE);
}

#[test]
fn bad_steps_are_rejected() {
    checks::bad_steps_are_rejected(&CASE);
}

#[test]
fn bad_instantiations_return_null() {
    checks::bad_instantiations_return_null(&CASE);
}

#[test]
fn unsupported_functions_are_errors() {
    checks::unsupported_functions_are_errors(&CASE);
}

#[test]
fn null_callbacks_and_resource_locations_work() {
    checks::null_callbacks_and_resource_locations_work(&CASE);
}

#[test]
fn percent_signs_are_printed_literally() {
    checks::percent_signs_are_printed_literally(&CASE);
}

#[test]
fn debug_logging_honours_categories() {
    checks::debug_logging_honours_categories(&CASE);
}

#[test]
fn state_rollback_is_exact() {
    checks::state_rollback_is_exact(&CASE);
}

#[test]
fn serialized_state_round_trips() {
    checks::serialized_state_round_trips(&CASE);
}

#[test]
fn corrupted_states_are_rejected() {
    checks::corrupted_states_are_rejected(&CASE);
}

#[test]
fn no_string_variables_and_get_string_rejects_a_real() {
    let f = CASE.fmu();
    assert!(f.md.variables.iter().all(|v| v.ty != Some(VarType::String)));
    let inst = Instance::new(f);
    checks::initialize(&inst, &[]);
    inst.take_log();
    checks::get_string_rejects_a_real(&inst, inst.vr("x[1]"), "x[1]");
}

#[test]
fn threads_match_a_serial_run() {
    checks::threads_match_a_serial_run(&CASE);
}

#[test]
fn reset_restores_start_values() {
    checks::reset_restores_start_values(&CASE);
}
