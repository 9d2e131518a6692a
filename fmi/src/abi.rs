//! The FMI 2.0 Co-Simulation C API, written once for every model. Each function converts its
//! arguments, checks every pointer, runs the body under `catch_unwind` (a panic becomes
//! fmi2Fatal with a logged message, never an unwind into the host), forwards the log to the
//! host's logger with `%` escaped, and returns a plain integer status. The
//! [`export_fmu!`](crate::export_fmu) macro emits the 34 exported symbols of an FMU as thin
//! wrappers around the generic functions here, each checked at compile time against its type in
//! [`sys`] (the one declaration of the C signatures, shared with the importer and the ABI test
//! host).
//!
//! Every unsafe operation is a primitive of the private `ffi` submodule, with its contract; the
//! bodies here are safe code around them.
//!
//! # Safety
//!
//! The contract of every `unsafe fn` of this module (what FMI 2.0 requires of a host):
//! - a component `c` is NULL, or a component returned by an fmi2Instantiate in this process (of
//!   any FMU: a component of another srths FMU, or of another FMU of at least 16 bytes, is
//!   refused with fmi2Error) that has not been freed, used by one call at a time;
//! - an array argument is NULL or points at as many elements as its length argument says,
//!   valid (and, for an output, writable and not aliased) for the duration of the call;
//! - a string argument is NULL or NUL-terminated, valid for the call;
//! - an fmi2FMUstate is NULL or a state returned by this FMU (or another srths FMU) and not yet
//!   freed; a pointer to one is NULL or valid for reads and writes of one pointer;
//! - the callbacks of fmi2Instantiate are NULL or a valid `fmi2CallbackFunctions` whose logger
//!   may be called with its componentEnvironment while the instance lives.

mod ffi;

use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

pub use srths_fmi_sys as sys;
use sys::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
};

use crate::capabilities::CAPABILITIES;
use crate::instance::{Category, FmiError, Instance, LogRecord, Phase, Status};
use crate::model::Model;
use ffi::{Comp, HostLogger, c_str, slice, slice_mut};

/// fmi2CallbackFunctions (the memory functions are never called,
/// `canNotUseMemoryManagementFunctions="true"`; the logger is copied at instantiation).
pub type CallbackFunctions = fmi2CallbackFunctions;
/// fmi2Component.
pub type Component = fmi2Component;
/// fmi2FMUstate.
pub type FmuState = fmi2FMUstate;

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

/// Runs `body` on a checked component (`None`, for a NULL or foreign component, is refused with
/// fmi2Error), catches panics, flushes the log to the host. Returns the C status.
#[inline]
fn call<M: Model>(
    comp: Option<&mut Comp<M>>,
    function: &str,
    body: impl FnOnce(&mut Comp<M>) -> Result<Status, FmiError>,
) -> fmi2Status {
    let Some(comp) = comp else {
        return Status::Error as fmi2Status;
    };
    let status = if comp.instance.phase() == Phase::Fatal {
        after_fatal(comp, function)
    } else {
        match catch_unwind(AssertUnwindSafe(|| body(&mut *comp))) {
            Ok(Ok(status)) => status,
            Ok(Err(e)) => refused(comp, e),
            Err(p) => panicked(comp, function, p),
        }
    };
    // A panic in the host's logger must not unwind into the host either.
    let _ = catch_unwind(AssertUnwindSafe(|| comp.flush_log()));
    status as fmi2Status
}

fn ok(r: Result<(), FmiError>) -> Result<Status, FmiError> {
    r.map(|()| Status::Ok)
}

/// The answer of a function the capability flags say is not provided: fmi2Error naming the flag.
#[cold]
fn not_supported(function: &str, flag: &str) -> Result<Status, FmiError> {
    Err(FmiError::error(format!(
        "{function}: not supported ({})",
        CAPABILITIES.xml_attribute(flag)
    )))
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
///
/// # Safety
/// The [module's contract](self#safety) for the strings and `functions`.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    const F: &str = "fmi2Instantiate";
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: functions is as the contract requires.
        let Some(logger) = (unsafe { HostLogger::from_callbacks(functions) }) else {
            return std::ptr::null_mut();
        };
        let fail = |name: &std::ffi::CStr, message: String| {
            let rec = LogRecord {
                status: Status::Error,
                category: Category::Error,
                message,
            };
            logger.emit(name, &rec);
            std::ptr::null_mut()
        };
        // SAFETY: the strings are NULL or NUL-terminated for the call (the contract).
        let (name, guid, resources) = unsafe {
            (
                c_str(instance_name, "instanceName", F),
                c_str(guid, "fmuGUID", F),
                c_str(resource_location, "fmuResourceLocation", F),
            )
        };
        let name = match name {
            Ok(n) => n,
            Err(e) => return fail(c"", e.message),
        };
        let name_c = CString::new(name).expect("came from a C string");
        let guid = match guid {
            Ok(g) => g,
            Err(e) => return fail(&name_c, e.message),
        };
        let co_simulation = fmu_type == sys::fmi2CoSimulation;
        let mut instance = match Instance::<M>::new(name, guid, co_simulation, logging_on != 0) {
            Ok(i) => i,
            Err(e) => return fail(&name_c, format!("{F}: {e}")),
        };
        // The model gets the folder as a path (Model::initialize_with_resources).
        let resources = resources.unwrap_or("(none)");
        instance.set_resources(crate::resources::resource_dir(resources));
        let msg = format!(
            "instantiated {} (resources at {resources})",
            M::INFO.model_name
        );
        instance.log(Status::Ok, Category::Events, msg);
        let mut comp = Comp::new(instance, logger, name_c);
        comp.flush_log();
        Comp::into_raw(comp)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance (a NULL or foreign component is ignored).
///
/// # Safety
/// The [module's contract](self#safety) for `c`; the host does not use `c` again.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: c is as the contract requires, and is given up.
        unsafe { Comp::<M>::free_raw(c) }
    }));
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// The [module's contract](self#safety) for `c` and `categories` (`n` strings).
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |comp| {
        // SAFETY: categories holds n strings, each NULL or NUL-terminated (the contract).
        let names = unsafe {
            slice(categories, n, "categories", F)?
                .iter()
                .map(|&p| c_str(p, "a category name", F))
                .collect::<Result<Vec<_>, _>>()?
        };
        ok(comp.instance.set_debug_logging(logging_on != 0, &names))
    })
}

/// fmi2SetupExperiment (the tolerance is not used: the integrators are fixed-step).
///
/// # Safety
/// The [module's contract](self#safety) for `c`.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, "fmi2SetupExperiment", |comp| {
        let stop = (stop_time_defined != 0).then_some(stop_time);
        ok(comp.instance.setup_experiment(start_time, stop))
    })
}

/// Declares the generic functions that take only a component and call one method of the
/// instance.
macro_rules! component_only {
    ($($(#[$doc:meta])* $rust:ident => $c:literal, $method:ident;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// The [module's contract](self#safety) for `c`.
        pub unsafe fn $rust<M: Model>(c: fmi2Component) -> fmi2Status {
            // SAFETY: c is as the contract requires.
            let comp = unsafe { Comp::<M>::from_raw(c) };
            call(comp, $c, |comp| ok(comp.instance.$method()))
        }
    )*};
}

component_only! {
    /// fmi2EnterInitializationMode.
    enter_initialization_mode => "fmi2EnterInitializationMode", enter_initialization_mode;
    /// fmi2ExitInitializationMode.
    exit_initialization_mode => "fmi2ExitInitializationMode", exit_initialization_mode;
    /// fmi2Terminate.
    terminate => "fmi2Terminate", terminate;
    /// fmi2Reset.
    reset => "fmi2Reset", reset;
}

/// Declares the generic getters and setters of one type: the value references and values are
/// arrays of `n` elements; `$get`/`$set` are the instance's methods.
macro_rules! get_set {
    ($($(#[$gdoc:meta])* $getter:ident => $gname:literal, $get:ident;
       $(#[$sdoc:meta])* $setter:ident => $sname:literal, $set:ident; $t:ty;)*) => {$(
        $(#[$gdoc])*
        ///
        /// # Safety
        /// The [module's contract](self#safety) for `c`, `vr` and `value` (`n` elements each).
        // (Inlined into the exported symbol: it is its only caller, and a call per value access
        // was 4 instructions on every get.)
        #[inline(always)]
        pub unsafe fn $getter<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut $t,
        ) -> fmi2Status {
            const F: &str = $gname;
            // SAFETY: c is as the contract requires.
            let comp = unsafe { Comp::<M>::from_raw(c) };
            call(comp, F, |comp| {
                // SAFETY: vr and value hold n elements each, value writable (the contract).
                let (vrs, out) = unsafe {
                    (slice(vr, n, "vr", F)?, slice_mut(value, n, "value", F)?)
                };
                ok(comp.instance.$get(vrs, out))
            })
        }

        $(#[$sdoc])*
        ///
        /// # Safety
        /// The [module's contract](self#safety) for `c`, `vr` and `value` (`n` elements each).
        #[inline(always)]
        pub unsafe fn $setter<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const $t,
        ) -> fmi2Status {
            const F: &str = $sname;
            // SAFETY: c is as the contract requires.
            let comp = unsafe { Comp::<M>::from_raw(c) };
            call(comp, F, |comp| {
                // SAFETY: vr and value hold n elements each (the contract).
                let (vrs, values) = unsafe {
                    (slice(vr, n, "vr", F)?, slice(value, n, "value", F)?)
                };
                ok(comp.instance.$set(vrs, values))
            })
        }
    )*};
}

get_set! {
    /// fmi2GetReal.
    get_real => "fmi2GetReal", get_real;
    /// fmi2SetReal.
    set_real => "fmi2SetReal", set_real; fmi2Real;
    /// fmi2GetInteger.
    get_integer => "fmi2GetInteger", get_integer;
    /// fmi2SetInteger.
    set_integer => "fmi2SetInteger", set_integer; fmi2Integer;
    /// fmi2GetBoolean (fmi2True = 1, fmi2False = 0).
    get_boolean => "fmi2GetBoolean", get_boolean;
    /// fmi2SetBoolean (any non-zero value is fmi2True).
    set_boolean => "fmi2SetBoolean", set_boolean; fmi2Boolean;
}

/// fmi2GetString: the returned pointers stay valid until the next fmi2GetString on this instance.
///
/// # Safety
/// The [module's contract](self#safety) for `c`, `vr` and `value` (`n` elements each).
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |comp| {
        // SAFETY: vr and value hold n elements each, value writable (the contract).
        let (vrs, out) = unsafe { (slice(vr, n, "vr", F)?, slice_mut(value, n, "value", F)?) };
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

/// fmi2SetString.
///
/// # Safety
/// The [module's contract](self#safety) for `c`, `vr` and `value` (`n` elements each, every
/// string NUL-terminated).
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetString";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |comp| {
        // SAFETY: vr and value hold n elements each, every string NULL or NUL-terminated (the
        // contract).
        let (vrs, strings) = unsafe {
            let strings = slice(value, n, "value", F)?
                .iter()
                .map(|&p| c_str(p, "a string value", F))
                .collect::<Result<Vec<_>, _>>()?;
            (slice(vr, n, "vr", F)?, strings)
        };
        ok(comp.instance.set_string(vrs, &strings))
    })
}

/// fmi2GetFMUstate: a snapshot of the whole instance (time, values, model, state machine).
///
/// # Safety
/// The [module's contract](self#safety) for `c` and `state`.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |comp| {
        let bytes = comp.instance.serialize_state()?;
        // SAFETY: state is as the contract requires.
        ok(unsafe { ffi::store_state(state, bytes, F) })
    })
}

/// fmi2SetFMUstate.
///
/// # Safety
/// The [module's contract](self#safety) for `c` and `state`.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |comp| {
        // SAFETY: state is as the contract requires.
        let handle = unsafe { ffi::state_handle(state, F) }?;
        ok(comp.instance.deserialize_state(&handle.bytes))
    })
}

/// fmi2FreeFMUstate (a NULL `*state` is accepted and does nothing).
///
/// # Safety
/// The [module's contract](self#safety) for `c` and `state`; the freed state is not used again.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    // SAFETY: state is as the contract requires.
    call(comp, F, |_| ok(unsafe { ffi::free_state(state, F) }))
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// The [module's contract](self#safety) for `c`, `state` and `size` (one element).
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |_| {
        // SAFETY: state and size (one writable element) are as the contract requires.
        let (handle, out) =
            unsafe { (ffi::state_handle(state, F)?, slice_mut(size, 1, "size", F)?) };
        out[0] = handle.bytes.len();
        Ok(Status::Ok)
    })
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// The [module's contract](self#safety) for `c`, `state` and `bytes` (`size` elements).
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |_| {
        // SAFETY: state is as the contract requires.
        let handle = unsafe { ffi::state_handle(state, F) }?;
        let needed = handle.bytes.len();
        if size < needed {
            return Err(FmiError::error(format!(
                "{F}: buffer of {size} bytes, the state needs {needed}"
            )));
        }
        // SAFETY: bytes holds size >= needed writable bytes (the contract; c_char and u8 have
        // the same layout).
        let out = unsafe { slice_mut(bytes.cast::<u8>(), needed, "serializedState", F) }?;
        out.copy_from_slice(&handle.bytes);
        Ok(Status::Ok)
    })
}

/// fmi2DeSerializeFMUstate: rejects corrupted or foreign byte strings.
///
/// # Safety
/// The [module's contract](self#safety) for `c`, `bytes` (`size` elements) and `state`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |comp| {
        // SAFETY: bytes holds size bytes (the contract; c_char and u8 have the same layout).
        let data = unsafe { slice(bytes.cast::<u8>(), size, "serializedState", F) }?;
        comp.instance.check_state(data)?;
        // SAFETY: state is as the contract requires.
        ok(unsafe { ffi::store_state(state, data.to_vec(), F) })
    })
}

// The functions below answer "not supported" because the capability flags say so; turning a
// flag on without writing the function fails the build here.
const _: () = assert!(!CAPABILITIES.provides_directional_derivative);
const _: () = assert!(!CAPABILITIES.can_interpolate_inputs);
const _: () = assert!(CAPABILITIES.max_output_derivative_order == 0);
const _: () = assert!(!CAPABILITIES.can_run_asynchronuously);

/// Declares the generic functions that only answer fmi2Error: `$flag` names the capability
/// (see [`CAPABILITIES`]) that says the function is not provided.
macro_rules! not_provided {
    ($($(#[$doc:meta])* $rust:ident => $c:literal, $flag:literal;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// The [module's contract](self#safety) for `c`.
        pub unsafe fn $rust<M: Model>(c: fmi2Component) -> fmi2Status {
            // SAFETY: c is as the contract requires.
            let comp = unsafe { Comp::<M>::from_raw(c) };
            call(comp, $c, |_| not_supported($c, $flag))
        }
    )*};
}

not_provided! {
    /// fmi2GetDirectionalDerivative: not provided.
    get_directional_derivative => "fmi2GetDirectionalDerivative", "providesDirectionalDerivative";
    /// fmi2SetRealInputDerivatives: not provided.
    set_real_input_derivatives => "fmi2SetRealInputDerivatives", "canInterpolateInputs";
    /// fmi2GetRealOutputDerivatives: not provided.
    get_real_output_derivatives => "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder";
}

/// fmi2DoStep.
///
/// # Safety
/// The [module's contract](self#safety) for `c`.
#[inline(always)]
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, "fmi2DoStep", |comp| ok(comp.instance.do_step(t, h)))
}

/// fmi2CancelStep: steps are synchronous, so there is never a step to cancel.
///
/// # Safety
/// The [module's contract](self#safety) for `c`.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2CancelStep";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |_| {
        Err(FmiError::error(format!(
            "{F}: no asynchronous step is pending ({})",
            CAPABILITIES.xml_attribute("canRunAsynchronuously")
        )))
    })
}

fn discard(function: &str) -> Result<Status, FmiError> {
    Err(FmiError {
        status: Status::Discard,
        message: format!("{function}: status not available (steps are synchronous)"),
    })
}

/// fmi2GetStatus: no status is available (steps never return fmi2Pending).
///
/// # Safety
/// The [module's contract](self#safety) for `c` (`value` is not used).
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, "fmi2GetStatus", |_| discard("fmi2GetStatus"))
}

/// fmi2GetRealStatus: answers fmi2LastSuccessfulTime.
///
/// # Safety
/// The [module's contract](self#safety) for `c` and `value` (one element).
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |comp| {
        if kind != sys::fmi2LastSuccessfulTime {
            return discard(F);
        }
        // SAFETY: value is one writable element (the contract).
        let out = unsafe { slice_mut(value, 1, "value", F) }?;
        out[0] = comp.instance.last_successful_time()?;
        Ok(Status::Ok)
    })
}

/// fmi2GetIntegerStatus: no integer status is defined.
///
/// # Safety
/// The [module's contract](self#safety) for `c` (`value` is not used).
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, "fmi2GetIntegerStatus", |_| {
        discard("fmi2GetIntegerStatus")
    })
}

/// fmi2GetBooleanStatus: answers fmi2Terminated (always false: the FMU never asks to stop).
///
/// # Safety
/// The [module's contract](self#safety) for `c` and `value` (one element).
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, F, |_| {
        if kind != sys::fmi2Terminated {
            return discard(F);
        }
        // SAFETY: value is one writable element (the contract).
        unsafe { slice_mut(value, 1, "value", F) }?[0] = sys::fmi2False;
        Ok(Status::Ok)
    })
}

/// fmi2GetStringStatus: no string status is available.
///
/// # Safety
/// The [module's contract](self#safety) for `c` (`value` is not used).
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: c is as the contract requires.
    let comp = unsafe { Comp::<M>::from_raw(c) };
    call(comp, "fmi2GetStringStatus", |_| {
        discard("fmi2GetStringStatus")
    })
}

/// Emits the 34 FMI 2.0 Co-Simulation functions of a model (and no other symbol) from a
/// `cdylib` crate: `srths_fmi::export_fmu!(my_crate::MyModel);`. Each export is checked at
/// compile time against its type in [`sys`] ([`sys::fmi2_check_exports!`]): a signature that
/// differs from fmi2FunctionTypes.h does not compile. Every export forwards its arguments to
/// the generic function of [`crate::abi`], whose contract is the host's (FMI 2.0).
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            use $crate::abi::{self, sys::*};
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const fmi2Char {
                abi::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const fmi2Char {
                abi::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                res: fmi2String,
                f: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                log: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::instantiate::<M>(name, ty, guid, res, f, visible, log) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                td: fmi2Boolean,
                tol: fmi2Real,
                t0: fmi2Real,
                sd: fmi2Boolean,
                t1: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::setup_experiment::<M>(c, td, tol, t0, sd, t1) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::set_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::set_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::set_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::set_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                b: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::serialize_fmu_state::<M>(c, s, b, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::deserialize_fmu_state::<M>(c, b, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _u: *const fmi2ValueReference,
                _nu: usize,
                _z: *const fmi2ValueReference,
                _nz: usize,
                _dv: *const fmi2Real,
                _dz: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_directional_derivative::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::set_real_input_derivatives::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_real_output_derivatives::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::do_step::<M>(c, t, h, no_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::cancel_step::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_real_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_integer_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_boolean_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the host calls with the contract of `abi` (FMI 2.0).
                unsafe { abi::get_string_status::<M>(c, k, v) }
            }

            // Each of the 34 exports against its fmi2FunctionTypes.h type.
            $crate::abi::sys::fmi2_check_exports!();
        };
    };
}
