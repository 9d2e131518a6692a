//! Call sequences and arguments into an FMU's C ABI, in process: the same `srths_fmi::abi`
//! functions that `export_fmu!` wraps as the 34 C symbols, called with raw pointers the way a
//! host calls them, logging through the test host's variadic C logger.
//!
//! The input is decoded (with `arbitrary`) into a list of calls; value references are drawn
//! from the model's own variable table most of the time (so that calls get past the lookup)
//! and at random otherwise, reals from classes that reach the physics (small, scaled by a power
//! of ten, a start value) as well as raw bit patterns (NaN, infinities, 1e300).
//!
//! What counts as a defect (the harness panics, which the fuzzer records as a crash):
//! - any panic inside the FMU (the panic barrier would hide it as fmi2Fatal; the fuzzer's panic
//!   hook aborts first);
//! - a message reaching the printf-style logger with an unescaped `%`;
//! - fmi2OK from fmi2ExitInitializationMode or fmi2DoStep while a Real output is not finite
//!   (issue 12 item 9: the README promises finite state and outputs or the Error state);
//! - a call that never returns is reported by the fuzzer as a hang (issue 12 item 8).

use std::ffi::{CString, c_char, c_int};

use arbitrary::{Arbitrary, Unstructured};
use srths_abi_tests::{LogEnv, assert_escaped};
use srths_fmi::abi::sys::{
    fmi2CoSimulation as CO_SIMULATION, fmi2DoStepStatus, fmi2LastSuccessfulTime, fmi2OK as OK,
    fmi2PendingStatus, fmi2Terminated,
};
use srths_fmi::abi::{self, CallbackFunctions, Component, FmuState};
use srths_fmi::{Causality, Kind, Model};

/// Every fmi2StatusKind, for the status getters.
const STATUS_KINDS: [c_int; 4] = [
    fmi2DoStepStatus,
    fmi2PendingStatus,
    fmi2LastSuccessfulTime,
    fmi2Terminated,
];
/// At most this many calls per input (keeps one execution short).
const MAX_CALLS: usize = 32;
/// At most this many `DoStep` calls (any step size) per input: one step may legitimately take
/// up to the layer's cap of internal steps (about 0.1 s), so this bounds a correct FMU's time.
const MAX_FREE_STEPS: usize = 2;
/// At most this many steps per `Steps` call.
const MAX_STEPS: u8 = 16;

/// A real argument.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Real {
    /// Any bit pattern: NaN, infinities, subnormals, 1e300.
    Raw(f64),
    /// A small value, `n / 256`.
    Small(i16),
    /// `m / 16 * 10^e`, `e` in [-40, 40]: magnitudes a careless user types.
    Scaled(i8, i8),
    /// The start value of a declared variable (chosen by index), times `1 + k / 64`.
    NearStart(u8, i8),
}

/// Which value reference a call names.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Vr {
    /// The n-th declared variable (modulo their count).
    Declared(u8),
    /// Any 32-bit value reference.
    Any(u32),
}

/// One call into the C ABI.
#[derive(Arbitrary, Debug)]
enum Call {
    SetupExperiment {
        tolerance: Option<Real>,
        start: Real,
        stop: Option<Real>,
    },
    EnterInitializationMode,
    ExitInitializationMode,
    /// A full setup (start 0, no stop) and initialisation, to reach stepping often.
    Initialize,
    Terminate,
    Reset,
    SetDebugLogging {
        on: bool,
        categories: Vec<String>,
    },
    SetReal(Vec<(Vr, Real)>),
    GetReal(Vec<Vr>),
    SetInteger(Vec<(Vr, i32)>),
    GetInteger(Vec<Vr>),
    SetBoolean(Vec<(Vr, i32)>),
    GetBoolean(Vec<Vr>),
    SetString(Vec<(Vr, String)>),
    GetString(Vec<Vr>),
    /// fmi2DoStep at the harness's current time plus `dt` (usually 0) with step `h` (any size;
    /// at most `MAX_FREE_STEPS` per input, the rest are skipped).
    DoStep {
        dt: Option<Real>,
        h: Real,
    },
    /// `n` steps (at most `MAX_STEPS`) of `h` (a positive multiple of 1/4096 s, at most
    /// 62 ms) at the current time.
    Steps {
        n: u8,
        h: u8,
    },
    CancelStep,
    GetState,
    SetState(u8),
    FreeState(u8),
    /// Serialise a held state, flip or cut bytes, deserialise it and set it.
    RoundTripState {
        which: u8,
        edits: Vec<(u16, u8)>,
        cut: Option<u16>,
    },
    DeserializeBytes(Vec<u8>),
    Status(u8),
    Unsupported(u8),
}

/// One instance under test and what the harness knows about it.
struct Host<M: Model> {
    c: Component,
    env: Box<LogEnv>,
    _callbacks: Box<CallbackFunctions>,
    states: Vec<FmuState>,
    /// The communication point the next step starts at, as the harness tracks it (s).
    time: f64,
    /// `DoStep` calls made so far.
    free_steps: usize,
    _model: std::marker::PhantomData<M>,
}

impl<M: Model> Host<M> {
    fn new(name: &str) -> Option<Host<M>> {
        let env = LogEnv::new();
        let callbacks = Box::new(srths_abi_tests::fmu::callbacks(&env, true, false));
        let guid = CString::new(srths_fmi::guid::<M>()).expect("a GUID has no NUL");
        let name = CString::new(name.replace('\0', "")).expect("NULs removed");
        let c = unsafe {
            abi::instantiate::<M>(
                name.as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                c"file:///nonexistent/resources".as_ptr(),
                &*callbacks,
                0,
                1,
            )
        };
        assert_escaped(&env.take());
        if c.is_null() {
            // Only an empty name may be refused.
            assert!(name.is_empty(), "fmi2Instantiate refused {name:?}");
            return None;
        }
        Some(Host {
            c,
            env,
            _callbacks: callbacks,
            states: Vec::new(),
            time: 0.0,
            free_steps: 0,
            _model: std::marker::PhantomData,
        })
    }

    fn real(&self, r: Real) -> f64 {
        match r {
            Real::Raw(x) => x,
            Real::Small(n) => f64::from(n) / 256.0,
            Real::Scaled(m, e) => f64::from(m) / 16.0 * 10f64.powi(i32::from(e.clamp(-40, 40))),
            Real::NearStart(i, k) => {
                let reals: Vec<f64> = M::VARIABLES
                    .iter()
                    .filter_map(|v| match v.kind {
                        Kind::Real(Some(s)) => Some(s),
                        _ => None,
                    })
                    .collect();
                let s = reals.get(usize::from(i) % reals.len().max(1)).copied();
                s.unwrap_or(1.0) * (1.0 + f64::from(k) / 64.0)
            }
        }
    }

    fn vr(&self, v: Vr) -> u32 {
        match v {
            Vr::Declared(i) => M::VARIABLES[usize::from(i) % M::VARIABLES.len()].vr,
            Vr::Any(x) => x,
        }
    }

    fn vrs(&self, list: &[Vr]) -> Vec<u32> {
        list.iter().map(|&v| self.vr(v)).collect()
    }

    /// Checks the log of the last call (every message escaped for printf).
    fn check_log(&self) {
        assert_escaped(&self.env.take());
    }

    /// After fmi2OK from a call that computes outputs: every Real output is finite.
    fn check_outputs_finite(&self, what: &str) {
        for v in M::VARIABLES {
            if v.causality != Causality::Output || !matches!(v.kind, Kind::Real(_)) {
                continue;
            }
            let mut x = 0.0;
            let status = unsafe { abi::get_real::<M>(self.c, &v.vr, 1, &mut x) };
            assert_eq!(status, OK, "fmi2GetReal({}) after {what}", v.name);
            assert!(
                x.is_finite(),
                "{what} returned fmi2OK but output {} = {x} (issue 12 item 9)",
                v.name
            );
        }
        self.check_log();
    }

    fn step(&mut self, t: f64, h: f64) {
        let status = unsafe { abi::do_step::<M>(self.c, t, h, 1) };
        self.check_log();
        if status == OK {
            self.time = t + h;
            self.check_outputs_finite("fmi2DoStep");
        }
    }

    fn exit_init(&mut self) {
        let status = unsafe { abi::exit_initialization_mode::<M>(self.c) };
        self.check_log();
        if status == OK {
            self.check_outputs_finite("fmi2ExitInitializationMode");
        }
    }

    fn call(&mut self, call: Call) {
        let c = self.c;
        match call {
            Call::SetupExperiment {
                tolerance,
                start,
                stop,
            } => {
                let start = self.real(start);
                let status = unsafe {
                    abi::setup_experiment::<M>(
                        c,
                        c_int::from(tolerance.is_some()),
                        tolerance.map_or(0.0, |t| self.real(t)),
                        start,
                        c_int::from(stop.is_some()),
                        stop.map_or(0.0, |s| self.real(s)),
                    )
                };
                if status == OK {
                    self.time = start;
                }
            }
            Call::EnterInitializationMode => unsafe {
                abi::enter_initialization_mode::<M>(c);
            },
            Call::ExitInitializationMode => self.exit_init(),
            Call::Initialize => {
                let status = unsafe { abi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0) };
                if status == OK {
                    self.time = 0.0;
                }
                unsafe { abi::enter_initialization_mode::<M>(c) };
                self.check_log();
                self.exit_init();
            }
            Call::Terminate => unsafe {
                abi::terminate::<M>(c);
            },
            Call::Reset => {
                let status = unsafe { abi::reset::<M>(c) };
                if status == OK {
                    self.time = 0.0;
                }
            }
            Call::SetDebugLogging { on, categories } => {
                let owned: Vec<CString> = categories
                    .iter()
                    .map(|s| CString::new(s.replace('\0', "")).expect("NULs removed"))
                    .collect();
                let ptrs: Vec<*const c_char> = owned.iter().map(|s| s.as_ptr()).collect();
                unsafe {
                    abi::set_debug_logging::<M>(c, c_int::from(on), ptrs.len(), ptrs.as_ptr())
                };
            }
            Call::SetReal(list) => {
                let vrs: Vec<u32> = list.iter().map(|&(v, _)| self.vr(v)).collect();
                let xs: Vec<f64> = list.iter().map(|&(_, x)| self.real(x)).collect();
                unsafe { abi::set_real::<M>(c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) };
            }
            Call::GetReal(list) => {
                let vrs = self.vrs(&list);
                let mut out = vec![0.0; vrs.len()];
                unsafe { abi::get_real::<M>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
            }
            Call::SetInteger(list) => {
                let vrs: Vec<u32> = list.iter().map(|&(v, _)| self.vr(v)).collect();
                let xs: Vec<c_int> = list.iter().map(|&(_, x)| x).collect();
                unsafe { abi::set_integer::<M>(c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) };
            }
            Call::GetInteger(list) => {
                let vrs = self.vrs(&list);
                let mut out = vec![0; vrs.len()];
                unsafe { abi::get_integer::<M>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
            }
            Call::SetBoolean(list) => {
                let vrs: Vec<u32> = list.iter().map(|&(v, _)| self.vr(v)).collect();
                let xs: Vec<c_int> = list.iter().map(|&(_, x)| x).collect();
                unsafe { abi::set_boolean::<M>(c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) };
            }
            Call::GetBoolean(list) => {
                let vrs = self.vrs(&list);
                let mut out = vec![0; vrs.len()];
                unsafe { abi::get_boolean::<M>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
            }
            Call::SetString(list) => {
                let vrs: Vec<u32> = list.iter().map(|&(v, _)| self.vr(v)).collect();
                let owned: Vec<CString> = list
                    .iter()
                    .map(|(_, s)| CString::new(s.replace('\0', "")).expect("NULs removed"))
                    .collect();
                let ptrs: Vec<*const c_char> = owned.iter().map(|s| s.as_ptr()).collect();
                unsafe { abi::set_string::<M>(c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) };
            }
            Call::GetString(list) => {
                let vrs = self.vrs(&list);
                let mut out = vec![std::ptr::null(); vrs.len()];
                let status =
                    unsafe { abi::get_string::<M>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                if status == OK {
                    for p in out {
                        assert!(!p.is_null(), "fmi2GetString returned fmi2OK and a NULL");
                        // Readable up to its NUL.
                        let _ = unsafe { std::ffi::CStr::from_ptr(p) }.to_bytes().len();
                    }
                }
            }
            Call::DoStep { dt, h } => {
                if self.free_steps == MAX_FREE_STEPS {
                    return;
                }
                self.free_steps += 1;
                let t = self.time + dt.map_or(0.0, |d| self.real(d));
                let h = self.real(h);
                self.step(t, h);
            }
            Call::Steps { n, h } => {
                let h = f64::from(h.max(1)) / 4096.0;
                for _ in 0..n.min(MAX_STEPS) {
                    self.step(self.time, h);
                }
            }
            Call::CancelStep => unsafe {
                abi::cancel_step::<M>(c);
            },
            Call::GetState => {
                let mut s: FmuState = std::ptr::null_mut();
                if unsafe { abi::get_fmu_state::<M>(c, &mut s) } == OK {
                    assert!(
                        !s.is_null(),
                        "fmi2GetFMUstate returned fmi2OK and a NULL state"
                    );
                    self.states.push(s);
                }
            }
            Call::SetState(i) => {
                if let Some(&s) = self.pick_state(i) {
                    unsafe { abi::set_fmu_state::<M>(c, s) };
                }
            }
            Call::FreeState(i) => {
                if !self.states.is_empty() {
                    let k = usize::from(i) % self.states.len();
                    let mut s = self.states.swap_remove(k);
                    unsafe { abi::free_fmu_state::<M>(c, &mut s) };
                }
            }
            Call::RoundTripState { which, edits, cut } => {
                let Some(&s) = self.pick_state(which) else {
                    return;
                };
                let mut size = 0usize;
                if unsafe { abi::serialized_fmu_state_size::<M>(c, s, &mut size) } != OK {
                    return;
                }
                let mut bytes = vec![0u8; size];
                let status = unsafe {
                    abi::serialize_fmu_state::<M>(c, s, bytes.as_mut_ptr() as *mut c_char, size)
                };
                assert_eq!(
                    status, OK,
                    "fmi2SerializeFMUstate into a buffer of the size given"
                );
                for (at, x) in edits {
                    if !bytes.is_empty() {
                        let k = usize::from(at) % bytes.len();
                        bytes[k] ^= x;
                    }
                }
                if let Some(n) = cut {
                    bytes.truncate(usize::from(n));
                }
                self.deserialize_and_set(&bytes);
            }
            Call::DeserializeBytes(bytes) => self.deserialize_and_set(&bytes),
            Call::Status(k) => {
                let kind = STATUS_KINDS[usize::from(k) % STATUS_KINDS.len()];
                let mut r = 0.0;
                let mut i: c_int = 0;
                let mut b: c_int = 0;
                let mut s: *const c_char = std::ptr::null();
                let mut st: c_int = 0;
                unsafe {
                    abi::get_real_status::<M>(c, kind, &mut r);
                    abi::get_integer_status::<M>(c, kind, &mut i);
                    abi::get_boolean_status::<M>(c, kind, &mut b);
                    abi::get_string_status::<M>(c, kind, &mut s);
                    abi::get_status::<M>(c, kind, &mut st);
                }
            }
            Call::Unsupported(k) => unsafe {
                match k % 3 {
                    0 => abi::get_directional_derivative::<M>(c),
                    1 => abi::set_real_input_derivatives::<M>(c),
                    _ => abi::get_real_output_derivatives::<M>(c),
                };
            },
        }
        self.check_log();
    }

    fn pick_state(&self, i: u8) -> Option<&FmuState> {
        (!self.states.is_empty()).then(|| &self.states[usize::from(i) % self.states.len()])
    }

    fn deserialize_and_set(&mut self, bytes: &[u8]) {
        let mut s: FmuState = std::ptr::null_mut();
        let status = unsafe {
            abi::deserialize_fmu_state::<M>(
                self.c,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut s,
            )
        };
        self.check_log();
        if status == OK {
            assert!(
                !s.is_null(),
                "fmi2DeSerializeFMUstate returned fmi2OK and NULL"
            );
            unsafe { abi::set_fmu_state::<M>(self.c, s) };
            self.states.push(s);
        }
    }
}

impl<M: Model> Drop for Host<M> {
    fn drop(&mut self) {
        for mut s in std::mem::take(&mut self.states) {
            unsafe { abi::free_fmu_state::<M>(self.c, &mut s) };
        }
        unsafe { abi::free_instance::<M>(self.c) };
    }
}

/// Whether `SRTHS_FUZZ_TRACE` is set: then each decoded call is printed to stderr before it
/// runs (for reading a crash or hang input; see docs/fuzzing.md).
fn trace() -> bool {
    static TRACE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("SRTHS_FUZZ_TRACE").is_some())
}

/// Runs one input: an instance name, then up to `MAX_CALLS` calls on that instance.
pub fn run<M: Model>(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let name: String = u.arbitrary().unwrap_or_default();
    let name = if name.is_empty() {
        "fuzz".to_owned()
    } else {
        name
    };
    let Some(mut host) = Host::<M>::new(&name) else {
        return;
    };
    for _ in 0..MAX_CALLS {
        if u.is_empty() {
            break;
        }
        match Call::arbitrary(&mut u) {
            Ok(call) => {
                if trace() {
                    eprintln!("call {call:?} at t = {}", host.time);
                }
                host.call(call)
            }
            Err(_) => break,
        }
    }
}
