//! Instantiate/free cycles keep the resident memory flat. Alone in its test binary, so no
//! other test allocates while VmRSS is measured.

use srths_abi_tests::cases::CASES;
use srths_abi_tests::checks::{self, Case};

const CYCLES: usize = 10_000;
/// Allowed VmRSS growth over the cycles after the warm-up (bytes).
const BOUND: u64 = 2 << 20;

/// Each registered FMU's case (srths_abi_tests::cases), one step per instance.
fn cases() -> impl Iterator<Item = Case> {
    CASES.iter().map(|case| Case { steps: 1, ..*case })
}

#[test]
fn instantiate_free_cycles_keep_resident_memory_flat() {
    for case in cases() {
        let (before, after) = checks::instantiate_free_cycles(&case, 500, CYCLES);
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
