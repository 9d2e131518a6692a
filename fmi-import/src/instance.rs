//! A running FMU instance: the safe life cycle of FMI 2.0 Co-Simulation around the C functions.
//!
//! Status policy: `fmi2OK` is `Ok`; `fmi2Warning` is logged (level warn, with the FMU's messages)
//! and returned as `Ok`, since the standard says the computation may go on; `fmi2Discard`,
//! `fmi2Error`, `fmi2Pending` (asynchronous stepping is not used) and `fmi2Fatal` are `Err`
//! naming the instance, the function and the messages the FMU logged during the call. After
//! `fmi2Fatal` the instance refuses every further call and is not freed (the standard forbids
//! calling the FMU again), so its memory is leaked on purpose.
//!
//! Call order: the instance tracks its FMI 2.0 CS state ([`InstanceState`]) and refuses a call
//! the standard forbids in it ([`Call`] holds the table) with [`ImportError::CallOrder`], without
//! calling the FMU. Call trace: see [`crate::TRACE_VAR`].
//!
//! The value accessors and `do_step` do not allocate on success: they check slice lengths and
//! call the FMU directly; only error reports allocate.

use std::ffi::{CString, c_char, c_int};
use std::mem::ManuallyDrop;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::{ImportError, Status};
use super::ffi;
use super::fmu::Shared;
use super::library::{Functions, c_text};
use super::logger::InstanceEnv;
use super::state::{Call, InstanceState};
use super::trace::Trace;
use srths_fmi_schema::fmi2::{ModelDescription, ValueReference};

/// Booleans are converted between `bool` and `fmi2Boolean` through a stack buffer of this many
/// values; longer slices are passed in several calls (each value is independent in FMI).
const BOOLEAN_CHUNK: usize = 64;

static NEXT_INSTANCE_ID: AtomicU64 = AtomicU64::new(1);

/// A saved FMU state (fmi2GetFMUstate), valid only for the instance that made it. Free it with
/// [`Instance::free_fmu_state`]; states still held when the instance is dropped are freed then.
#[derive(Debug)]
pub struct FmuState {
    pointer: ffi::Fmi2FmuState,
    owner: u64,
    /// The instance state restoring it leads to: the one it was saved in (`StepComplete` for a
    /// deserialized state, whose origin is unknown: serialized states restart simulations).
    phase: InstanceState,
}

// SAFETY: an FmuState is an opaque token only dereferenced by its owner instance, which checks
// ownership and is itself Send.
unsafe impl Send for FmuState {}

/// `fmi2StatusKind`: what the status queries ask about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(i32)]
pub enum StatusKind {
    /// fmi2DoStepStatus: the status of an asynchronous fmi2DoStep.
    DoStepStatus = 0,
    /// fmi2PendingStatus: what a pending step is doing (a string).
    PendingStatus = 1,
    /// fmi2LastSuccessfulTime: the time the last step reached (s).
    LastSuccessfulTime = 2,
    /// fmi2Terminated: whether the FMU wants the simulation to end.
    Terminated = 3,
}

/// One FMU instance (fmi2Component). Owns an `Arc` to its FMU's library and folder, so it may
/// outlive the `Fmu` it came from. `Send` but not `Sync`: one thread at a time drives it.
pub struct Instance {
    component: ffi::Fmi2Component,
    shared: Arc<Shared>,
    /// Read by the FMU through `callbacks.component_environment`; must outlive `component`
    /// (dropped by hand after fmi2FreeInstance, leaked after fmi2Fatal).
    env: ManuallyDrop<Box<InstanceEnv>>,
    /// The FMU may keep this pointer until fmi2FreeInstance (dropped like `env`).
    callbacks: ManuallyDrop<Box<ffi::Fmi2CallbackFunctions>>,
    name: String,
    id: u64,
    state: InstanceState,
    trace: Trace,
    live_states: Vec<ffi::Fmi2FmuState>,
}

// SAFETY: FMI 2.0 lets the importer call an instance from any thread as long as calls are not
// concurrent; `&mut self` on every call and the absence of `Sync` guarantee that.
unsafe impl Send for Instance {}

/// An array accessor fmi2Get/SetX: (component, value references, their count, values).
type ArrayFn<P> =
    unsafe extern "C" fn(ffi::Fmi2Component, *const ValueReference, usize, P) -> c_int;

impl Instance {
    pub(crate) fn new(
        shared: Arc<Shared>,
        instance_name: &str,
        logging_on: bool,
    ) -> Result<Instance, ImportError> {
        let fmu = shared.label().to_owned();
        let argument = |what: &str| ImportError::Argument {
            instance: instance_name.to_owned(),
            function: Call::Instantiate.name(),
            message: format!("{what} contains a NUL byte"),
        };
        let c_name = CString::new(instance_name).map_err(|_| argument("the instance name"))?;
        let c_guid = CString::new(shared.model_description().guid.as_str())
            .map_err(|_| argument("the GUID"))?;
        let c_resources = CString::new(shared.resource_location())
            .map_err(|_| argument("the resource location"))?;
        let env = InstanceEnv::new(instance_name);
        let callbacks = Box::new(ffi::Fmi2CallbackFunctions {
            logger: Some(ffi::srths_fmi2_logger),
            allocate_memory: Some(libc::calloc),
            free_memory: Some(libc::free),
            step_finished: None,
            component_environment: &*env as *const InstanceEnv as *mut _,
        });
        let mark = env.mark();
        // SAFETY: all strings are valid for the call; callbacks and env are boxed and kept by the
        // Instance until after fmi2FreeInstance.
        let component = unsafe {
            (shared.library.functions.instantiate)(
                c_name.as_ptr(),
                ffi::FMI2_CO_SIMULATION,
                c_guid.as_ptr(),
                c_resources.as_ptr(),
                &*callbacks,
                ffi::FMI2_FALSE,
                fmi2_boolean(logging_on),
            )
        };
        let trace = Trace::from_environment();
        if trace != Trace::Off {
            let arguments = format!(
                "instanceName = {instance_name:?}, fmuType = fmi2CoSimulation, fmuGUID = {:?}, \
                 fmuResourceLocation = {:?}, visible = false, loggingOn = {logging_on}",
                shared.model_description().guid,
                shared.resource_location()
            );
            let (status, state) = if component.is_null() {
                (Status::Error, InstanceState::Fatal)
            } else {
                (Status::Ok, InstanceState::Instantiated)
            };
            trace.emit(instance_name, Call::Instantiate, &arguments, status, state);
        }
        if component.is_null() {
            return Err(ImportError::Instantiate {
                fmu,
                instance: instance_name.to_owned(),
                messages: env.messages_since(mark),
            });
        }
        Ok(Instance {
            component,
            shared,
            env: ManuallyDrop::new(env),
            callbacks: ManuallyDrop::new(callbacks),
            name: instance_name.to_owned(),
            id: NEXT_INSTANCE_ID.fetch_add(1, Ordering::Relaxed),
            state: InstanceState::Instantiated,
            trace,
            live_states: Vec::new(),
        })
    }

    /// The instance name given to `Fmu::instantiate`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The model description of the FMU this instance belongs to.
    pub fn model_description(&self) -> &ModelDescription {
        self.shared.model_description()
    }

    fn functions(&self) -> &Functions {
        &self.shared.library.functions
    }

    /// The instance's FMI 2.0 CS state as the importer tracks it.
    pub fn state(&self) -> InstanceState {
        self.state
    }

    /// Refuses a call its state forbids (and every call after fmi2Fatal); returns the log mark
    /// to check the call against.
    #[inline(always)]
    fn begin(&self, call: Call) -> Result<u64, ImportError> {
        if call.allowed_in(self.state) {
            Ok(self.env.mark())
        } else {
            Err(self.refuse(call))
        }
    }

    #[cold]
    #[inline(never)]
    fn refuse(&self, call: Call) -> ImportError {
        let instance = self.name.clone();
        if self.state == InstanceState::Fatal {
            ImportError::AfterFatal {
                instance,
                function: call.name(),
            }
        } else {
            ImportError::CallOrder {
                instance,
                call,
                state: self.state,
            }
        }
    }

    /// Moves to the state the call leads to, traces it (`arguments` is only called when the
    /// trace is on) and applies the status policy (module documentation).
    #[inline(always)]
    fn finish(
        &mut self,
        call: Call,
        raw: c_int,
        mark: u64,
        arguments: impl Fn() -> String,
    ) -> Result<(), ImportError> {
        self.finish_into(call, raw, mark, arguments, None)
    }

    /// [`Self::finish`], with the state to take on success given by the caller (`restored`,
    /// fmi2SetFMUstate) instead of the table.
    #[inline(always)]
    fn finish_into(
        &mut self,
        call: Call,
        raw: c_int,
        mark: u64,
        arguments: impl Fn() -> String,
        restored: Option<InstanceState>,
    ) -> Result<(), ImportError> {
        if raw == ffi::FMI2_OK && self.trace == Trace::Off {
            // The hot path: `call` is a constant here, so for the value accessors the next
            // state folds to the current one.
            self.state = restored.unwrap_or_else(|| call.next(self.state, Status::Ok));
            return Ok(());
        }
        self.finish_slow(call, raw, mark, arguments, restored)
    }

    /// [`Self::finish_into`] when the call did not return fmi2OK or the trace is on. It takes
    /// the closure by value, so that the hot path builds nothing for it.
    #[cold]
    #[inline(never)]
    fn finish_slow(
        &mut self,
        call: Call,
        raw: c_int,
        mark: u64,
        arguments: impl Fn() -> String,
        restored: Option<InstanceState>,
    ) -> Result<(), ImportError> {
        let status = Status::from_raw(raw);
        self.state = match (status, restored) {
            (Status::Ok | Status::Warning, Some(state)) => state,
            _ => call.next(self.state, status),
        };
        if self.trace != Trace::Off {
            self.trace
                .emit(&self.name, call, &arguments(), status, self.state);
        }
        if raw == ffi::FMI2_OK {
            Ok(())
        } else {
            self.finish_not_ok(call.name(), status, mark)
        }
    }

    #[cold]
    #[inline(never)]
    fn finish_not_ok(
        &mut self,
        function: &'static str,
        status: Status,
        mark: u64,
    ) -> Result<(), ImportError> {
        match status {
            Status::Ok => Ok(()),
            Status::Warning => {
                log::warn!(
                    "instance \"{}\": {function} returned fmi2Warning; {}",
                    self.name,
                    self.env.messages_since(mark)
                );
                Ok(())
            }
            status => Err(ImportError::Call {
                instance: self.name.clone(),
                function,
                status,
                messages: self.env.messages_since(mark),
            }),
        }
    }

    #[inline(always)]
    fn check_lengths(
        &self,
        function: Call,
        references: usize,
        values: usize,
    ) -> Result<(), ImportError> {
        if references == values {
            Ok(())
        } else {
            Err(ImportError::Argument {
                instance: self.name.clone(),
                function: function.name(),
                message: format!("{references} value references but {values} values"),
            })
        }
    }

    /// fmi2SetDebugLogging: switches the FMU's logging on or off for `categories` (all if empty).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::SetDebugLogging;
        let owned = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|_| ImportError::Argument {
                instance: self.name.clone(),
                function: FUNCTION.name(),
                message: "a category contains a NUL byte".to_owned(),
            })?;
        let pointers: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let mark = self.begin(FUNCTION)?;
        // SAFETY: component is live; pointers are valid for the call.
        let raw = unsafe {
            (self.functions().set_debug_logging)(
                self.component,
                fmi2_boolean(on),
                pointers.len(),
                pointers.as_ptr(),
            )
        };
        self.finish(FUNCTION, raw, mark, || {
            format!("loggingOn = {on}, categories = {categories:?}")
        })
    }

    /// fmi2SetupExperiment without tolerance: `start` and optional `stop` in s.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), ImportError> {
        self.setup_experiment_with_tolerance(None, start, stop)
    }

    /// fmi2SetupExperiment with an optional relative tolerance (1) and times in s.
    pub fn setup_experiment_with_tolerance(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::SetupExperiment;
        let mark = self.begin(FUNCTION)?;
        // SAFETY: component is live.
        let raw = unsafe {
            (self.functions().setup_experiment)(
                self.component,
                fmi2_boolean(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                fmi2_boolean(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.finish(FUNCTION, raw, mark, || {
            format!("tolerance = {tolerance:?}, startTime = {start:?}, stopTime = {stop:?}")
        })
    }

    fn component_call(
        &mut self,
        function: Call,
        pick: fn(&Functions) -> ffi::ComponentOnly,
    ) -> Result<(), ImportError> {
        let mark = self.begin(function)?;
        let f = pick(self.functions());
        // SAFETY: component is live; f takes only the component.
        let raw = unsafe { f(self.component) };
        self.finish(function, raw, mark, String::new)
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<(), ImportError> {
        self.component_call(Call::EnterInitializationMode, |f| {
            f.enter_initialization_mode
        })
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Result<(), ImportError> {
        self.component_call(Call::ExitInitializationMode, |f| f.exit_initialization_mode)
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<(), ImportError> {
        self.component_call(Call::Terminate, |f| f.terminate)
    }

    /// fmi2Reset: back to the state right after instantiation.
    pub fn reset(&mut self) -> Result<(), ImportError> {
        self.component_call(Call::Reset, |f| f.reset)
    }

    /// One array call `f(component, references, n, values)` with the length check and the
    /// status policy; no allocation on success.
    #[inline(always)]
    fn transfer<P: Values>(
        &mut self,
        function: Call,
        f: ArrayFn<P>,
        references: &[ValueReference],
        values_len: usize,
        values: P,
    ) -> Result<(), ImportError> {
        self.check_lengths(function, references.len(), values_len)?;
        let mark = self.begin(function)?;
        if self.trace != Trace::Off {
            return self.transfer_traced(function, f, references, values_len, values, mark);
        }
        let raw = self.call_array(f, references, values);
        // Untraced, the arguments are never shown: nothing of them stays live past the call.
        self.finish(function, raw, mark, String::new)
    }

    /// [`Self::transfer`] with the trace on: the call, then its trace line with the arguments.
    #[cold]
    #[inline(never)]
    fn transfer_traced<P: Values>(
        &mut self,
        function: Call,
        f: ArrayFn<P>,
        references: &[ValueReference],
        values_len: usize,
        values: P,
        mark: u64,
    ) -> Result<(), ImportError> {
        let raw = self.call_array(f, references, values);
        self.finish(function, raw, mark, move || {
            format!(
                "vr = {references:?}, nvr = {}, value = {}",
                references.len(),
                values.show(values_len)
            )
        })
    }

    /// `f(component, references, references.len(), values)`; the caller has checked that
    /// `values` holds `references.len()` elements.
    #[inline(always)]
    fn call_array<P: Values>(
        &self,
        f: ArrayFn<P>,
        references: &[ValueReference],
        values: P,
    ) -> c_int {
        // SAFETY: component is live; `values` points to references.len() elements of the type
        // the standard fixes for `f` (the callers' length check).
        unsafe {
            f(
                self.component,
                references.as_ptr(),
                references.len(),
                values,
            )
        }
    }

    /// fmi2SetReal; values in the variables' units. Does not allocate on success.
    #[inline]
    pub fn set_real(
        &mut self,
        references: &[ValueReference],
        values: &[f64],
    ) -> Result<(), ImportError> {
        let f = self.functions().set_real;
        self.transfer(Call::SetReal, f, references, values.len(), values.as_ptr())
    }

    /// fmi2GetReal into `values`. Does not allocate on success.
    #[inline]
    pub fn get_real(
        &mut self,
        references: &[ValueReference],
        values: &mut [f64],
    ) -> Result<(), ImportError> {
        let f = self.functions().get_real;
        self.transfer(
            Call::GetReal,
            f,
            references,
            values.len(),
            values.as_mut_ptr(),
        )
    }

    /// fmi2SetInteger (also for Enumeration variables).
    pub fn set_integer(
        &mut self,
        references: &[ValueReference],
        values: &[i32],
    ) -> Result<(), ImportError> {
        let f = self.functions().set_integer;
        self.transfer(
            Call::SetInteger,
            f,
            references,
            values.len(),
            values.as_ptr(),
        )
    }

    /// fmi2GetInteger into `values`.
    pub fn get_integer(
        &mut self,
        references: &[ValueReference],
        values: &mut [i32],
    ) -> Result<(), ImportError> {
        let f = self.functions().get_integer;
        self.transfer(
            Call::GetInteger,
            f,
            references,
            values.len(),
            values.as_mut_ptr(),
        )
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(
        &mut self,
        references: &[ValueReference],
        values: &[bool],
    ) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::SetBoolean;
        self.check_lengths(FUNCTION, references.len(), values.len())?;
        let f = self.functions().set_boolean;
        let mut buffer = [ffi::FMI2_FALSE; BOOLEAN_CHUNK];
        for (refs, vals) in references
            .chunks(BOOLEAN_CHUNK)
            .zip(values.chunks(BOOLEAN_CHUNK))
        {
            for (slot, &value) in buffer.iter_mut().zip(vals) {
                *slot = fmi2_boolean(value);
            }
            self.transfer(FUNCTION, f, refs, vals.len(), buffer.as_ptr())?;
        }
        Ok(())
    }

    /// fmi2GetBoolean into `values`.
    pub fn get_boolean(
        &mut self,
        references: &[ValueReference],
        values: &mut [bool],
    ) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::GetBoolean;
        self.check_lengths(FUNCTION, references.len(), values.len())?;
        let f = self.functions().get_boolean;
        let mut buffer = [ffi::FMI2_FALSE; BOOLEAN_CHUNK];
        for (refs, vals) in references
            .chunks(BOOLEAN_CHUNK)
            .zip(values.chunks_mut(BOOLEAN_CHUNK))
        {
            self.transfer(FUNCTION, f, refs, vals.len(), buffer.as_mut_ptr())?;
            for (value, &slot) in vals.iter_mut().zip(&buffer) {
                *value = slot != ffi::FMI2_FALSE;
            }
        }
        Ok(())
    }

    /// fmi2SetString (allocates: the strings are copied to C strings).
    pub fn set_string(
        &mut self,
        references: &[ValueReference],
        values: &[&str],
    ) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::SetString;
        let owned = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|_| ImportError::Argument {
                instance: self.name.clone(),
                function: FUNCTION.name(),
                message: "a value contains a NUL byte".to_owned(),
            })?;
        let pointers: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let f = self.functions().set_string;
        self.transfer(FUNCTION, f, references, pointers.len(), pointers.as_ptr())
    }

    /// fmi2GetString, copied (the FMU's buffers are only valid until its next call).
    pub fn get_string(
        &mut self,
        references: &[ValueReference],
    ) -> Result<Vec<String>, ImportError> {
        let mut pointers: Vec<ffi::Fmi2String> = vec![std::ptr::null(); references.len()];
        let f = self.functions().get_string;
        self.transfer(
            Call::GetString,
            f,
            references,
            pointers.len(),
            pointers.as_mut_ptr(),
        )?;
        // SAFETY: after fmi2OK each pointer is a valid C string (or null) until the next call.
        Ok(pointers.iter().map(|&p| unsafe { c_text(p) }).collect())
    }

    /// fmi2DoStep from `t` over `h` (s), with noSetFMUStatePriorToCurrentPoint = true (the master
    /// never rolls back behind the current time). Does not allocate on success.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), ImportError> {
        self.do_step_with_rollback(t, h, false)
    }

    /// fmi2DoStep; `may_roll_back` = true tells the FMU the master may later restore a state
    /// saved before `t` (noSetFMUStatePriorToCurrentPoint = false).
    #[inline]
    pub fn do_step_with_rollback(
        &mut self,
        t: f64,
        h: f64,
        may_roll_back: bool,
    ) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::DoStep;
        let mark = self.begin(FUNCTION)?;
        let raw = self.call_do_step(t, h, may_roll_back);
        if self.trace == Trace::Off {
            return self.finish(FUNCTION, raw, mark, String::new);
        }
        self.finish(FUNCTION, raw, mark, move || {
            format!(
                "currentCommunicationPoint = {t:?}, communicationStepSize = {h:?}, \
                 noSetFMUStatePriorToCurrentPoint = {}",
                !may_roll_back
            )
        })
    }

    #[inline(always)]
    fn call_do_step(&self, t: f64, h: f64, may_roll_back: bool) -> c_int {
        // SAFETY: component is live.
        unsafe { (self.functions().do_step)(self.component, t, h, fmi2_boolean(!may_roll_back)) }
    }

    /// fmi2CancelStep (only meaningful for asynchronous stepping).
    pub fn cancel_step(&mut self) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::CancelStep;
        let f = self.state_function(|f| f.cancel_step, FUNCTION)?;
        let mark = self.begin(FUNCTION)?;
        // SAFETY: component is live.
        let raw = unsafe { f(self.component) };
        self.finish(FUNCTION, raw, mark, String::new)
    }

    /// One status query `f(component, kind, &mut value)` of an optional function.
    fn status_query<T: std::fmt::Debug>(
        &mut self,
        function: Call,
        f: Option<unsafe extern "C" fn(ffi::Fmi2Component, c_int, *mut T) -> c_int>,
        kind: StatusKind,
        mut value: T,
    ) -> Result<T, ImportError> {
        let f = self.shared.library.require(f, function.name())?;
        let mark = self.begin(function)?;
        // SAFETY: component is live; value is a valid out pointer of the standard's type.
        let raw = unsafe { f(self.component, kind as c_int, &mut value) };
        self.finish(function, raw, mark, || {
            format!("s = {kind:?}, value = {value:?}")
        })?;
        Ok(value)
    }

    /// fmi2GetStatus.
    pub fn get_status(&mut self, kind: StatusKind) -> Result<Status, ImportError> {
        let f = self.functions().get_status;
        Ok(Status::from_raw(self.status_query(
            Call::GetStatus,
            f,
            kind,
            0,
        )?))
    }

    /// fmi2GetRealStatus; `StatusKind::LastSuccessfulTime` gives the time (s) a failed
    /// fmi2DoStep reached.
    pub fn get_real_status(&mut self, kind: StatusKind) -> Result<f64, ImportError> {
        let f = self.functions().get_real_status;
        self.status_query(Call::GetRealStatus, f, kind, f64::NAN)
    }

    /// fmi2GetIntegerStatus.
    pub fn get_integer_status(&mut self, kind: StatusKind) -> Result<i32, ImportError> {
        let f = self.functions().get_integer_status;
        self.status_query(Call::GetIntegerStatus, f, kind, 0)
    }

    /// fmi2GetBooleanStatus; `StatusKind::Terminated` tells whether the slave wants to stop.
    pub fn get_boolean_status(&mut self, kind: StatusKind) -> Result<bool, ImportError> {
        let f = self.functions().get_boolean_status;
        let value = self.status_query(Call::GetBooleanStatus, f, kind, ffi::FMI2_FALSE)?;
        Ok(value != ffi::FMI2_FALSE)
    }

    /// fmi2GetStringStatus (`StatusKind::PendingStatus`: what an asynchronous step is doing).
    pub fn get_string_status(&mut self, kind: StatusKind) -> Result<String, ImportError> {
        let f = self.functions().get_string_status;
        let value = self.status_query(Call::GetStringStatus, f, kind, std::ptr::null())?;
        // SAFETY: after fmi2OK, value is null or a valid C string until the next call.
        Ok(unsafe { c_text(value) })
    }

    /// fmi2GetDirectionalDerivative: `sensitivity` = J * `seed`, J = d unknowns / d knowns.
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::GetDirectionalDerivative;
        self.check_lengths(FUNCTION, knowns.len(), seed.len())?;
        self.check_lengths(FUNCTION, unknowns.len(), sensitivity.len())?;
        let f = self.state_function(|f| f.get_directional_derivative, FUNCTION)?;
        let mark = self.begin(FUNCTION)?;
        // SAFETY: component is live; the array pairs have matching lengths.
        let raw = unsafe {
            f(
                self.component,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                sensitivity.as_mut_ptr(),
            )
        };
        self.finish(FUNCTION, raw, mark, || {
            format!(
                "vUnknown_ref = {unknowns:?}, vKnown_ref = {knowns:?}, dvKnown = {seed:?}, \
                 dvUnknown = {sensitivity:?}"
            )
        })
    }

    /// One derivative call `f(component, references, n, orders, values)` of an optional
    /// function, with the length checks and the status policy.
    fn derivative_transfer<P: Values>(
        &mut self,
        function: Call,
        f: Option<
            unsafe extern "C" fn(
                ffi::Fmi2Component,
                *const ValueReference,
                usize,
                *const c_int,
                P,
            ) -> c_int,
        >,
        (references, orders): (&[ValueReference], &[i32]),
        values_len: usize,
        values: P,
    ) -> Result<(), ImportError> {
        self.check_lengths(function, references.len(), orders.len())?;
        self.check_lengths(function, references.len(), values_len)?;
        let f = self.shared.library.require(f, function.name())?;
        let mark = self.begin(function)?;
        // SAFETY: component is live; the three arrays have references.len() elements.
        let raw = unsafe {
            f(
                self.component,
                references.as_ptr(),
                references.len(),
                orders.as_ptr(),
                values,
            )
        };
        self.finish(function, raw, mark, || {
            format!(
                "vr = {references:?}, nvr = {}, order = {orders:?}, value = {}",
                references.len(),
                values.show(values_len)
            )
        })
    }

    /// fmi2SetRealInputDerivatives: the `orders[i]`-th time derivative of input `references[i]`.
    pub fn set_real_input_derivatives(
        &mut self,
        references: &[ValueReference],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), ImportError> {
        let f = self.functions().set_real_input_derivatives;
        let arrays = (references, orders);
        self.derivative_transfer(
            Call::SetRealInputDerivatives,
            f,
            arrays,
            values.len(),
            values.as_ptr(),
        )
    }

    /// fmi2GetRealOutputDerivatives: the `orders[i]`-th time derivative of output `references[i]`.
    pub fn get_real_output_derivatives(
        &mut self,
        references: &[ValueReference],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<(), ImportError> {
        let f = self.functions().get_real_output_derivatives;
        let arrays = (references, orders);
        let len = values.len();
        self.derivative_transfer(
            Call::GetRealOutputDerivatives,
            f,
            arrays,
            len,
            values.as_mut_ptr(),
        )
    }

    /// An optional FMI function, or an error naming its missing symbol.
    fn state_function<T: Copy>(
        &self,
        pick: fn(&Functions) -> Option<T>,
        call: Call,
    ) -> Result<T, ImportError> {
        self.shared
            .library
            .require(pick(self.functions()), call.name())
    }

    fn check_owner(&self, state: &FmuState, function: Call) -> Result<(), ImportError> {
        if state.owner == self.id {
            Ok(())
        } else {
            Err(ImportError::Argument {
                instance: self.name.clone(),
                function: function.name(),
                message: "the FMU state belongs to another instance".to_owned(),
            })
        }
    }

    fn adopt(&mut self, pointer: ffi::Fmi2FmuState, phase: InstanceState) -> FmuState {
        self.live_states.push(pointer);
        FmuState {
            pointer,
            owner: self.id,
            phase,
        }
    }

    /// fmi2GetFMUstate: saves a copy of the instance's complete state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, ImportError> {
        const FUNCTION: Call = Call::GetFmuState;
        let f = self.state_function(|f| f.get_fmu_state, FUNCTION)?;
        let mark = self.begin(FUNCTION)?;
        let mut pointer: ffi::Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: component is live; a null *state asks the FMU for a new state.
        let raw = unsafe { f(self.component, &mut pointer) };
        self.finish(FUNCTION, raw, mark, || format!("FMUstate = {pointer:?}"))?;
        Ok(self.adopt(pointer, self.state))
    }

    /// fmi2SetFMUstate: restores a state saved by this instance.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::SetFmuState;
        let f = self.state_function(|f| f.set_fmu_state, FUNCTION)?;
        self.check_owner(state, FUNCTION)?;
        let mark = self.begin(FUNCTION)?;
        // SAFETY: component is live; the state is this instance's and not yet freed.
        let raw = unsafe { f(self.component, state.pointer) };
        let arguments = || format!("FMUstate = {:?}", state.pointer);
        self.finish_into(FUNCTION, raw, mark, arguments, Some(state.phase))
    }

    /// fmi2FreeFMUstate.
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<(), ImportError> {
        const FUNCTION: Call = Call::FreeFmuState;
        let f = self.state_function(|f| f.free_fmu_state, FUNCTION)?;
        self.check_owner(&state, FUNCTION)?;
        self.live_states.retain(|&p| p != state.pointer);
        let mark = self.begin(FUNCTION)?;
        let mut pointer = state.pointer;
        // SAFETY: component is live; the state is this instance's, freed once.
        let raw = unsafe { f(self.component, &mut pointer) };
        self.finish(FUNCTION, raw, mark, || {
            format!("FMUstate = {:?}", state.pointer)
        })
    }

    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate: the state as bytes.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, ImportError> {
        const SIZE: Call = Call::SerializedFmuStateSize;
        const FUNCTION: Call = Call::SerializeFmuState;
        let size_of = self.state_function(|f| f.serialized_fmu_state_size, SIZE)?;
        let serialize = self.state_function(|f| f.serialize_fmu_state, FUNCTION)?;
        self.check_owner(state, FUNCTION)?;
        let mark = self.begin(SIZE)?;
        let mut size = 0usize;
        // SAFETY: component is live; the state is this instance's.
        let raw = unsafe { size_of(self.component, state.pointer, &mut size) };
        self.finish(SIZE, raw, mark, || {
            format!("FMUstate = {:?}, size = {size}", state.pointer)
        })?;
        let mut bytes = vec![0u8; size];
        let mark = self.begin(FUNCTION)?;
        // SAFETY: bytes has exactly `size` bytes.
        let raw = unsafe {
            serialize(
                self.component,
                state.pointer,
                bytes.as_mut_ptr().cast::<c_char>(),
                size,
            )
        };
        self.finish(FUNCTION, raw, mark, || {
            format!("FMUstate = {:?}, size = {size}", state.pointer)
        })?;
        Ok(bytes)
    }

    /// fmi2DeSerializeFMUstate: a state of this instance from bytes made by
    /// `serialize_fmu_state` (of any instance of the same FMU).
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, ImportError> {
        const FUNCTION: Call = Call::DeSerializeFmuState;
        let f = self.state_function(|f| f.de_serialize_fmu_state, FUNCTION)?;
        let mark = self.begin(FUNCTION)?;
        let mut pointer: ffi::Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: component is live; bytes is valid for bytes.len() bytes.
        let raw = unsafe {
            f(
                self.component,
                bytes.as_ptr().cast::<c_char>(),
                bytes.len(),
                &mut pointer,
            )
        };
        self.finish(FUNCTION, raw, mark, || {
            format!("size = {}, FMUstate = {pointer:?}", bytes.len())
        })?;
        Ok(self.adopt(pointer, InstanceState::StepComplete))
    }
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name)
            .field("fmu", &self.shared.label())
            .field("state", &self.state)
            .finish()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        self.shared.live_instances.fetch_sub(1, Ordering::AcqRel);
        if self.state == InstanceState::Fatal {
            log::error!(
                "instance \"{}\" returned fmi2Fatal earlier: not calling fmi2FreeInstance (its \
                 memory is leaked)",
                self.name
            );
            // The FMU may still use the callbacks and environment: they are leaked too (never
            // dropped from their ManuallyDrop).
            return;
        }
        if let Some(free_state) = self.functions().free_fmu_state {
            for mut pointer in std::mem::take(&mut self.live_states) {
                // SAFETY: component is live; each pointer is a state of it not yet freed.
                unsafe {
                    free_state(self.component, &mut pointer);
                }
            }
        }
        // SAFETY: component is live and freed exactly once; callbacks and env outlive the call.
        unsafe {
            (self.functions().free_instance)(self.component);
        }
        if self.trace != Trace::Off {
            let state = self.state;
            self.trace
                .emit(&self.name, Call::FreeInstance, "", Status::Ok, state);
        }
        // SAFETY: the FMU has released the instance; neither box is used again.
        unsafe {
            ManuallyDrop::drop(&mut self.callbacks);
            ManuallyDrop::drop(&mut self.env);
        }
    }
}

fn fmi2_boolean(value: bool) -> ffi::Fmi2Boolean {
    if value {
        ffi::FMI2_TRUE
    } else {
        ffi::FMI2_FALSE
    }
}

/// The values pointer of an array call, shown in the call trace.
trait Values: Copy {
    /// The `len` values behind the pointer, as text.
    fn show(self, len: usize) -> String;
}

/// Numbers (fmi2Real, fmi2Integer, fmi2Boolean) behind a const or mut pointer.
macro_rules! numbers {
    ($($t:ty),*) => {$(
        impl Values for *const $t {
            fn show(self, len: usize) -> String {
                // SAFETY: called right after the FMU call the pointer was made for, with its
                // length; the slice it points to is still borrowed by the caller.
                format!("{:?}", unsafe { std::slice::from_raw_parts(self, len) })
            }
        }
        impl Values for *mut $t {
            fn show(self, len: usize) -> String {
                self.cast_const().show(len)
            }
        }
    )*};
}
numbers!(f64, c_int);

impl Values for *const ffi::Fmi2String {
    fn show(self, len: usize) -> String {
        // SAFETY: as for numbers; each string pointer is null or a C string valid until the
        // FMU's next call (the trace runs before it).
        let pointers = unsafe { std::slice::from_raw_parts(self, len) };
        let texts: Vec<String> = pointers.iter().map(|&p| unsafe { c_text(p) }).collect();
        format!("{texts:?}")
    }
}

impl Values for *mut ffi::Fmi2String {
    fn show(self, len: usize) -> String {
        self.cast_const().show(len)
    }
}
