//! Passes the folder of the importer's C test FMU binaries (compiled by the build script of
//! `srths-fmi-import`, see `fmi-import/build.rs`) to the master's tests and benchmarks as
//! `SRTHS_IMPORTER_TEST_BINARIES`.

fn main() {
    let folder = std::env::var("DEP_SRTHS_FMI_IMPORT_TEST_BINARIES")
        .expect("srths-fmi-import's build script sets test_binaries (links = srths_fmi_import)");
    println!("cargo:rustc-env=SRTHS_IMPORTER_TEST_BINARIES={folder}");
}
