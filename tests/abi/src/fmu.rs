//! Locating (and, if needed, building) an srths FMU binary, its model description, and a thin
//! instance wrapper that owns the callbacks and the log of one fmi2Component.

use std::ffi::{CString, c_int, c_void};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, OnceLock};

use crate::description::ModelDescription;
use crate::ffi::{
    self, Boolean, CallbackFunctions, Component, FmuState, Library, Status, ValueReference,
};
use crate::logger::{LogEnv, LogRecord, abi_host_fmi2_logger};

/// The workspace root (`/work/main` in the project's layout).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the workspace root exists")
}

/// A loaded FMU: its binary and its committed model description.
pub struct Fmu {
    /// The short name (`structure`, `damper`, `controller`).
    pub name: String,
    /// The dlopen-ed binary.
    pub lib: Library,
    /// The committed `modelDescription/srths_<name>/modelDescription.xml`.
    pub md: ModelDescription,
}

/// The FMUs of srths, by short name: package `srths-<name>-fmu` (`_` written `-`), binary
/// `libsrths_<name>.so`.
pub const FMUS: &[&str] = &["structure", "damper", "controller", "ground_motion"];

static BUILT: OnceLock<()> = OnceLock::new();

/// Builds every FMU binary in release into the workspace's default target directory
/// (`<workspace>/target`, whatever `CARGO_TARGET_DIR` says) as `scripts/build-fmus` builds the
/// shipped ones, with the same single `scripts/zigbuild` command (same packages, so the same
/// feature resolution: after that script it is a no-op), once per process, and returns the
/// path of `libsrths_<name>.so`. Running the build every time means the tests never load a
/// stale binary.
pub fn build_binary(name: &str) -> PathBuf {
    assert!(FMUS.contains(&name), "unknown FMU {name} (known: {FMUS:?})");
    let root = workspace_root();
    let target = root.join("target");
    BUILT.get_or_init(|| {
        let mut args = vec!["build".to_owned(), "--release".into(), "--quiet".into()];
        for f in FMUS {
            args.extend([
                "-p".to_owned(),
                format!("srths-{}-fmu", f.replace('_', "-")),
            ]);
        }
        let command = format!(
            "CARGO_TARGET_DIR={} scripts/zigbuild {}",
            target.display(),
            args.join(" ")
        );
        let out = Command::new(root.join("scripts/zigbuild"))
            .args(&args)
            .env("CARGO_TARGET_DIR", &target)
            .current_dir(&root)
            .output()
            .unwrap_or_else(|e| {
                panic!(
                    "cannot run scripts/zigbuild ({e}); run `{command}` in {}",
                    root.display()
                )
            });
        assert!(
            out.status.success(),
            "building the FMU binaries failed ({}); run `{command}` in {}:\n{}",
            out.status,
            root.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    });
    let so = target.join(format!(
        "x86_64-unknown-linux-gnu/release/libsrths_{name}.so"
    ));
    assert!(so.is_file(), "{} missing after the build", so.display());
    so
}

static LOADED: Mutex<Vec<&'static Fmu>> = Mutex::new(Vec::new());

/// The FMU `srths_<name>`, built if needed, loaded once per process.
pub fn fmu(name: &str) -> &'static Fmu {
    let mut loaded = LOADED.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(f) = loaded.iter().find(|f| f.name == name) {
        return f;
    }
    let so = build_binary(name);
    let lib = Library::open(&so).unwrap_or_else(|e| panic!("{e}"));
    let md_path = workspace_root().join(format!(
        "modelDescription/srths_{name}/modelDescription.xml"
    ));
    let xml = std::fs::read_to_string(&md_path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", md_path.display()));
    let md = ModelDescription::parse(&xml).unwrap_or_else(|e| panic!("{}: {e}", md_path.display()));
    let f: &'static Fmu = Box::leak(Box::new(Fmu {
        name: name.to_owned(),
        lib,
        md,
    }));
    loaded.push(f);
    f
}

/// The arguments of fmi2Instantiate.
#[derive(Clone, Debug)]
pub struct Options {
    /// instanceName (`None`: NULL).
    pub name: Option<String>,
    /// fmuType.
    pub fmu_type: c_int,
    /// fmuGUID (`None`: the model description's GUID).
    pub guid: Option<String>,
    /// fmuResourceLocation (`None`: NULL).
    pub resources: Option<String>,
    /// Pass the logger (else NULL).
    pub logger: bool,
    /// Pass calloc/free as allocateMemory/freeMemory (else NULL).
    pub memory: bool,
    /// loggingOn.
    pub logging_on: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            name: Some("abi-test".into()),
            fmu_type: ffi::CO_SIMULATION,
            guid: None,
            resources: Some("file:///tmp/srths-abi/resources/".into()),
            logger: true,
            memory: true,
            logging_on: true,
        }
    }
}

unsafe extern "C" fn host_calloc(n: usize, size: usize) -> *mut c_void {
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn host_free(p: *mut c_void) {
    unsafe { libc::free(p) }
}

/// The fmi2CallbackFunctions a host passes, with `env` as componentEnvironment.
pub fn callbacks(env: &LogEnv, logger: bool, memory: bool) -> CallbackFunctions {
    CallbackFunctions {
        logger: logger.then_some(abi_host_fmi2_logger as _),
        allocate_memory: memory.then_some(host_calloc as _),
        free_memory: memory.then_some(host_free as _),
        step_finished: None,
        component_environment: env.as_env_ptr(),
    }
}

fn c_opt(s: &Option<String>) -> Option<CString> {
    s.as_ref()
        .map(|s| CString::new(s.as_str()).expect("no NUL"))
}

fn ptr(s: &Option<CString>) -> *const std::ffi::c_char {
    s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr())
}

/// One instance: the component, its callbacks and its log. Freed on drop.
pub struct Instance<'a> {
    /// The FMU.
    pub fmu: &'a Fmu,
    /// The fmi2Component.
    pub c: Component,
    env: Box<LogEnv>,
    _callbacks: Box<CallbackFunctions>,
}

// One instance is used by one thread at a time (FMI 2.0 allows moving it between threads).
unsafe impl Send for Instance<'_> {}

impl<'a> Instance<'a> {
    /// fmi2Instantiate with `opts`; on NULL returns the messages logged.
    pub fn with(fmu: &'a Fmu, opts: &Options) -> Result<Instance<'a>, Vec<LogRecord>> {
        let env = LogEnv::new();
        let callbacks = Box::new(callbacks(&env, opts.logger, opts.memory));
        let name = c_opt(&opts.name);
        let guid = c_opt(&Some(
            opts.guid.clone().unwrap_or_else(|| fmu.md.guid.clone()),
        ));
        let res = c_opt(&opts.resources);
        let c = unsafe {
            (fmu.lib.fmi.fmi2Instantiate)(
                ptr(&name),
                opts.fmu_type,
                ptr(&guid),
                ptr(&res),
                &*callbacks,
                0,
                opts.logging_on as Boolean,
            )
        };
        if c.is_null() {
            return Err(env.take());
        }
        Ok(Instance {
            fmu,
            c,
            env,
            _callbacks: callbacks,
        })
    }

    /// fmi2Instantiate with the default options; panics with the log on NULL.
    pub fn new(fmu: &'a Fmu) -> Instance<'a> {
        Self::named(fmu, "abi-test")
    }

    /// Like [`Instance::new`] with an instance name.
    pub fn named(fmu: &'a Fmu, name: &str) -> Instance<'a> {
        let opts = Options {
            name: Some(name.into()),
            ..Options::default()
        };
        Self::with(fmu, &opts).unwrap_or_else(|log| panic!("fmi2Instantiate failed: {log:#?}"))
    }

    /// The function table.
    pub fn f(&self) -> &'a ffi::Fmi2 {
        &self.fmu.lib.fmi
    }

    /// Takes the messages logged so far; asserts that each one reached the printf-style
    /// logger with every `%` escaped (so the text printed is the text meant).
    pub fn take_log(&self) -> Vec<LogRecord> {
        let log = self.env.take();
        crate::logger::assert_escaped(&log);
        log
    }

    /// The value reference of a variable, by name.
    pub fn vr(&self, name: &str) -> ValueReference {
        self.fmu.md.vr(name)
    }

    /// fmi2SetupExperiment(no tolerance, start t0, no stop time).
    pub fn setup(&self, t0: f64) -> Status {
        unsafe { (self.f().fmi2SetupExperiment)(self.c, 0, 0.0, t0, 0, 0.0) }
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_init(&self) -> Status {
        unsafe { (self.f().fmi2EnterInitializationMode)(self.c) }
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_init(&self) -> Status {
        unsafe { (self.f().fmi2ExitInitializationMode)(self.c) }
    }

    /// fmi2Terminate.
    pub fn terminate(&self) -> Status {
        unsafe { (self.f().fmi2Terminate)(self.c) }
    }

    /// fmi2Reset.
    pub fn reset(&self) -> Status {
        unsafe { (self.f().fmi2Reset)(self.c) }
    }

    /// fmi2DoStep (noSetFMUStatePriorToCurrentPoint = false).
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        unsafe { (self.f().fmi2DoStep)(self.c, t, h, 0) }
    }

    /// fmi2SetReal.
    pub fn set_real(&self, vrs: &[ValueReference], xs: &[f64]) -> Status {
        assert_eq!(vrs.len(), xs.len());
        unsafe { (self.f().fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }

    /// fmi2SetReal by variable names.
    pub fn set_named(&self, values: &[(&str, f64)]) -> Status {
        let vrs: Vec<u32> = values.iter().map(|(n, _)| self.vr(n)).collect();
        let xs: Vec<f64> = values.iter().map(|(_, x)| *x).collect();
        self.set_real(&vrs, &xs)
    }

    /// fmi2GetReal.
    pub fn get_real(&self, vrs: &[ValueReference]) -> Result<Vec<f64>, Status> {
        let mut out = vec![f64::NAN; vrs.len()];
        let s =
            unsafe { (self.f().fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == ffi::OK { Ok(out) } else { Err(s) }
    }

    /// fmi2GetReal of one variable by name; panics on a status other than fmi2OK.
    pub fn real(&self, name: &str) -> f64 {
        self.get_real(&[self.vr(name)])
            .unwrap_or_else(|s| panic!("fmi2GetReal({name}) gave {s}: {:#?}", self.take_log()))[0]
    }

    /// fmi2SetInteger.
    pub fn set_integer(&self, vrs: &[ValueReference], xs: &[c_int]) -> Status {
        assert_eq!(vrs.len(), xs.len());
        unsafe { (self.f().fmi2SetInteger)(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }

    /// fmi2GetInteger.
    pub fn get_integer(&self, vrs: &[ValueReference]) -> Result<Vec<c_int>, Status> {
        let mut out = vec![0; vrs.len()];
        let s =
            unsafe { (self.f().fmi2GetInteger)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == ffi::OK { Ok(out) } else { Err(s) }
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&self, vrs: &[ValueReference], xs: &[Boolean]) -> Status {
        assert_eq!(vrs.len(), xs.len());
        unsafe { (self.f().fmi2SetBoolean)(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&self, vrs: &[ValueReference]) -> Result<Vec<Boolean>, Status> {
        let mut out = vec![0; vrs.len()];
        let s =
            unsafe { (self.f().fmi2GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == ffi::OK { Ok(out) } else { Err(s) }
    }

    /// fmi2GetFMUstate into `*state` (allocating or reusing).
    pub fn get_state(&self, state: &mut FmuState) -> Status {
        unsafe { (self.f().fmi2GetFMUstate)(self.c, state) }
    }

    /// fmi2SetFMUstate.
    /// The handle goes to the FMU unchecked: validating it is the FMU's job, and the tests
    /// pass foreign pointers on purpose.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, state: FmuState) -> Status {
        unsafe { (self.f().fmi2SetFMUstate)(self.c, state) }
    }

    /// fmi2FreeFMUstate.
    pub fn free_state(&self, state: &mut FmuState) -> Status {
        unsafe { (self.f().fmi2FreeFMUstate)(self.c, state) }
    }

    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate of a state.
    /// The handle goes to the FMU unchecked: validating it is the FMU's job, and the tests
    /// pass foreign pointers on purpose.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, state: FmuState) -> Result<Vec<u8>, Status> {
        let mut size = 0usize;
        let s = unsafe { (self.f().fmi2SerializedFMUstateSize)(self.c, state, &mut size) };
        if s != ffi::OK {
            return Err(s);
        }
        let mut bytes = vec![0u8; size];
        let s = unsafe {
            (self.f().fmi2SerializeFMUstate)(self.c, state, bytes.as_mut_ptr().cast(), size)
        };
        if s == ffi::OK { Ok(bytes) } else { Err(s) }
    }

    /// fmi2DeSerializeFMUstate into `*state`.
    pub fn deserialize(&self, bytes: &[u8], state: &mut FmuState) -> Status {
        unsafe {
            (self.f().fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr().cast(), bytes.len(), state)
        }
    }

    /// fmi2SetDebugLogging with category names.
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Status {
        let c: Vec<CString> = categories
            .iter()
            .map(|s| CString::new(*s).expect("no NUL"))
            .collect();
        let p: Vec<*const std::ffi::c_char> = c.iter().map(|s| s.as_ptr()).collect();
        unsafe { (self.f().fmi2SetDebugLogging)(self.c, on as Boolean, p.len(), p.as_ptr()) }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> Result<f64, Status> {
        let mut t = f64::NAN;
        let s = unsafe { (self.f().fmi2GetRealStatus)(self.c, ffi::LAST_SUCCESSFUL_TIME, &mut t) };
        if s == ffi::OK { Ok(t) } else { Err(s) }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        if !self.c.is_null() {
            unsafe { (self.f().fmi2FreeInstance)(self.c) };
        }
    }
}

/// The names of the dynamic symbols a shared library defines (exports), sorted.
pub fn exported_symbols(path: &Path) -> Result<Vec<String>, String> {
    use object::{Object, ObjectSymbol};
    let data = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let file = object::File::parse(&*data).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut names: Vec<String> = file
        .dynamic_symbols()
        .filter(|s| !s.is_undefined() && !s.is_local() && s.kind() != object::SymbolKind::Section)
        .filter_map(|s| s.name().ok().map(str::to_owned))
        .filter(|n| !n.is_empty())
        .collect();
    names.sort();
    Ok(names)
}
