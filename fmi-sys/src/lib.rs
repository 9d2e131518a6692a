//! The C side of FMI 2.0 Co-Simulation, declared once: the types of `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h` under their C names, the status and enum codes, and one table of the 34
//! functions (the private `fmi2_functions!` macro of this file), from which come
//! - the function types `fmi2<Name>TYPE` (as the header's typedefs, as `unsafe extern "C"`
//!   function pointers);
//! - [`FMI2_FUNCTION_NAMES`], the symbol names, in the header's order;
//! - [`Fmi2Symbols`] (every symbol as found, `None` if absent) and [`Fmi2Functions`] (all 34),
//!   loaded by name through a `dlsym`-like lookup, for a host;
//! - [`fmi2_check_exports!`](crate::fmi2_check_exports), which checks at compile time that an
//!   FMU defines each of the 34 functions with its standard type.
//!
//! The exporter (`srths-fmi`), the importer (`srths-fmi-import`) and the ABI test host
//! (`tests/abi`) all use these declarations, so a signature slip (an `int` for a `size_t`) is a
//! compile error, not a crash in the one test that happens to call that function.
//!
//! Mapping of the C types (the "default" types platform): `fmi2Real` is `double` (`f64`),
//! `fmi2Integer` and `fmi2Boolean` are `int`, `size_t` is `usize`, C enums (`fmi2Status`,
//! `fmi2Type`, `fmi2StatusKind`) are passed as `int` and given as constants (a Rust enum would
//! make a foreign out-of-range value undefined behaviour).

#![no_std]
#![deny(missing_docs)]
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use core::ffi::{CStr, c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the FMU's opaque pointer to one instance.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the host's opaque pointer, passed back to its callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: the FMU's opaque pointer to a saved state.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference` (`unsigned int`).
pub type fmi2ValueReference = c_uint;
/// `fmi2Real` (`double`).
pub type fmi2Real = f64;
/// `fmi2Integer` (`int`).
pub type fmi2Integer = c_int;
/// `fmi2Boolean` (`int`): [`fmi2False`] is false, any other value true.
pub type fmi2Boolean = c_int;
/// `fmi2Char` (`char`).
pub type fmi2Char = c_char;
/// `fmi2String` (`const fmi2Char*`).
pub type fmi2String = *const fmi2Char;
/// `fmi2Byte` (`char`), the unit of a serialised FMU state.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2Status`, a C enum passed as `int`.
pub type fmi2Status = c_int;
/// `fmi2OK`: all well.
pub const fmi2OK: fmi2Status = 0;
/// `fmi2Warning`: things are not quite right, the computation can continue.
pub const fmi2Warning: fmi2Status = 1;
/// `fmi2Discard`: the call's result is not usable (a step that could not be completed).
pub const fmi2Discard: fmi2Status = 2;
/// `fmi2Error`: the call failed; the instance may still be reset or freed.
pub const fmi2Error: fmi2Status = 3;
/// `fmi2Fatal`: the instance (and possibly all of this FMU's) is unusable.
pub const fmi2Fatal: fmi2Status = 4;
/// `fmi2Pending`: an asynchronous fmi2DoStep is still running.
pub const fmi2Pending: fmi2Status = 5;

/// `fmi2Type`, the `fmuType` argument of fmi2Instantiate (a C enum passed as `int`).
pub type fmi2Type = c_int;
/// `fmi2ModelExchange`.
pub const fmi2ModelExchange: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const fmi2CoSimulation: fmi2Type = 1;

/// `fmi2StatusKind`, the `s` argument of the fmi2Get*Status functions (a C enum passed as `int`).
pub type fmi2StatusKind = c_int;
/// `fmi2DoStepStatus`.
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const fmi2PendingStatus: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const fmi2Terminated: fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: `message` is a printf format followed by its arguments (variadic in C;
/// stable Rust can call such a function but not define one, hence the C logger shims).
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        componentEnvironment: fmi2ComponentEnvironment,
        instanceName: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory(nobj, size)`, calloc's contract.
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory(obj)`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
/// `fmi2StepFinished(componentEnvironment, status)`: the end of an asynchronous fmi2DoStep.
pub type fmi2StepFinished = Option<
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status),
>;

/// `fmi2CallbackFunctions`, the host's callbacks given to fmi2Instantiate (fields in C order;
/// the C names are `logger`, `allocateMemory`, `freeMemory`, `stepFinished`,
/// `componentEnvironment`). An FMU may keep the pointer it is given for the instance's life.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    /// `logger` (NULL: the FMU logs nothing).
    pub logger: fmi2CallbackLogger,
    /// `allocateMemory`.
    pub allocate_memory: fmi2CallbackAllocateMemory,
    /// `freeMemory`.
    pub free_memory: fmi2CallbackFreeMemory,
    /// `stepFinished` (NULL: the host wants synchronous steps only).
    pub step_finished: fmi2StepFinished,
    /// `componentEnvironment`, passed back to every callback.
    pub component_environment: fmi2ComponentEnvironment,
}

/// Declares the 34 functions once. Each row is `TYPE name(arguments) -> result;` as in
/// fmi2FunctionTypes.h; `$d` is a `$` for the macro this one defines.
macro_rules! fmi2_functions {
    ($d:tt $($ty:ident $name:ident($($arg:ident: $argty:ty),* $(,)?) $(-> $ret:ty)?;)*) => {
        $(
            #[doc = concat!("`", stringify!($ty), "`: the type of `", stringify!($name),
                "` (fmi2FunctionTypes.h).")]
            pub type $ty = unsafe extern "C" fn($($arg: $argty),*) $(-> $ret)?;
        )*

        /// The names of the 34 FMI 2.0 Co-Simulation functions, in the header's order.
        pub const FMI2_FUNCTION_NAMES: &[&str] = &[$(stringify!($name)),*];

        /// Every FMI 2.0 Co-Simulation function of a loaded binary, `None` where the binary
        /// does not export it (a host decides which ones it requires).
        #[derive(Clone, Copy, Debug)]
        pub struct Fmi2Symbols {
            $(
                #[doc = concat!("`", stringify!($name), "`.")]
                pub $name: Option<$ty>,
            )*
        }

        /// All 34 FMI 2.0 Co-Simulation functions of a loaded binary.
        #[derive(Clone, Copy, Debug)]
        pub struct Fmi2Functions {
            $(
                #[doc = concat!("`", stringify!($name), "`.")]
                pub $name: $ty,
            )*
        }

        impl Fmi2Symbols {
            /// Looks each function up by its C name with `lookup` (for example `dlsym` on a
            /// `dlopen` handle); a null address is an absent function.
            ///
            /// # Safety
            /// Each non-null address `lookup` returns for a name must be that of a function with
            /// the standard's signature for the name (true of any conforming FMI 2.0 binary),
            /// callable as long as the returned table is used.
            pub unsafe fn load(mut lookup: impl FnMut(&CStr) -> *mut c_void) -> Fmi2Symbols {
                Fmi2Symbols {
                    $($name: {
                        const NAME: &CStr = match CStr::from_bytes_with_nul(
                            concat!(stringify!($name), "\0").as_bytes(),
                        ) {
                            Ok(name) => name,
                            Err(_) => panic!("a function name has no NUL byte"),
                        };
                        let address = lookup(NAME);
                        if address.is_null() {
                            None
                        } else {
                            // SAFETY: a function pointer and a data pointer have the same size on
                            // every platform FMI 2.0 binaries exist for, and the caller
                            // guarantees that the address is a function of type $ty.
                            Some(unsafe { core::mem::transmute::<*mut c_void, $ty>(address) })
                        }
                    },)*
                }
            }

            /// The names of the functions that are absent, in the header's order.
            pub fn missing(&self) -> impl Iterator<Item = &'static str> + '_ {
                [$((stringify!($name), self.$name.is_none())),*]
                    .into_iter()
                    .filter(|(_, absent)| *absent)
                    .map(|(name, _)| name)
            }

            /// All 34 functions, or `None` if any is absent (see [`Fmi2Symbols::missing`]).
            pub fn complete(&self) -> Option<Fmi2Functions> {
                Some(Fmi2Functions { $($name: self.$name?,)* })
            }
        }

        /// Checks at compile time that the 34 functions in scope (the `#[no_mangle]` exports of
        /// an FMU) have the standard's types: `const _: fmi2GetRealTYPE = fmi2GetReal;` and so on.
        /// A function that is missing or has another signature is a compile error.
        #[macro_export]
        macro_rules! fmi2_check_exports {
            () => {
                $(const _: $d crate::$ty = $name;)*
            };
        }
    };
}

type VRs = *const fmi2ValueReference;

fmi2_functions! { $
    fmi2GetTypesPlatformTYPE fmi2GetTypesPlatform() -> *const c_char;
    fmi2GetVersionTYPE fmi2GetVersion() -> *const c_char;
    fmi2SetDebugLoggingTYPE fmi2SetDebugLogging(
        c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize,
        categories: *const fmi2String) -> fmi2Status;
    fmi2InstantiateTYPE fmi2Instantiate(
        instanceName: fmi2String, fmuType: fmi2Type, fmuGUID: fmi2String,
        fmuResourceLocation: fmi2String, functions: *const fmi2CallbackFunctions,
        visible: fmi2Boolean, loggingOn: fmi2Boolean) -> fmi2Component;
    fmi2FreeInstanceTYPE fmi2FreeInstance(c: fmi2Component);
    fmi2SetupExperimentTYPE fmi2SetupExperiment(
        c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real,
        startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status;
    fmi2EnterInitializationModeTYPE fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status;
    fmi2ExitInitializationModeTYPE fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status;
    fmi2TerminateTYPE fmi2Terminate(c: fmi2Component) -> fmi2Status;
    fmi2ResetTYPE fmi2Reset(c: fmi2Component) -> fmi2Status;
    fmi2GetRealTYPE fmi2GetReal(
        c: fmi2Component, vr: VRs, nvr: usize, value: *mut fmi2Real) -> fmi2Status;
    fmi2GetIntegerTYPE fmi2GetInteger(
        c: fmi2Component, vr: VRs, nvr: usize, value: *mut fmi2Integer) -> fmi2Status;
    fmi2GetBooleanTYPE fmi2GetBoolean(
        c: fmi2Component, vr: VRs, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status;
    fmi2GetStringTYPE fmi2GetString(
        c: fmi2Component, vr: VRs, nvr: usize, value: *mut fmi2String) -> fmi2Status;
    fmi2SetRealTYPE fmi2SetReal(
        c: fmi2Component, vr: VRs, nvr: usize, value: *const fmi2Real) -> fmi2Status;
    fmi2SetIntegerTYPE fmi2SetInteger(
        c: fmi2Component, vr: VRs, nvr: usize, value: *const fmi2Integer) -> fmi2Status;
    fmi2SetBooleanTYPE fmi2SetBoolean(
        c: fmi2Component, vr: VRs, nvr: usize, value: *const fmi2Boolean) -> fmi2Status;
    fmi2SetStringTYPE fmi2SetString(
        c: fmi2Component, vr: VRs, nvr: usize, value: *const fmi2String) -> fmi2Status;
    fmi2GetFMUstateTYPE fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate)
        -> fmi2Status;
    fmi2SetFMUstateTYPE fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status;
    fmi2FreeFMUstateTYPE fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate)
        -> fmi2Status;
    fmi2SerializedFMUstateSizeTYPE fmi2SerializedFMUstateSize(
        c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status;
    fmi2SerializeFMUstateTYPE fmi2SerializeFMUstate(
        c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize)
        -> fmi2Status;
    fmi2DeSerializeFMUstateTYPE fmi2DeSerializeFMUstate(
        c: fmi2Component, serializedState: *const fmi2Byte, size: usize,
        FMUstate: *mut fmi2FMUstate) -> fmi2Status;
    fmi2GetDirectionalDerivativeTYPE fmi2GetDirectionalDerivative(
        c: fmi2Component, vUnknown_ref: VRs, nUnknown: usize, vKnown_ref: VRs, nKnown: usize,
        dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real) -> fmi2Status;
    fmi2SetRealInputDerivativesTYPE fmi2SetRealInputDerivatives(
        c: fmi2Component, vr: VRs, nvr: usize, order: *const fmi2Integer,
        value: *const fmi2Real) -> fmi2Status;
    fmi2GetRealOutputDerivativesTYPE fmi2GetRealOutputDerivatives(
        c: fmi2Component, vr: VRs, nvr: usize, order: *const fmi2Integer,
        value: *mut fmi2Real) -> fmi2Status;
    fmi2DoStepTYPE fmi2DoStep(
        c: fmi2Component, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real,
        noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status;
    fmi2CancelStepTYPE fmi2CancelStep(c: fmi2Component) -> fmi2Status;
    fmi2GetStatusTYPE fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status)
        -> fmi2Status;
    fmi2GetRealStatusTYPE fmi2GetRealStatus(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
    fmi2GetIntegerStatusTYPE fmi2GetIntegerStatus(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status;
    fmi2GetBooleanStatusTYPE fmi2GetBooleanStatus(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status;
    fmi2GetStringStatusTYPE fmi2GetStringStatus(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_has_the_34_functions_once_each() {
        assert_eq!(FMI2_FUNCTION_NAMES.len(), 34);
        for (i, name) in FMI2_FUNCTION_NAMES.iter().enumerate() {
            assert!(name.starts_with("fmi2"), "{name}");
            assert!(!FMI2_FUNCTION_NAMES[..i].contains(name), "{name} twice");
        }
    }

    #[test]
    fn load_finds_functions_by_name_and_reports_the_missing_ones() {
        unsafe extern "C" fn do_step(
            _: fmi2Component,
            _: f64,
            _: f64,
            _: fmi2Boolean,
        ) -> fmi2Status {
            fmi2Discard
        }
        let step: fmi2DoStepTYPE = do_step;
        // SAFETY: the only non-null address is that of a function of fmi2DoStep's type.
        let symbols = unsafe {
            Fmi2Symbols::load(|name| {
                if name == c"fmi2DoStep" {
                    step as *mut c_void
                } else {
                    core::ptr::null_mut()
                }
            })
        };
        let f = symbols.fmi2DoStep.expect("found");
        // SAFETY: do_step ignores its arguments.
        assert_eq!(
            unsafe { f(core::ptr::null_mut(), 0.0, 1.0, fmi2False) },
            fmi2Discard
        );
        assert_eq!(symbols.missing().count(), 33);
        assert!(symbols.missing().any(|n| n == "fmi2GetReal"));
        assert!(symbols.complete().is_none());
    }
}
