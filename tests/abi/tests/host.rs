//! Self-tests of the test host: the C logger formats like printf, the loader names missing
//! symbols.

use std::ffi::c_int;
use std::path::Path;

use srths_abi_tests::ffi::{ERROR, OK};
use srths_abi_tests::{Library, LogEnv, abi_host_fmi2_logger};

#[test]
fn the_c_logger_formats_its_arguments_like_printf() {
    let env = LogEnv::new();
    unsafe {
        abi_host_fmi2_logger(
            env.as_env_ptr(),
            c"inst".as_ptr(),
            ERROR,
            c"logStatusError".as_ptr(),
            c"%d items, %s, 100%% done".as_ptr(),
            42 as c_int,
            c"ok".as_ptr(),
        );
        abi_host_fmi2_logger(
            env.as_env_ptr(),
            c"inst".as_ptr(),
            OK,
            c"logEvents".as_ptr(),
            std::ptr::null(),
        );
    }
    let log = env.take();
    assert_eq!(log.len(), 2);
    assert_eq!(log[0].text(), "42 items, ok, 100% done");
    assert_eq!(log[0].format.as_deref(), Some("%d items, %s, 100%% done"));
    assert_eq!(
        (log[0].status, log[0].category.as_str()),
        (ERROR, "logStatusError")
    );
    assert_eq!(log[0].instance, "inst");
    assert_eq!((log[1].format.as_ref(), log[1].text.as_ref()), (None, None));
}

#[test]
fn loading_a_library_without_the_fmi_functions_names_them() {
    let err = match Library::open(Path::new("libm.so.6")) {
        Ok(_) => panic!("libm is not an FMU"),
        Err(e) => e,
    };
    assert!(err.contains("34 of the FMI 2.0 CS functions"), "{err}");
    assert!(
        err.contains("fmi2DoStep") && err.contains("fmi2Instantiate"),
        "{err}"
    );
    let err = match Library::open(Path::new("/nonexistent/libsrths_none.so")) {
        Ok(_) => panic!("opened a missing file"),
        Err(e) => e,
    };
    assert!(
        err.contains("dlopen") && err.contains("libsrths_none.so"),
        "{err}"
    );
}

#[test]
fn the_symbol_reader_lists_defined_dynamic_symbols_only() {
    // The C library this process has mapped: it defines malloc and printf, and its only
    // undefined dynamic symbols (from the dynamic loader) must not be listed.
    let maps = std::fs::read_to_string("/proc/self/maps").expect("/proc/self/maps");
    let libc = maps
        .lines()
        .filter_map(|l| l.split_whitespace().nth(5))
        .find(|p| p.contains("/libc.so"))
        .expect("libc is mapped");
    let names = srths_abi_tests::exported_symbols(Path::new(libc)).expect("read libc");
    for defined in ["malloc", "printf", "vsnprintf", "dlopen"] {
        assert!(
            names.iter().any(|n| n == defined),
            "{defined} missing from {libc}"
        );
    }
    for undefined in ["__libc_stack_end", "__tls_get_addr"] {
        assert!(
            !names.iter().any(|n| n == undefined),
            "{undefined} is not defined by libc"
        );
    }
}
