//! The generic C API of the layer (`srths_fmi::abi`) driven in-process with raw pointers, the
//! way a host calls it, on the test model of `common/`, logging through the test host's
//! variadic C logger.

mod common;

use std::ffi::{CStr, c_char, c_int};

use common::{
    COUNT_START, ECHO, FROZEN, HOLD, Host, K, LABEL, Lag, MODE, SETTLED, STEPS, TAG, TAU, U, Y,
};
use srths_abi_tests::{LogRecord, assert_escaped, assert_one_error};
use srths_fmi::abi::sys::{
    fmi2Error as ERROR, fmi2Fatal as FATAL, fmi2OK as OK, fmi2Warning as WARNING,
};
use srths_fmi::abi::{self, FmuState};

const H: f64 = 0.0078125;

impl Host {
    /// One instance of the test model, instantiated through `abi::instantiate`.
    fn new() -> Host {
        Host::instantiate::<Lag>(c"lag")
    }

    /// The messages so far, each checked to have reached the printf-style logger escaped.
    fn log(&self) -> Vec<LogRecord> {
        let log = self.env.take();
        assert_escaped(&log);
        log
    }

    /// setupExperiment(0) and enterInitializationMode.
    fn enter_init(&self) {
        unsafe {
            assert_eq!(
                abi::setup_experiment::<Lag>(self.c, 0, 0.0, 0.0, 0, 0.0),
                OK
            );
            assert_eq!(abi::enter_initialization_mode::<Lag>(self.c), OK);
        }
    }

    /// enter_init and exitInitializationMode; drops the log.
    fn init(&self) {
        self.enter_init();
        unsafe {
            assert_eq!(
                abi::exit_initialization_mode::<Lag>(self.c),
                OK,
                "{:#?}",
                self.log()
            );
        }
        self.log();
    }

    fn step(&self, t: f64) -> c_int {
        unsafe { abi::do_step::<Lag>(self.c, t, H, 0) }
    }

    fn real(&self, vr: u32) -> (c_int, f64) {
        let mut x = f64::NAN;
        (unsafe { abi::get_real::<Lag>(self.c, &vr, 1, &mut x) }, x)
    }

    fn set_real(&self, vr: u32, x: f64) -> c_int {
        unsafe { abi::set_real::<Lag>(self.c, &vr, 1, &x) }
    }

    fn integers(&self, vrs: &[u32]) -> (c_int, Vec<c_int>) {
        let mut x = vec![-1; vrs.len()];
        let s = unsafe { abi::get_integer::<Lag>(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) };
        (s, x)
    }

    fn set_integers(&self, vrs: &[u32], xs: &[c_int]) -> c_int {
        unsafe { abi::set_integer::<Lag>(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }

    fn booleans(&self, vrs: &[u32]) -> (c_int, Vec<c_int>) {
        let mut x = vec![-1; vrs.len()];
        let s = unsafe { abi::get_boolean::<Lag>(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) };
        (s, x)
    }

    fn set_booleans(&self, vrs: &[u32], xs: &[c_int]) -> c_int {
        unsafe { abi::set_boolean::<Lag>(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }

    /// fmi2GetString: the status and the raw pointers.
    fn string_ptrs(&self, vrs: &[u32]) -> (c_int, Vec<*const c_char>) {
        let mut p = vec![std::ptr::null(); vrs.len()];
        let s = unsafe { abi::get_string::<Lag>(self.c, vrs.as_ptr(), vrs.len(), p.as_mut_ptr()) };
        (s, p)
    }

    fn strings(&self, vrs: &[u32]) -> Vec<String> {
        let (s, p) = self.string_ptrs(vrs);
        assert_eq!(s, OK, "{:#?}", self.log());
        p.iter().map(|&p| read(p)).collect()
    }

    fn set_strings(&self, vrs: &[u32], xs: &[&CStr]) -> c_int {
        let p: Vec<*const c_char> = xs.iter().map(|s| s.as_ptr()).collect();
        unsafe { abi::set_string::<Lag>(self.c, vrs.as_ptr(), vrs.len(), p.as_ptr()) }
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        unsafe { abi::free_instance::<Lag>(self.c) };
    }
}

fn read(p: *const c_char) -> String {
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .expect("UTF-8")
        .to_owned()
}

#[test]
fn a_panic_in_the_model_is_fatal_and_only_free_remains() {
    let host = Host::new();
    host.init();
    assert_eq!(host.set_integers(&[MODE.vr], &[2]), OK);
    assert_eq!(host.step(0.0), FATAL, "a panic must be fmi2Fatal");
    let log = host.log();
    assert_eq!(log.len(), 1, "{log:#?}");
    assert_eq!(
        (log[0].status, log[0].category.as_str()),
        (FATAL, "logStatusFatal")
    );
    for needle in ["fmi2DoStep", "caught panic", "mode 2 requests a panic"] {
        assert!(
            log[0].text().contains(needle),
            "{:?} lacks {needle}",
            log[0].text()
        );
    }
    // Every function but fmi2FreeInstance now answers fmi2Fatal and says why.
    let mut state: FmuState = std::ptr::null_mut();
    let c = host.c;
    let statuses = unsafe {
        [
            host.real(Y.vr).0,
            host.set_real(U.vr, 1.0),
            host.step(0.0),
            abi::reset::<Lag>(c),
            abi::terminate::<Lag>(c),
            abi::get_fmu_state::<Lag>(c, &mut state),
            abi::set_debug_logging::<Lag>(c, 1, 0, std::ptr::null()),
            abi::cancel_step::<Lag>(c),
        ]
    };
    assert_eq!(statuses, [FATAL; 8]);
    assert!(state.is_null());
    let log = host.log();
    assert_eq!(log.len(), 8);
    assert!(
        log.iter()
            .all(|r| r.status == FATAL && r.text().contains("Fatal state")),
        "{log:#?}"
    );
    drop(host); // fmi2FreeInstance works.
}

#[test]
fn a_panic_while_computing_outputs_is_fatal_too() {
    let host = Host::new();
    host.init();
    assert_eq!(host.set_strings(&[TAG.vr], &[c"panic"]), OK);
    assert_eq!(
        host.real(Y.vr).0,
        FATAL,
        "the panic in calculate() must be fmi2Fatal"
    );
    let log = host.log();
    assert_eq!(log.len(), 1, "{log:#?}");
    assert!(log[0].text().contains("fmi2GetReal") && log[0].text().contains("requests a panic"));
    assert_eq!(host.set_strings(&[TAG.vr], &[c"calm"]), FATAL);
    assert_eq!(host.real(Y.vr).0, FATAL);
}

#[test]
fn a_model_failure_is_an_error_state_that_keeps_getters_and_reset() {
    let host = Host::new();
    host.init();
    assert_eq!(host.set_real(U.vr, 1.0), OK);
    assert_eq!(host.step(0.0), OK);
    let mut before: FmuState = std::ptr::null_mut();
    assert_eq!(
        unsafe { abi::get_fmu_state::<Lag>(host.c, &mut before) },
        OK
    );
    let y1 = host.real(Y.vr).1;
    assert_eq!(host.set_integers(&[MODE.vr], &[1]), OK);
    assert_eq!(host.step(H), ERROR);
    assert_one_error(
        &host.log(),
        &["fmi2DoStep", "mode 1 requests a model failure"],
    );
    assert_eq!(host.real(Y.vr), (OK, y1), "getters work in the Error state");
    assert_eq!(host.step(H), ERROR);
    assert_one_error(&host.log(), &["fmi2DoStep", "illegal call in state Error"]);
    assert_eq!(host.set_real(U.vr, 0.0), ERROR);
    host.log();
    // Back to the state before the failure, then carry on.
    assert_eq!(unsafe { abi::set_fmu_state::<Lag>(host.c, before) }, OK);
    assert_eq!(host.integers(&[MODE.vr]).1, [0]);
    assert_eq!(host.step(H), OK, "{:#?}", host.log());
    assert_eq!(
        unsafe { abi::free_fmu_state::<Lag>(host.c, &mut before) },
        OK
    );
    assert_eq!(unsafe { abi::reset::<Lag>(host.c) }, OK);
    host.init();
    assert_eq!(host.real(Y.vr), (OK, 0.0));
}

#[test]
fn get_string_pointers_stay_valid_until_the_next_get_string() {
    let host = Host::new();
    host.init();
    let (s, old) = host.string_ptrs(&[LABEL.vr, ECHO.vr, TAG.vr]);
    assert_eq!(s, OK);
    // Calls in between, including ones that change the strings and a rejected GetString.
    assert_eq!(host.set_strings(&[TAG.vr], &[c"second tag"]), OK);
    assert_eq!(host.step(0.0), OK);
    assert_eq!(host.real(Y.vr).0, OK);
    assert_eq!(host.integers(&[STEPS.vr]).0, OK);
    assert_eq!(host.string_ptrs(&[Y.vr]).0, ERROR);
    host.log();
    let old_text: Vec<String> = old.iter().map(|&p| read(p)).collect();
    assert_eq!(old_text, ["lag", "lag:t0", "t0"]);
    assert_eq!(
        host.strings(&[TAG.vr, ECHO.vr]),
        ["second tag", "lag:second tag"]
    );
}

#[test]
fn integer_boolean_and_string_values_round_trip() {
    let host = Host::new();
    host.enter_init();
    // Start values.
    assert_eq!(host.integers(&[COUNT_START.vr, MODE.vr]), (OK, vec![5, 0]));
    assert_eq!(host.booleans(&[FROZEN.vr, HOLD.vr]), (OK, vec![0, 0]));
    assert_eq!(host.strings(&[LABEL.vr, TAG.vr]), ["lag", "t0"]);
    // Parameters of every type.
    assert_eq!(host.set_integers(&[COUNT_START.vr], &[7]), OK);
    assert_eq!(
        host.set_booleans(&[FROZEN.vr], &[2]),
        OK,
        "any non-zero is fmi2True"
    );
    let label = c"h\xc3\xa9llo %s %% w\xc3\xb6rld";
    assert_eq!(host.set_strings(&[LABEL.vr], &[label]), OK);
    assert_eq!(host.integers(&[COUNT_START.vr]), (OK, vec![7]));
    assert_eq!(host.booleans(&[FROZEN.vr]), (OK, vec![1]), "fmi2True is 1");
    assert_eq!(host.strings(&[LABEL.vr]), ["héllo %s %% wörld"]);
    // Range and encoding checks.
    assert_eq!(host.set_integers(&[COUNT_START.vr], &[1001]), ERROR);
    assert_one_error(&host.log(), &["fmi2SetInteger", "count_start", "outside"]);
    assert_eq!(host.set_strings(&[LABEL.vr], &[c"\xff\xfe"]), ERROR);
    assert_one_error(&host.log(), &["fmi2SetString", "not valid UTF-8"]);
    assert_eq!(host.integers(&[COUNT_START.vr]), (OK, vec![7]));
    assert_eq!(unsafe { abi::exit_initialization_mode::<Lag>(host.c) }, OK);
    host.log();
    // Inputs of every type after initialisation, outputs of every type.
    assert_eq!(host.set_integers(&[MODE.vr], &[3]), OK);
    assert_eq!(host.set_booleans(&[HOLD.vr], &[1]), OK);
    assert_eq!(host.set_strings(&[TAG.vr], &[c"T"]), OK);
    assert_eq!(host.set_real(U.vr, 1.0), OK);
    assert_eq!(host.step(0.0), OK);
    assert_eq!(host.step(H), OK);
    assert_eq!(host.integers(&[STEPS.vr, MODE.vr]), (OK, vec![9, 3]));
    assert_eq!(host.booleans(&[SETTLED.vr, HOLD.vr]), (OK, vec![0, 1]));
    assert_eq!(
        host.strings(&[ECHO.vr, TAG.vr, LABEL.vr]),
        ["héllo %s %% wörld:T", "T", "héllo %s %% wörld"]
    );
    assert_eq!(host.real(Y.vr), (OK, 0.0), "frozen");
    // Parameters of every type are fixed now.
    assert_eq!(host.set_integers(&[COUNT_START.vr], &[1]), ERROR);
    assert_eq!(host.set_booleans(&[FROZEN.vr], &[0]), ERROR);
    assert_eq!(host.set_strings(&[LABEL.vr], &[c"x"]), ERROR);
    assert_eq!(host.log().len(), 3);
}

#[test]
fn model_warnings_are_logged_and_the_step_succeeds() {
    let host = Host::new();
    host.init();
    assert_eq!(host.set_real(U.vr, 1000.0), OK);
    assert_eq!(host.step(0.0), OK);
    let log = host.log();
    assert_eq!(log.len(), 1, "{log:#?}");
    assert_eq!(
        (log[0].status, log[0].category.as_str()),
        (WARNING, "logStatusWarning")
    );
    assert!(log[0].text().contains("exceeds 100"));
}

#[test]
fn a_multi_parameter_check_fails_exit_initialization_and_can_be_fixed() {
    let host = Host::new();
    host.enter_init();
    assert_eq!(host.set_booleans(&[FROZEN.vr], &[1]), OK);
    assert_eq!(host.set_real(K.vr, 0.0), OK);
    host.log();
    assert_eq!(
        unsafe { abi::exit_initialization_mode::<Lag>(host.c) },
        ERROR
    );
    assert_one_error(&host.log(), &["fmi2ExitInitializationMode", "frozen", "k"]);
    assert_eq!(host.set_real(K.vr, 1.0), OK, "still in initialisation mode");
    assert_eq!(unsafe { abi::exit_initialization_mode::<Lag>(host.c) }, OK);
}

#[test]
fn outputs_follow_the_exact_lag() {
    // y(t) = k u (1 - exp(-t / tau)) for a step of u at t = 0, with tau = 0.05 s, k = -1.5.
    let host = Host::new();
    host.enter_init();
    assert_eq!(host.set_real(TAU.vr, 0.05), OK);
    assert_eq!(host.set_real(K.vr, -1.5), OK);
    assert_eq!(unsafe { abi::exit_initialization_mode::<Lag>(host.c) }, OK);
    assert_eq!(host.set_real(U.vr, 2.0), OK);
    // Variable communication steps.
    let mut t = 0.0;
    for (i, h) in [H, 2.0 * H, 0.5 * H, 3.0 * H]
        .iter()
        .cycle()
        .take(40)
        .enumerate()
    {
        assert_eq!(
            unsafe { abi::do_step::<Lag>(host.c, t, *h, 0) },
            OK,
            "step {i}"
        );
        t += h;
        let exact = -3.0 * (1.0 - (-t / 0.05f64).exp());
        let (s, y) = host.real(Y.vr);
        assert_eq!(s, OK);
        assert!(
            (y - exact).abs() <= 1e-12,
            "t = {t}: y = {y}, exact {exact}"
        );
    }
    let mut last = f64::NAN;
    let s = unsafe { abi::get_real_status::<Lag>(host.c, 2, &mut last) };
    assert_eq!((s, last), (OK, t));
}

/// Issue 12, item 12: an array length whose byte size exceeds isize::MAX (the largest slice
/// Rust can form) is refused with fmi2Error before any slice is made; the instance stays usable.
#[test]
fn an_array_beyond_isize_max_bytes_is_refused() {
    let host = Host::new();
    host.init();
    let vr = Y.vr;
    let mut x = 0.0f64;
    let mut i: c_int = 0;
    let (px, pi) = (&raw mut x, &raw mut i);
    // vr holds u32 (4 bytes): 2^61 of them are 2^63 bytes, one more than isize::MAX.
    let n = isize::MAX as usize / 4 + 1;
    let calls: [(&str, &dyn Fn() -> c_int); 4] = [
        ("fmi2GetReal", &|| unsafe {
            abi::get_real::<Lag>(host.c, &vr, n, px)
        }),
        ("fmi2SetReal", &|| unsafe {
            abi::set_real::<Lag>(host.c, &U.vr, n, px)
        }),
        ("fmi2GetInteger", &|| unsafe {
            abi::get_integer::<Lag>(host.c, &STEPS.vr, n, pi)
        }),
        ("fmi2SetBoolean", &|| unsafe {
            abi::set_boolean::<Lag>(host.c, &HOLD.vr, n, pi)
        }),
    ];
    for (function, call) in calls {
        assert_eq!(call(), ERROR, "{function}");
        let log = host.log();
        let text = assert_one_error(&log, &[function, "vr", "isize::MAX"]);
        assert!(text.contains(&n.to_string()), "{text}");
    }
    // The values array alone too large (f64: 8 bytes each): nvr = 2^60 passes the vr check.
    let n = isize::MAX as usize / 8 + 1;
    let status = unsafe { abi::get_real::<Lag>(host.c, &vr, n, px) };
    assert_eq!(status, ERROR);
    assert_one_error(&host.log(), &["fmi2GetReal", "isize::MAX"]);
    // The instance is unharmed.
    assert_eq!(host.real(Y.vr).0, OK);
    assert_eq!(host.step(0.0), OK);
}

/// A misaligned array pointer (undefined behaviour for a Rust slice) is refused with fmi2Error.
#[test]
fn a_misaligned_array_is_refused() {
    let host = Host::new();
    host.init();
    let vrs = [Y.vr, Y.vr];
    let mut out = [0.0f64; 2];
    let odd = unsafe { (vrs.as_ptr() as *const u8).add(1) } as *const u32;
    let status = unsafe { abi::get_real::<Lag>(host.c, odd, 1, out.as_mut_ptr()) };
    assert_eq!(status, ERROR);
    assert_one_error(&host.log(), &["fmi2GetReal", "vr", "aligned"]);
    assert_eq!(host.real(Y.vr).0, OK);
}
