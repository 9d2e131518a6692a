//! Across FMUs: a state serialised by one FMU is rejected by every other one.

use srths_abi_tests::cases::CASES;
use srths_abi_tests::checks::{Case, foreign_fmu_state_is_rejected};

/// Each registered FMU's case (srths_abi_tests::cases), 8 steps before the state is taken.
fn cases() -> Vec<Case> {
    CASES
        .iter()
        .map(|case| Case { steps: 8, ..*case })
        .collect()
}

#[test]
fn a_state_of_another_fmu_is_rejected() {
    let cases = cases();
    for a in &cases {
        for b in cases.iter().filter(|b| b.fmu != a.fmu) {
            foreign_fmu_state_is_rejected(a, b);
        }
    }
}
