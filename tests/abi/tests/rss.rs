//! Instantiate/free cycles keep the resident memory flat. Alone in its test binary, so no
//! other test allocates while VmRSS is measured.

use srths_abi_tests::checks::{self, Case};

const CYCLES: usize = 10_000;
/// Allowed VmRSS growth over the cycles after the warm-up (bytes).
const BOUND: u64 = 2 << 20;

const FMUS: &[Case] = &[
    Case {
        fmu: "structure",
        positive_parameters: &[],
        inputs: &[("a_g", 2.0, 1.5), ("f", 200.0, 4.0)],
        steps: 1,
    },
    Case {
        fmu: "damper",
        positive_parameters: &[],
        inputs: &[("u", 0.002, 2.0)],
        steps: 1,
    },
    Case {
        fmu: "controller",
        positive_parameters: &[],
        inputs: &[("x_ref", 0.002, 1.5), ("x_meas", 0.0018, 1.5)],
        steps: 1,
    },
    Case {
        fmu: "ground_motion",
        positive_parameters: &[],
        inputs: &[],
        steps: 1,
    },
];

#[test]
fn instantiate_free_cycles_keep_resident_memory_flat() {
    checks::assert_one_case_per_fmu("rss.rs", FMUS);
    for case in FMUS {
        let (before, after) = checks::instantiate_free_cycles(case, 500, CYCLES);
        let growth = after as i64 - before as i64;
        println!(
            "{}: VmRSS {before} B after 500 warm-up cycles, {after} B after {CYCLES} more \
             (growth {growth} B, bound {BOUND} B)",
            case.fmu
        );
        assert!(
            growth < BOUND as i64,
            "{}: VmRSS grew by {growth} B",
            case.fmu
        );
    }
}
