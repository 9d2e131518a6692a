//! One FMU instance in plain Rust: its values, its model, and the FMI 2.0 Co-Simulation state
//! machine. Every rule that the standard imposes on a call sequence lives here; the C ABI in
//! [`crate::abi`] only converts pointers and statuses.
//!
//! Error policy: a call that is illegal in the current state, names an unknown value reference,
//! has the wrong type, carries a value outside its range, or asks for a step longer than the
//! model may take in one call ([`crate::model::MAX_INTERNAL_STEPS`]) is rejected with fmi2Error and
//! changes nothing (the instance stays usable). A failure of the model itself during a step,
//! and a computed value (output, calculated parameter) that is not finite, move the instance
//! to the Error state (no NaN or infinity is ever returned with fmi2OK), from which only getters, fmi2SetFMUstate, fmi2Reset
//! and fmi2FreeInstance are accepted. A panic inside the model moves it to the Fatal state.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::model::{MAX_INTERNAL_STEPS, Messages, Model};
use crate::values::Values;
use crate::variable::{Causality, Kind, Variable, check_table};

/// FMI 2.0 status codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(i32)]
pub enum Status {
    /// fmi2OK.
    Ok = srths_fmi_sys::fmi2OK,
    /// fmi2Warning.
    Warning = srths_fmi_sys::fmi2Warning,
    /// fmi2Discard.
    Discard = srths_fmi_sys::fmi2Discard,
    /// fmi2Error.
    Error = srths_fmi_sys::fmi2Error,
    /// fmi2Fatal.
    Fatal = srths_fmi_sys::fmi2Fatal,
}

/// The states of the FMI 2.0 Co-Simulation state machine that these FMUs can be in (they
/// never return fmi2Pending or fmi2Discard, so stepFailed, stepPending and stepCanceled do
/// not occur).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    Initialization,
    /// Initialised; ready for fmi2DoStep (the standard's slaveInitialized / stepComplete).
    StepComplete,
    /// After fmi2Terminate.
    Terminated,
    /// The model failed; see the module docs.
    Error,
    /// A panic was caught; only fmi2FreeInstance remains.
    Fatal,
}

impl Phase {
    fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::Initialization => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }
}

/// A rejected or failed call: the status to return and the reason to log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FmiError {
    /// fmi2Error or fmi2Fatal (or fmi2Discard for an unavailable status).
    pub status: Status,
    /// The reason, logged under the instance's name.
    pub message: String,
}

impl FmiError {
    /// An fmi2Error with a message.
    pub fn error(message: impl Into<String>) -> Self {
        FmiError {
            status: Status::Error,
            message: message.into(),
        }
    }
}

/// Log categories declared in every model description, in mask-bit order.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Life-cycle events and model information (initialisation, reset, solver statistics)",
    ),
    (
        "logStatusWarning",
        "Calls that returned or logged a warning",
    ),
    (
        "logStatusError",
        "Calls that returned fmi2Error, with the reason",
    ),
    (
        "logStatusFatal",
        "Calls that returned fmi2Fatal (a caught internal panic)",
    ),
];

/// Index of a log category in [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// logEvents.
    Events = 0,
    /// logStatusWarning.
    Warning = 1,
    /// logStatusError.
    Error = 2,
    /// logStatusFatal.
    Fatal = 3,
}

/// One message waiting to be passed to the host's logger.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogRecord {
    /// The status the message is logged with.
    pub status: Status,
    /// Its category.
    pub category: Category,
    /// The text (not yet escaped for the logger's format syntax).
    pub message: String,
}

const STATE_MAGIC: &[u8; 8] = b"srthsFS\x01";

#[derive(Serialize, Deserialize)]
#[serde(bound = "M: Model")]
struct Snapshot<M> {
    phase: Phase,
    time: f64,
    stop_time: Option<f64>,
    values: Values,
    model: Option<M>,
    model_stale: bool,
    outputs_stale: bool,
}

/// What the hot path checks about one variable, packed: its type, whether it may be set before
/// and after initialisation, and the closed interval its value must lie in (non-finite values
/// fall outside every interval).
#[derive(Clone, Copy, Debug)]
struct Slot {
    kind: u8,
    settable_before: bool,
    settable_after: bool,
    lo: f64,
    hi: f64,
}

impl Slot {
    fn of(v: &Variable) -> Slot {
        let (lo, hi) = v.range.interval();
        Slot {
            kind: kind_tag(&v.kind),
            settable_before: v.settable(false),
            settable_after: v.settable(true),
            lo,
            hi,
        }
    }
}

/// The value references of the Reals a model computes: outputs and calculated parameters.
fn computed_reals(vars: &[Variable]) -> Box<[u32]> {
    vars.iter()
        .filter(|v| {
            matches!(v.kind, Kind::Real(_))
                && matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                )
        })
        .map(|v| v.vr)
        .collect()
}

/// A number per FMI type.
const fn kind_tag(kind: &Kind) -> u8 {
    match kind {
        Kind::Real(_) => 0,
        Kind::Integer(_) => 1,
        Kind::Boolean(_) => 2,
        Kind::String(_) => 3,
    }
}

/// One FMU instance.
pub struct Instance<M: Model> {
    name: String,
    guid: String,
    /// The FMU's resources folder, handed to [`Model::initialize_with_resources`].
    resources: Option<std::path::PathBuf>,
    s: Snapshot<M>,
    log_mask: u32,
    log: Vec<LogRecord>,
    /// The model's messages of the current call (kept, so a quiet step allocates nothing).
    messages: Messages,
    /// [`Slot`]s of the variable table, indexed by value reference.
    slots: Box<[Slot]>,
    /// Value references of the Reals the model computes (outputs, calculated parameters),
    /// checked to be finite whenever they are computed.
    computed: Box<[u32]>,
}

/// A set of phases as a bit mask (bit `phase as u8`), so that a state check is one test.
#[derive(Clone, Copy)]
struct Phases(&'static [Phase], u8);

const fn phases(list: &'static [Phase]) -> Phases {
    let mut mask = 0u8;
    let mut i = 0;
    while i < list.len() {
        mask |= 1 << list[i] as u8;
        i += 1;
    }
    Phases(list, mask)
}

#[inline]
fn check_phase(phase: Phase, allowed: Phases, function: &str) -> Result<(), FmiError> {
    if allowed.1 & (1 << phase as u8) != 0 {
        Ok(())
    } else {
        Err(illegal_call(phase, allowed.0, function))
    }
}

#[cold]
fn illegal_call(phase: Phase, allowed: &[Phase], function: &str) -> FmiError {
    FmiError::error(format!(
        "{function}: illegal call in state {} (allowed in: {})",
        phase.name(),
        allowed
            .iter()
            .map(|p| p.name())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

#[cold]
fn length_mismatch(function: &str, references: usize, values: usize) -> FmiError {
    FmiError::error(format!(
        "{function}: {references} references but {values} values"
    ))
}

#[cold]
fn not_settable(function: &str, v: &Variable, phase: Phase) -> FmiError {
    FmiError::error(format!(
        "{function}: '{}' ({:?}, {:?}) cannot be set in state {}",
        v.name,
        v.causality,
        v.variability,
        phase.name()
    ))
}

#[cold]
fn too_many_internal_steps(h: f64, internal: f64) -> FmiError {
    FmiError::error(format!(
        "fmi2DoStep: communicationStepSize {h} s needs {internal:.0} internal steps of this model, \
         more than the {MAX_INTERNAL_STEPS} one step may take; split it into shorter steps"
    ))
}

#[cold]
fn bad_value(function: &str, v: &Variable, reason: String) -> FmiError {
    FmiError::error(format!("{function}: '{}': {reason}", v.name))
}

use Phase::*;
const GETTABLE: Phases = phases(&[Initialization, StepComplete, Terminated, Error]);
const SETTABLE: Phases = phases(&[Instantiated, Initialization, StepComplete]);
const ALIVE: Phases = phases(&[
    Instantiated,
    Initialization,
    StepComplete,
    Terminated,
    Error,
]);
const INSTANTIATED: Phases = phases(&[Instantiated]);
const INITIALIZATION: Phases = phases(&[Initialization]);
const STEP_COMPLETE: Phases = phases(&[StepComplete]);

impl<M: Model> Instance<M> {
    /// A new instance at its start values, after the checks of fmi2Instantiate: the variable
    /// table obeys the rules, the type is Co-Simulation and the GUID matches.
    pub fn new(
        name: &str,
        guid: &str,
        co_simulation: bool,
        logging_on: bool,
    ) -> Result<Self, String> {
        check_table(M::VARIABLES).map_err(|e| format!("model {}: {e}", M::INFO.model_name))?;
        if !co_simulation {
            return Err(
                "this FMU supports Co-Simulation only (fmuType must be fmi2CoSimulation)".into(),
            );
        }
        let own = crate::description::guid::<M>();
        if guid != own {
            return Err(format!(
                "GUID mismatch: the host passed {guid}, this binary is {own}"
            ));
        }
        if name.is_empty() {
            return Err("instanceName is empty".into());
        }
        Ok(Instance {
            name: name.to_owned(),
            guid: own,
            resources: None,
            s: Self::start(),
            log_mask: if logging_on {
                u32::MAX
            } else {
                Self::errors_only()
            },
            log: Vec::new(),
            messages: Messages::default(),
            slots: M::VARIABLES.iter().map(Slot::of).collect(),
            computed: computed_reals(M::VARIABLES),
        })
    }

    fn errors_only() -> u32 {
        (1 << Category::Error as u32) | (1 << Category::Fatal as u32)
    }

    fn start() -> Snapshot<M> {
        Snapshot {
            phase: Instantiated,
            time: 0.0,
            stop_time: None,
            values: Values::start(M::VARIABLES),
            model: None,
            model_stale: true,
            outputs_stale: true,
        }
    }

    /// Sets the FMU's resources folder the model is built with (fmi2Instantiate passes the
    /// folder of its fmuResourceLocation; `None`: no folder).
    pub fn set_resources(&mut self, dir: Option<std::path::PathBuf>) {
        self.resources = dir;
    }

    /// The FMU's resources folder, if the host gave one.
    pub fn resources(&self) -> Option<&std::path::Path> {
        self.resources.as_deref()
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The current state of the state machine.
    pub fn phase(&self) -> Phase {
        self.s.phase
    }

    /// The current communication time (s).
    pub fn time(&self) -> f64 {
        self.s.time
    }

    /// The model, once initialised.
    pub fn model(&self) -> Option<&M> {
        self.s.model.as_ref()
    }

    /// Whether messages are waiting for [`Instance::take_log`].
    #[inline]
    pub fn has_log(&self) -> bool {
        !self.log.is_empty()
    }

    /// Takes the messages collected since the last call (already filtered by the log mask).
    pub fn take_log(&mut self) -> Vec<LogRecord> {
        std::mem::take(&mut self.log)
    }

    /// Records a message if its category is enabled.
    pub fn log(&mut self, status: Status, category: Category, message: String) {
        if self.log_mask & (1 << category as u32) != 0 {
            self.log.push(LogRecord {
                status,
                category,
                message,
            });
        }
    }

    /// Moves the model's messages of this call into the log.
    #[inline]
    fn forward(&mut self) {
        if !(self.messages.events.is_empty() && self.messages.warnings.is_empty()) {
            self.forward_messages();
        }
    }

    #[cold]
    fn forward_messages(&mut self) {
        let msg = std::mem::take(&mut self.messages);
        for m in msg.events {
            self.log(Status::Ok, Category::Events, m);
        }
        for m in msg.warnings {
            self.log(Status::Warning, Category::Warning, m);
        }
    }

    /// Marks the instance Fatal after a caught panic.
    pub fn set_fatal(&mut self) {
        self.s.phase = Fatal;
    }

    /// fmi2SetDebugLogging: with no categories, switches every category; otherwise the named ones.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), FmiError> {
        check_phase(self.s.phase, ALIVE, "fmi2SetDebugLogging")?;
        let mut mask = 0u32;
        if categories.is_empty() {
            mask = u32::MAX;
        }
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => mask |= 1 << i,
                None if *c == "logAll" => mask = u32::MAX,
                None => {
                    return Err(FmiError::error(format!(
                        "fmi2SetDebugLogging: unknown log category '{c}' (known: {}, logAll)",
                        LOG_CATEGORIES
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                }
            }
        }
        if on {
            self.log_mask |= mask;
        } else {
            self.log_mask &= !mask;
        }
        Ok(())
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmiError> {
        check_phase(self.s.phase, INSTANTIATED, "fmi2SetupExperiment")?;
        if !start.is_finite() {
            return Err(FmiError::error(format!(
                "fmi2SetupExperiment: startTime {start} is not finite"
            )));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(FmiError::error(format!(
                "fmi2SetupExperiment: stopTime {stop} is not a finite time >= startTime {start}"
            )));
        }
        self.s.time = start;
        self.s.stop_time = stop;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<(), FmiError> {
        check_phase(self.s.phase, INSTANTIATED, "fmi2EnterInitializationMode")?;
        self.s.phase = Initialization;
        self.s.model_stale = true;
        Ok(())
    }

    /// Builds the model from the current parameters if they changed (initialisation mode), and
    /// brings the outputs up to date with the inputs.
    #[inline]
    fn refresh(&mut self, function: &str) -> Result<(), FmiError> {
        if self.s.phase == Initialization && (self.s.model_stale || self.s.model.is_none()) {
            self.build_model(function)?;
        }
        if self.s.outputs_stale
            && let Some(model) = &self.s.model
        {
            model.calculate(&mut self.s.values);
            let reals = &self.s.values.reals;
            if let Some(&vr) = self
                .computed
                .iter()
                .find(|&&vr| !reals[vr as usize].is_finite())
            {
                return Err(self.not_finite(function, vr));
            }
            self.s.outputs_stale = false;
        }
        Ok(())
    }

    /// A computed value that is not finite (the model left its domain): the instance enters
    /// the Error state, and every later get fails the same way (the outputs stay stale, so they
    /// are computed and checked again), so that no NaN or infinity is ever returned with
    /// fmi2OK.
    #[cold]
    fn not_finite(&mut self, function: &str, vr: u32) -> FmiError {
        let v = &M::VARIABLES[vr as usize];
        let x = self.s.values.reals[vr as usize];
        self.s.phase = Error;
        FmiError::error(format!(
            "{function}: '{}' is {x} at t = {} s, not a finite number: the model left its \
             domain; the instance is in the Error state",
            v.name, self.s.time
        ))
    }

    #[cold]
    fn build_model(&mut self, function: &str) -> Result<(), FmiError> {
        let built = M::initialize_with_resources(
            &self.s.values,
            self.resources.as_deref(),
            &mut self.messages,
        );
        self.forward();
        let model = built.map_err(|e| FmiError::error(format!("{function}: {e}")))?;
        self.s.model = Some(model);
        self.s.model_stale = false;
        self.s.outputs_stale = true;
        Ok(())
    }

    /// fmi2ExitInitializationMode: builds the model (errors name the offending parameters).
    pub fn exit_initialization_mode(&mut self) -> Result<(), FmiError> {
        check_phase(self.s.phase, INITIALIZATION, "fmi2ExitInitializationMode")?;
        self.refresh("fmi2ExitInitializationMode")?;
        self.s.phase = StepComplete;
        let info = format!(
            "initialised {} at t = {} s",
            M::INFO.model_name,
            self.s.time
        );
        self.log(Status::Ok, Category::Events, info);
        Ok(())
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<(), FmiError> {
        check_phase(self.s.phase, STEP_COMPLETE, "fmi2Terminate")?;
        self.s.phase = Terminated;
        Ok(())
    }

    /// fmi2Reset: back to the start values in the Instantiated state.
    pub fn reset(&mut self) -> Result<(), FmiError> {
        check_phase(self.s.phase, ALIVE, "fmi2Reset")?;
        self.s = Self::start();
        self.log(Status::Ok, Category::Events, "reset to start values".into());
        Ok(())
    }

    #[cold]
    fn variable(
        &self,
        vr: u32,
        kind: &Kind,
        function: &str,
    ) -> Result<&'static Variable, FmiError> {
        let type_name = kind.type_name();
        match M::VARIABLES.get(vr as usize) {
            Some(v) if std::mem::discriminant(&v.kind) == std::mem::discriminant(kind) => Ok(v),
            Some(v) => Err(FmiError::error(format!(
                "{function}: value reference {vr} is '{}', a {} variable, not {type_name}",
                v.name,
                v.type_name()
            ))),
            None => Err(FmiError::error(format!(
                "{function}: unknown value reference {vr} (this FMU has {} variables)",
                M::VARIABLES.len()
            ))),
        }
    }

    /// Reads the values of `vrs` of one kind into `out` via `read` (given the values and a vr).
    #[inline]
    fn get<T>(
        &mut self,
        vrs: &[u32],
        out: &mut [T],
        kind: &Kind,
        function: &str,
        read: impl Fn(&Values, usize) -> T,
    ) -> Result<(), FmiError> {
        check_phase(self.s.phase, GETTABLE, function)?;
        if vrs.len() != out.len() {
            return Err(length_mismatch(function, vrs.len(), out.len()));
        }
        let tag = kind_tag(kind);
        if let Some(&bad) = vrs
            .iter()
            .find(|&&vr| self.slots.get(vr as usize).is_none_or(|s| s.kind != tag))
        {
            self.variable(bad, kind, function)?;
        }
        self.refresh(function)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = read(&self.s.values, vr as usize);
        }
        Ok(())
    }

    /// Checks every (vr, value) pair first (state, type, causality, range), then writes them
    /// all with `write`, so that a rejected call writes nothing and the hot path never allocates.
    /// `number` gives the value to check against the variable's range (None: no range).
    #[inline]
    fn set<T: Copy>(
        &mut self,
        vrs: &[u32],
        xs: &[T],
        kind: &Kind,
        function: &str,
        number: impl Fn(T) -> Option<f64>,
        write: impl Fn(&mut Values, usize, T),
    ) -> Result<(), FmiError> {
        check_phase(self.s.phase, SETTABLE, function)?;
        if vrs.len() != xs.len() {
            return Err(length_mismatch(function, vrs.len(), xs.len()));
        }
        let initialized = self.s.phase == StepComplete;
        let tag = kind_tag(kind);
        let accepted = vrs.iter().zip(xs).all(|(&vr, &x)| {
            self.slots.get(vr as usize).is_some_and(|s| {
                s.kind == tag
                    && (if initialized {
                        s.settable_after
                    } else {
                        s.settable_before
                    })
                    && number(x).is_none_or(|x| s.lo <= x && x <= s.hi)
            })
        });
        if !accepted {
            return Err(self.set_refusal(vrs, xs, kind, function, number));
        }
        for (&vr, &x) in vrs.iter().zip(xs) {
            write(&mut self.s.values, vr as usize, x);
        }
        if self.s.phase == Initialization {
            self.s.model_stale = true;
        }
        self.s.outputs_stale = true;
        Ok(())
    }

    /// Why [`Self::set`] refuses: the first (vr, value) pair at fault, from the variable table.
    #[cold]
    fn set_refusal<T: Copy>(
        &self,
        vrs: &[u32],
        xs: &[T],
        kind: &Kind,
        function: &str,
        number: impl Fn(T) -> Option<f64>,
    ) -> FmiError {
        let initialized = self.s.phase == StepComplete;
        for (&vr, &x) in vrs.iter().zip(xs) {
            let v = match self.variable(vr, kind, function) {
                Ok(v) => v,
                Err(e) => return e,
            };
            if !v.settable(initialized) {
                return not_settable(function, v, self.s.phase);
            }
            if let Some(Err(e)) = number(x).map(|x| v.range.check(x)) {
                return bad_value(function, v, e);
            }
        }
        FmiError::error(format!("{function}: refused"))
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        self.get(vrs, out, &Kind::Real(None), "fmi2GetReal", |v, i| {
            v.reals[i]
        })
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmiError> {
        self.get(vrs, out, &Kind::Integer(None), "fmi2GetInteger", |v, i| {
            v.integers[i]
        })
    }

    /// fmi2GetBoolean.
    /// `T` is `bool`, or the C ABI's int (fmi2True = 1, fmi2False = 0).
    pub fn get_boolean<T: From<bool>>(
        &mut self,
        vrs: &[u32],
        out: &mut [T],
    ) -> Result<(), FmiError> {
        self.get(vrs, out, &Kind::Boolean(None), "fmi2GetBoolean", |v, i| {
            T::from(v.booleans[i])
        })
    }

    /// fmi2GetString (copies; the ABI keeps the C strings alive until the next call).
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<(), FmiError> {
        self.get(vrs, out, &Kind::String(None), "fmi2GetString", |v, i| {
            v.strings[i].clone()
        })
    }

    /// fmi2SetReal: every value must be finite and inside its variable's range.
    pub fn set_real(&mut self, vrs: &[u32], xs: &[f64]) -> Result<(), FmiError> {
        self.set(
            vrs,
            xs,
            &Kind::Real(None),
            "fmi2SetReal",
            Some,
            |v, i, x| v.reals[i] = x,
        )
    }

    /// fmi2SetInteger: every value must be inside its variable's range.
    pub fn set_integer(&mut self, vrs: &[u32], xs: &[i32]) -> Result<(), FmiError> {
        self.set(
            vrs,
            xs,
            &Kind::Integer(None),
            "fmi2SetInteger",
            |x| Some(x as f64),
            |v, i, x| v.integers[i] = x,
        )
    }

    /// fmi2SetBoolean.
    /// `T` is `bool`, or the C ABI's int (any non-zero value is fmi2True).
    pub fn set_boolean<T: Copy + PartialEq + From<bool>>(
        &mut self,
        vrs: &[u32],
        xs: &[T],
    ) -> Result<(), FmiError> {
        self.set(
            vrs,
            xs,
            &Kind::Boolean(None),
            "fmi2SetBoolean",
            |_| None,
            |v, i, x| v.booleans[i] = x != T::from(false),
        )
    }

    /// fmi2SetString.
    pub fn set_string(&mut self, vrs: &[u32], xs: &[&str]) -> Result<(), FmiError> {
        self.set(
            vrs,
            xs,
            &Kind::String(None),
            "fmi2SetString",
            |_| None,
            |v, i, x| x.clone_into(&mut v.strings[i]),
        )
    }

    /// fmi2DoStep from `t` (s) by `h` (s). `t` must equal the FMU's time up to rounding
    /// (1e-9 relative to max(1 s, |t|)), and the step may need at most
    /// [`MAX_INTERNAL_STEPS`] internal steps of the model ([`Model::internal_steps`]); a
    /// refused step changes nothing. The FMU's time becomes `t + h`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmiError> {
        check_phase(self.s.phase, STEP_COMPLETE, "fmi2DoStep")?;
        let time = self.s.time;
        let step_ok = h.is_finite() && h > 0.0;
        let start_ok = t.is_finite() && (t - time).abs() <= 1e-9 * time.abs().max(1.0);
        let stop_ok = self
            .s
            .stop_time
            .is_none_or(|stop| t + h <= stop + 1e-9 * stop.abs().max(1.0));
        if !(step_ok && start_ok && stop_ok) {
            return Err(self.step_argument_error(t, h, step_ok, start_ok));
        }
        let model = self
            .s
            .model
            .as_mut()
            .expect("a model exists in StepComplete");
        let internal = model.internal_steps(h);
        // (NaN, which no model should give, is refused too.)
        if internal.is_nan() || internal > MAX_INTERNAL_STEPS as f64 {
            return Err(too_many_internal_steps(h, internal));
        }
        let result = model.do_step(&self.s.values, t, h, &mut self.messages);
        self.forward();
        if let Err(e) = result {
            return Err(self.step_failed(t, e));
        }
        self.s.time = t + h;
        self.s.outputs_stale = true;
        Ok(())
    }

    /// A model failure during fmi2DoStep: the instance enters the Error state.
    #[cold]
    fn step_failed(&mut self, t: f64, reason: String) -> FmiError {
        self.s.phase = Error;
        FmiError::error(format!("fmi2DoStep at t = {t} s: {reason}"))
    }

    /// Why fmi2DoStep refuses (t, h), given which of the checks of [`Self::do_step`] held
    /// (when both did, the step passes stopTime).
    #[cold]
    fn step_argument_error(&self, t: f64, h: f64, step_ok: bool, start_ok: bool) -> FmiError {
        FmiError::error(if !step_ok {
            format!("fmi2DoStep: communicationStepSize {h} is not a positive finite number")
        } else if !start_ok {
            format!(
                "fmi2DoStep: currentCommunicationPoint {t} s does not match the FMU's time {} s",
                self.s.time
            )
        } else {
            format!(
                "fmi2DoStep: step to {} s passes stopTime {} s",
                t + h,
                self.s.stop_time.unwrap_or(f64::NAN)
            )
        })
    }

    /// The last successful communication time, for fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> Result<f64, FmiError> {
        check_phase(
            self.s.phase,
            const { phases(&[StepComplete, Terminated, Error]) },
            "fmi2GetRealStatus",
        )?;
        Ok(self.s.time)
    }

    /// Serialises the complete instance state (time, values, model, state-machine state) into a
    /// self-checking byte string: magic, GUID digest, length, payload, SHA-256 of all before.
    pub fn serialize_state(&self) -> Result<Vec<u8>, FmiError> {
        check_phase(self.s.phase, ALIVE, "fmi2GetFMUstate")?;
        let payload = postcard::to_stdvec(&self.s)
            .map_err(|e| FmiError::error(format!("fmi2GetFMUstate: cannot serialise: {e}")))?;
        let mut out = Vec::with_capacity(payload.len() + 64);
        out.extend_from_slice(STATE_MAGIC);
        out.extend_from_slice(&Sha256::digest(self.guid.as_bytes())[..16]);
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        let check = Sha256::digest(&out);
        out.extend_from_slice(&check);
        Ok(out)
    }

    /// Restores a state made by [`Instance::serialize_state`]; a corrupted, truncated or
    /// foreign byte string is rejected and changes nothing.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<(), FmiError> {
        check_phase(self.s.phase, ALIVE, "fmi2SetFMUstate")?;
        let bad = |why: &str| {
            Err(FmiError::error(format!(
                "fmi2SetFMUstate: rejected FMU state: {why}"
            )))
        };
        let head = STATE_MAGIC.len() + 16 + 8;
        if bytes.len() < head + 32 {
            return bad("too short");
        }
        if &bytes[..8] != STATE_MAGIC {
            return bad("not an srths FMU state (bad magic)");
        }
        if bytes[8..24] != Sha256::digest(self.guid.as_bytes())[..16] {
            return bad("made by another FMU (GUID differs)");
        }
        let len = u64::from_le_bytes(bytes[24..32].try_into().expect("8 bytes")) as usize;
        if bytes.len() != head + len + 32 {
            return bad("length does not match");
        }
        if Sha256::digest(&bytes[..head + len])[..] != bytes[head + len..] {
            return bad("checksum mismatch (corrupted)");
        }
        match postcard::from_bytes::<Snapshot<M>>(&bytes[head..head + len]) {
            Ok(s) => {
                self.s = s;
                Ok(())
            }
            Err(e) => bad(&format!("cannot decode: {e}")),
        }
    }

    /// Checks that a state byte string would be accepted (fmi2DeSerializeFMUstate), without
    /// applying it.
    pub fn check_state(&self, bytes: &[u8]) -> Result<(), FmiError> {
        let mut probe = Instance::<M> {
            name: self.name.clone(),
            guid: self.guid.clone(),
            resources: self.resources.clone(),
            s: Self::start(),
            log_mask: 0,
            log: Vec::new(),
            messages: Messages::default(),
            slots: self.slots.clone(),
            computed: self.computed.clone(),
        };
        probe.deserialize_state(bytes).map_err(|e| FmiError {
            status: e.status,
            message: e
                .message
                .replace("fmi2SetFMUstate", "fmi2DeSerializeFMUstate"),
        })
    }
}
