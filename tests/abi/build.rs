//! Generates, from the registry `fmus.toml`, `$OUT_DIR/fmus.rs` (the FMUs under test),
//! `$OUT_DIR/cases.rs` (their test cases, from each entry's `[fmu.abi]` table) and
//! `$OUT_DIR/generic_tests.rs` (a module of generic checks per FMU, run by tests/generic.rs).

fn main() {
    // Each registered FMU's case, from the `[fmu.abi]` table of its entry, and one test module
    // per FMU running the generic checks (tests/generic.rs).
    let fmus = srths_registry::load_in_build_script();
    let mut names = Vec::new();
    let mut code = String::from("use crate::checks::Case;\n\n");
    let mut tests = String::new();
    for fmu in &fmus {
        let name = fmu.name();
        let abi = &fmu.abi;
        let constant = name.to_uppercase();
        let inputs: Vec<String> = abi
            .inputs
            .iter()
            .map(|i| format!("({:?}, {:?}, {:?})", i.name, i.amplitude, i.frequency))
            .collect();
        code += &format!(
            "/// The case of {id} (its `[fmu.abi]` in fmus.toml).\n\
             pub const {constant}: Case = Case {{\n    fmu: {name:?},\n    \
             positive_parameters: &{positive:?},\n    inputs: &[{inputs}],\n    \
             steps: {steps},\n}};\n",
            id = fmu.model_identifier,
            positive = abi.positive_parameters,
            inputs = inputs.join(", "),
            steps = abi.steps,
        );
        // An FMU without inputs runs the checks that need none.
        let checks = if abi.inputs.is_empty() {
            "@without_inputs "
        } else {
            ""
        };
        tests += &format!(
            "/// The generic C-ABI checks of {id}.\nmod {name} {{\n    \
             srths_abi_tests::abi_checks!({checks}srths_abi_tests::cases::{constant});\n}}\n",
            id = fmu.model_identifier,
        );
        names.push(constant);
    }
    code += &format!(
        "\n/// The case of every FMU of fmus.toml, in its order.\npub const CASES: &[Case] = &[{}];\n",
        names.join(", ")
    );
    srths_registry::write_generated("cases.rs", &code);
    srths_registry::write_generated("generic_tests.rs", &tests);

    let short: Vec<String> = fmus.iter().map(|f| format!("{:?}", f.name())).collect();
    let code = format!(
        "/// The FMUs of srths (fmus.toml), by short name: the model identifier without `srths_`\n\
         /// (binary `libsrths_<name>.so`).\npub const FMUS: &[&str] = &[{}];\n",
        short.join(", ")
    );
    srths_registry::write_generated("fmus.rs", &code);
}
