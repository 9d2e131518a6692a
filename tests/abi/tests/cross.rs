//! Across FMUs: a state serialised by one FMU is rejected by every other one.

use srths_abi_tests::checks::{Case, assert_one_case_per_fmu, foreign_fmu_state_is_rejected};

const FMUS: &[Case] = &[
    Case {
        fmu: "structure",
        positive_parameters: &[],
        inputs: &[("a_g", 2.0, 1.5)],
        steps: 8,
    },
    Case {
        fmu: "damper",
        positive_parameters: &[],
        inputs: &[("u", 0.002, 2.0)],
        steps: 8,
    },
    Case {
        fmu: "controller",
        positive_parameters: &[],
        inputs: &[("x_ref", 0.002, 1.5)],
        steps: 8,
    },
    Case {
        fmu: "ground_motion",
        positive_parameters: &[],
        inputs: &[],
        steps: 8,
    },
];

#[test]
fn a_state_of_another_fmu_is_rejected() {
    assert_one_case_per_fmu("cross.rs", FMUS);
    for a in FMUS {
        for b in FMUS.iter().filter(|b| b.fmu != a.fmu) {
            foreign_fmu_state_is_rejected(a, b);
        }
    }
}
