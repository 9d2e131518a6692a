// The C-ABI test case of srths_ground_motion: what the generic checks (tests/abi/src/checks.rs) need to
// know beyond its model description. Included by build.rs into srths_abi_tests::cases for
// every FMU of fmus.toml (tests/ground_motion.rs, cross.rs and rss.rs run it).
Case {
    fmu: "ground_motion",
    positive_parameters: &[],
    inputs: &[],
    // 0.25 s of El Centro.
    steps: 1024,
}
