//! The pure-Rust instance (`srths_fmi::Instance`): state machine, checks, logging and states,
//! without any C pointer.

mod common;

use common::{COUNTER_TICK, Counter, K, Lag, TAU, U, Y};
use srths_fmi::instance::Category;
use srths_fmi::{Instance, MAX_INTERNAL_STEPS, Phase, guid};

fn lag() -> Instance<Lag> {
    Instance::new("lag", &guid::<Lag>(), true, true).expect("instantiate")
}

#[test]
fn the_state_machine_moves_through_the_fmi_phases() {
    let mut i = lag();
    assert_eq!(i.phase(), Phase::Instantiated);
    i.setup_experiment(1.0, Some(2.0)).unwrap();
    assert_eq!(i.time(), 1.0);
    i.enter_initialization_mode().unwrap();
    assert_eq!(i.phase(), Phase::Initialization);
    i.exit_initialization_mode().unwrap();
    assert_eq!(i.phase(), Phase::StepComplete);
    assert!(i.model().is_some());
    i.do_step(1.0, 0.5).unwrap();
    assert_eq!(i.time(), 1.5);
    let e = i.do_step(1.5, 0.75).unwrap_err();
    assert!(e.message.contains("stopTime"), "{}", e.message);
    i.terminate().unwrap();
    assert_eq!(i.phase(), Phase::Terminated);
    i.reset().unwrap();
    assert_eq!((i.phase(), i.time()), (Phase::Instantiated, 0.0));
    assert!(i.model().is_none());
}

#[test]
fn instantiation_checks_type_guid_and_name() {
    let g = guid::<Lag>();
    let fails = |name: &str, guid: &str, cs: bool| match Instance::<Lag>::new(name, guid, cs, true)
    {
        Ok(_) => panic!("instantiated {name:?} {guid} co-simulation = {cs}"),
        Err(e) => e,
    };
    assert!(fails("x", &g, false).contains("Co-Simulation"));
    assert!(fails("x", &guid::<Counter>(), true).contains("GUID mismatch"));
    assert!(fails("", &g, true).contains("empty"));
    assert_ne!(guid::<Lag>(), guid::<Counter>());
}

#[test]
fn a_rejected_set_writes_nothing() {
    let mut i = lag();
    i.enter_initialization_mode().unwrap();
    let e = i.set_real(&[TAU.vr, K.vr], &[0.2, 99.0]).unwrap_err();
    assert!(
        e.message.contains("'k'") && e.message.contains("outside [-10, 10]"),
        "{}",
        e.message
    );
    let mut out = [0.0; 2];
    i.get_real(&[TAU.vr, K.vr], &mut out).unwrap();
    assert_eq!(out, [0.1, 2.0]);
    let e = i.set_real(&[TAU.vr], &[0.2, 0.3]).unwrap_err();
    assert!(
        e.message.contains("1 references but 2 values"),
        "{}",
        e.message
    );
}

#[test]
fn the_log_mask_filters_categories() {
    let mut i = lag();
    assert!(i.take_log().is_empty(), "Instance::new logs nothing itself");
    i.set_debug_logging(false, &["logEvents"]).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    assert!(i.take_log().is_empty());
    i.set_debug_logging(true, &["logAll"]).unwrap();
    i.reset().unwrap();
    let log = i.take_log();
    assert_eq!(log.len(), 1);
    assert_eq!(log[0].category, Category::Events);
    let quiet = Instance::<Lag>::new("q", &guid::<Lag>(), true, false).unwrap();
    drop(quiet);
}

#[test]
fn states_round_trip_and_foreign_states_are_rejected() {
    let mut i = lag();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.set_real(&[U.vr], &[1.0]).unwrap();
    i.do_step(0.0, 0.01).unwrap();
    let bytes = i.serialize_state().unwrap();
    i.do_step(0.01, 0.01).unwrap();
    let mut y = [0.0];
    i.get_real(&[Y.vr], &mut y).unwrap();
    i.deserialize_state(&bytes).unwrap();
    assert_eq!(i.time(), 0.01);
    i.do_step(0.01, 0.01).unwrap();
    let mut again = [0.0];
    i.get_real(&[Y.vr], &mut again).unwrap();
    assert_eq!(y[0].to_bits(), again[0].to_bits());
    // A state of another model (another GUID) is refused, even with a valid checksum.
    let mut c = Instance::<Counter>::new("c", &guid::<Counter>(), true, false).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    let foreign = c.serialize_state().unwrap();
    let e = i.deserialize_state(&foreign).unwrap_err();
    assert!(e.message.contains("another FMU"), "{}", e.message);
    let e = i.check_state(&foreign).unwrap_err();
    assert!(
        e.message.starts_with("fmi2DeSerializeFMUstate"),
        "{}",
        e.message
    );
    assert_eq!(i.time(), 0.02, "a rejected state changes nothing");
}

#[test]
fn getters_in_initialization_mode_build_the_model() {
    // Reading any variable in initialisation mode builds the model from the parameters set so
    // far, so an inconsistent intermediate parameter set makes even a parameter read fail
    // (with the model's message); consistent parameters read back fine.
    let mut i = lag();
    i.enter_initialization_mode().unwrap();
    i.set_boolean(&[common::FROZEN.vr], &[true]).unwrap();
    i.set_real(&[K.vr], &[0.0]).unwrap();
    let mut tau = [0.0];
    let e = i.get_real(&[TAU.vr], &mut tau).unwrap_err();
    assert!(
        e.message.contains("fmi2GetReal") && e.message.contains("frozen"),
        "{}",
        e.message
    );
    i.set_real(&[K.vr], &[1.0]).unwrap();
    i.get_real(&[TAU.vr], &mut tau).unwrap();
    assert_eq!(tau, [0.1]);
}

/// Issue 12, item 8: a step that needs more than MAX_INTERNAL_STEPS internal steps of the model
/// (h = 1e300 s never returned, 1e6 s took minutes) is refused with fmi2Error before the model
/// runs; nothing changes and the instance stays usable. The cap itself is a legal step.
#[test]
fn a_step_beyond_the_internal_step_cap_is_refused_and_changes_nothing() {
    let mut c = Instance::<Counter>::new("c", &guid::<Counter>(), true, false).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    let cap = MAX_INTERNAL_STEPS as f64 * COUNTER_TICK;
    for h in [1e300, 1e6, f64::MAX, cap * (1.0 + 1e-12)] {
        let e = c.do_step(0.0, h).unwrap_err();
        assert!(
            e.message.contains("internal steps")
                && e.message.contains(&MAX_INTERNAL_STEPS.to_string()),
            "{}",
            e.message
        );
        assert_eq!((c.phase(), c.time()), (Phase::StepComplete, 0.0));
        assert_eq!(c.model().unwrap().steps(), 0);
    }
    c.do_step(0.0, cap).unwrap();
    c.do_step(cap, COUNTER_TICK).unwrap();
    assert_eq!(c.model().unwrap().steps(), 2);
    // The models of the workspace state the cap in seconds of model time in their docs.
    assert_eq!(cap, 256.0);
}

/// FMI 2.0, section 4.2.4: fmi2GetRealStatus is not allowed in the error state (the layer
/// answered fmi2LastSuccessfulTime there before its rules became one table checked against
/// the standard's).
#[test]
fn the_step_status_is_refused_in_the_error_state() {
    let mut i = lag();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.01).unwrap();
    assert_eq!(i.last_successful_time(), Ok(0.01));
    i.set_integer(&[common::MODE.vr], &[1]).unwrap();
    i.do_step(0.01, 0.01).unwrap_err();
    assert_eq!(i.phase(), Phase::Error);
    let e = i.last_successful_time().unwrap_err();
    assert_eq!(
        e.message,
        "fmi2GetRealStatus: illegal call in state Error (allowed in: StepComplete, Terminated)"
    );
}

/// The eighth byte of a state is its format version: a state of another version is refused,
/// naming both, even with a valid checksum; the instance is unchanged.
#[test]
fn a_state_of_another_format_version_is_refused_naming_both_versions() {
    use sha2::{Digest, Sha256};
    let mut i = lag();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    let mut bytes = i.serialize_state().unwrap();
    assert_eq!(
        &bytes[..8],
        b"srthsFS\x01",
        "version 1, the layout of every earlier build"
    );
    i.do_step(0.0, 0.01).unwrap();
    bytes[7] = 2;
    let end = bytes.len() - 32;
    let check = Sha256::digest(&bytes[..end]);
    bytes[end..].copy_from_slice(&check);
    let want = "rejected FMU state: state format version 2, this FMU reads version 1";
    let e = i.deserialize_state(&bytes).unwrap_err();
    assert_eq!(e.message, format!("fmi2SetFMUstate: {want}"));
    let e = i.check_state(&bytes).unwrap_err();
    assert_eq!(e.message, format!("fmi2DeSerializeFMUstate: {want}"));
    assert_eq!((i.phase(), i.time()), (Phase::StepComplete, 0.01));
}
