//! Loading an FMU's shared library with dlopen and resolving the FMI 2.0 Co-Simulation functions.

use std::ffi::{CStr, CString, c_void};
use std::path::{Path, PathBuf};

use super::archive;
use super::error::ImportError;
use super::ffi;

/// The 34 functions of FMI 2.0 Co-Simulation (their types are `srths-fmi-sys`'s). Those an FMU may legitimately lack (because its
/// capability flags say it does not support them) are `Option`s; calling one that is absent
/// returns `ImportError::MissingSymbol`.
pub struct Functions {
    pub get_types_platform: ffi::GetTypesPlatform,
    pub get_version: ffi::GetVersion,
    pub set_debug_logging: ffi::SetDebugLogging,
    pub instantiate: ffi::Instantiate,
    pub free_instance: ffi::FreeInstance,
    pub setup_experiment: ffi::SetupExperiment,
    pub enter_initialization_mode: ffi::ComponentOnly,
    pub exit_initialization_mode: ffi::ComponentOnly,
    pub terminate: ffi::ComponentOnly,
    pub reset: ffi::ComponentOnly,
    pub get_real: ffi::GetReal,
    pub get_integer: ffi::GetInteger,
    pub get_boolean: ffi::GetBoolean,
    pub get_string: ffi::GetString,
    pub set_real: ffi::SetReal,
    pub set_integer: ffi::SetInteger,
    pub set_boolean: ffi::SetBoolean,
    pub set_string: ffi::SetString,
    pub do_step: ffi::DoStep,
    pub get_fmu_state: Option<ffi::GetFmuState>,
    pub set_fmu_state: Option<ffi::SetFmuState>,
    pub free_fmu_state: Option<ffi::FreeFmuState>,
    pub serialized_fmu_state_size: Option<ffi::SerializedFmuStateSize>,
    pub serialize_fmu_state: Option<ffi::SerializeFmuState>,
    pub de_serialize_fmu_state: Option<ffi::DeSerializeFmuState>,
    pub get_directional_derivative: Option<ffi::GetDirectionalDerivative>,
    pub set_real_input_derivatives: Option<ffi::SetRealInputDerivatives>,
    pub get_real_output_derivatives: Option<ffi::GetRealOutputDerivatives>,
    pub cancel_step: Option<ffi::ComponentOnly>,
    pub get_status: Option<ffi::GetStatus>,
    pub get_real_status: Option<ffi::GetRealStatus>,
    pub get_integer_status: Option<ffi::GetIntegerStatus>,
    pub get_boolean_status: Option<ffi::GetBooleanStatus>,
    pub get_string_status: Option<ffi::GetStringStatus>,
}

/// A dlopen handle, dlclose'd on drop.
struct Handle(*mut c_void);

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: the pointer came from a successful dlopen and is closed once. Instances hold an
        // Arc to their Library, so every fmi2FreeInstance has run before this.
        unsafe {
            libc::dlclose(self.0);
        }
    }
}

/// A loaded FMU binary with its resolved functions.
pub struct Library {
    _handle: Handle,
    path: PathBuf,
    label: String,
    pub functions: Functions,
}

// SAFETY: the dlopen handle and the resolved function pointers are immutable after loading and
// may be used from any thread; whether the FMU's functions are safe to call concurrently is the
// concern of `Instance` (Send, not Sync).
unsafe impl Send for Library {}
unsafe impl Sync for Library {}

impl Library {
    /// dlopens `path` and resolves the FMI functions; `label` names the FMU in errors. Before
    /// dlopen (which runs the library's constructors, and dies of SIGBUS on a truncated file),
    /// `path` must be a regular file, not a link, and on Linux an ELF object for this host whose
    /// segments lie inside the file.
    pub fn load(path: &Path, label: &str) -> Result<Library, ImportError> {
        let refuse = |message: String| ImportError::Load {
            fmu: label.to_owned(),
            path: path.to_owned(),
            message,
        };
        let file = archive::open_regular(path).map_err(|e| refuse(e.to_string()))?;
        #[cfg(target_os = "linux")]
        super::elf::check(&file).map_err(refuse)?;
        drop(file);
        let c_path =
            CString::new(path.as_os_str().as_encoded_bytes()).map_err(|_| ImportError::Load {
                fmu: label.to_owned(),
                path: path.to_owned(),
                message: "the path contains a NUL byte".to_owned(),
            })?;
        // SAFETY: c_path is a valid C string; the flags are standard.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            return Err(ImportError::Load {
                fmu: label.to_owned(),
                path: path.to_owned(),
                message: without_prefix(last_dl_error(), path),
            });
        }
        let handle = Handle(handle);
        let functions = Resolver {
            handle: &handle,
            path,
            label,
        }
        .resolve()?;
        let library = Library {
            _handle: handle,
            path: path.to_owned(),
            label: label.to_owned(),
            functions,
        };
        library.check_platform()?;
        Ok(library)
    }

    /// Rejects binaries built for another FMI version or types platform.
    fn check_platform(&self) -> Result<(), ImportError> {
        // SAFETY: both functions take no argument and return a static C string (FMI 2.0 2.1.4).
        let (platform, version) = unsafe {
            (
                c_text((self.functions.get_types_platform)()),
                c_text((self.functions.get_version)()),
            )
        };
        if platform != "default" {
            return Err(ImportError::Unsupported {
                fmu: self.label.clone(),
                reason: format!(
                    "fmi2GetTypesPlatform returned \"{platform}\", the standard binary platform is \"default\""
                ),
            });
        }
        if !version.starts_with("2.") {
            return Err(ImportError::UnsupportedVersion {
                fmu: self.label.clone(),
                found: format!("{version} (fmi2GetVersion of {})", self.path.display()),
            });
        }
        Ok(())
    }

    /// A symbol that the FMU does not export, as an error naming it.
    pub fn require<T: Copy>(
        &self,
        function: Option<T>,
        symbol: &'static str,
    ) -> Result<T, ImportError> {
        function.ok_or_else(|| missing_symbol(&self.label, symbol, &self.path))
    }
}

/// Looks the FMI functions up in a freshly opened library.
struct Resolver<'a> {
    handle: &'a Handle,
    path: &'a Path,
    label: &'a str,
}

impl Resolver<'_> {
    fn missing(&self, symbol: &'static str) -> ImportError {
        missing_symbol(self.label, symbol, self.path)
    }

    fn resolve(&self) -> Result<Functions, ImportError> {
        // SAFETY: handle is a live dlopen handle and each name a valid C string; a conforming
        // FMI 2.0 binary exports each of these names with the standard's signature (the one
        // srths-fmi-sys declares), which is what `load` requires.
        let s = unsafe { ffi::Fmi2Symbols::load(|name| libc::dlsym(self.handle.0, name.as_ptr())) };
        macro_rules! required {
            ($name:ident) => {
                s.$name.ok_or_else(|| self.missing(stringify!($name)))?
            };
        }
        Ok(Functions {
            get_types_platform: required!(fmi2GetTypesPlatform),
            get_version: required!(fmi2GetVersion),
            set_debug_logging: required!(fmi2SetDebugLogging),
            instantiate: required!(fmi2Instantiate),
            free_instance: required!(fmi2FreeInstance),
            setup_experiment: required!(fmi2SetupExperiment),
            enter_initialization_mode: required!(fmi2EnterInitializationMode),
            exit_initialization_mode: required!(fmi2ExitInitializationMode),
            terminate: required!(fmi2Terminate),
            reset: required!(fmi2Reset),
            get_real: required!(fmi2GetReal),
            get_integer: required!(fmi2GetInteger),
            get_boolean: required!(fmi2GetBoolean),
            get_string: required!(fmi2GetString),
            set_real: required!(fmi2SetReal),
            set_integer: required!(fmi2SetInteger),
            set_boolean: required!(fmi2SetBoolean),
            set_string: required!(fmi2SetString),
            do_step: required!(fmi2DoStep),
            get_fmu_state: s.fmi2GetFMUstate,
            set_fmu_state: s.fmi2SetFMUstate,
            free_fmu_state: s.fmi2FreeFMUstate,
            serialized_fmu_state_size: s.fmi2SerializedFMUstateSize,
            serialize_fmu_state: s.fmi2SerializeFMUstate,
            de_serialize_fmu_state: s.fmi2DeSerializeFMUstate,
            get_directional_derivative: s.fmi2GetDirectionalDerivative,
            set_real_input_derivatives: s.fmi2SetRealInputDerivatives,
            get_real_output_derivatives: s.fmi2GetRealOutputDerivatives,
            cancel_step: s.fmi2CancelStep,
            get_status: s.fmi2GetStatus,
            get_real_status: s.fmi2GetRealStatus,
            get_integer_status: s.fmi2GetIntegerStatus,
            get_boolean_status: s.fmi2GetBooleanStatus,
            get_string_status: s.fmi2GetStringStatus,
        })
    }
}

fn missing_symbol(label: &str, symbol: &'static str, path: &Path) -> ImportError {
    ImportError::MissingSymbol {
        fmu: label.to_owned(),
        symbol,
        path: path.to_owned(),
    }
}

/// Copies a C string returned by the FMU (empty if null).
///
/// # Safety
/// `text` is null or a valid NUL-terminated string.
pub unsafe fn c_text(text: *const std::ffi::c_char) -> String {
    if text.is_null() {
        String::new()
    } else {
        // SAFETY: guaranteed by the caller.
        unsafe { CStr::from_ptr(text) }
            .to_string_lossy()
            .into_owned()
    }
}

/// The loader's message without the leading "`path`: " that the error already says.
fn without_prefix(message: String, path: &Path) -> String {
    let prefix = format!("{}: ", path.display());
    match message.strip_prefix(&prefix) {
        Some(rest) => rest.to_owned(),
        None => message,
    }
}

fn last_dl_error() -> String {
    // SAFETY: dlerror returns null or a valid C string owned by libc.
    let message = unsafe { libc::dlerror() };
    // SAFETY: as above.
    let text = unsafe { c_text(message) };
    if text.is_empty() {
        "dlopen failed without a message".to_owned()
    } else {
        text
    }
}
