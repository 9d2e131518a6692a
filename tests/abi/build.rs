//! Generates, from the registry `fmus.toml`, `$OUT_DIR/fmus.rs` (the FMUs under test) and
//! `$OUT_DIR/cases.rs` (their test cases, from `cases/<name>.rs`).

fn main() {
    // Each registered FMU's case, tests/abi/cases/<name>.rs (a `Case` expression).
    let fmus = srths_registry::load_in_build_script();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut names = Vec::new();
    let mut code = String::from("use crate::checks::Case;\n\n");
    for fmu in &fmus {
        let name = fmu.name();
        let file = dir.join(format!("{name}.rs"));
        assert!(
            file.is_file(),
            "{}: missing, for {} of {}: every FMU of fmus.toml needs its C-ABI test case",
            file.display(),
            fmu.model_identifier,
            srths_registry::path().display()
        );
        println!("cargo:rerun-if-changed={}", file.display());
        let constant = name.to_uppercase();
        code += &format!(
            "/// The case of {id} (tests/abi/cases/{name}.rs).\n\
             pub const {constant}: Case = include!({file:?});\n",
            id = fmu.model_identifier,
            file = file.display().to_string()
        );
        names.push(constant);
    }
    code += &format!(
        "\n/// The case of every FMU of fmus.toml, in its order.\npub const CASES: &[Case] = &[{}];\n",
        names.join(", ")
    );
    srths_registry::write_generated("cases.rs", &code);

    let short: Vec<String> = fmus.iter().map(|f| format!("{:?}", f.name())).collect();
    let code = format!(
        "/// The FMUs of srths (fmus.toml), by short name: the model identifier without `srths_`\n\
         /// (binary `libsrths_<name>.so`).\npub const FMUS: &[&str] = &[{}];\n",
        short.join(", ")
    );
    srths_registry::write_generated("fmus.rs", &code);
}
