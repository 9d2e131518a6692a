//! The FMI 2.0 Co-Simulation C types and the table of the 34 functions, from their one
//! declaration in `srths-fmi-sys` (shared with the exporter and the importer), resolved by name
//! with `dlopen`/`dlsym` exactly as any FMI host resolves them.

use std::ffi::{CStr, CString, c_int, c_void};
use std::path::{Path, PathBuf};

pub use srths_fmi_sys::{FMI2_FUNCTION_NAMES as FMI2_CS_FUNCTIONS, Fmi2Functions as Fmi2};
pub use srths_fmi_sys::{
    fmi2Boolean as Boolean, fmi2CallbackFunctions as CallbackFunctions, fmi2Component as Component,
    fmi2FMUstate as FmuState, fmi2Status as Status, fmi2ValueReference as ValueReference,
};

use srths_fmi_sys as sys;

/// fmi2OK.
pub const OK: Status = sys::fmi2OK;
/// fmi2Warning.
pub const WARNING: Status = sys::fmi2Warning;
/// fmi2Discard.
pub const DISCARD: Status = sys::fmi2Discard;
/// fmi2Error.
pub const ERROR: Status = sys::fmi2Error;
/// fmi2Fatal.
pub const FATAL: Status = sys::fmi2Fatal;
/// fmi2ModelExchange.
pub const MODEL_EXCHANGE: c_int = sys::fmi2ModelExchange;
/// fmi2CoSimulation.
pub const CO_SIMULATION: c_int = sys::fmi2CoSimulation;
/// fmi2StatusKind fmi2DoStepStatus.
pub const DO_STEP_STATUS: c_int = sys::fmi2DoStepStatus;
/// fmi2StatusKind fmi2LastSuccessfulTime.
pub const LAST_SUCCESSFUL_TIME: c_int = sys::fmi2LastSuccessfulTime;
/// fmi2StatusKind fmi2Terminated.
pub const TERMINATED: c_int = sys::fmi2Terminated;

/// Resolves all 34 functions; the error names each missing symbol.
///
/// # Safety
/// `handle` must come from `dlopen`, and the symbols it has under these names must have the
/// FMI 2.0 signatures.
unsafe fn resolve(handle: *mut c_void, path: &Path) -> Result<Fmi2, String> {
    let symbols = unsafe { sys::Fmi2Symbols::load(|name| libc::dlsym(handle, name.as_ptr())) };
    symbols.complete().ok_or_else(|| {
        let missing: Vec<&str> = symbols.missing().collect();
        format!(
            "{} does not export {} of the FMI 2.0 CS functions: {}",
            path.display(),
            missing.len(),
            missing.join(", ")
        )
    })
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
        match unsafe { resolve(handle, path) } {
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
