//! The call rules of the FMI 2.0 facade (`srths_fmi::instance::RULES`) against the standard,
//! and the instance's methods against the rules.
//!
//! The standard's table is transcribed here on its own, not derived from the layer: FMI 2.0
//! (2.0.4 and 2.0.5 word for word), section 4.2.4 "State Machine of Calling Sequence from
//! Master to Slave", the table of the functions allowed in each state for Co-Simulation.

mod common;

use common::{Lag, MODE, U, Y};
use srths_fmi::instance::{Call, Next, RULES};
use srths_fmi::{FmiError, Instance, Phase, guid};

/// The columns of the standard's table, in its order.
const COLUMNS: [&str; 10] = [
    "start, end",
    "instantiated",
    "Initialization Mode",
    "stepComplete",
    "stepInProgress",
    "stepFailed",
    "stepCanceled",
    "terminated",
    "error",
    "fatal",
];

/// The standard's rows: one cell per column of [`COLUMNS`]; `x`: allowed; a digit: allowed
/// under the condition of that number (1, 2, 3, 6: for some variables; 7, 8: the values are
/// for debugging only); `.`: not allowed (an empty cell in the standard).
const STANDARD: [(&str, &str); 34] = [
    ("fmi2GetTypesPlatform", "x x x x x x x x x ."),
    ("fmi2GetVersion", "x x x x x x x x x ."),
    ("fmi2SetDebugLogging", ". x x x x x x x x ."),
    ("fmi2Instantiate", "x . . . . . . . . ."),
    ("fmi2FreeInstance", ". x x x . x x x x ."),
    ("fmi2SetupExperiment", ". x . . . . . . . ."),
    ("fmi2EnterInitializationMode", ". x . . . . . . . ."),
    ("fmi2ExitInitializationMode", ". . x . . . . . . ."),
    ("fmi2Terminate", ". . . x . x . . . ."),
    ("fmi2Reset", ". x x x . x x x x ."),
    ("fmi2GetReal", ". . 2 x . 8 7 x 7 ."),
    ("fmi2GetInteger", ". . 2 x . 8 7 x 7 ."),
    ("fmi2GetBoolean", ". . 2 x . 8 7 x 7 ."),
    ("fmi2GetString", ". . 2 x . 8 7 x 7 ."),
    ("fmi2SetReal", ". 1 3 6 . . . . . ."),
    ("fmi2SetInteger", ". 1 3 6 . . . . . ."),
    ("fmi2SetBoolean", ". 1 3 6 . . . . . ."),
    ("fmi2SetString", ". 1 3 6 . . . . . ."),
    ("fmi2GetFMUstate", ". x x x . 8 7 x 7 ."),
    ("fmi2SetFMUstate", ". x x x . x x x x ."),
    ("fmi2FreeFMUstate", ". x x x . x x x x ."),
    ("fmi2SerializedFMUstateSize", ". x x x . x x x x ."),
    ("fmi2SerializeFMUstate", ". x x x . x x x x ."),
    ("fmi2DeSerializeFMUstate", ". x x x . x x x x ."),
    ("fmi2GetDirectionalDerivative", ". . x x . 8 7 x 7 ."),
    ("fmi2SetRealInputDerivatives", ". x x x . . . . . ."),
    ("fmi2GetRealOutputDerivatives", ". . . x . 8 x x 7 ."),
    ("fmi2DoStep", ". . . x . . . . . ."),
    ("fmi2CancelStep", ". . . . x . . . . ."),
    ("fmi2GetStatus", ". . . x x x . x . ."),
    ("fmi2GetRealStatus", ". . . x x x . x . ."),
    ("fmi2GetIntegerStatus", ". . . x x x . x . ."),
    ("fmi2GetBooleanStatus", ". . . x x x . x . ."),
    ("fmi2GetStringStatus", ". . . x x x . x . ."),
];

/// The layer's phase of each column of the standard: none for "start, end" (no instance) and
/// for the states of a pending, failed or cancelled step (these FMUs never return fmi2Pending
/// or fmi2Discard).
fn phase_of(column: &str) -> Option<Phase> {
    match column {
        "instantiated" => Some(Phase::Instantiated),
        "Initialization Mode" => Some(Phase::Initialization),
        "stepComplete" => Some(Phase::StepComplete),
        "terminated" => Some(Phase::Terminated),
        "error" => Some(Phase::Error),
        "fatal" => Some(Phase::Fatal),
        _ => None,
    }
}

/// Where the layer departs from the standard on purpose: (function, phase, allowed by the
/// layer). fmi2FreeInstance releases the instance after a caught panic (the standard allows no
/// call at all after fmi2Fatal).
const DEVIATIONS: &[(&str, Phase, bool)] = &[("fmi2FreeInstance", Phase::Fatal, true)];

/// The phases the standard's row of `function` allows, with the deviations.
fn standard_phases(function: &str) -> Vec<Phase> {
    let (_, cells) = STANDARD
        .iter()
        .find(|(f, _)| *f == function)
        .unwrap_or_else(|| panic!("{function} is not in the standard's table"));
    let cells: Vec<&str> = cells.split(' ').collect();
    assert_eq!(cells.len(), COLUMNS.len(), "row of {function}");
    Phase::ALL
        .into_iter()
        .filter(|&p| {
            let standard = COLUMNS
                .iter()
                .zip(&cells)
                .any(|(col, cell)| phase_of(col) == Some(p) && *cell != ".");
            DEVIATIONS
                .iter()
                .find(|(f, q, _)| *f == function && *q == p)
                .map_or(standard, |&(_, _, allowed)| allowed)
        })
        .collect()
}

#[test]
fn every_rule_allows_the_phases_of_the_standard_table() {
    assert_eq!(RULES.len(), STANDARD.len());
    for (rule, (function, _)) in RULES.iter().zip(STANDARD) {
        assert_eq!(
            rule.call.name(),
            function,
            "the rows follow the standard's order"
        );
        let ours: Vec<Phase> = rule.allowed.iter().collect();
        assert_eq!(ours, standard_phases(function), "{function}");
    }
}

#[test]
fn every_call_name_is_a_function_of_the_standard() {
    let standard: Vec<&str> = STANDARD.iter().map(|(f, _)| *f).collect();
    let mut names: Vec<&str> = Call::ALL.iter().map(|c| c.name()).collect();
    for (call, name) in Call::ALL.iter().zip(&names) {
        assert!(standard.contains(name), "{call:?}: {name}");
        assert_eq!(*name, format!("fmi2{call:?}"));
        assert_eq!(call.rule().call, *call);
    }
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 34, "34 distinct functions");
}

#[test]
fn every_transition_is_the_standard_state_machine() {
    // Section 4.2.4's state machine (and 2.1.8 for fmi2SetFMUstate, which makes the saved
    // state the current one); every other call leaves the state as it is when it succeeds.
    for rule in &RULES {
        let want = match rule.call {
            Call::Instantiate | Call::Reset => Next::To(Phase::Instantiated),
            Call::EnterInitializationMode => Next::To(Phase::Initialization),
            Call::ExitInitializationMode => Next::To(Phase::StepComplete),
            Call::Terminate => Next::To(Phase::Terminated),
            Call::SetFMUstate => Next::Restored,
            Call::FreeInstance => Next::Freed,
            _ => Next::Stay,
        };
        assert_eq!(rule.next, want, "{}", rule.call.name());
    }
}

/// A Lag instance in `phase`, and a state saved in it (None in Fatal).
fn in_phase(phase: Phase) -> (Instance<Lag>, Option<Vec<u8>>) {
    let mut i = Instance::<Lag>::new("lag", &guid::<Lag>(), true, false).expect("instantiate");
    if phase != Phase::Instantiated {
        i.enter_initialization_mode().unwrap();
    }
    if !matches!(phase, Phase::Instantiated | Phase::Initialization) {
        i.exit_initialization_mode().unwrap();
    }
    match phase {
        Phase::Terminated => i.terminate().unwrap(),
        Phase::Error => {
            i.set_integer(&[MODE.vr], &[1]).unwrap();
            i.do_step(0.0, 0.01).unwrap_err();
        }
        Phase::Fatal => i.set_fatal(),
        _ => {}
    }
    assert_eq!(i.phase(), phase);
    let saved = (phase != Phase::Fatal).then(|| i.serialize_state().unwrap());
    (i, saved)
}

/// Calls the instance method of `call` (if it has one) with arguments that are good in every
/// phase that allows it; `saved` is a state saved in the same phase.
fn invoke(i: &mut Instance<Lag>, call: Call, saved: &[u8]) -> Option<Result<(), FmiError>> {
    let mut r = [0.0];
    let mut n = [0];
    let mut b = [false];
    let mut s = [String::new()];
    Some(match call {
        Call::SetDebugLogging => i.set_debug_logging(true, &[]),
        Call::SetupExperiment => i.setup_experiment(0.0, None),
        Call::EnterInitializationMode => i.enter_initialization_mode(),
        Call::ExitInitializationMode => i.exit_initialization_mode(),
        Call::Terminate => i.terminate(),
        Call::Reset => i.reset(),
        Call::GetReal => i.get_real(&[Y.vr], &mut r),
        Call::GetInteger => i.get_integer(&[common::STEPS.vr], &mut n),
        Call::GetBoolean => i.get_boolean(&[common::SETTLED.vr], &mut b),
        Call::GetString => i.get_string(&[common::ECHO.vr], &mut s),
        Call::SetReal => i.set_real(&[U.vr], &[0.5]),
        Call::SetInteger => i.set_integer(&[MODE.vr], &[0]),
        Call::SetBoolean => i.set_boolean(&[common::HOLD.vr], &[false]),
        Call::SetString => i.set_string(&[common::TAG.vr], &["t1"]),
        Call::GetFMUstate => i.serialize_state().map(drop),
        Call::SetFMUstate => i.deserialize_state(saved),
        Call::DeSerializeFMUstate => i.check_state(saved),
        Call::DoStep => i.do_step(i.time(), 0.01),
        Call::GetRealStatus => i.last_successful_time().map(drop),
        _ => return None,
    })
}

#[test]
fn every_method_is_legal_exactly_where_its_rule_says_and_moves_as_it_says() {
    // A state to pass in the Fatal phase, where the instance cannot save one.
    let (_, error_state) = in_phase(Phase::Error);
    let mut checked = 0;
    for phase in Phase::ALL {
        for call in Call::ALL {
            let (mut i, saved) = in_phase(phase);
            let saved = saved.unwrap_or_else(|| error_state.clone().unwrap());
            let Some(result) = invoke(&mut i, call, &saved) else {
                continue;
            };
            let rule = call.rule();
            let illegal = result
                .as_ref()
                .is_err_and(|e| e.message.contains("illegal call"));
            assert_eq!(
                illegal,
                !rule.allowed.contains(phase),
                "{} in {phase:?}: {result:?}",
                call.name()
            );
            if rule.allowed.contains(phase) {
                assert_eq!(result, Ok(()), "{} in {phase:?}", call.name());
                // (Restored: the state was saved in this phase.)
                let after = match rule.next {
                    Next::To(p) => p,
                    Next::Stay | Next::Restored | Next::Freed => phase,
                };
                assert_eq!(i.phase(), after, "{} in {phase:?}", call.name());
            } else {
                let e = result.unwrap_err();
                assert!(e.message.starts_with(call.name()), "{}", e.message);
                assert_eq!(i.phase(), phase, "a refused call changes nothing");
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 19 * Phase::ALL.len());
}
