// The C-ABI test case of srths_structure: what the generic checks (tests/abi/src/checks.rs) need to
// know beyond its model description. Included by build.rs into srths_abi_tests::cases for
// every FMU of fmus.toml (tests/structure.rs, cross.rs and rss.rs run it).
Case {
    fmu: "structure",
    positive_parameters: &["L_b", "L_c", "m", "zeta"],
    // 2 m/s^2 ground acceleration at 1.5 Hz and a 200 N damper force at 4 Hz.
    inputs: &[("a_g", 2.0, 1.5), ("f", 200.0, 4.0)],
    steps: 1024,
}
