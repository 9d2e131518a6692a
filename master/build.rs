//! Passes the folder of the importer's C test FMU binaries (compiled by the build script of
//! `srths-fmi-import`, see `fmi-import/build.rs`) to the master's tests and benchmarks as
//! `SRTHS_IMPORTER_TEST_BINARIES`, and generates `$OUT_DIR/in_process.rs`: the in-process back
//! end's model list, the FMUs of the registry `fmus.toml` marked `in_process = true` (each
//! model crate a dependency of the master; a missing one fails the build naming it).

fn main() {
    let folder = std::env::var("DEP_SRTHS_FMI_IMPORT_TEST_BINARIES")
        .expect("srths-fmi-import's build script sets test_binaries (links = srths_fmi_import)");
    println!("cargo:rustc-env=SRTHS_IMPORTER_TEST_BINARIES={folder}");

    let models: Vec<String> = srths_registry::load_in_build_script()
        .iter()
        .filter(|f| f.in_process)
        .map(|f| format!("        entry::<{}>(),\n", f.model))
        .collect();
    let code = format!(
        "/// The models of fmus.toml marked `in_process`, in its order.\n\
         fn models() -> [Entry; {}] {{\n    [\n{}    ]\n}}\n",
        models.len(),
        models.concat()
    );
    srths_registry::write_generated("in_process.rs", &code);
}
