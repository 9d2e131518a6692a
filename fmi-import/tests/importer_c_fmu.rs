//! The importer against a hand-written C FMU (fmi-import/csrc/test_fmu/integrator.c, compiled by
//! build.rs): life cycle, every value type, status policy, logging, FMU states, and the errors
//! for a missing symbol, a missing binary, a wrong GUID and broken archives.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

use srths_fmi_import::{Call, Fmu, ImportError, Instance, InstanceState, StatusKind};

const GUID: &str = "{8c4e810f-3df3-4a00-8276-176fa3c9f000}";

fn model_description(guid: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="integrator" guid="{guid}">
  <CoSimulation modelIdentifier="integrator" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <DefaultExperiment startTime="0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="10" causality="parameter" variability="tunable"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="20" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="30" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="steps" valueReference="40" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="positive" valueReference="50" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="label" valueReference="60" causality="parameter" variability="tunable"><String start="integrator"/></ScalarVariable>
    <ScalarVariable name="resources" valueReference="61" causality="output" variability="constant"><String/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
"#
    )
}

/// The compiled test binaries (build.rs puts them in OUT_DIR).
fn binary(name: &str) -> PathBuf {
    Path::new(env!("SRTHS_IMPORTER_TEST_BINARIES")).join(name)
}

/// Writes an .fmu archive with the given description and binary (if any) into `folder`.
fn write_fmu(folder: &Path, description: &str, binary_file: Option<&Path>) -> PathBuf {
    let path = folder.join("integrator.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(description.as_bytes()).unwrap();
    zip.add_directory("resources/", options).unwrap();
    if let Some(binary_file) = binary_file {
        zip.start_file("binaries/linux64/integrator.so", options)
            .unwrap();
        zip.write_all(&std::fs::read(binary_file).unwrap()).unwrap();
    }
    zip.finish().unwrap();
    path
}

/// A folder holding a valid integrator.fmu.
fn good_fmu() -> (tempfile::TempDir, PathBuf) {
    let folder = tempfile::tempdir().unwrap();
    let path = write_fmu(
        folder.path(),
        &model_description(GUID),
        Some(&binary("integrator.so")),
    );
    (folder, path)
}

fn initialized(fmu: &Fmu, name: &str) -> Instance {
    let mut instance = fmu.instantiate(name, false).unwrap();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance
}

/// Records every `log` record so the tests can see what reached the master's log.
struct Recorder(Mutex<Vec<(log::Level, String, String)>>);

impl log::Log for Recorder {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        self.0.lock().unwrap().push((
            record.level(),
            record.target().to_owned(),
            record.args().to_string(),
        ));
    }
    fn flush(&self) {}
}

fn recorder() -> &'static Recorder {
    static RECORDER: OnceLock<&'static Recorder> = OnceLock::new();
    RECORDER.get_or_init(|| {
        let recorder: &'static Recorder = Box::leak(Box::new(Recorder(Mutex::new(Vec::new()))));
        log::set_logger(recorder).unwrap();
        log::set_max_level(log::LevelFilter::Trace);
        recorder
    })
}

fn logged_containing(text: &str) -> Vec<(log::Level, String, String)> {
    recorder()
        .0
        .lock()
        .unwrap()
        .iter()
        .filter(|(_, _, message)| message.contains(text))
        .cloned()
        .collect()
}

#[test]
fn runs_the_life_cycle_and_matches_the_same_arithmetic_in_rust() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let md = fmu.model_description();
    assert_eq!(md.model_identifier(), "integrator");
    assert_eq!(md.default_experiment.unwrap().step_size, Some(0.001));
    let [k, u, x] = ["k", "u", "x"].map(|name| fmu.real_ref(name).unwrap());
    let steps = fmu.integer_ref("steps").unwrap();
    let positive = fmu.boolean_ref("positive").unwrap();
    let (label, resources) = (
        fmu.string_ref("label").unwrap(),
        fmu.string_ref("resources").unwrap(),
    );

    let mut instance = initialized(&fmu, "run");
    let (gain, input, h) = (2.5, -0.3, 1.0 / 4096.0);
    instance.set_real(&[k, u], &[gain, input]).unwrap();
    let mut expected = 0.0f64;
    let mut t = 0.0;
    for _ in 0..300 {
        instance.do_step(t, h).unwrap();
        expected += gain * input * h;
        t += h;
    }
    let mut values = [f64::NAN; 3];
    instance.get_real(&[k, u, x], &mut values).unwrap();
    assert_eq!(values, [gain, input, expected], "bit for bit");
    let mut count = [0];
    instance.get_integer(&[steps], &mut count).unwrap();
    assert_eq!(count, [300]);
    let mut flag = [true];
    instance.get_boolean(&[positive], &mut flag).unwrap();
    assert_eq!(flag, [false], "x < 0 after a negative input");
    assert_eq!(
        instance
            .get_real_status(StatusKind::LastSuccessfulTime)
            .unwrap(),
        t
    );

    instance.set_string(&[label], &["second floor"]).unwrap();
    let strings = instance.get_string(&[label, resources]).unwrap();
    assert_eq!(strings[0], "second floor");
    assert_eq!(strings[1], fmu.resource_location());
    assert!(strings[1].starts_with("file:///"));
    assert!(fmu.unpacked_folder().join("resources").is_dir());

    instance.terminate().unwrap();
    instance.reset().unwrap();
    assert_eq!(instance.state(), InstanceState::Instantiated);
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.get_real(&[x], &mut values[..1]).unwrap();
    assert_eq!(values[0], 0.0, "fmi2Reset restores the initial state");
}

#[test]
fn a_failing_call_names_instance_function_status_and_the_fmu_message() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let mut instance = initialized(&fmu, "shaky");
    let error = instance.do_step(0.5, 0.0).unwrap_err();
    assert!(matches!(error, ImportError::Call { .. }));
    assert_eq!(
        error.to_string(),
        "instance \"shaky\": fmi2DoStep returned fmi2Error; FMU log: fmi2Error logStatusError: \
         fmi2DoStep: communication step size 0 s at t = 0.5 s is not positive"
    );
    let error = instance
        .get_real(&[999], &mut [0.0])
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("fmi2GetReal returned fmi2Error")
            && error.contains("unknown value reference 999")
            && !error.contains("step size"),
        "only the messages of this call: {error}"
    );
    // After fmi2Error the standard allows no further step, only fmi2Reset (or restoring a
    // state): the importer refuses the step, and the instance works again after a reset.
    let error = instance.do_step(0.5, 0.25).unwrap_err();
    assert!(
        matches!(
            error,
            ImportError::CallOrder {
                state: InstanceState::Error,
                ..
            }
        ),
        "{error}"
    );
    instance.reset().unwrap();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance.do_step(0.5, 0.25).unwrap();
}

#[test]
fn a_warning_is_logged_and_passed_as_ok() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let u = fmu.real_ref("u").unwrap();
    let mut instance = initialized(&fmu, "loud");
    recorder();
    instance.set_real(&[u], &[2.0e6]).unwrap();
    let mut value = [0.0];
    instance.get_real(&[u], &mut value).unwrap();
    assert_eq!(value, [2.0e6]);
    // The FMU's own message, routed with the instance name to the srths::fmu target ...
    let fmu_messages = logged_containing("value 2e+06 of vr 20 is very large");
    assert!(
        fmu_messages
            .iter()
            .any(|(level, target, message)| *level == log::Level::Warn
                && target == srths_fmi_import::LOG_TARGET
                && message.starts_with("[loud] fmi2Warning logStatusWarning:")),
        "{fmu_messages:?}"
    );
    // ... and the importer's note that the call returned fmi2Warning.
    assert!(
        fmu_messages
            .iter()
            .any(|(_, _, m)| m.starts_with("instance \"loud\": fmi2SetReal returned fmi2Warning")),
        "{fmu_messages:?}"
    );
}

#[test]
fn logging_on_reaches_the_log_at_info_level() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    recorder();
    let _instance = fmu.instantiate("chatty", true).unwrap();
    let messages = logged_containing("instance chatty ready, 7 variables");
    assert_eq!(messages.len(), 1, "{messages:?}");
    assert_eq!(messages[0].0, log::Level::Info);
    assert_eq!(
        messages[0].2,
        "[chatty] fmi2OK logAll: fmi2Instantiate: instance chatty ready, 7 variables"
    );
}

#[test]
fn fmu_states_restore_and_serialize() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let [u, x] = ["u", "x"].map(|name| fmu.real_ref(name).unwrap());
    let mut instance = initialized(&fmu, "saver");
    instance.set_real(&[u], &[1.0]).unwrap();
    instance.do_step(0.0, 0.5).unwrap();
    let saved = instance.get_fmu_state().unwrap();
    let bytes = instance.serialize_fmu_state(&saved).unwrap();
    instance.do_step(0.5, 0.5).unwrap();
    let mut value = [0.0];
    instance.get_real(&[x], &mut value).unwrap();
    assert_eq!(value, [1.0]);
    instance.set_fmu_state(&saved).unwrap();
    instance.get_real(&[x], &mut value).unwrap();
    assert_eq!(value, [0.5]);
    instance.free_fmu_state(saved).unwrap();

    // The bytes restore the state in another instance of the same FMU.
    let mut other = initialized(&fmu, "restorer");
    let restored = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&restored).unwrap();
    other.get_real(&[x], &mut value).unwrap();
    assert_eq!(value, [0.5]);
    // A state belongs to the instance that made it; unfreed states are freed with it.
    let error = instance.set_fmu_state(&restored).unwrap_err().to_string();
    assert!(error.contains("belongs to another instance"), "{error}");
    let error = other
        .deserialize_fmu_state(&bytes[1..])
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("fmi2DeSerializeFMUstate returned fmi2Error"),
        "{error}"
    );
}

#[test]
fn instances_are_send_and_outlive_their_fmu() {
    fn assert_send<T: Send>() {}
    assert_send::<Instance>();
    assert_send::<Fmu>();
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let x = fmu.real_ref("x").unwrap();
    let u = fmu.real_ref("u").unwrap();
    let unpacked = fmu.unpacked_folder().to_owned();
    let mut instance = initialized(&fmu, "worker");
    drop(fmu);
    assert!(
        unpacked.is_dir(),
        "the instance keeps the unpacked FMU alive"
    );
    let value = std::thread::spawn(move || {
        instance.set_real(&[u], &[4.0]).unwrap();
        instance.do_step(0.0, 0.25).unwrap();
        let mut value = [0.0];
        instance.get_real(&[x], &mut value).unwrap();
        value[0]
    })
    .join()
    .unwrap();
    assert_eq!(value, 1.0);
    assert!(
        !unpacked.exists(),
        "folder removed once the last instance is dropped"
    );
}

#[test]
fn argument_errors_are_reported_without_calling_the_fmu() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let mut instance = initialized(&fmu, "careful");
    let error = instance.set_real(&[1, 2], &[0.0]).unwrap_err().to_string();
    assert_eq!(
        error,
        "instance \"careful\": fmi2SetReal: 2 value references but 1 values"
    );
    let error = instance
        .set_string(&[60], &["a\0b"])
        .unwrap_err()
        .to_string();
    assert!(error.contains("NUL"), "{error}");
    let error = fmu.real_ref("steps").unwrap_err().to_string();
    assert!(
        error.contains("integrator.fmu")
            && error.contains("\"steps\" is of type Integer, not Real"),
        "{error}"
    );
}

#[test]
fn a_missing_symbol_is_named_with_the_library_path() {
    let folder = tempfile::tempdir().unwrap();
    let path = write_fmu(
        folder.path(),
        &model_description(GUID),
        Some(&binary("integrator_without_do_step.so")),
    );
    let error = Fmu::open(&path).expect_err("an FMU without fmi2DoStep is rejected");
    assert!(matches!(
        error,
        ImportError::MissingSymbol {
            symbol: "fmi2DoStep",
            ..
        }
    ));
    let text = error.to_string();
    assert!(
        text.starts_with(&format!(
            "FMU {}: symbol fmi2DoStep missing in ",
            path.display()
        )) && text.ends_with("/binaries/linux64/integrator.so"),
        "{text}"
    );
}

#[test]
fn a_missing_binary_a_wrong_guid_and_broken_archives_are_clear_errors() {
    let folder = tempfile::tempdir().unwrap();
    let path = write_fmu(folder.path(), &model_description(GUID), None);
    let text = Fmu::open(&path).unwrap_err().to_string();
    assert!(
        text.contains("no binary for this platform")
            && text.ends_with("binaries/linux64/integrator.so does not exist"),
        "{text}"
    );

    let path = write_fmu(
        folder.path(),
        &model_description("{wrong}"),
        Some(&binary("integrator.so")),
    );
    let fmu = Fmu::open(&path).unwrap();
    let text = fmu
        .instantiate("stranger", false)
        .err()
        .unwrap()
        .to_string();
    assert_eq!(
        text,
        format!(
            "FMU {}: fmi2Instantiate of instance \"stranger\" failed; FMU log: fmi2Error \
             logStatusError: fmi2Instantiate: GUID {{wrong}} does not match {GUID}",
            path.display()
        )
    );

    let not_zip = folder.path().join("plain.fmu");
    std::fs::write(&not_zip, b"not a zip archive").unwrap();
    let text = Fmu::open(&not_zip).unwrap_err().to_string();
    assert!(
        text.contains("plain.fmu: not a valid FMU archive"),
        "{text}"
    );
    let text = Fmu::open(folder.path().join("absent.fmu"))
        .err()
        .unwrap()
        .to_string();
    assert!(text.contains("absent.fmu: cannot open"), "{text}");
}

#[test]
fn optional_functions_are_called_and_their_statuses_reported() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let u = fmu.real_ref("u").unwrap();
    let mut instance = initialized(&fmu, "optional");
    // This FMU has no fmi2DoStepStatus and refuses input derivatives (below): both are errors
    // that say so.
    let text = instance
        .get_status(StatusKind::DoStepStatus)
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("fmi2GetStatus returned fmi2Discard"),
        "{text}"
    );
    let text = instance
        .get_real_output_derivatives(&[u], &[1, 2], &mut [0.0])
        .unwrap_err()
        .to_string();
    assert!(text.contains("1 value references but 2 values"), "{text}");
    instance.do_step(0.0, 0.5).unwrap();
    assert_eq!(
        instance
            .get_real_status(StatusKind::LastSuccessfulTime)
            .unwrap(),
        0.5
    );
    let text = instance
        .set_real_input_derivatives(&[u], &[1], &[0.0])
        .unwrap_err()
        .to_string();
    assert!(
        text.starts_with("instance \"optional\": fmi2SetRealInputDerivatives returned fmi2Error"),
        "{text}"
    );
}

/// Asserts that `result` is the importer's refusal of `call` in `state`, with the message that
/// names both.
#[track_caller]
fn assert_refused<T: std::fmt::Debug>(
    result: Result<T, ImportError>,
    call: Call,
    state: InstanceState,
) {
    let error = result.unwrap_err();
    let text = error.to_string();
    assert!(
        matches!(error, ImportError::CallOrder { call: c, state: s, .. } if c == call && s == state),
        "{text}"
    );
    assert!(
        text.contains(&format!("{} is not allowed in state {state}", call.name()))
            && text.ends_with("the FMU was not called"),
        "{text}"
    );
}

/// The steps the FMU has made (its `steps` output; the state must allow fmi2GetInteger).
fn steps_made(fmu: &Fmu, instance: &mut Instance) -> i32 {
    let mut steps = [-1];
    instance
        .get_integer(&[fmu.integer_ref("steps").unwrap()], &mut steps)
        .unwrap();
    steps[0]
}

#[test]
fn a_step_before_initialization_is_refused_without_calling_the_fmu() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let mut instance = fmu.instantiate("early", false).unwrap();
    assert_refused(
        instance.do_step(0.0, 0.25),
        Call::DoStep,
        InstanceState::Instantiated,
    );
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    assert_refused(
        instance.do_step(0.0, 0.25),
        Call::DoStep,
        InstanceState::InitializationMode,
    );
    let error = instance.do_step(0.0, 0.25).unwrap_err().to_string();
    assert_eq!(
        error,
        "instance \"early\": fmi2DoStep is not allowed in state initializationMode (FMI 2.0 CS \
         allows it in: stepComplete); the FMU was not called"
    );
    assert_eq!(steps_made(&fmu, &mut instance), 0, "the FMU never stepped");
    instance.exit_initialization_mode().unwrap();
    instance.do_step(0.0, 0.25).unwrap();
    assert_eq!(steps_made(&fmu, &mut instance), 1);
}

#[test]
fn reading_before_initialization_is_refused() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let x = fmu.real_ref("x").unwrap();
    let mut instance = fmu.instantiate("eager", false).unwrap();
    assert_refused(
        instance.get_real(&[x], &mut [0.0]),
        Call::GetReal,
        InstanceState::Instantiated,
    );
    assert_refused(
        instance.get_string(&[60]),
        Call::GetString,
        InstanceState::Instantiated,
    );
    assert_refused(
        instance.get_boolean_status(StatusKind::Terminated),
        Call::GetBooleanStatus,
        InstanceState::Instantiated,
    );
}

#[test]
fn initialization_calls_out_of_order_are_refused() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let mut instance = fmu.instantiate("shuffled", false).unwrap();
    assert_refused(
        instance.exit_initialization_mode(),
        Call::ExitInitializationMode,
        InstanceState::Instantiated,
    );
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    assert_refused(
        instance.enter_initialization_mode(),
        Call::EnterInitializationMode,
        InstanceState::InitializationMode,
    );
    assert_refused(
        instance.setup_experiment(0.0, None),
        Call::SetupExperiment,
        InstanceState::InitializationMode,
    );
    instance.exit_initialization_mode().unwrap();
    assert_eq!(instance.state(), InstanceState::StepComplete);
    assert_refused(
        instance.setup_experiment(0.0, None),
        Call::SetupExperiment,
        InstanceState::StepComplete,
    );
    assert_refused(
        instance.exit_initialization_mode(),
        Call::ExitInitializationMode,
        InstanceState::StepComplete,
    );
}

#[test]
fn calls_after_terminate_are_refused_until_reset() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let u = fmu.real_ref("u").unwrap();
    let mut instance = initialized(&fmu, "finished");
    instance.do_step(0.0, 0.25).unwrap();
    instance.terminate().unwrap();
    assert_eq!(instance.state(), InstanceState::Terminated);
    assert_refused(
        instance.do_step(0.25, 0.25),
        Call::DoStep,
        InstanceState::Terminated,
    );
    assert_refused(
        instance.set_real(&[u], &[1.0]),
        Call::SetReal,
        InstanceState::Terminated,
    );
    assert_refused(
        instance.terminate(),
        Call::Terminate,
        InstanceState::Terminated,
    );
    // Results stay readable after fmi2Terminate.
    assert_eq!(
        steps_made(&fmu, &mut instance),
        1,
        "the refused step never ran"
    );
    instance.reset().unwrap();
    instance.set_real(&[u], &[1.0]).unwrap();
}

#[test]
fn calls_after_an_error_are_refused_but_reset_and_restore_are_allowed() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let [u, x] = ["u", "x"].map(|name| fmu.real_ref(name).unwrap());
    let mut instance = initialized(&fmu, "broken");
    instance.set_real(&[u], &[1.0]).unwrap();
    instance.do_step(0.0, 0.5).unwrap();
    let saved = instance.get_fmu_state().unwrap();
    // h = 0: the FMU returns fmi2Error.
    assert!(matches!(
        instance.do_step(0.5, 0.0),
        Err(ImportError::Call { .. })
    ));
    assert_eq!(instance.state(), InstanceState::Error);
    assert_refused(
        instance.do_step(0.5, 0.5),
        Call::DoStep,
        InstanceState::Error,
    );
    assert_refused(
        instance.set_real(&[u], &[2.0]),
        Call::SetReal,
        InstanceState::Error,
    );
    assert_refused(instance.terminate(), Call::Terminate, InstanceState::Error);
    // Restoring a state saved before the error goes back to the state it was saved in.
    instance.set_fmu_state(&saved).unwrap();
    assert_eq!(instance.state(), InstanceState::StepComplete);
    instance.do_step(0.5, 0.5).unwrap();
    let mut value = [0.0];
    instance.get_real(&[x], &mut value).unwrap();
    assert_eq!(value, [1.0]);
}

/// Set by [`the_call_trace_lists_every_call_in_order`] for its child process.
const TRACE_CHILD: &str = "SRTHS_TRACE_TEST_CHILD";

/// A short life cycle, traced when run as the child of the trace test (a no-op otherwise).
#[test]
fn call_trace_child() {
    if std::env::var_os(TRACE_CHILD).is_none() {
        return;
    }
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    let [u, x] = ["u", "x"].map(|name| fmu.real_ref(name).unwrap());
    let mut instance = initialized(&fmu, "traced");
    instance.set_real(&[u], &[2.0]).unwrap();
    instance.do_step(0.0, 0.25).unwrap();
    let mut value = [0.0];
    instance.get_real(&[x], &mut value).unwrap();
    let _ = instance.do_step(0.25, 0.0);
    let _ = instance.do_step(0.25, 0.25);
}

#[test]
fn the_call_trace_lists_every_call_in_order() {
    let run = |trace: Option<&str>| {
        let mut command = std::process::Command::new(std::env::current_exe().unwrap());
        command
            .args([
                "--exact",
                "call_trace_child",
                "--nocapture",
                "--test-threads=1",
            ])
            .env(TRACE_CHILD, "1")
            .env_remove(srths_fmi_import::TRACE_VAR);
        if let Some(value) = trace {
            command.env(srths_fmi_import::TRACE_VAR, value);
        }
        let output = command.output().unwrap();
        assert!(output.status.success(), "{output:?}");
        String::from_utf8(output.stderr)
            .unwrap()
            .lines()
            .filter_map(|line| line.strip_prefix("srths fmi trace: "))
            .map(str::to_owned)
            .collect::<Vec<_>>()
    };
    let lines = run(Some("1"));
    let guid = GUID;
    let expected_start = [
        format!(
            "instance \"traced\": fmi2Instantiate(instanceName = \"traced\", fmuType = \
             fmi2CoSimulation, fmuGUID = \"{guid}\", fmuResourceLocation = "
        ),
        "instance \"traced\": fmi2SetupExperiment(tolerance = None, startTime = 0.0, stopTime = \
         None) -> fmi2OK, state instantiated"
            .to_owned(),
        "instance \"traced\": fmi2EnterInitializationMode() -> fmi2OK, state initializationMode"
            .to_owned(),
        "instance \"traced\": fmi2ExitInitializationMode() -> fmi2OK, state stepComplete"
            .to_owned(),
        "instance \"traced\": fmi2SetReal(vr = [20], nvr = 1, value = [2.0]) -> fmi2OK, state \
         stepComplete"
            .to_owned(),
        "instance \"traced\": fmi2DoStep(currentCommunicationPoint = 0.0, \
         communicationStepSize = 0.25, noSetFMUStatePriorToCurrentPoint = true) -> fmi2OK, \
         state stepComplete"
            .to_owned(),
        "instance \"traced\": fmi2GetReal(vr = [30], nvr = 1, value = [0.5]) -> fmi2OK, state \
         stepComplete"
            .to_owned(),
        "instance \"traced\": fmi2DoStep(currentCommunicationPoint = 0.25, \
         communicationStepSize = 0.0, noSetFMUStatePriorToCurrentPoint = true) -> fmi2Error, \
         state error"
            .to_owned(),
        "instance \"traced\": fmi2FreeInstance() -> fmi2OK, state error".to_owned(),
    ];
    assert_eq!(lines.len(), expected_start.len(), "{lines:#?}");
    assert!(lines[0].starts_with(&expected_start[0]), "{lines:#?}");
    assert!(lines[0].ends_with("loggingOn = false) -> fmi2OK, state instantiated"));
    assert_eq!(
        lines[1..],
        expected_start[1..],
        "the refused step is no FMI call"
    );
    // Off by default, and only `1` turns it on.
    assert_eq!(run(None), Vec::<String>::new());
    assert_eq!(run(Some("0")), Vec::<String>::new());
}

#[test]
fn the_call_trace_goes_to_its_log_target_when_that_is_enabled() {
    let (_folder, path) = good_fmu();
    let fmu = Fmu::open(&path).unwrap();
    // The recorder enables every target at level trace, srths::fmi_trace included.
    recorder();
    let mut instance = initialized(&fmu, "logged trace");
    instance.do_step(0.0, 0.25).unwrap();
    let traced: Vec<(log::Level, String)> = logged_containing("instance \"logged trace\": fmi2")
        .into_iter()
        .filter(|(_, target, _)| target == srths_fmi_import::TRACE_TARGET)
        .map(|(level, _, message)| (level, message))
        .collect();
    let calls: Vec<&str> = traced
        .iter()
        .map(|(_, m)| m.split('(').next().unwrap())
        .collect();
    assert_eq!(
        calls,
        [
            "instance \"logged trace\": fmi2Instantiate",
            "instance \"logged trace\": fmi2SetupExperiment",
            "instance \"logged trace\": fmi2EnterInitializationMode",
            "instance \"logged trace\": fmi2ExitInitializationMode",
            "instance \"logged trace\": fmi2DoStep",
        ],
        "{traced:#?}"
    );
    assert!(traced.iter().all(|(level, _)| *level == log::Level::Trace));
}
