//! The FMI 2.0 Co-Simulation C API, written once for every model. This is the only place in
//! srths that touches C pointers. Each function converts its arguments, checks every pointer,
//! runs the body under `catch_unwind` (a panic becomes fmi2Fatal with a logged message, never an
//! unwind into the host), forwards the log to the host's logger with `%` escaped, and returns a
//! plain integer status. The [`export_fmu!`](crate::export_fmu) macro emits the 34 exported
//! symbols of an FMU as thin wrappers around the generic functions here.

#![allow(clippy::missing_safety_doc)]

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{Category, FmiError, Instance, LogRecord, Status};
use crate::model::Model;

/// fmi2Component.
pub type Component = *mut c_void;
/// fmi2Status as a C int.
pub type CStatus = c_int;
/// fmi2Boolean, a C int.
pub type CBoolean = c_int;
/// fmi2ValueReference.
pub type ValueReference = c_uint;
/// fmi2FMUstate.
pub type FmuState = *mut c_void;
/// The host's variadic logger, fmi2CallbackLogger.
pub type Logger = Option<
    unsafe extern "C" fn(*mut c_void, *const c_char, CStatus, *const c_char, *const c_char, ...),
>;

/// fmi2CallbackFunctions. The memory functions are never called
/// (`canNotUseMemoryManagementFunctions="true"`); the struct is copied at instantiation.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    /// fmi2CallbackLogger (may be NULL: then nothing is logged).
    pub logger: Logger,
    /// fmi2CallbackAllocateMemory (unused).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// fmi2CallbackFreeMemory (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// fmi2StepFinished (unused: steps are synchronous).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, CStatus)>,
    /// fmi2ComponentEnvironment, passed back to the logger.
    pub component_environment: *mut c_void,
}

const COMPONENT_MAGIC: u64 = 0x5352_5448_5346_4d55; // "SRTHSFMU"
const STATE_HANDLE_MAGIC: u64 = 0x5352_5448_5353_5441; // "SRTHSSTA"
const FMI2_CO_SIMULATION: c_int = 1;
const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
const FMI2_TERMINATED: c_int = 3;

struct Comp<M: Model> {
    magic: u64,
    instance: Instance<M>,
    logger: Logger,
    env: *mut c_void,
    name: CString,
    strings: Vec<CString>,
}

struct StateHandle {
    magic: u64,
    bytes: Vec<u8>,
}

fn category_name(c: Category) -> &'static CStr {
    match c {
        Category::Events => c"logEvents",
        Category::Warning => c"logStatusWarning",
        Category::Error => c"logStatusError",
        Category::Fatal => c"logStatusFatal",
    }
}

/// Passes one message to the host's logger. The logger treats the message as a printf-like
/// format, so `%` is escaped as `%%`; NUL bytes (impossible in a C string) become spaces.
unsafe fn emit(logger: Logger, env: *mut c_void, name: &CStr, rec: &LogRecord) {
    if let Some(log) = logger {
        let text = rec.message.replace('%', "%%").replace('\0', " ");
        let text = CString::new(text).expect("NUL bytes replaced");
        unsafe {
            log(
                env,
                name.as_ptr(),
                rec.status as CStatus,
                category_name(rec.category).as_ptr(),
                text.as_ptr(),
            )
        };
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}

#[cold]
fn after_fatal<M: Model>(comp: &mut Comp<M>, function: &str) -> Status {
    let msg = format!(
        "{function}: the instance is in the Fatal state; only fmi2FreeInstance is possible"
    );
    comp.instance.log(Status::Fatal, Category::Fatal, msg);
    Status::Fatal
}

#[cold]
fn refused<M: Model>(comp: &mut Comp<M>, e: FmiError) -> Status {
    let category = if e.status == Status::Fatal {
        Category::Fatal
    } else {
        Category::Error
    };
    comp.instance.log(e.status, category, e.message);
    e.status
}

#[cold]
fn panicked<M: Model>(
    comp: &mut Comp<M>,
    function: &str,
    payload: Box<dyn std::any::Any + Send>,
) -> Status {
    comp.instance.set_fatal();
    let msg = format!(
        "{function}: internal error (caught panic: {})",
        panic_message(&*payload)
    );
    comp.instance.log(Status::Fatal, Category::Fatal, msg);
    Status::Fatal
}

/// Runs `body` on a checked component: NULL or foreign pointers are refused, panics are caught,
/// the log is flushed to the host. Returns the C status.
#[inline]
unsafe fn with<M: Model>(
    c: Component,
    function: &str,
    body: impl FnOnce(&mut Comp<M>) -> Result<Status, FmiError>,
) -> CStatus {
    if c.is_null() {
        return Status::Error as CStatus;
    }
    let comp = unsafe { &mut *(c as *mut Comp<M>) };
    if comp.magic != COMPONENT_MAGIC {
        return Status::Error as CStatus;
    }
    let status = if comp.instance.phase() == crate::instance::Phase::Fatal {
        after_fatal(comp, function)
    } else {
        match catch_unwind(AssertUnwindSafe(|| body(&mut *comp))) {
            Ok(Ok(status)) => status,
            Ok(Err(e)) => refused(comp, e),
            Err(p) => panicked(comp, function, p),
        }
    };
    if comp.instance.has_log() {
        flush_log(comp);
    }
    status as CStatus
}

/// Passes the collected messages to the host's logger.
#[cold]
fn flush_log<M: Model>(comp: &mut Comp<M>) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        for rec in comp.instance.take_log() {
            // SAFETY: logger and env are the host's, checked at instantiation.
            unsafe { emit(comp.logger, comp.env, &comp.name, &rec) };
        }
    }));
}

#[cold]
fn null_argument(function: &str, what: &str) -> FmiError {
    FmiError::error(format!("{function}: {what} is NULL"))
}

/// Checks that a C array of `n` elements of `T` at `p` can be a Rust slice: not NULL, aligned
/// for `T`, and at most `isize::MAX` bytes in all (a longer "array" cannot exist in the host's
/// memory, and forming a slice of it would be undefined behaviour). The error names the argument
/// and the length.
fn check_array<T>(p: *const T, n: usize, what: &str, function: &str) -> Result<(), FmiError> {
    if p.is_null() {
        return Err(null_argument(function, what));
    }
    if !p.is_aligned() {
        return Err(misaligned(function, what, std::mem::align_of::<T>()));
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(too_long(function, what, n, std::mem::size_of::<T>()));
    }
    Ok(())
}

#[cold]
fn misaligned(function: &str, what: &str, align: usize) -> FmiError {
    FmiError::error(format!(
        "{function}: {what} is not aligned to {align} bytes, as its C type requires"
    ))
}

#[cold]
fn too_long(function: &str, what: &str, n: usize, size: usize) -> FmiError {
    FmiError::error(format!(
        "{function}: {what} cannot hold {n} elements of {size} bytes (more than isize::MAX bytes in all)"
    ))
}

/// A slice from a C array; `n == 0` gives an empty slice whatever the pointer; otherwise the
/// array must pass [`check_array`].
unsafe fn slice<'a, T>(
    p: *const T,
    n: usize,
    what: &str,
    function: &str,
) -> Result<&'a [T], FmiError> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, what, function)?;
    // SAFETY: p is non-NULL and aligned, n elements are at most isize::MAX bytes, and the host
    // promises (FMI 2.0) that p points at n valid elements for the duration of the call.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// The mutable form of [`slice`].
unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    what: &str,
    function: &str,
) -> Result<&'a mut [T], FmiError> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p, n, what, function)?;
    // SAFETY: as in `slice`; the host's array is not aliased during the call.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

unsafe fn c_str<'a>(p: *const c_char, what: &str, function: &str) -> Result<&'a str, FmiError> {
    if p.is_null() {
        return Err(null_argument(function, what));
    }
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| FmiError::error(format!("{function}: {what} is not valid UTF-8")))
}

fn ok(r: Result<(), FmiError>) -> Result<Status, FmiError> {
    r.map(|()| Status::Ok)
}

/// fmi2GetTypesPlatform.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate. Returns NULL (after logging the reason, if a logger was given) when the
/// arguments are unusable: NULL callbacks, NULL or empty name, wrong type, wrong GUID.
pub unsafe fn instantiate<M: Model>(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: CBoolean,
    logging_on: CBoolean,
) -> Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let functions = unsafe { *functions };
        let fail = |name: &CStr, message: String| {
            let rec = LogRecord {
                status: Status::Error,
                category: Category::Error,
                message,
            };
            unsafe {
                emit(
                    functions.logger,
                    functions.component_environment,
                    name,
                    &rec,
                )
            };
            std::ptr::null_mut()
        };
        let f = "fmi2Instantiate";
        let name = match unsafe { c_str(instance_name, "instanceName", f) } {
            Ok(n) => n,
            Err(e) => return fail(c"", e.message),
        };
        let name_c = CString::new(name).expect("came from a C string");
        let guid = match unsafe { c_str(guid, "fmuGUID", f) } {
            Ok(g) => g,
            Err(e) => return fail(&name_c, e.message),
        };
        let mut instance =
            match Instance::<M>::new(name, guid, fmu_type == FMI2_CO_SIMULATION, logging_on != 0) {
                Ok(i) => i,
                Err(e) => return fail(&name_c, format!("{f}: {e}")),
            };
        // The model gets the folder as a path (Model::initialize_with_resources).
        let resources =
            unsafe { c_str(resource_location, "fmuResourceLocation", f) }.unwrap_or("(none)");
        instance.set_resources(crate::resources::resource_dir(resources));
        let msg = format!(
            "instantiated {} (resources at {resources})",
            M::INFO.model_name
        );
        instance.log(Status::Ok, Category::Events, msg);
        let mut comp = Box::new(Comp {
            magic: COMPONENT_MAGIC,
            instance,
            logger: functions.logger,
            env: functions.component_environment,
            name: name_c,
            strings: Vec::new(),
        });
        for rec in comp.instance.take_log() {
            unsafe { emit(comp.logger, comp.env, &comp.name, &rec) };
        }
        Box::into_raw(comp) as Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance.
pub unsafe fn free_instance<M: Model>(c: Component) {
    if c.is_null() {
        return;
    }
    let comp = c as *mut Comp<M>;
    if unsafe { (*comp).magic } != COMPONENT_MAGIC {
        return;
    }
    unsafe { (*comp).magic = 0 };
    let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(comp) })));
}

/// fmi2SetDebugLogging.
pub unsafe fn set_debug_logging<M: Model>(
    c: Component,
    logging_on: CBoolean,
    n: usize,
    categories: *const *const c_char,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SetDebugLogging", |comp| {
            let f = "fmi2SetDebugLogging";
            let ptrs = slice(categories, n, "categories", f)?;
            let names = ptrs
                .iter()
                .map(|&p| c_str(p, "a category name", f))
                .collect::<Result<Vec<_>, _>>()?;
            ok(comp.instance.set_debug_logging(logging_on != 0, &names))
        })
    }
}

/// fmi2SetupExperiment (the tolerance is not used: the integrators are fixed-step).
pub unsafe fn setup_experiment<M: Model>(
    c: Component,
    _tolerance_defined: CBoolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: CBoolean,
    stop_time: f64,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SetupExperiment", |comp| {
            ok(comp
                .instance
                .setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time)))
        })
    }
}

/// fmi2EnterInitializationMode.
pub unsafe fn enter_initialization_mode<M: Model>(c: Component) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2EnterInitializationMode", |comp| {
            ok(comp.instance.enter_initialization_mode())
        })
    }
}

/// fmi2ExitInitializationMode.
pub unsafe fn exit_initialization_mode<M: Model>(c: Component) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2ExitInitializationMode", |comp| {
            ok(comp.instance.exit_initialization_mode())
        })
    }
}

/// fmi2Terminate.
pub unsafe fn terminate<M: Model>(c: Component) -> CStatus {
    unsafe { with::<M>(c, "fmi2Terminate", |comp| ok(comp.instance.terminate())) }
}

/// fmi2Reset.
pub unsafe fn reset<M: Model>(c: Component) -> CStatus {
    unsafe { with::<M>(c, "fmi2Reset", |comp| ok(comp.instance.reset())) }
}

/// fmi2GetReal.
pub unsafe fn get_real<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut f64,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetReal", |comp| {
            let f = "fmi2GetReal";
            let vrs = slice(vr, n, "vr", f)?;
            let out = slice_mut(value, n, "value", f)?;
            ok(comp.instance.get_real(vrs, out))
        })
    }
}

/// fmi2GetInteger.
pub unsafe fn get_integer<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut c_int,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetInteger", |comp| {
            let f = "fmi2GetInteger";
            let vrs = slice(vr, n, "vr", f)?;
            let out = slice_mut(value, n, "value", f)?;
            ok(comp.instance.get_integer(vrs, out))
        })
    }
}

/// fmi2GetBoolean (fmi2True = 1, fmi2False = 0).
pub unsafe fn get_boolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut CBoolean,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetBoolean", |comp| {
            let f = "fmi2GetBoolean";
            let vrs = slice(vr, n, "vr", f)?;
            let out = slice_mut(value, n, "value", f)?;
            ok(comp.instance.get_boolean(vrs, out))
        })
    }
}

/// fmi2GetString: the returned pointers stay valid until the next fmi2GetString on this instance.
pub unsafe fn get_string<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut *const c_char,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetString", |comp| {
            let f = "fmi2GetString";
            let vrs = slice(vr, n, "vr", f)?;
            let out = slice_mut(value, n, "value", f)?;
            let mut s = vec![String::new(); n];
            comp.instance.get_string(vrs, &mut s)?;
            comp.strings = s
                .into_iter()
                .map(|x| CString::new(x.replace('\0', " ")).expect("no NUL"))
                .collect();
            for (o, x) in out.iter_mut().zip(&comp.strings) {
                *o = x.as_ptr();
            }
            Ok(Status::Ok)
        })
    }
}

/// fmi2SetReal.
pub unsafe fn set_real<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const f64,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SetReal", |comp| {
            let f = "fmi2SetReal";
            ok(comp
                .instance
                .set_real(slice(vr, n, "vr", f)?, slice(value, n, "value", f)?))
        })
    }
}

/// fmi2SetInteger.
pub unsafe fn set_integer<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const c_int,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SetInteger", |comp| {
            let f = "fmi2SetInteger";
            ok(comp
                .instance
                .set_integer(slice(vr, n, "vr", f)?, slice(value, n, "value", f)?))
        })
    }
}

/// fmi2SetBoolean (any non-zero value is fmi2True).
pub unsafe fn set_boolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const CBoolean,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SetBoolean", |comp| {
            let f = "fmi2SetBoolean";
            ok(comp
                .instance
                .set_boolean(slice(vr, n, "vr", f)?, slice(value, n, "value", f)?))
        })
    }
}

/// fmi2SetString.
pub unsafe fn set_string<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const *const c_char,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SetString", |comp| {
            let f = "fmi2SetString";
            let ptrs = slice(value, n, "value", f)?;
            let s = ptrs
                .iter()
                .map(|&p| c_str(p, "a string value", f))
                .collect::<Result<Vec<_>, _>>()?;
            ok(comp.instance.set_string(slice(vr, n, "vr", f)?, &s))
        })
    }
}

unsafe fn handle<'a>(state: FmuState, function: &str) -> Result<&'a mut StateHandle, FmiError> {
    if state.is_null() {
        return Err(FmiError::error(format!("{function}: FMUstate is NULL")));
    }
    let h = unsafe { &mut *(state as *mut StateHandle) };
    if h.magic != STATE_HANDLE_MAGIC {
        return Err(FmiError::error(format!(
            "{function}: FMUstate is not a state of this FMU (or was freed)"
        )));
    }
    Ok(h)
}

/// Stores `bytes` in `*state`, reusing the handle if `*state` already holds one.
unsafe fn store(state: *mut FmuState, bytes: Vec<u8>, function: &str) -> Result<Status, FmiError> {
    if state.is_null() {
        return Err(FmiError::error(format!(
            "{function}: the FMUstate argument is NULL"
        )));
    }
    if unsafe { (*state).is_null() } {
        let h = Box::new(StateHandle {
            magic: STATE_HANDLE_MAGIC,
            bytes,
        });
        unsafe { *state = Box::into_raw(h) as FmuState };
    } else {
        unsafe { handle(*state, function)? }.bytes = bytes;
    }
    Ok(Status::Ok)
}

/// fmi2GetFMUstate: a snapshot of the whole instance (time, values, model, state machine).
pub unsafe fn get_fmu_state<M: Model>(c: Component, state: *mut FmuState) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetFMUstate", |comp| {
            let bytes = comp.instance.serialize_state()?;
            store(state, bytes, "fmi2GetFMUstate")
        })
    }
}

/// fmi2SetFMUstate.
pub unsafe fn set_fmu_state<M: Model>(c: Component, state: FmuState) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SetFMUstate", |comp| {
            let h = handle(state, "fmi2SetFMUstate")?;
            ok(comp.instance.deserialize_state(&h.bytes))
        })
    }
}

/// fmi2FreeFMUstate (a NULL `*state` is accepted and does nothing).
pub unsafe fn free_fmu_state<M: Model>(c: Component, state: *mut FmuState) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2FreeFMUstate", |_| {
            let f = "fmi2FreeFMUstate";
            if state.is_null() {
                return Err(FmiError::error(format!(
                    "{f}: the FMUstate argument is NULL"
                )));
            }
            if (*state).is_null() {
                return Ok(Status::Ok);
            }
            let h = handle(*state, f)?;
            h.magic = 0;
            drop(Box::from_raw(h as *mut StateHandle));
            *state = std::ptr::null_mut();
            Ok(Status::Ok)
        })
    }
}

/// fmi2SerializedFMUstateSize.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Component,
    state: FmuState,
    size: *mut usize,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SerializedFMUstateSize", |_| {
            let f = "fmi2SerializedFMUstateSize";
            let h = handle(state, f)?;
            let out = slice_mut(size, 1, "size", f)?;
            out[0] = h.bytes.len();
            Ok(Status::Ok)
        })
    }
}

/// fmi2SerializeFMUstate.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Component,
    state: FmuState,
    bytes: *mut c_char,
    size: usize,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SerializeFMUstate", |_| {
            let f = "fmi2SerializeFMUstate";
            let h = handle(state, f)?;
            if size < h.bytes.len() {
                return Err(FmiError::error(format!(
                    "{f}: buffer of {size} bytes, the state needs {}",
                    h.bytes.len()
                )));
            }
            let out = slice_mut(bytes as *mut u8, h.bytes.len(), "serializedState", f)?;
            out.copy_from_slice(&h.bytes);
            Ok(Status::Ok)
        })
    }
}

/// fmi2DeSerializeFMUstate: rejects corrupted or foreign byte strings.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Component,
    bytes: *const c_char,
    size: usize,
    state: *mut FmuState,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2DeSerializeFMUstate", |comp| {
            let f = "fmi2DeSerializeFMUstate";
            let data = slice(bytes as *const u8, size, "serializedState", f)?;
            comp.instance.check_state(data)?;
            store(state, data.to_vec(), f)
        })
    }
}

/// fmi2GetDirectionalDerivative: not provided.
pub unsafe fn get_directional_derivative<M: Model>(c: Component) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetDirectionalDerivative", |_| {
            Err(FmiError::error(
                "fmi2GetDirectionalDerivative: not supported (providesDirectionalDerivative=\"false\")",
            ))
        })
    }
}

/// fmi2SetRealInputDerivatives: not provided.
pub unsafe fn set_real_input_derivatives<M: Model>(c: Component) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2SetRealInputDerivatives", |_| {
            Err(FmiError::error(
                "fmi2SetRealInputDerivatives: not supported (canInterpolateInputs=\"false\")",
            ))
        })
    }
}

/// fmi2GetRealOutputDerivatives: not provided.
pub unsafe fn get_real_output_derivatives<M: Model>(c: Component) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetRealOutputDerivatives", |_| {
            Err(FmiError::error(
                "fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder=\"0\")",
            ))
        })
    }
}

/// fmi2DoStep.
pub unsafe fn do_step<M: Model>(c: Component, t: f64, h: f64, _no_set_prior: CBoolean) -> CStatus {
    unsafe { with::<M>(c, "fmi2DoStep", |comp| ok(comp.instance.do_step(t, h))) }
}

/// fmi2CancelStep: steps are synchronous, so there is never a step to cancel.
pub unsafe fn cancel_step<M: Model>(c: Component) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2CancelStep", |_| {
            Err(FmiError::error(
                "fmi2CancelStep: no asynchronous step is pending (canRunAsynchronuously=\"false\")",
            ))
        })
    }
}

fn discard(function: &str) -> Result<Status, FmiError> {
    Err(FmiError {
        status: Status::Discard,
        message: format!("{function}: status not available (steps are synchronous)"),
    })
}

/// fmi2GetStatus: no status is available (steps never return fmi2Pending).
pub unsafe fn get_status<M: Model>(c: Component, _kind: c_int, _value: *mut CStatus) -> CStatus {
    unsafe { with::<M>(c, "fmi2GetStatus", |_| discard("fmi2GetStatus")) }
}

/// fmi2GetRealStatus: answers fmi2LastSuccessfulTime.
pub unsafe fn get_real_status<M: Model>(c: Component, kind: c_int, value: *mut f64) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetRealStatus", |comp| {
            if kind != FMI2_LAST_SUCCESSFUL_TIME {
                return discard("fmi2GetRealStatus");
            }
            let out = slice_mut(value, 1, "value", "fmi2GetRealStatus")?;
            out[0] = comp.instance.last_successful_time()?;
            Ok(Status::Ok)
        })
    }
}

/// fmi2GetIntegerStatus: no integer status is defined.
pub unsafe fn get_integer_status<M: Model>(
    c: Component,
    _kind: c_int,
    _value: *mut c_int,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetIntegerStatus", |_| {
            discard("fmi2GetIntegerStatus")
        })
    }
}

/// fmi2GetBooleanStatus: answers fmi2Terminated (always false: the FMU never asks to stop).
pub unsafe fn get_boolean_status<M: Model>(
    c: Component,
    kind: c_int,
    value: *mut CBoolean,
) -> CStatus {
    unsafe {
        with::<M>(c, "fmi2GetBooleanStatus", |_| {
            if kind != FMI2_TERMINATED {
                return discard("fmi2GetBooleanStatus");
            }
            slice_mut(value, 1, "value", "fmi2GetBooleanStatus")?[0] = 0;
            Ok(Status::Ok)
        })
    }
}

/// fmi2GetStringStatus: no string status is available.
pub unsafe fn get_string_status<M: Model>(
    c: Component,
    _kind: c_int,
    _value: *mut *const c_char,
) -> CStatus {
    unsafe { with::<M>(c, "fmi2GetStringStatus", |_| discard("fmi2GetStringStatus")) }
}

/// Emits the 34 FMI 2.0 Co-Simulation functions of a model (and no other symbol) from a
/// `cdylib` crate: `srths_fmi::export_fmu!(my_crate::MyModel);`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            use ::std::ffi::{c_char, c_int, c_void};
            use $crate::abi::{
                self, CBoolean, CStatus, CallbackFunctions, Component, FmuState, ValueReference,
            };
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                abi::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                abi::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Component,
                on: CBoolean,
                n: usize,
                cats: *const *const c_char,
            ) -> CStatus {
                unsafe { abi::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: *const c_char,
                ty: c_int,
                guid: *const c_char,
                res: *const c_char,
                f: *const CallbackFunctions,
                visible: CBoolean,
                log: CBoolean,
            ) -> Component {
                unsafe { abi::instantiate::<M>(name, ty, guid, res, f, visible, log) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
                unsafe { abi::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Component,
                td: CBoolean,
                tol: f64,
                t0: f64,
                sd: CBoolean,
                t1: f64,
            ) -> CStatus {
                unsafe { abi::setup_experiment::<M>(c, td, tol, t0, sd, t1) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> CStatus {
                unsafe { abi::enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> CStatus {
                unsafe { abi::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Component) -> CStatus {
                unsafe { abi::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Component) -> CStatus {
                unsafe { abi::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *mut f64,
            ) -> CStatus {
                unsafe { abi::get_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *mut c_int,
            ) -> CStatus {
                unsafe { abi::get_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *mut CBoolean,
            ) -> CStatus {
                unsafe { abi::get_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *mut *const c_char,
            ) -> CStatus {
                unsafe { abi::get_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *const f64,
            ) -> CStatus {
                unsafe { abi::set_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *const c_int,
            ) -> CStatus {
                unsafe { abi::set_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *const CBoolean,
            ) -> CStatus {
                unsafe { abi::set_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *const *const c_char,
            ) -> CStatus {
                unsafe { abi::set_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, s: *mut FmuState) -> CStatus {
                unsafe { abi::get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, s: FmuState) -> CStatus {
                unsafe { abi::set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, s: *mut FmuState) -> CStatus {
                unsafe { abi::free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Component,
                s: FmuState,
                size: *mut usize,
            ) -> CStatus {
                unsafe { abi::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Component,
                s: FmuState,
                b: *mut c_char,
                size: usize,
            ) -> CStatus {
                unsafe { abi::serialize_fmu_state::<M>(c, s, b, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Component,
                b: *const c_char,
                size: usize,
                s: *mut FmuState,
            ) -> CStatus {
                unsafe { abi::deserialize_fmu_state::<M>(c, b, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Component,
                _u: *const ValueReference,
                _nu: usize,
                _z: *const ValueReference,
                _nz: usize,
                _dv: *const f64,
                _dz: *mut f64,
            ) -> CStatus {
                unsafe { abi::get_directional_derivative::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _n: usize,
                _order: *const c_int,
                _v: *const f64,
            ) -> CStatus {
                unsafe { abi::set_real_input_derivatives::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _n: usize,
                _order: *const c_int,
                _v: *mut f64,
            ) -> CStatus {
                unsafe { abi::get_real_output_derivatives::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Component,
                t: f64,
                h: f64,
                no_prior: CBoolean,
            ) -> CStatus {
                unsafe { abi::do_step::<M>(c, t, h, no_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> CStatus {
                unsafe { abi::cancel_step::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Component,
                k: c_int,
                v: *mut CStatus,
            ) -> CStatus {
                unsafe { abi::get_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Component,
                k: c_int,
                v: *mut f64,
            ) -> CStatus {
                unsafe { abi::get_real_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Component,
                k: c_int,
                v: *mut c_int,
            ) -> CStatus {
                unsafe { abi::get_integer_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Component,
                k: c_int,
                v: *mut CBoolean,
            ) -> CStatus {
                unsafe { abi::get_boolean_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Component,
                k: c_int,
                v: *mut *const c_char,
            ) -> CStatus {
                unsafe { abi::get_string_status::<M>(c, k, v) }
            }
            // Silence the unused import when a model exports no pointer-typed function.
            const _: Option<*mut c_void> = None;
        };
    };
}
