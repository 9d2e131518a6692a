// The C-ABI test case of srths_controller: what the generic checks (tests/abi/src/checks.rs) need to
// know beyond its model description. Included by build.rs into srths_abi_tests::cases for
// every FMU of fmus.toml (tests/controller.rs, cross.rs and rss.rs run it).
Case {
    fmu: "controller",
    positive_parameters: &[
        "control_interval",
        "output_weight",
        "move_weight",
        "stroke_limit",
        "velocity_limit",
        "Td",
        "kalman.process_noise",
        "kalman.measurement_noise",
        "kalman.disturbance_noise",
        "actuator.b0",
        "actuator.a1",
        "actuator.a0",
    ],
    // A 2 mm reference at 1.5 Hz, measured 10 % low.
    inputs: &[("x_ref", 0.002, 1.5), ("x_meas", 0.0018, 1.5)],
    steps: 256,
}
