// The C-ABI test case of srths_damper: what the generic checks (tests/abi/src/checks.rs) need to
// know beyond its model description. Included by build.rs into srths_abi_tests::cases for
// every FMU of fmus.toml (tests/damper.rs, cross.rs and rss.rs run it).
Case {
    fmu: "damper",
    positive_parameters: &["actuator.b0", "actuator.a1", "actuator.a0"],
    // A 2 mm displacement command at 2 Hz.
    inputs: &[("u", 0.002, 2.0)],
    steps: 1024,
}
