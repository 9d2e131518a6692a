//! Compiles the test host's variadic fmi2CallbackLogger (`csrc/host_logger.c`) and generates
//! `$OUT_DIR/fmus.rs`, the FMUs under test, from the registry `fmus.toml`.

fn main() {
    println!("cargo:rerun-if-changed=csrc/host_logger.c");
    cc::Build::new()
        .file("csrc/host_logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("abi_host_logger");

    let names: Vec<String> = srths_registry::load_in_build_script()
        .iter()
        .map(|f| format!("{:?}", f.name()))
        .collect();
    let code = format!(
        "/// The FMUs of srths (fmus.toml), by short name: the model identifier without `srths_`\n\
         /// (binary `libsrths_<name>.so`).\npub const FMUS: &[&str] = &[{}];\n",
        names.join(", ")
    );
    srths_registry::write_generated("fmus.rs", &code);
}
