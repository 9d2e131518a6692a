//! The C types of the FMI 2.0 Co-Simulation API (fmi2TypesPlatform.h, fmi2FunctionTypes.h) as
//! Rust declarations. Nothing here is safe to call directly: `library` resolves the functions and
//! `instance` wraps them.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the FMU's opaque instance pointer.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's opaque per-instance pointer.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque saved state.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference` (unsigned int).
pub type Fmi2ValueReference = c_uint;
/// `fmi2Boolean` (int): 0 is false, anything else true.
pub type Fmi2Boolean = c_int;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Status` as returned by the C functions (an enum, passed as int).
pub type Fmi2StatusRaw = c_int;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;
pub const FMI2_OK: c_int = 0;
/// `fmi2Type::fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2CallbackLogger`, variadic in C; the importer's implementation is `csrc/logger.c`.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2StatusRaw,
    Fmi2String,
    Fmi2String,
    ...
);
pub type Fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type Fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type Fmi2StepFinished = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2StatusRaw);

/// `fmi2CallbackFunctions`. The FMU may keep the pointer it is given for the instance's whole
/// life, so the importer keeps this struct at a fixed address (boxed) until fmi2FreeInstance.
#[repr(C)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2CallbackLogger>,
    pub allocate_memory: Option<Fmi2CallbackAllocateMemory>,
    pub free_memory: Option<Fmi2CallbackFreeMemory>,
    pub step_finished: Option<Fmi2StepFinished>,
    pub component_environment: Fmi2ComponentEnvironment,
}

unsafe extern "C" {
    /// The variadic logger of `csrc/logger.c`: formats with vsnprintf, then calls the sink whose
    /// pointer heads the component environment (`logger::InstanceEnv`).
    pub fn srths_fmi2_logger(
        component_environment: Fmi2ComponentEnvironment,
        instance_name: Fmi2String,
        status: Fmi2StatusRaw,
        category: Fmi2String,
        message: Fmi2String,
        ...
    );
}

// Function types of the 34 FMI 2.0 Co-Simulation functions.
pub type GetTypesPlatform = unsafe extern "C" fn() -> *const c_char;
pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
pub type SetDebugLogging =
    unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Fmi2StatusRaw;
pub type Instantiate = unsafe extern "C" fn(
    Fmi2String,
    c_int,
    Fmi2String,
    Fmi2String,
    *const Fmi2CallbackFunctions,
    Fmi2Boolean,
    Fmi2Boolean,
) -> Fmi2Component;
pub type FreeInstance = unsafe extern "C" fn(Fmi2Component);
pub type SetupExperiment =
    unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, f64, f64, Fmi2Boolean, f64) -> Fmi2StatusRaw;
pub type ComponentOnly = unsafe extern "C" fn(Fmi2Component) -> Fmi2StatusRaw;
pub type GetReal = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *mut f64,
) -> Fmi2StatusRaw;
pub type GetInteger = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *mut c_int,
) -> Fmi2StatusRaw;
pub type GetBoolean = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *mut Fmi2Boolean,
) -> Fmi2StatusRaw;
pub type GetString = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *mut Fmi2String,
) -> Fmi2StatusRaw;
pub type SetReal = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const f64,
) -> Fmi2StatusRaw;
pub type SetInteger = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const c_int,
) -> Fmi2StatusRaw;
pub type SetBoolean = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2Boolean,
) -> Fmi2StatusRaw;
pub type SetString = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2String,
) -> Fmi2StatusRaw;
pub type GetFmuState = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2StatusRaw;
pub type SetFmuState = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> Fmi2StatusRaw;
pub type FreeFmuState = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2StatusRaw;
pub type SerializedFmuStateSize =
    unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Fmi2StatusRaw;
pub type SerializeFmuState =
    unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut c_char, usize) -> Fmi2StatusRaw;
pub type DeSerializeFmuState =
    unsafe extern "C" fn(Fmi2Component, *const c_char, usize, *mut Fmi2FmuState) -> Fmi2StatusRaw;
pub type GetDirectionalDerivative = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2ValueReference,
    usize,
    *const f64,
    *mut f64,
) -> Fmi2StatusRaw;
pub type SetRealInputDerivatives = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const c_int,
    *const f64,
) -> Fmi2StatusRaw;
pub type GetRealOutputDerivatives = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const c_int,
    *mut f64,
) -> Fmi2StatusRaw;
pub type DoStep = unsafe extern "C" fn(Fmi2Component, f64, f64, Fmi2Boolean) -> Fmi2StatusRaw;
pub type GetStatus =
    unsafe extern "C" fn(Fmi2Component, c_int, *mut Fmi2StatusRaw) -> Fmi2StatusRaw;
pub type GetRealStatus = unsafe extern "C" fn(Fmi2Component, c_int, *mut f64) -> Fmi2StatusRaw;
pub type GetIntegerStatus = unsafe extern "C" fn(Fmi2Component, c_int, *mut c_int) -> Fmi2StatusRaw;
pub type GetBooleanStatus =
    unsafe extern "C" fn(Fmi2Component, c_int, *mut Fmi2Boolean) -> Fmi2StatusRaw;
pub type GetStringStatus =
    unsafe extern "C" fn(Fmi2Component, c_int, *mut Fmi2String) -> Fmi2StatusRaw;
