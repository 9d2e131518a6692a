//! Compiles the test host's variadic fmi2CallbackLogger (`csrc/host_logger.c`).

fn main() {
    println!("cargo:rerun-if-changed=csrc/host_logger.c");
    cc::Build::new()
        .file("csrc/host_logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("abi_host_logger");
}
