//! C-ABI tests particular to the ground-motion FMU (`libsrths_ground_motion.so`), loaded with
//! dlopen.
//!
//! It has no inputs, so the generic checks that set or scale `case.inputs[0]` (illegal calls,
//! unknown value references, wrong types, NULL pointers, unsupported functions, threads, reset)
//! do not apply as written; every other generic check runs in generic.rs. The checks below cover threads and
//! reset with the intensity and the record in place of an input, and what is particular to this
//! FMU: the record read from the resources folder the host passes, and a bad record failing
//! fmi2ExitInitializationMode with file and line. (The argument and state checks that need an
//! input exercise the layer's code shared by every srths FMU; the other three FMUs run them.)

use srths_abi_tests::checks::{Case, ok};
use srths_abi_tests::ffi::{ERROR, Status};
use srths_abi_tests::{Instance, Options, assert_one_error};
use std::ffi::CString;
use std::path::PathBuf;

const CASE: Case = srths_abi_tests::cases::GROUND_MOTION;

/// A fresh folder under the temp dir holding `files` (name, content), and its file URI.
fn resources(tag: &str, files: &[(&str, &str)]) -> (PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("srths-abi-gm-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let uri = format!("file://{}/", dir.display());
    (dir, uri)
}

fn set_string(inst: &Instance, name: &str, value: &str) -> Status {
    let vr = inst.vr(name);
    let v = CString::new(value).unwrap();
    let p = v.as_ptr();
    unsafe { (inst.f().fmi2SetString)(inst.c, &vr, 1, &p) }
}

/// An instance with `record` (a name in the folder of `uri`) in initialisation mode.
fn with_record<'a>(uri: &str, record: &str) -> Instance<'a> {
    let opts = Options {
        resources: Some(uri.into()),
        ..Options::default()
    };
    let inst = Instance::with(CASE.fmu(), &opts).unwrap_or_else(|log| panic!("{log:#?}"));
    ok(&inst, inst.setup(0.0), "fmi2SetupExperiment");
    ok(&inst, inst.enter_init(), "fmi2EnterInitializationMode");
    ok(
        &inst,
        set_string(&inst, "record", record),
        "fmi2SetString(record)",
    );
    inst
}

#[test]
fn a_record_in_the_resources_folder_is_played() {
    let (dir, uri) = resources("ok", &[("r m.txt", "0 0\n0.5 1\n1 -2\n")]);
    // The host's URI escapes the space.
    let inst = with_record(&uri.replace(' ', "%20"), "r m.txt");
    ok(
        &inst,
        set_string(&inst, "units", "m/s2"),
        "fmi2SetString(units)",
    );
    ok(&inst, inst.exit_init(), "fmi2ExitInitializationMode");
    let h = CASE.h();
    let mut got = vec![inst.real("a_g")];
    for k in 0..4096 {
        ok(&inst, inst.do_step(k as f64 * h, h), "fmi2DoStep");
        got.push(inst.real("a_g"));
    }
    // Linear between the samples: a_g(0.25 s) = 0.5, a_g(0.5 s) = 1, a_g(1 s) = -2 (exact in binary).
    assert_eq!(
        (got[0], got[1024], got[2048], got[4096]),
        (0.0, 0.5, 1.0, -2.0)
    );
    assert_eq!(inst.real("end_time"), 1.0);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_bad_record_fails_the_initialisation_naming_file_and_line() {
    let (dir, uri) = resources(
        "bad",
        &[("bad.AT2", "a\nb\nc\nNPTS= 3, DT= .01 SEC\n.1 .2 zz\n")],
    );
    let inst = with_record(&uri, "bad.AT2");
    inst.take_log();
    assert_eq!(inst.exit_init(), ERROR);
    assert_one_error(
        &inst.take_log(),
        &["fmi2ExitInitializationMode", "bad.AT2", "line 5", "\"zz\""],
    );
    // A missing file and a name outside the folder are errors too, naming the parameter or file.
    let inst = with_record(&uri, "missing.txt");
    inst.take_log();
    assert_eq!(inst.exit_init(), ERROR);
    assert_one_error(&inst.take_log(), &["missing.txt"]);
    let inst = with_record(&uri, "../bad.AT2");
    inst.take_log();
    assert_eq!(inst.exit_init(), ERROR);
    assert_one_error(&inst.take_log(), &["parameter 'record'", ".."]);
    std::fs::remove_dir_all(dir).unwrap();
}

/// `n` steps of `case.h()` from an initialised instance; a_g after each.
fn played(inst: &Instance, n: usize) -> Vec<u64> {
    let h = CASE.h();
    (0..n)
        .map(|k| {
            ok(inst, inst.do_step(k as f64 * h, h), "fmi2DoStep");
            inst.real("a_g").to_bits()
        })
        .collect()
}

fn get_string(inst: &Instance, name: &str) -> String {
    let vr = inst.vr(name);
    let mut p: *const std::ffi::c_char = std::ptr::null();
    ok(
        inst,
        unsafe { (inst.f().fmi2GetString)(inst.c, &vr, 1, &mut p) },
        "fmi2GetString",
    );
    unsafe { std::ffi::CStr::from_ptr(p) }
        .to_string_lossy()
        .into_owned()
}

/// The generic threads check scales the inputs; this FMU has none, so its two runs differ by the
/// intensity: two instances on two threads give the bits of the same runs done one after the
/// other.
#[test]
fn threads_match_a_serial_run_at_two_intensities() {
    let one = |intensity: f64, name: &str| {
        let inst = Instance::named(CASE.fmu(), name);
        srths_abi_tests::checks::initialize(&inst, &[("intensity", intensity)]);
        played(&inst, CASE.steps)
    };
    let serial = [one(1.0, "serial-1"), one(0.7, "serial-2")];
    assert!(
        serial[0] != serial[1],
        "the two intensities must give different a_g"
    );
    let parallel = std::thread::scope(|s| {
        let t1 = s.spawn(|| one(1.0, "thread-1"));
        let t2 = s.spawn(|| one(0.7, "thread-2"));
        [t1.join().unwrap(), t2.join().unwrap()]
    });
    assert!(
        parallel == serial,
        "threaded runs differ from the serial runs"
    );
}

/// fmi2Reset after a run with another record and intensity: the String and Real parameters are
/// back at their start values and the run is a fresh instance's.
#[test]
fn reset_restores_the_record_and_the_intensity() {
    let (dir, uri) = resources("reset", &[("r.txt", "0 0\n0.1 1\n")]);
    let fresh = {
        let inst = Instance::named(CASE.fmu(), "fresh");
        srths_abi_tests::checks::initialize(&inst, &[]);
        played(&inst, 64)
    };
    let inst = with_record(&uri, "r.txt");
    ok(&inst, inst.set_named(&[("intensity", 2.0)]), "fmi2SetReal");
    ok(&inst, inst.exit_init(), "fmi2ExitInitializationMode");
    assert!(
        played(&inst, 64) != fresh,
        "another record played the same a_g"
    );
    ok(&inst, inst.reset(), "fmi2Reset");
    ok(&inst, inst.setup(0.0), "fmi2SetupExperiment");
    ok(&inst, inst.enter_init(), "fmi2EnterInitializationMode");
    assert_eq!(get_string(&inst, "record"), "builtin:elcentro_1940_ns");
    assert_eq!(inst.real("intensity"), 1.0);
    ok(&inst, inst.exit_init(), "fmi2ExitInitializationMode");
    assert_eq!(played(&inst, 64), fresh);
    std::fs::remove_dir_all(dir).unwrap();
}
