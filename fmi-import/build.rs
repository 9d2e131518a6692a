//! Builds the C side of the FMU importer:
//! - `csrc/logger.c`, the variadic `fmi2CallbackLogger` shim, linked into the crate;
//! - `csrc/test_fmu/integrator.c`, a hand-written FMI 2.0 CS binary used only by the importer's
//!   tests, as two shared objects in OUT_DIR: a complete one and one without `fmi2DoStep`
//!   (their folder is passed to this crate's tests as `SRTHS_IMPORTER_TEST_BINARIES`, and to the
//!   build scripts of dependents as `DEP_SRTHS_FMI_IMPORT_TEST_BINARIES` through `links`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=csrc/logger.c");
    println!("cargo:rerun-if-changed=csrc/test_fmu/integrator.c");
    cc::Build::new()
        .file("csrc/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("srths_fmi2_logger");

    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let source = Path::new("csrc/test_fmu/integrator.c");
    build_shared_object(source, &out_dir.join("integrator.so"), &[]);
    build_shared_object(
        source,
        &out_dir.join("integrator_without_do_step.so"),
        &["-DOMIT_DO_STEP"],
    );
    println!(
        "cargo:rustc-env=SRTHS_IMPORTER_TEST_BINARIES={}",
        out_dir.display()
    );
    println!("cargo:test_binaries={}", out_dir.display());
}

/// Compiles one C file into a shared object with the compiler the `cc` crate selects.
fn build_shared_object(source: &Path, output: &Path, defines: &[&str]) {
    let compiler = cc::Build::new().get_compiler();
    let mut command: Command = compiler.to_command();
    command
        .args(["-shared", "-fPIC", "-O2", "-fvisibility=hidden", "-Wall"])
        .args(defines)
        .arg("-o")
        .arg(output)
        .arg(source);
    let status = command
        .status()
        .unwrap_or_else(|e| panic!("cannot run the C compiler for {}: {e}", source.display()));
    assert!(
        status.success(),
        "the C compiler failed on {} ({status})",
        source.display()
    );
}
