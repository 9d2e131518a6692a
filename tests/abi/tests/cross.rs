//! Across FMUs: a state serialised by one FMU is rejected by every other one, and so is a
//! component (fmi2Component) of another srths FMU.

use std::ffi::c_char;

use srths_abi_tests::Instance;
use srths_abi_tests::cases::CASES;
use srths_abi_tests::checks::{Case, foreign_fmu_state_is_rejected, initialize, run};
use srths_abi_tests::ffi::{
    DO_STEP_STATUS, ERROR, FMI2_CS_FUNCTIONS, FmuState, LAST_SUCCESSFUL_TIME, TERMINATED,
};

/// Each registered FMU's case (srths_abi_tests::cases), 8 steps before the state is taken.
fn cases() -> Vec<Case> {
    CASES
        .iter()
        .map(|case| Case { steps: 8, ..*case })
        .collect()
}

#[test]
fn a_state_of_another_fmu_is_rejected() {
    let cases = cases();
    for a in &cases {
        for b in cases.iter().filter(|b| b.fmu != a.fmu) {
            foreign_fmu_state_is_rejected(a, b);
        }
    }
}

/// Every function of FMU `b` that takes a component, called with a live, initialised component
/// of FMU `a` (a host bug the standard does not rule out: two FMUs loaded in one process, the
/// handles mixed up). Each must answer fmi2Error without touching the instance: nothing logged
/// through its logger, fmi2FreeInstance does not free it, and `a` steps on afterwards with the
/// results of an instance that was never passed around, bit for bit.
fn component_is_refused_by_another_fmu(a: &Case, b: &Case) {
    const BEFORE: usize = 2;
    const AFTER: usize = 3;
    let reference = {
        let inst = Instance::named(a.fmu(), "reference");
        initialize(&inst, &[]);
        run(&inst, a, 0, BEFORE + AFTER, 1.0)
    };
    let inst = Instance::named(a.fmu(), "passed-around");
    initialize(&inst, &[]);
    run(&inst, a, 0, BEFORE, 1.0);
    inst.take_log();
    let x = &b.fmu().lib.fmi;
    let c = inst.c;
    let t = BEFORE as f64 * a.h();
    let mut st: FmuState = std::ptr::null_mut();
    let mut real = 0.0;
    let mut int = 0;
    let mut size = 0usize;
    let mut text: *const c_char = std::ptr::null();
    let mut bytes = [0u8; 16];
    let vr = 0u32;
    let statuses = unsafe {
        [
            (x.fmi2DoStep)(c, t, b.h(), 0),
            (x.fmi2GetReal)(c, &vr, 1, &mut real),
            (x.fmi2SetReal)(c, &vr, 1, &real),
            (x.fmi2GetInteger)(c, &vr, 1, &mut int),
            (x.fmi2SetInteger)(c, &vr, 1, &int),
            (x.fmi2GetBoolean)(c, &vr, 1, &mut int),
            (x.fmi2SetBoolean)(c, &vr, 1, &int),
            (x.fmi2GetString)(c, &vr, 1, &mut text),
            (x.fmi2SetString)(c, &vr, 1, &c"x".as_ptr()),
            (x.fmi2SetDebugLogging)(c, 1, 0, std::ptr::null()),
            (x.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
            (x.fmi2EnterInitializationMode)(c),
            (x.fmi2ExitInitializationMode)(c),
            (x.fmi2Reset)(c),
            (x.fmi2GetFMUstate)(c, &mut st),
            (x.fmi2SetFMUstate)(c, st),
            (x.fmi2SerializedFMUstateSize)(c, st, &mut size),
            (x.fmi2SerializeFMUstate)(c, st, bytes.as_mut_ptr().cast(), bytes.len()),
            (x.fmi2DeSerializeFMUstate)(c, bytes.as_ptr().cast(), bytes.len(), &mut st),
            (x.fmi2FreeFMUstate)(c, &mut st),
            (x.fmi2GetDirectionalDerivative)(c, &vr, 1, &vr, 1, &real, &mut real),
            (x.fmi2SetRealInputDerivatives)(c, &vr, 1, &int, &real),
            (x.fmi2GetRealOutputDerivatives)(c, &vr, 1, &int, &mut real),
            (x.fmi2CancelStep)(c),
            (x.fmi2GetStatus)(c, DO_STEP_STATUS, &mut int),
            (x.fmi2GetRealStatus)(c, LAST_SUCCESSFUL_TIME, &mut real),
            (x.fmi2GetIntegerStatus)(c, DO_STEP_STATUS, &mut int),
            (x.fmi2GetBooleanStatus)(c, TERMINATED, &mut int),
            (x.fmi2GetStringStatus)(c, DO_STEP_STATUS, &mut text),
            (x.fmi2Terminate)(c),
        ]
    };
    // Every function but fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate and
    // fmi2FreeInstance (called below: it returns nothing).
    assert_eq!(statuses.len(), FMI2_CS_FUNCTIONS.len() - 4);
    for (i, s) in statuses.iter().enumerate() {
        assert_eq!(
            *s, ERROR,
            "call #{i} into {} with a component of {}",
            b.fmu, a.fmu
        );
    }
    assert!(
        st.is_null(),
        "{} made a state of a foreign component",
        b.fmu
    );
    unsafe { (x.fmi2FreeInstance)(c) };
    assert_eq!(
        inst.take_log(),
        vec![],
        "{} logged through the callbacks of an instance of {}",
        b.fmu,
        a.fmu
    );
    let after = run(&inst, a, BEFORE, AFTER, 1.0);
    assert!(
        after[..] == reference[BEFORE..],
        "the instance of {} changed after its component went to {}",
        a.fmu,
        b.fmu
    );
}

#[test]
fn a_component_of_another_fmu_is_refused() {
    for a in CASES {
        for b in CASES.iter().filter(|b| b.fmu != a.fmu) {
            component_is_refused_by_another_fmu(a, b);
        }
    }
}
