//! Generic C-ABI checks of an srths FMU. Each FMU's test file describes itself with a
//! [`Case`] and calls these functions; value references come from the model description.

use std::ffi::{CStr, c_char, c_int};

use crate::description::{BaseType, Causality, HostLookups};
use crate::ffi::{self, DISCARD, ERROR, FMI2_CS_FUNCTIONS, FmuState, OK};
use crate::fmu::{Fmu, Instance, Options, exported_symbols, fmu};
use crate::logger::{LogRecord, assert_escaped, assert_one_error};

/// What the generic checks need to know about an FMU beyond its model description.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// Short FMU name: the binary is `libsrths_<fmu>.so`.
    pub fmu: &'static str,
    /// Parameters whose physical range is strictly positive (zero and negatives rejected).
    pub positive_parameters: &'static [&'static str],
    /// The excitation of a run: each input is `amplitude * sin(2 pi frequency t)` (SI units
    /// of the input; frequency in Hz).
    pub inputs: &'static [(&'static str, f64, f64)],
    /// Communication steps of one run (keep it short: a few hundred milliseconds of model time).
    pub steps: usize,
}

impl Case {
    /// The loaded FMU.
    pub fn fmu(&self) -> &'static Fmu {
        fmu(self.fmu)
    }

    /// The communication step: the DefaultExperiment step size.
    pub fn h(&self) -> f64 {
        self.fmu()
            .md
            .default_step()
            .expect("DefaultExperiment stepSize")
    }
}

/// Value references of the outputs of one type.
fn outputs(f: &Fmu, ty: BaseType) -> Vec<u32> {
    f.md.select(Causality::Output, ty)
        .iter()
        .map(|v| v.value_reference)
        .collect()
}

/// Every Real parameter with its start value.
fn real_parameters(f: &Fmu) -> Vec<(String, u32, f64)> {
    f.md.select(Causality::Parameter, BaseType::Real)
        .iter()
        .map(|v| {
            (
                v.name.clone(),
                v.value_reference,
                v.real_start().expect("parameter start"),
            )
        })
        .collect()
}

/// Asserts fmi2OK, showing the log otherwise.
#[track_caller]
pub fn ok(inst: &Instance, status: c_int, what: &str) {
    assert_eq!(status, OK, "{what} gave {status}: {:#?}", inst.take_log());
}

/// Asserts fmi2Error with exactly one logged error whose text contains the needles.
#[track_caller]
pub fn rejected(inst: &Instance, status: c_int, needles: &[&str]) -> String {
    assert_eq!(status, ERROR, "expected fmi2Error for {needles:?}");
    assert_one_error(&inst.take_log(), needles)
}

/// setupExperiment(0), enterInitializationMode, the given parameters, exitInitializationMode.
pub fn initialize(inst: &Instance, params: &[(&str, f64)]) {
    ok(inst, inst.setup(0.0), "fmi2SetupExperiment");
    ok(inst, inst.enter_init(), "fmi2EnterInitializationMode");
    if !params.is_empty() {
        ok(inst, inst.set_named(params), "fmi2SetReal(parameters)");
    }
    ok(inst, inst.exit_init(), "fmi2ExitInitializationMode");
}

/// All outputs (Real, Integer, Boolean) as bit patterns, for bit-exact comparisons.
pub fn output_bits(inst: &Instance) -> Vec<u64> {
    let f = inst.fmu;
    let mut bits: Vec<u64> = inst
        .get_real(&outputs(f, BaseType::Real))
        .unwrap_or_else(|s| panic!("fmi2GetReal(outputs) gave {s}: {:#?}", inst.take_log()))
        .iter()
        .map(|x| x.to_bits())
        .collect();
    let ints = inst
        .get_integer(&outputs(f, BaseType::Integer))
        .expect("Integer outputs");
    bits.extend(ints.iter().map(|&i| i as u32 as u64));
    let bools = inst
        .get_boolean(&outputs(f, BaseType::Boolean))
        .expect("Boolean outputs");
    bits.extend(bools.iter().map(|&b| b as u32 as u64));
    bits
}

/// Sets the inputs of `case` at time `t`, scaled by `scale`.
pub fn set_inputs(inst: &Instance, case: &Case, t: f64, scale: f64) {
    let values: Vec<(&str, f64)> = case
        .inputs
        .iter()
        .map(|&(n, a, hz)| (n, scale * a * (2.0 * std::f64::consts::PI * hz * t).sin()))
        .collect();
    ok(inst, inst.set_named(&values), "fmi2SetReal(inputs)");
}

/// Runs `n` communication steps from step index `k0` (time `k0 h`) with the excitation scaled
/// by `scale`; returns the output bits after every step.
pub fn run(inst: &Instance, case: &Case, k0: usize, n: usize, scale: f64) -> Vec<Vec<u64>> {
    let h = case.h();
    (k0..k0 + n)
        .map(|k| {
            let t = k as f64 * h;
            set_inputs(inst, case, t, scale);
            ok(inst, inst.do_step(t, h), "fmi2DoStep");
            output_bits(inst)
        })
        .collect()
}

fn real_outputs_of(trace: &[Vec<u64>], n_real: usize) -> impl Iterator<Item = f64> + '_ {
    trace
        .iter()
        .flat_map(move |o| o[..n_real].iter().map(|&b| f64::from_bits(b)))
}

/// The whole life cycle: instantiate, setup, initialise with every parameter set to its
/// start value, get/set, many steps (finite, non-zero response), terminate, reset,
/// re-initialise, the same run again bit for bit, free. No call logs an error.
pub fn life_cycle(case: &Case) {
    let f = case.fmu();
    let version = unsafe { CStr::from_ptr((f.lib.fmi.fmi2GetVersion)()) };
    assert_eq!(version.to_str(), Ok("2.0"));
    let platform = unsafe { CStr::from_ptr((f.lib.fmi.fmi2GetTypesPlatform)()) };
    assert_eq!(platform.to_str(), Ok("default"));
    let inst = Instance::new(f);
    let starts: Vec<(String, u32, f64)> = real_parameters(f);
    let params: Vec<(&str, f64)> = starts.iter().map(|(n, _, x)| (n.as_str(), *x)).collect();
    ok(&inst, inst.setup(0.0), "fmi2SetupExperiment");
    ok(&inst, inst.enter_init(), "fmi2EnterInitializationMode");
    ok(&inst, inst.set_named(&params), "fmi2SetReal(parameters)");
    for v in f.md.select(Causality::CalculatedParameter, BaseType::Real) {
        assert!(
            inst.real(&v.name).is_finite(),
            "{} in initialisation mode",
            v.name
        );
    }
    ok(&inst, inst.exit_init(), "fmi2ExitInitializationMode");
    for (name, _, x) in &starts {
        assert_eq!(
            inst.real(name).to_bits(),
            x.to_bits(),
            "parameter {name} read back"
        );
    }
    let n_real = outputs(f, BaseType::Real).len();
    let first = run(&inst, case, 0, case.steps, 1.0);
    assert!(
        real_outputs_of(&first, n_real).all(f64::is_finite),
        "outputs not finite"
    );
    let peak = real_outputs_of(&first, n_real).fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(peak > 0.0, "the excitation produced no response");
    let t_end = case.steps as f64 * case.h();
    assert_eq!(inst.last_successful_time(), Ok(t_end));
    ok(&inst, inst.terminate(), "fmi2Terminate");
    assert_eq!(
        &output_bits(&inst),
        first.last().expect("steps > 0"),
        "outputs after terminate"
    );
    ok(&inst, inst.reset(), "fmi2Reset");
    initialize(&inst, &params);
    let second = run(&inst, case, 0, case.steps, 1.0);
    assert!(
        first == second,
        "the run after fmi2Reset differs from the first run"
    );
    ok(&inst, inst.terminate(), "fmi2Terminate");
    let errors: Vec<LogRecord> = inst
        .take_log()
        .into_iter()
        .filter(|r| r.status != OK)
        .collect();
    assert!(
        errors.is_empty(),
        "a correct life cycle logged errors: {errors:#?}"
    );
}

/// The binary exports exactly the 34 FMI 2.0 Co-Simulation functions and no other symbol.
pub fn exports_exactly_fmi2_cs(case: &Case) {
    let f = case.fmu();
    let got = exported_symbols(&f.lib.path).expect("read the dynamic symbol table");
    let mut want: Vec<String> = FMI2_CS_FUNCTIONS.iter().map(|s| s.to_string()).collect();
    want.sort();
    assert_eq!(FMI2_CS_FUNCTIONS.len(), 34);
    assert_eq!(got, want, "exported symbols of {}", f.lib.path.display());
}

/// Calls that are illegal in the current state return fmi2Error with a message naming the
/// function and the state, change nothing, and the instance goes on working.
pub fn illegal_calls_are_rejected(case: &Case) {
    let f = case.fmu();
    let h = case.h();
    let inst = Instance::new(f);
    inst.take_log();
    let out = outputs(f, BaseType::Real);
    // Instantiated.
    rejected(&inst, inst.do_step(0.0, h), &["fmi2DoStep", "Instantiated"]);
    rejected(
        &inst,
        inst.exit_init(),
        &["fmi2ExitInitializationMode", "Instantiated"],
    );
    rejected(&inst, inst.terminate(), &["fmi2Terminate", "Instantiated"]);
    assert_eq!(inst.get_real(&out), Err(ERROR));
    assert_one_error(&inst.take_log(), &["fmi2GetReal", "Instantiated"]);
    // Initialisation mode.
    ok(&inst, inst.setup(0.0), "fmi2SetupExperiment");
    ok(&inst, inst.enter_init(), "fmi2EnterInitializationMode");
    rejected(
        &inst,
        inst.enter_init(),
        &["fmi2EnterInitializationMode", "InitializationMode"],
    );
    rejected(
        &inst,
        inst.setup(0.0),
        &["fmi2SetupExperiment", "InitializationMode"],
    );
    rejected(
        &inst,
        inst.do_step(0.0, h),
        &["fmi2DoStep", "InitializationMode"],
    );
    rejected(
        &inst,
        inst.terminate(),
        &["fmi2Terminate", "InitializationMode"],
    );
    ok(&inst, inst.exit_init(), "fmi2ExitInitializationMode");
    // Initialised.
    rejected(
        &inst,
        inst.exit_init(),
        &["fmi2ExitInitializationMode", "StepComplete"],
    );
    rejected(
        &inst,
        inst.setup(0.0),
        &["fmi2SetupExperiment", "StepComplete"],
    );
    rejected(
        &inst,
        inst.enter_init(),
        &["fmi2EnterInitializationMode", "StepComplete"],
    );
    let trace = run(&inst, case, 0, 4, 1.0);
    ok(&inst, inst.terminate(), "fmi2Terminate");
    // Terminated: getters still work, steps and sets do not.
    assert_eq!(&output_bits(&inst), trace.last().expect("4 steps"));
    rejected(
        &inst,
        inst.do_step(4.0 * h, h),
        &["fmi2DoStep", "Terminated"],
    );
    rejected(&inst, inst.terminate(), &["fmi2Terminate", "Terminated"]);
    let input = case.inputs[0].0;
    rejected(
        &inst,
        inst.set_named(&[(input, 1.0)]),
        &["fmi2SetReal", "Terminated"],
    );
    ok(&inst, inst.reset(), "fmi2Reset");
    initialize(&inst, &[]);
    assert_eq!(
        run(&inst, case, 0, 4, 1.0),
        trace,
        "after the rejected calls and a reset"
    );
}

/// Unknown value references are rejected by every getter and setter, a rejected set writes
/// nothing (not even its valid entries).
pub fn unknown_value_references_are_rejected(case: &Case) {
    let f = case.fmu();
    let inst = Instance::new(f);
    initialize(&inst, &[]);
    inst.take_log();
    let bad = f.md.unknown_vr();
    let out = outputs(f, BaseType::Real)[0];
    for vrs in [vec![bad], vec![out, u32::MAX]] {
        assert_eq!(inst.get_real(&vrs), Err(ERROR));
        assert_one_error(
            &inst.take_log(),
            &["fmi2GetReal", "unknown value reference"],
        );
        assert_eq!(inst.get_integer(&vrs), Err(ERROR));
        assert_one_error(&inst.take_log(), &["fmi2GetInteger", "value reference"]);
        assert_eq!(inst.get_boolean(&vrs), Err(ERROR));
        assert_one_error(&inst.take_log(), &["fmi2GetBoolean", "value reference"]);
    }
    let input = inst.vr(case.inputs[0].0);
    ok(
        &inst,
        inst.set_real(&[input], &[0.25]),
        "fmi2SetReal(input)",
    );
    rejected(
        &inst,
        inst.set_real(&[input, bad], &[0.5, 0.5]),
        &["unknown value reference"],
    );
    assert_eq!(
        inst.get_real(&[input]),
        Ok(vec![0.25]),
        "a rejected set wrote a value"
    );
    rejected(
        &inst,
        inst.set_integer(&[bad], &[1]),
        &["fmi2SetInteger", "value reference"],
    );
    rejected(
        &inst,
        inst.set_boolean(&[bad], &[1]),
        &["fmi2SetBoolean", "value reference"],
    );
    assert!(inst.get_real(&[out]).is_ok());
}

/// A value reference of another type is rejected by the getters and setters of each type,
/// with a message naming the variable and both types.
pub fn wrong_types_are_rejected(case: &Case) {
    let f = case.fmu();
    let inst = Instance::new(f);
    initialize(&inst, &[]);
    inst.take_log();
    let out = f.md.select(Causality::Output, BaseType::Real)[0];
    let name = out.name.as_str();
    assert_eq!(inst.get_integer(&[out.value_reference]), Err(ERROR));
    assert_one_error(
        &inst.take_log(),
        &["fmi2GetInteger", name, "Real", "not Integer"],
    );
    assert_eq!(inst.get_boolean(&[out.value_reference]), Err(ERROR));
    assert_one_error(&inst.take_log(), &["fmi2GetBoolean", name, "not Boolean"]);
    get_string_rejects_a_real(&inst, out.value_reference, name);
    let input = inst.vr(case.inputs[0].0);
    rejected(
        &inst,
        inst.set_integer(&[input], &[1]),
        &["fmi2SetInteger", "not Integer"],
    );
    rejected(
        &inst,
        inst.set_boolean(&[input], &[1]),
        &["fmi2SetBoolean", "not Boolean"],
    );
    let s = c"x".as_ptr();
    let status = unsafe { (inst.f().fmi2SetString)(inst.c, &input, 1, &s) };
    rejected(&inst, status, &["fmi2SetString", "not String"]);
    for v in
        f.md.variables
            .iter()
            .filter(|v| v.variable_type.base_type() == BaseType::Integer)
    {
        assert_eq!(
            inst.get_real(&[v.value_reference]),
            Err(ERROR),
            "GetReal of Integer {}",
            v.name
        );
        assert_one_error(&inst.take_log(), &["fmi2GetReal", &v.name, "not Real"]);
    }
}

/// fmi2GetString of a Real value reference is fmi2Error and leaves the output untouched.
pub fn get_string_rejects_a_real(inst: &Instance, vr: u32, name: &str) {
    let mut p: *const c_char = std::ptr::null();
    let s = unsafe { (inst.f().fmi2GetString)(inst.c, &vr, 1, &mut p) };
    assert_eq!(s, ERROR);
    assert!(p.is_null(), "a rejected fmi2GetString wrote a pointer");
    assert_one_error(&inst.take_log(), &["fmi2GetString", name, "not String"]);
}

/// NULL pointers: a NULL component is refused by every function (fmi2FreeInstance(NULL) is a
/// no-op); NULL arrays with n > 0 and NULL FMUstate arguments are fmi2Error with a message
/// naming the argument; n = 0 with NULL arrays is a valid empty call. The instance goes on.
pub fn null_pointers_are_rejected(case: &Case) {
    let f = case.fmu();
    let x = &f.lib.fmi;
    let h = case.h();
    let nul = std::ptr::null_mut();
    let mut st: FmuState = nul;
    let mut real = 0.0;
    let mut int = 0;
    let mut size = 0usize;
    let mut text: *const c_char = std::ptr::null();
    let vr = 0u32;
    unsafe {
        (x.fmi2FreeInstance)(nul);
        let statuses = [
            (x.fmi2SetDebugLogging)(nul, 1, 0, std::ptr::null()),
            (x.fmi2SetupExperiment)(nul, 0, 0.0, 0.0, 0, 0.0),
            (x.fmi2EnterInitializationMode)(nul),
            (x.fmi2ExitInitializationMode)(nul),
            (x.fmi2Terminate)(nul),
            (x.fmi2Reset)(nul),
            (x.fmi2GetReal)(nul, &vr, 1, &mut real),
            (x.fmi2GetInteger)(nul, &vr, 1, &mut int),
            (x.fmi2GetBoolean)(nul, &vr, 1, &mut int),
            (x.fmi2GetString)(nul, &vr, 1, &mut text),
            (x.fmi2SetReal)(nul, &vr, 1, &real),
            (x.fmi2SetInteger)(nul, &vr, 1, &int),
            (x.fmi2SetBoolean)(nul, &vr, 1, &int),
            (x.fmi2SetString)(nul, &vr, 1, &text),
            (x.fmi2GetFMUstate)(nul, &mut st),
            (x.fmi2SetFMUstate)(nul, st),
            (x.fmi2FreeFMUstate)(nul, &mut st),
            (x.fmi2SerializedFMUstateSize)(nul, st, &mut size),
            (x.fmi2SerializeFMUstate)(nul, st, nul.cast(), 0),
            (x.fmi2DeSerializeFMUstate)(nul, std::ptr::null(), 0, &mut st),
            (x.fmi2GetDirectionalDerivative)(nul, &vr, 1, &vr, 1, &real, &mut real),
            (x.fmi2SetRealInputDerivatives)(nul, &vr, 1, &int, &real),
            (x.fmi2GetRealOutputDerivatives)(nul, &vr, 1, &int, &mut real),
            (x.fmi2DoStep)(nul, 0.0, h, 0),
            (x.fmi2CancelStep)(nul),
            (x.fmi2GetStatus)(nul, ffi::DO_STEP_STATUS, &mut int),
            (x.fmi2GetRealStatus)(nul, ffi::LAST_SUCCESSFUL_TIME, &mut real),
            (x.fmi2GetIntegerStatus)(nul, 0, &mut int),
            (x.fmi2GetBooleanStatus)(nul, ffi::TERMINATED, &mut int),
            (x.fmi2GetStringStatus)(nul, 0, &mut text),
        ];
        assert_eq!(statuses.len(), FMI2_CS_FUNCTIONS.len() - 4);
        for (i, s) in statuses.iter().enumerate() {
            assert_eq!(*s, ERROR, "function #{i} with a NULL component");
        }
    }
    let inst = Instance::new(f);
    initialize(&inst, &[]);
    inst.take_log();
    let c = inst.c;
    let out = outputs(f, BaseType::Real)[0];
    let input = inst.vr(case.inputs[0].0);
    let null_vr: *const u32 = std::ptr::null();
    unsafe {
        let s = (x.fmi2GetReal)(c, null_vr, 1, &mut real);
        rejected(&inst, s, &["fmi2GetReal", "vr is NULL"]);
        let s = (x.fmi2GetReal)(c, &out, 1, std::ptr::null_mut());
        rejected(&inst, s, &["fmi2GetReal", "value is NULL"]);
        let s = (x.fmi2SetReal)(c, null_vr, 1, &real);
        rejected(&inst, s, &["fmi2SetReal", "vr is NULL"]);
        let s = (x.fmi2SetReal)(c, &input, 1, std::ptr::null());
        rejected(&inst, s, &["fmi2SetReal", "value is NULL"]);
        let s = (x.fmi2GetInteger)(c, null_vr, 1, &mut int);
        rejected(&inst, s, &["fmi2GetInteger", "vr is NULL"]);
        let s = (x.fmi2SetInteger)(c, &input, 1, std::ptr::null());
        rejected(&inst, s, &["fmi2SetInteger", "value is NULL"]);
        let s = (x.fmi2GetBoolean)(c, &out, 1, std::ptr::null_mut());
        rejected(&inst, s, &["fmi2GetBoolean", "value is NULL"]);
        let s = (x.fmi2SetBoolean)(c, null_vr, 1, &int);
        rejected(&inst, s, &["fmi2SetBoolean", "vr is NULL"]);
        let s = (x.fmi2GetString)(c, &out, 1, std::ptr::null_mut());
        rejected(&inst, s, &["fmi2GetString", "value is NULL"]);
        let s = (x.fmi2SetString)(c, &input, 1, std::ptr::null());
        rejected(&inst, s, &["fmi2SetString", "value is NULL"]);
        let one_null: *const c_char = std::ptr::null();
        let s = (x.fmi2SetString)(c, &input, 1, &one_null);
        rejected(&inst, s, &["fmi2SetString", "NULL"]);
        // Empty calls with NULL arrays are valid.
        for s in [
            (x.fmi2GetReal)(c, null_vr, 0, std::ptr::null_mut()),
            (x.fmi2SetReal)(c, null_vr, 0, std::ptr::null()),
            (x.fmi2GetInteger)(c, null_vr, 0, std::ptr::null_mut()),
            (x.fmi2GetBoolean)(c, null_vr, 0, std::ptr::null_mut()),
            (x.fmi2SetDebugLogging)(c, 1, 0, std::ptr::null()),
        ] {
            ok(&inst, s, "an empty call with NULL arrays");
        }
        let s = (x.fmi2SetDebugLogging)(c, 1, 1, std::ptr::null());
        rejected(&inst, s, &["fmi2SetDebugLogging", "categories is NULL"]);
        let s = (x.fmi2SetDebugLogging)(c, 1, 1, &one_null);
        rejected(&inst, s, &["fmi2SetDebugLogging", "NULL"]);
        let s = (x.fmi2GetRealStatus)(c, ffi::LAST_SUCCESSFUL_TIME, std::ptr::null_mut());
        rejected(&inst, s, &["fmi2GetRealStatus", "NULL"]);
        // FMUstate arguments.
        rejected(
            &inst,
            (x.fmi2GetFMUstate)(c, std::ptr::null_mut()),
            &["fmi2GetFMUstate", "NULL"],
        );
        rejected(
            &inst,
            (x.fmi2SetFMUstate)(c, nul),
            &["fmi2SetFMUstate", "NULL"],
        );
        rejected(
            &inst,
            (x.fmi2FreeFMUstate)(c, std::ptr::null_mut()),
            &["fmi2FreeFMUstate", "NULL"],
        );
        let mut none: FmuState = nul;
        ok(
            &inst,
            (x.fmi2FreeFMUstate)(c, &mut none),
            "fmi2FreeFMUstate(&NULL)",
        );
        let s = (x.fmi2SerializedFMUstateSize)(c, nul, &mut size);
        rejected(&inst, s, &["fmi2SerializedFMUstateSize", "NULL"]);
        let mut state: FmuState = nul;
        ok(&inst, inst.get_state(&mut state), "fmi2GetFMUstate");
        let s = (x.fmi2SerializedFMUstateSize)(c, state, std::ptr::null_mut());
        rejected(&inst, s, &["fmi2SerializedFMUstateSize", "size is NULL"]);
        let s = (x.fmi2SerializeFMUstate)(c, nul, nul.cast(), 100);
        rejected(&inst, s, &["fmi2SerializeFMUstate", "NULL"]);
        ok(
            &inst,
            (x.fmi2SerializedFMUstateSize)(c, state, &mut size),
            "size",
        );
        let mut small = vec![0u8; size - 1];
        let s = (x.fmi2SerializeFMUstate)(c, state, small.as_mut_ptr().cast(), size - 1);
        rejected(&inst, s, &["fmi2SerializeFMUstate", "buffer of"]);
        let s = (x.fmi2SerializeFMUstate)(c, state, std::ptr::null_mut(), size);
        rejected(
            &inst,
            s,
            &["fmi2SerializeFMUstate", "serializedState is NULL"],
        );
        let s = (x.fmi2DeSerializeFMUstate)(c, std::ptr::null(), 10, &mut none);
        rejected(
            &inst,
            s,
            &["fmi2DeSerializeFMUstate", "serializedState is NULL"],
        );
        let bytes = inst.serialize(state).expect("serialise");
        let s = (x.fmi2DeSerializeFMUstate)(
            c,
            bytes.as_ptr().cast(),
            bytes.len(),
            std::ptr::null_mut(),
        );
        rejected(&inst, s, &["fmi2DeSerializeFMUstate", "NULL"]);
        ok(&inst, inst.free_state(&mut state), "fmi2FreeFMUstate");
        assert!(state.is_null(), "fmi2FreeFMUstate did not clear the handle");
    }
    // Still alive and on time.
    run(&inst, case, 0, 4, 1.0);
    assert_eq!(inst.last_successful_time(), Ok(4.0 * h));
}

/// Parameters cannot be set after initialisation (variability fixed): fmi2Error naming the
/// parameter, the value stays.
pub fn fixed_parameters_cannot_change_after_init(case: &Case) {
    let f = case.fmu();
    let inst = Instance::new(f);
    initialize(&inst, &[]);
    inst.take_log();
    for (name, vr, start) in real_parameters(f) {
        let s = inst.set_real(&[vr], &[start * 1.5]);
        rejected(&inst, s, &["fmi2SetReal", &name, "cannot be set"]);
        assert_eq!(inst.real(&name), start, "{name} changed");
    }
    ok(&inst, inst.terminate(), "fmi2Terminate");
    for (name, vr, start) in real_parameters(f) {
        rejected(
            &inst,
            inst.set_real(&[vr], &[start]),
            &["fmi2SetReal", "Terminated"],
        );
        assert_eq!(inst.real(&name), start, "{name} changed");
    }
}

const NON_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// NaN and infinities are rejected for every Real parameter (before initialisation) and every
/// input (after), with a message naming the variable; the previous value stays.
pub fn non_finite_values_are_rejected(case: &Case) {
    let f = case.fmu();
    let inst = Instance::new(f);
    ok(&inst, inst.setup(0.0), "fmi2SetupExperiment");
    ok(&inst, inst.enter_init(), "fmi2EnterInitializationMode");
    inst.take_log();
    for (name, vr, start) in real_parameters(f) {
        for x in NON_FINITE {
            rejected(
                &inst,
                inst.set_real(&[vr], &[x]),
                &["fmi2SetReal", &name, "not a finite"],
            );
        }
        assert_eq!(inst.real(&name), start);
    }
    ok(&inst, inst.exit_init(), "fmi2ExitInitializationMode");
    for &(name, _, _) in case.inputs {
        let vr = inst.vr(name);
        ok(&inst, inst.set_real(&[vr], &[0.125]), "fmi2SetReal(input)");
        for x in NON_FINITE {
            rejected(
                &inst,
                inst.set_real(&[vr], &[x]),
                &["fmi2SetReal", name, "not a finite"],
            );
        }
        assert_eq!(inst.real(name), 0.125);
    }
    run(&inst, case, 0, 2, 1.0);
}

/// The next double below (`dir` = -1) or above (`dir` = 1) `x`.
fn next_double(x: f64, dir: i32) -> f64 {
    if x == 0.0 {
        return f64::from_bits(1) * dir as f64;
    }
    let up = (x > 0.0) == (dir > 0);
    f64::from_bits(if up { x.to_bits() + 1 } else { x.to_bits() - 1 })
}

/// Issue 12, item 9: every Real parameter declares its physical range in the model
/// description, and the FMU enforces exactly that range: `min` and `max` are accepted, the next
/// doubles outside them are refused with a message naming the parameter and the range; zero and
/// negative values of the strictly positive parameters are refused too.
pub fn out_of_range_parameters_are_rejected(case: &Case) {
    let f = case.fmu();
    let inst = Instance::new(f);
    ok(&inst, inst.setup(0.0), "fmi2SetupExperiment");
    ok(&inst, inst.enter_init(), "fmi2EnterInitializationMode");
    inst.take_log();
    for &name in case.positive_parameters {
        let start = f.md.var(name).real_start().expect("start");
        for x in [0.0, -0.0, -1e-300, -start, -1.0] {
            let s = inst.set_named(&[(name, x)]);
            rejected(&inst, s, &["fmi2SetReal", name, "outside"]);
        }
        assert_eq!(inst.real(name), start);
    }
    for v in f.md.select(Causality::Parameter, BaseType::Real) {
        let bound = |bound: Option<f64>, key: &str| -> f64 {
            bound.unwrap_or_else(|| panic!("{}: parameter {} declares no {key}", f.name, v.name))
        };
        let (min, max) = v.real_range();
        let (min, max) = (bound(min, "min"), bound(max, "max"));
        let start = v.real_start().expect("start");
        assert!(
            min <= start && start <= max,
            "{}: start outside its range",
            v.name
        );
        for (x, dir) in [(min, -1), (max, 1)] {
            ok(
                &inst,
                inst.set_real(&[v.value_reference], &[x]),
                &format!("{} = {x}", v.name),
            );
            let outside = next_double(x, dir);
            let s = inst.set_real(&[v.value_reference], &[outside]);
            rejected(&inst, s, &["fmi2SetReal", &v.name, "outside"]);
        }
        // (No read-back here: a get in initialisation mode builds the model, which a bound
        // of one parameter with the start values of the others may not allow.)
        ok(
            &inst,
            inst.set_real(&[v.value_reference], &[start]),
            "restore the start value",
        );
    }
    for (name, _, start) in real_parameters(f) {
        assert_eq!(
            inst.real(&name),
            start,
            "{name}: a refused set wrote a value"
        );
    }
    ok(&inst, inst.exit_init(), "fmi2ExitInitializationMode");
}

/// fmi2DoStep with a communication point that is not the FMU's time, or with a zero,
/// negative or non-finite step, or past the stop time, is fmi2Error and does not advance.
pub fn bad_steps_are_rejected(case: &Case) {
    let f = case.fmu();
    let h = case.h();
    let inst = Instance::new(f);
    initialize(&inst, &[]);
    inst.take_log();
    for t in [h, -h, 1.0, f64::NAN, f64::INFINITY] {
        rejected(&inst, inst.do_step(t, h), &["fmi2DoStep", "does not match"]);
    }
    for step in [0.0, -0.0, -h, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        rejected(
            &inst,
            inst.do_step(0.0, step),
            &["fmi2DoStep", "communicationStepSize"],
        );
    }
    assert_eq!(inst.last_successful_time(), Ok(0.0));
    ok(&inst, inst.do_step(0.0, h), "fmi2DoStep");
    rejected(
        &inst,
        inst.do_step(0.0, h),
        &["fmi2DoStep", "does not match"],
    );
    ok(&inst, inst.do_step(h, h), "fmi2DoStep");
    assert_eq!(inst.last_successful_time(), Ok(2.0 * h));
    // A stop time bounds the steps.
    let inst = Instance::new(f);
    let s = unsafe { (inst.f().fmi2SetupExperiment)(inst.c, 0, 0.0, 0.0, 1, 2.0 * h) };
    ok(&inst, s, "fmi2SetupExperiment with a stop time");
    ok(&inst, inst.enter_init(), "enter");
    ok(&inst, inst.exit_init(), "exit");
    inst.take_log();
    ok(&inst, inst.do_step(0.0, 2.0 * h), "a step to the stop time");
    rejected(&inst, inst.do_step(2.0 * h, h), &["fmi2DoStep", "stopTime"]);
    let inst = Instance::new(f);
    inst.take_log();
    let s = unsafe { (inst.f().fmi2SetupExperiment)(inst.c, 0, 0.0, 1.0, 1, 0.5) };
    rejected(&inst, s, &["fmi2SetupExperiment", "stopTime"]);
    let s = unsafe { (inst.f().fmi2SetupExperiment)(inst.c, 0, 0.0, f64::NAN, 0, 0.0) };
    rejected(&inst, s, &["fmi2SetupExperiment", "startTime"]);
}

/// Issue 12, item 8: a huge step (h = 1e300 s never returned, 1e6 s took minutes) returns at
/// once (within 1 s). A model that sub-steps refuses it with fmi2Error naming the layer's cap
/// of internal steps, does not advance and keeps stepping normally; a model whose step is exact
/// for any h (one internal step) takes it and its outputs stay finite. A 10 s step (40960
/// substeps at 4096 Hz, as a host with a coarse output interval asks) is accepted.
pub fn huge_steps_return_at_once(case: &Case) {
    let f = case.fmu();
    let h = case.h();
    for step in [1e300, f64::MAX, 1e6] {
        let inst = Instance::new(f);
        initialize(&inst, &[]);
        inst.take_log();
        let reference = output_bits(&inst);
        let start = std::time::Instant::now();
        let status = inst.do_step(0.0, step);
        assert!(
            start.elapsed().as_secs_f64() < 1.0,
            "h = {step} s took {:?}",
            start.elapsed()
        );
        if status == OK {
            assert_eq!(inst.last_successful_time(), Ok(step));
            let values = inst
                .get_real(&outputs(f, BaseType::Real))
                .unwrap_or_else(|s| panic!("fmi2GetReal gave {s}: {:#?}", inst.take_log()));
            assert!(
                values.iter().all(|v| v.is_finite()),
                "h = {step} s: non-finite outputs {values:?}"
            );
            continue;
        }
        rejected(&inst, status, &["fmi2DoStep", "internal steps", "1048576"]);
        assert_eq!(inst.last_successful_time(), Ok(0.0));
        assert!(
            output_bits(&inst) == reference,
            "a refused step changed the outputs"
        );
        ok(
            &inst,
            inst.do_step(0.0, h),
            "fmi2DoStep after a refused one",
        );
        ok(&inst, inst.do_step(h, 10.0), "a 10 s step");
        assert_eq!(inst.last_successful_time(), Ok(h + 10.0));
    }
}

/// fmi2Instantiate returns NULL and logs the reason for a wrong GUID, a wrong fmuType, a NULL
/// or empty instance name, a NULL GUID; NULL callbacks give NULL without a crash.
pub fn bad_instantiations_return_null(case: &Case) {
    let f = case.fmu();
    let fail = |opts: Options, needles: &[&str]| {
        let log = match Instance::with(f, &opts) {
            Ok(_) => panic!("fmi2Instantiate accepted {opts:?}"),
            Err(log) => log,
        };
        let text = assert_one_error(&log, needles);
        assert!(text.contains("fmi2Instantiate"), "{text}");
    };
    let guid = "{00000000-0000-0000-0000-000000000000}";
    fail(
        Options {
            guid: Some(guid.into()),
            ..Options::default()
        },
        &["GUID", guid, &f.md.guid],
    );
    fail(
        Options {
            fmu_type: ffi::MODEL_EXCHANGE,
            ..Options::default()
        },
        &["Co-Simulation"],
    );
    fail(
        Options {
            fmu_type: 7,
            ..Options::default()
        },
        &["fmuType"],
    );
    fail(
        Options {
            name: Some(String::new()),
            ..Options::default()
        },
        &["instanceName", "empty"],
    );
    fail(
        Options {
            name: None,
            ..Options::default()
        },
        &["instanceName is NULL"],
    );
    // Without a logger the reason cannot be logged, but the result is still NULL.
    let quiet = Options {
        guid: Some(guid.into()),
        logger: false,
        ..Options::default()
    };
    match Instance::with(f, &quiet) {
        Ok(_) => panic!("a wrong GUID was accepted without a logger"),
        Err(log) => assert!(log.is_empty()),
    }
    let c = unsafe {
        (f.lib.fmi.fmi2Instantiate)(
            c"x".as_ptr(),
            ffi::CO_SIMULATION,
            std::ptr::null(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            1,
        )
    };
    assert!(c.is_null(), "NULL callbacks and NULL GUID accepted");
}

/// The functions this FMU does not provide return fmi2Error with a message; the status
/// inquiries that have no answer return fmi2Discard; fmi2Terminated is false.
pub fn unsupported_functions_are_errors(case: &Case) {
    let f = case.fmu();
    let inst = Instance::new(f);
    initialize(&inst, &[]);
    inst.take_log();
    let x = inst.f();
    let c = inst.c;
    let out = outputs(f, BaseType::Real)[0];
    let input = inst.vr(case.inputs[0].0);
    let order = 1;
    let mut v = 0.0;
    let mut int = 7;
    let mut text: *const c_char = std::ptr::null();
    unsafe {
        let s = (x.fmi2GetDirectionalDerivative)(c, &out, 1, &input, 1, &1.0, &mut v);
        rejected(&inst, s, &["fmi2GetDirectionalDerivative", "not supported"]);
        let s = (x.fmi2SetRealInputDerivatives)(c, &input, 1, &order, &1.0);
        rejected(&inst, s, &["fmi2SetRealInputDerivatives", "not supported"]);
        let s = (x.fmi2GetRealOutputDerivatives)(c, &out, 1, &order, &mut v);
        rejected(&inst, s, &["fmi2GetRealOutputDerivatives", "not supported"]);
        rejected(&inst, (x.fmi2CancelStep)(c), &["fmi2CancelStep"]);
        assert_eq!((x.fmi2GetStatus)(c, ffi::DO_STEP_STATUS, &mut int), DISCARD);
        assert_eq!((x.fmi2GetIntegerStatus)(c, 0, &mut int), DISCARD);
        assert_eq!((x.fmi2GetStringStatus)(c, 0, &mut text), DISCARD);
        assert_eq!(
            (x.fmi2GetRealStatus)(c, ffi::DO_STEP_STATUS, &mut v),
            DISCARD
        );
        assert_eq!((x.fmi2GetBooleanStatus)(c, ffi::TERMINATED, &mut int), OK);
        assert_eq!(int, 0, "fmi2Terminated");
    }
    inst.take_log();
    run(&inst, case, 0, 2, 1.0);
}

/// NULL allocateMemory/freeMemory, a NULL logger, and resource locations with and without a
/// trailing slash or NULL all give a working instance with the same results.
pub fn null_callbacks_and_resource_locations_work(case: &Case) {
    let f = case.fmu();
    let reference = {
        let inst = Instance::new(f);
        initialize(&inst, &[]);
        run(&inst, case, 0, 16, 1.0)
    };
    let variants = [
        Options {
            memory: false,
            ..Options::default()
        },
        Options {
            logger: false,
            ..Options::default()
        },
        Options {
            logger: false,
            memory: false,
            ..Options::default()
        },
        Options {
            resources: Some("file:///tmp/srths-abi/resources".into()),
            ..Options::default()
        },
        Options {
            resources: Some("file:///tmp/srths-abi/resources/".into()),
            ..Options::default()
        },
        Options {
            resources: None,
            ..Options::default()
        },
        Options {
            resources: Some(String::new()),
            ..Options::default()
        },
    ];
    for opts in variants {
        let inst = Instance::with(f, &opts).unwrap_or_else(|l| panic!("{opts:?}: {l:#?}"));
        initialize(&inst, &[]);
        assert!(
            run(&inst, case, 0, 16, 1.0) == reference,
            "{opts:?} changed the results"
        );
        // Errors without a logger are still reported by the status.
        assert_eq!(inst.do_step(0.0, case.h()), ERROR);
        let log = inst.take_log();
        assert_eq!(log.is_empty(), !opts.logger, "{opts:?}: {log:#?}");
    }
}

/// Messages echoing host text with `%` (a resource URI with %-escapes and `%s%n`, an unknown
/// log category `log%s%n`) reach the printf-style logger escaped as `%%`, so a host prints
/// them literally; the instance name is passed verbatim as its own argument.
pub fn percent_signs_are_printed_literally(case: &Case) {
    let f = case.fmu();
    let name = "a%sb%n%%";
    let uri = "file:///tmp/a%20b/%s%n%d/resources/";
    let opts = Options {
        name: Some(name.into()),
        resources: Some(uri.into()),
        ..Options::default()
    };
    let inst = Instance::with(f, &opts).expect("instantiate");
    let log = inst.take_log();
    assert_escaped(&log);
    let event = log
        .iter()
        .find(|r| r.text().contains(uri))
        .unwrap_or_else(|| panic!("no message echoes the resource location: {log:#?}"));
    assert_eq!(event.instance, name);
    assert!(
        event
            .format
            .as_deref()
            .expect("format")
            .contains("a%%20b/%%s%%n%%d")
    );
    let s = inst.set_debug_logging(true, &["log%s%n"]);
    assert_eq!(s, ERROR);
    let log = inst.take_log();
    assert_escaped(&log);
    let text = assert_one_error(&log, &["unknown log category", "'log%s%n'"]);
    assert!(
        log[0]
            .format
            .as_deref()
            .expect("format")
            .contains("'log%%s%%n'"),
        "{text}"
    );
    assert_eq!(log[0].instance, name);
    initialize(&inst, &[]);
    run(&inst, case, 0, 2, 1.0);
    assert_escaped(&inst.take_log());
}

/// fmi2SetDebugLogging switches categories: with logEvents off no event reaches the logger
/// while errors still do; back on, events arrive again; all off silences errors too; an
/// unknown category is fmi2Error. loggingOn = false at instantiation keeps only errors.
pub fn debug_logging_honours_categories(case: &Case) {
    let f = case.fmu();
    let h = case.h();
    let events = |log: &[LogRecord]| log.iter().filter(|r| r.category == "logEvents").count();
    let inst = Instance::new(f);
    assert!(
        events(&inst.take_log()) > 0,
        "loggingOn = true logs the instantiation"
    );
    ok(
        &inst,
        inst.set_debug_logging(false, &["logEvents"]),
        "logEvents off",
    );
    initialize(&inst, &[]);
    ok(&inst, inst.reset(), "fmi2Reset");
    assert_eq!(
        events(&inst.take_log()),
        0,
        "events arrived with logEvents off"
    );
    assert_eq!(inst.do_step(0.0, h), ERROR);
    assert_one_error(&inst.take_log(), &["fmi2DoStep"]);
    ok(
        &inst,
        inst.set_debug_logging(true, &["logEvents"]),
        "logEvents on",
    );
    ok(&inst, inst.reset(), "fmi2Reset");
    initialize(&inst, &[]);
    let log = inst.take_log();
    assert!(
        events(&log) >= 2,
        "reset and initialisation events expected: {log:#?}"
    );
    assert!(log.iter().all(|r| r.status == OK));
    ok(&inst, inst.set_debug_logging(false, &[]), "all off");
    assert_eq!(inst.do_step(1.0, h), ERROR);
    assert!(
        inst.take_log().is_empty(),
        "all categories off but something was logged"
    );
    ok(
        &inst,
        inst.set_debug_logging(true, &["logStatusError"]),
        "errors on",
    );
    assert_eq!(inst.do_step(1.0, h), ERROR);
    assert_one_error(&inst.take_log(), &["fmi2DoStep"]);
    let s = inst.set_debug_logging(true, &["logEvents", "logNothing"]);
    rejected(&inst, s, &["fmi2SetDebugLogging", "logNothing"]);
    for c in &f.md.log_categories {
        ok(&inst, inst.set_debug_logging(true, &[&c.name]), &c.name);
    }
    let quiet = Instance::with(
        f,
        &Options {
            logging_on: false,
            ..Options::default()
        },
    )
    .expect("instantiate");
    initialize(&quiet, &[]);
    assert_eq!(
        events(&quiet.take_log()),
        0,
        "loggingOn = false logged events"
    );
    assert_eq!(quiet.do_step(1.0, h), ERROR);
    assert_one_error(&quiet.take_log(), &["fmi2DoStep"]);
}

/// fmi2GetFMUstate / fmi2SetFMUstate roll back: the steps after a restore reproduce the
/// outputs bit for bit, the time comes back, a handle can be reused and freed.
pub fn state_rollback_is_exact(case: &Case) {
    let (n1, n2) = (case.steps / 2, case.steps - case.steps / 2);
    let (inst, mut s) = stepped_with_state(case, n1);
    let here = output_bits(&inst);
    let a = run(&inst, case, n1, n2, 1.0);
    let mut end: FmuState = std::ptr::null_mut();
    ok(&inst, inst.get_state(&mut end), "fmi2GetFMUstate");
    ok(&inst, inst.set_state(s), "fmi2SetFMUstate");
    assert_eq!(inst.last_successful_time(), Ok(n1 as f64 * case.h()));
    assert_eq!(output_bits(&inst), here);
    let b = run(&inst, case, n1, n2, 1.0);
    assert!(a == b, "the run after fmi2SetFMUstate differs");
    // Reuse the handle for a later state; restoring it jumps to the end again.
    ok(&inst, inst.set_state(s), "fmi2SetFMUstate");
    let before = s;
    ok(&inst, inst.get_state(&mut s), "fmi2GetFMUstate (reuse)");
    assert_eq!(s, before, "a non-NULL handle is reused");
    ok(&inst, inst.set_state(end), "fmi2SetFMUstate(end)");
    assert_eq!(&output_bits(&inst), a.last().expect("steps"));
    for st in [&mut s, &mut end] {
        ok(&inst, inst.free_state(st), "fmi2FreeFMUstate");
        assert!(st.is_null());
    }
}

/// Serialise / de-serialise: the byte string restores the same outputs bit for bit, in the
/// same instance and in a fresh (never initialised) one, and re-serialises to the same bytes.
pub fn serialized_state_round_trips(case: &Case) {
    let f = case.fmu();
    let (n1, n2) = (case.steps / 2, case.steps - case.steps / 2);
    let (inst, mut s) = stepped_with_state(case, n1);
    let bytes = inst.serialize(s).expect("serialise");
    ok(&inst, inst.free_state(&mut s), "free");
    let a = run(&inst, case, n1, n2, 1.0);
    let mut s2: FmuState = std::ptr::null_mut();
    ok(
        &inst,
        inst.deserialize(&bytes, &mut s2),
        "fmi2DeSerializeFMUstate",
    );
    ok(&inst, inst.set_state(s2), "fmi2SetFMUstate");
    assert!(
        run(&inst, case, n1, n2, 1.0) == a,
        "same instance after de-serialisation"
    );
    ok(&inst, inst.free_state(&mut s2), "free");
    let fresh = Instance::named(f, "fresh");
    let mut s3: FmuState = std::ptr::null_mut();
    ok(
        &fresh,
        fresh.deserialize(&bytes, &mut s3),
        "fmi2DeSerializeFMUstate (fresh)",
    );
    ok(&fresh, fresh.set_state(s3), "fmi2SetFMUstate (fresh)");
    let mut again: FmuState = std::ptr::null_mut();
    ok(
        &fresh,
        fresh.get_state(&mut again),
        "fmi2GetFMUstate (fresh)",
    );
    assert!(
        fresh.serialize(again).expect("serialise") == bytes,
        "re-serialised bytes differ"
    );
    assert!(
        run(&fresh, case, n1, n2, 1.0) == a,
        "fresh instance after de-serialisation"
    );
    ok(&fresh, fresh.free_state(&mut s3), "free");
    ok(&fresh, fresh.free_state(&mut again), "free");
}

/// An initialised instance after `n` steps of the excitation, and its FMU state then.
fn stepped_with_state(case: &Case, n: usize) -> (Instance<'static>, FmuState) {
    let inst = Instance::new(case.fmu());
    initialize(&inst, &[]);
    run(&inst, case, 0, n, 1.0);
    let mut s: FmuState = std::ptr::null_mut();
    ok(&inst, inst.get_state(&mut s), "fmi2GetFMUstate");
    (inst, s)
}

/// A serialised state of the FMU after a few steps.
pub fn some_state_bytes(case: &Case) -> Vec<u8> {
    let (inst, mut s) = stepped_with_state(case, 8);
    let bytes = inst.serialize(s).expect("serialise");
    ok(&inst, inst.free_state(&mut s), "free");
    bytes
}

/// Corrupted state byte strings are rejected by fmi2DeSerializeFMUstate (a flipped bit
/// anywhere, truncation, an extra byte, empty, foreign bytes), a pointer that is not a state
/// handle by fmi2SetFMUstate; the instance is unchanged.
pub fn corrupted_states_are_rejected(case: &Case) {
    let f = case.fmu();
    let good = some_state_bytes(case);
    let inst = Instance::new(f);
    initialize(&inst, &[]);
    let a = run(&inst, case, 0, 4, 1.0);
    inst.take_log();
    let try_bytes = |b: &[u8], what: &str| {
        let mut s: FmuState = std::ptr::null_mut();
        let st = inst.deserialize(b, &mut s);
        assert_eq!(st, ERROR, "{what} accepted");
        assert!(s.is_null(), "{what}: a handle was returned");
        assert_one_error(
            &inst.take_log(),
            &["fmi2DeSerializeFMUstate", "rejected FMU state"],
        );
    };
    let n = good.len();
    for i in (0..n)
        .step_by((n / 64).max(1))
        .chain([n - 1, 8, 24, 31, 32])
    {
        for bit in [0u8, 7] {
            let mut b = good.clone();
            b[i] ^= 1 << bit;
            try_bytes(&b, &format!("bit {bit} of byte {i} flipped"));
        }
    }
    for len in [0, 1, 31, 32, n / 2, n - 32, n - 1] {
        try_bytes(&good[..len], &format!("truncated to {len} bytes"));
    }
    let mut longer = good.clone();
    longer.push(0);
    try_bytes(&longer, "one extra byte");
    let foreign: Vec<u8> = (0..n).map(|i| (i * 37 % 251) as u8).collect();
    try_bytes(&foreign, "foreign bytes");
    let mut not_a_handle = [0u64; 8];
    let s = inst.set_state(not_a_handle.as_mut_ptr().cast());
    rejected(&inst, s, &["fmi2SetFMUstate", "not a state"]);
    assert_eq!(inst.last_successful_time(), Ok(4.0 * case.h()));
    assert_eq!(&output_bits(&inst), a.last().expect("steps"));
}

/// A state serialised by FMU `a` is rejected by FMU `b` (different GUID).
pub fn foreign_fmu_state_is_rejected(a: &Case, b: &Case) {
    let bytes = some_state_bytes(a);
    let inst = Instance::new(b.fmu());
    inst.take_log();
    let mut s: FmuState = std::ptr::null_mut();
    let st = inst.deserialize(&bytes, &mut s);
    rejected(&inst, st, &["fmi2DeSerializeFMUstate", "another FMU"]);
    assert!(s.is_null());
}

/// Two instances stepping on two threads give exactly (bit for bit) the results of the same
/// two runs done one after the other on one thread.
pub fn threads_match_a_serial_run(case: &Case) {
    let f = case.fmu();
    let one = |scale: f64, name: &str| {
        let inst = Instance::named(f, name);
        initialize(&inst, &[]);
        run(&inst, case, 0, case.steps, scale)
    };
    let serial = [one(1.0, "serial-1"), one(-0.7, "serial-2")];
    assert!(
        serial[0] != serial[1],
        "the two excitations must give different results"
    );
    let parallel = std::thread::scope(|s| {
        let t1 = s.spawn(|| one(1.0, "thread-1"));
        let t2 = s.spawn(|| one(-0.7, "thread-2"));
        [t1.join().expect("thread 1"), t2.join().expect("thread 2")]
    });
    assert!(
        parallel == serial,
        "threaded runs differ from the serial runs"
    );
}

/// Instantiate / initialise / one step / get and free a state / free, `cycles` times after a
/// warm-up; returns the resident memory (bytes) before and after. The caller asserts.
pub fn instantiate_free_cycles(case: &Case, warm_up: usize, cycles: usize) -> (u64, u64) {
    let f = case.fmu();
    let cycle = || {
        let inst = Instance::new(f);
        initialize(&inst, &[]);
        set_inputs(&inst, case, 0.0, 1.0);
        ok(&inst, inst.do_step(0.0, case.h()), "fmi2DoStep");
        let mut s: FmuState = std::ptr::null_mut();
        ok(&inst, inst.get_state(&mut s), "fmi2GetFMUstate");
        ok(&inst, inst.free_state(&mut s), "fmi2FreeFMUstate");
        assert_eq!(inst.do_step(0.0, case.h()), ERROR);
        inst.take_log();
    };
    for _ in 0..warm_up {
        cycle();
    }
    let before = crate::resident_bytes();
    for _ in 0..cycles {
        cycle();
    }
    (before, crate::resident_bytes())
}

/// fmi2Reset restores the start values: after changing the parameters and running, reset and
/// re-initialisation read back the start values and give the results of a fresh instance
/// (which differ from the changed-parameter run, so the check can fail).
pub fn reset_restores_start_values(case: &Case) {
    let f = case.fmu();
    let fresh = {
        let inst = Instance::named(f, "fresh");
        initialize(&inst, &[]);
        run(&inst, case, 0, case.steps, 1.0)
    };
    let inst = Instance::new(f);
    let changed: Vec<(&str, f64)> = case
        .positive_parameters
        .iter()
        .map(|&n| (n, 1.1 * f.md.var(n).real_start().expect("start")))
        .collect();
    initialize(&inst, &changed);
    let other = run(&inst, case, 0, case.steps, 1.0);
    assert!(other != fresh, "changing {changed:?} changed no output");
    ok(&inst, inst.reset(), "fmi2Reset");
    ok(&inst, inst.setup(0.0), "fmi2SetupExperiment");
    ok(&inst, inst.enter_init(), "fmi2EnterInitializationMode");
    for (name, _, start) in real_parameters(f) {
        assert_eq!(
            inst.real(&name).to_bits(),
            start.to_bits(),
            "{name} after reset"
        );
    }
    for &(name, _, _) in case.inputs {
        let start = f.md.var(name).real_start().expect("input start");
        assert_eq!(
            inst.real(name).to_bits(),
            start.to_bits(),
            "{name} after reset"
        );
    }
    ok(&inst, inst.exit_init(), "fmi2ExitInitializationMode");
    assert!(
        run(&inst, case, 0, case.steps, 1.0) == fresh,
        "reset run differs from fresh"
    );
}

/// Emits one `#[test]` per generic check for a [`Case`] constant (tests/generic.rs runs it for
/// every FMU of the registry): `abi_checks!(CASE)` for an FMU with inputs, and
/// `abi_checks!(@without_inputs CASE)` for one without, which runs every check that does not
/// set or scale an input (illegal calls, unknown value references, wrong types, NULL pointers,
/// huge steps, unsupported functions, threads and reset use `case.inputs[0]` or the inputs'
/// excitation; such an FMU covers threads and reset in its own test file).
#[macro_export]
macro_rules! abi_checks {
    ($case:expr) => {
        $crate::abi_checks!(@without_inputs $case);
        $crate::abi_checks!(@tests $case;
            illegal_calls_are_rejected,
            unknown_value_references_are_rejected,
            wrong_types_are_rejected,
            null_pointers_are_rejected,
            huge_steps_return_at_once,
            unsupported_functions_are_errors,
            threads_match_a_serial_run,
            reset_restores_start_values,
        );
    };
    (@without_inputs $case:expr) => {
        $crate::abi_checks!(@tests $case;
            life_cycle,
            exports_exactly_fmi2_cs,
            fixed_parameters_cannot_change_after_init,
            non_finite_values_are_rejected,
            out_of_range_parameters_are_rejected,
            bad_steps_are_rejected,
            bad_instantiations_return_null,
            null_callbacks_and_resource_locations_work,
            percent_signs_are_printed_literally,
            debug_logging_honours_categories,
            state_rollback_is_exact,
            serialized_state_round_trips,
            corrupted_states_are_rejected,
        );

        #[test]
        fn model_description_obeys_fmi_rules() {
            let case = $case;
            let md = &case.fmu().md;
            md.check_fmi_rules().unwrap();
            assert_eq!(md.model_identifier(), format!("srths_{}", case.fmu));
        }
    };
    (@tests $case:expr; $($check:ident),* $(,)?) => {
        $(
            #[test]
            fn $check() {
                $crate::checks::$check(&$case);
            }
        )*
    };
}
