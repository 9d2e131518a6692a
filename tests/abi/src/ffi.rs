//! The FMI 2.0 Co-Simulation C types and the table of the 34 functions, resolved by name with
//! `dlopen`/`dlsym` exactly as any FMI host resolves them.

#![allow(non_snake_case)]

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::path::{Path, PathBuf};

/// fmi2Component.
pub type Component = *mut c_void;
/// fmi2FMUstate.
pub type FmuState = *mut c_void;
/// fmi2Status.
pub type Status = c_int;
/// fmi2Boolean.
pub type Boolean = c_int;
/// fmi2ValueReference.
pub type ValueReference = c_uint;

/// fmi2OK.
pub const OK: Status = 0;
/// fmi2Warning.
pub const WARNING: Status = 1;
/// fmi2Discard.
pub const DISCARD: Status = 2;
/// fmi2Error.
pub const ERROR: Status = 3;
/// fmi2Fatal.
pub const FATAL: Status = 4;
/// fmi2ModelExchange.
pub const MODEL_EXCHANGE: c_int = 0;
/// fmi2CoSimulation.
pub const CO_SIMULATION: c_int = 1;
/// fmi2StatusKind fmi2DoStepStatus.
pub const DO_STEP_STATUS: c_int = 0;
/// fmi2StatusKind fmi2LastSuccessfulTime.
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
/// fmi2StatusKind fmi2Terminated.
pub const TERMINATED: c_int = 3;

/// fmi2CallbackLogger: `message` is a printf format followed by its arguments.
pub type Logger = Option<
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...),
>;

/// fmi2CallbackFunctions (fmi2FunctionTypes.h).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    /// fmi2CallbackLogger.
    pub logger: Logger,
    /// fmi2CallbackAllocateMemory(nobj, size).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// fmi2CallbackFreeMemory.
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// fmi2StepFinished.
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    /// fmi2ComponentEnvironment, passed back to the logger.
    pub component_environment: *mut c_void,
}

/// Declares the function table once: the struct fields are the C names, and the same list
/// gives [`FMI2_CS_FUNCTIONS`] and the resolution by name.
macro_rules! fmi2_functions {
    ($($name:ident : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The 34 functions of an FMI 2.0 Co-Simulation binary, named as in the standard.
        #[derive(Clone, Copy)]
        pub struct Fmi2 {
            $(
                #[doc = stringify!($name)]
                pub $name: unsafe extern "C" fn($($arg),*) $(-> $ret)?,
            )*
        }

        /// The names of the 34 FMI 2.0 Co-Simulation functions.
        pub const FMI2_CS_FUNCTIONS: &[&str] = &[$(stringify!($name)),*];

        impl Fmi2 {
            /// Resolves every function; the error names each missing symbol.
            ///
            /// # Safety
            /// `handle` must come from `dlopen`, and the symbols it has under these names must
            /// have the FMI 2.0 signatures.
            unsafe fn resolve(handle: *mut c_void, path: &Path) -> Result<Fmi2, String> {
                let ptrs: Vec<*mut c_void> = FMI2_CS_FUNCTIONS
                    .iter()
                    .map(|n| {
                        let n = CString::new(*n).expect("no NUL");
                        unsafe { libc::dlsym(handle, n.as_ptr()) }
                    })
                    .collect();
                let missing: Vec<&str> = FMI2_CS_FUNCTIONS
                    .iter()
                    .zip(&ptrs)
                    .filter(|(_, p)| p.is_null())
                    .map(|(n, _)| *n)
                    .collect();
                if !missing.is_empty() {
                    return Err(format!(
                        "{} does not export {} of the FMI 2.0 CS functions: {}",
                        path.display(),
                        missing.len(),
                        missing.join(", ")
                    ));
                }
                let mut it = ptrs.into_iter();
                Ok(Fmi2 {
                    $(
                        $name: unsafe {
                            std::mem::transmute::<
                                *mut c_void,
                                unsafe extern "C" fn($($arg),*) $(-> $ret)?,
                            >(it.next().expect("one pointer per function"))
                        },
                    )*
                })
            }
        }
    };
}

type VR = *const ValueReference;

fmi2_functions! {
    fmi2GetTypesPlatform: fn() -> *const c_char;
    fmi2GetVersion: fn() -> *const c_char;
    fmi2SetDebugLogging: fn(Component, Boolean, usize, *const *const c_char) -> Status;
    fmi2Instantiate: fn(*const c_char, c_int, *const c_char, *const c_char,
        *const CallbackFunctions, Boolean, Boolean) -> Component;
    fmi2FreeInstance: fn(Component);
    fmi2SetupExperiment: fn(Component, Boolean, f64, f64, Boolean, f64) -> Status;
    fmi2EnterInitializationMode: fn(Component) -> Status;
    fmi2ExitInitializationMode: fn(Component) -> Status;
    fmi2Terminate: fn(Component) -> Status;
    fmi2Reset: fn(Component) -> Status;
    fmi2GetReal: fn(Component, VR, usize, *mut f64) -> Status;
    fmi2GetInteger: fn(Component, VR, usize, *mut c_int) -> Status;
    fmi2GetBoolean: fn(Component, VR, usize, *mut Boolean) -> Status;
    fmi2GetString: fn(Component, VR, usize, *mut *const c_char) -> Status;
    fmi2SetReal: fn(Component, VR, usize, *const f64) -> Status;
    fmi2SetInteger: fn(Component, VR, usize, *const c_int) -> Status;
    fmi2SetBoolean: fn(Component, VR, usize, *const Boolean) -> Status;
    fmi2SetString: fn(Component, VR, usize, *const *const c_char) -> Status;
    fmi2GetFMUstate: fn(Component, *mut FmuState) -> Status;
    fmi2SetFMUstate: fn(Component, FmuState) -> Status;
    fmi2FreeFMUstate: fn(Component, *mut FmuState) -> Status;
    fmi2SerializedFMUstateSize: fn(Component, FmuState, *mut usize) -> Status;
    fmi2SerializeFMUstate: fn(Component, FmuState, *mut c_char, usize) -> Status;
    fmi2DeSerializeFMUstate: fn(Component, *const c_char, usize, *mut FmuState) -> Status;
    fmi2GetDirectionalDerivative: fn(Component, VR, usize, VR, usize, *const f64, *mut f64)
        -> Status;
    fmi2SetRealInputDerivatives: fn(Component, VR, usize, *const c_int, *const f64) -> Status;
    fmi2GetRealOutputDerivatives: fn(Component, VR, usize, *const c_int, *mut f64) -> Status;
    fmi2DoStep: fn(Component, f64, f64, Boolean) -> Status;
    fmi2CancelStep: fn(Component) -> Status;
    fmi2GetStatus: fn(Component, c_int, *mut Status) -> Status;
    fmi2GetRealStatus: fn(Component, c_int, *mut f64) -> Status;
    fmi2GetIntegerStatus: fn(Component, c_int, *mut c_int) -> Status;
    fmi2GetBooleanStatus: fn(Component, c_int, *mut Boolean) -> Status;
    fmi2GetStringStatus: fn(Component, c_int, *mut *const c_char) -> Status;
}

/// A shared library opened with `dlopen(RTLD_NOW | RTLD_LOCAL)` and its FMI 2.0 functions.
pub struct Library {
    handle: *mut c_void,
    /// The resolved functions.
    pub fmi: Fmi2,
    /// Where the library was loaded from.
    pub path: PathBuf,
}

// The handle and the function pointers are plain addresses; FMI 2.0 allows calls from any
// thread as long as one instance is not used by two threads at once.
unsafe impl Send for Library {}
unsafe impl Sync for Library {}

fn dlerror_text() -> String {
    let e = unsafe { libc::dlerror() };
    if e.is_null() {
        "no dlerror text".into()
    } else {
        unsafe { CStr::from_ptr(e) }.to_string_lossy().into_owned()
    }
}

impl Library {
    /// Opens a shared library (a path, or a soname the dynamic loader finds) and resolves the
    /// 34 functions; the error names the library and every missing symbol.
    pub fn open(path: &Path) -> Result<Library, String> {
        let c = CString::new(path.as_os_str().as_encoded_bytes())
            .map_err(|_| format!("{}: path contains a NUL byte", path.display()))?;
        let handle = unsafe { libc::dlopen(c.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            return Err(format!(
                "dlopen({}) failed: {}",
                path.display(),
                dlerror_text()
            ));
        }
        match unsafe { Fmi2::resolve(handle, path) } {
            Ok(fmi) => Ok(Library {
                handle,
                fmi,
                path: path.to_owned(),
            }),
            Err(e) => {
                unsafe { libc::dlclose(handle) };
                Err(e)
            }
        }
    }
}

impl Drop for Library {
    fn drop(&mut self) {
        unsafe { libc::dlclose(self.handle) };
    }
}
