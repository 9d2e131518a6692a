//! The part of an FMU instance that any FMI version needs: its values and their checks (type,
//! settability, range, finite computed values), the model's life cycle (built from the
//! parameters, outputs brought up to date on demand, stepped), the log buffer with its
//! categories, and the state an FMU state saves. A version's facade ([`crate::instance`] for
//! FMI 2.0) owns the state machine and the names of its calls: it tells the core the calling
//! function and where the instance is in the model's life cycle ([`Stage`]), and enters its
//! error state when the core reports that the model failed.
//!
//! The checks of a model type that do not depend on an instance (the variable table's rules,
//! the GUID, the per-variable slots of the hot path) are made once per type ([`ModelFacts`]).

use std::any::TypeId;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{OnceLock, PoisonError, RwLock};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::model::{MAX_INTERNAL_STEPS, Messages, Model};
use crate::values::Values;
use crate::variable::{Causality, Kind, Variable, check_table};

/// The status codes of a call (the same five in FMI 2.0 and 3.0: fmi2OK/fmi3OK, ...).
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

/// Where an instance is in the model's life cycle, as far as its values and its model are
/// concerned (a facade maps each of its states to one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Before initialisation: start values may be set; there is no model.
    Configuring,
    /// Initialisation: the model is built from the current parameters when a value is read.
    Initializing,
    /// Initialised: the model steps; inputs and tunable parameters may be set.
    Running,
    /// Terminated or failed: values may be read; nothing is built.
    Stopped,
}

/// The context of one call, given by the facade: the calling function's name and the name of
/// the facade's state (both for messages), and the life-cycle stage.
#[derive(Clone, Copy, Debug)]
pub(crate) struct At {
    pub function: &'static str,
    pub state: &'static str,
    pub stage: Stage,
}

/// A set call the core refused, having changed nothing ([`Core::set`]; the reason is
/// [`Core::set_refusal`]'s).
#[derive(Debug)]
pub(crate) struct Refused;

/// Why a core operation did not complete.
#[derive(Debug)]
pub(crate) enum Fault {
    /// The call is refused and changed nothing; the instance stays usable.
    Refused(FmiError),
    /// The model failed (a step failed, or a computed value is not finite): the facade enters
    /// its error state.
    Failed(FmiError),
}

impl From<FmiError> for Fault {
    fn from(e: FmiError) -> Self {
        Fault::Refused(e)
    }
}

/// The state an FMU state saves, besides the facade's own state: time, values, model, and
/// whether the model and the outputs must be recomputed.
#[derive(Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub(crate) struct State<M> {
    pub time: f64,
    pub stop_time: Option<f64>,
    pub values: Values,
    pub model: Option<M>,
    pub model_stale: bool,
    pub outputs_stale: bool,
}

impl<M: Model> State<M> {
    /// The state after instantiation or reset: start values, no model.
    fn start() -> Self {
        State {
            time: 0.0,
            stop_time: None,
            values: Values::start(M::VARIABLES),
            model: None,
            model_stale: true,
            outputs_stale: true,
        }
    }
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

/// A number per FMI type.
const fn kind_tag(kind: &Kind) -> u8 {
    match kind {
        Kind::Real(_) => 0,
        Kind::Integer(_) => 1,
        Kind::Boolean(_) => 2,
        Kind::String(_) => 3,
    }
}

/// What every instance of one model type shares, computed once per type (on its first
/// instantiation): the GUID (from the generated model description), its digest in the FMU
/// state bytes, and the hot path's view of the variable table.
#[derive(Debug)]
pub struct ModelFacts {
    /// The GUID of the model description.
    pub guid: String,
    /// The first 16 bytes of the GUID's SHA-256, which an FMU state carries.
    pub(crate) digest: [u8; 16],
    /// [`Slot`]s of the variable table, indexed by value reference.
    slots: Box<[Slot]>,
    /// Value references of the Reals the model computes (outputs, calculated parameters),
    /// checked to be finite whenever they are computed.
    computed: Box<[u32]>,
}

impl ModelFacts {
    /// The facts of `M`: made on the first call for `M` (which checks the variable table, as
    /// [`check_table`] does, and generates the model description for the GUID), looked up
    /// afterwards. The error names the model and the rule its table breaks.
    pub fn of<M: Model>() -> Result<&'static ModelFacts, String> {
        type Cache = RwLock<HashMap<TypeId, &'static Result<ModelFacts, String>>>;
        // (A static in a generic function is one for all `M`, hence the map by type.)
        static CACHE: OnceLock<Cache> = OnceLock::new();
        let cache = CACHE.get_or_init(Cache::default);
        let id = TypeId::of::<M>();
        let known = cache
            .read()
            .unwrap_or_else(PoisonError::into_inner)
            .get(&id)
            .copied();
        let facts = match known {
            Some(f) => f,
            None => *cache
                .write()
                .unwrap_or_else(PoisonError::into_inner)
                .entry(id)
                // One allocation per model type for the life of the process.
                .or_insert_with(|| Box::leak(Box::new(Self::make::<M>()))),
        };
        facts.as_ref().map_err(Clone::clone)
    }

    fn make<M: Model>() -> Result<ModelFacts, String> {
        check_table(M::VARIABLES).map_err(|e| format!("model {}: {e}", M::INFO.model_name))?;
        let guid = crate::description::guid::<M>();
        let digest = Sha256::digest(guid.as_bytes())[..16]
            .try_into()
            .expect("16 bytes");
        let vars = M::VARIABLES;
        Ok(ModelFacts {
            guid,
            digest,
            slots: vars.iter().map(Slot::of).collect(),
            computed: vars
                .iter()
                .filter(|v| {
                    matches!(v.kind, Kind::Real(_))
                        && matches!(
                            v.causality,
                            Causality::Output | Causality::CalculatedParameter
                        )
                })
                .map(|v| v.vr)
                .collect(),
        })
    }
}

/// The version-neutral part of one instance.
pub struct Core<M: Model> {
    name: String,
    facts: &'static ModelFacts,
    /// The FMU's resources folder, handed to [`Model::initialize_with_resources`].
    resources: Option<PathBuf>,
    pub(crate) s: State<M>,
    log_mask: u32,
    log: Vec<LogRecord>,
    /// The model's messages of the current call (kept, so a quiet step allocates nothing).
    messages: Messages,
}

#[cold]
fn length_mismatch(function: &str, references: usize, values: usize) -> FmiError {
    FmiError::error(format!(
        "{function}: {references} references but {values} values"
    ))
}

#[cold]
fn not_settable(at: At, v: &Variable) -> FmiError {
    FmiError::error(format!(
        "{}: '{}' ({:?}, {:?}) cannot be set in state {}",
        at.function, v.name, v.causality, v.variability, at.state
    ))
}

#[cold]
fn too_many_internal_steps(function: &str, h: f64, internal: f64) -> FmiError {
    FmiError::error(format!(
        "{function}: communicationStepSize {h} s needs {internal:.0} internal steps of this model, \
         more than the {MAX_INTERNAL_STEPS} one step may take; split it into shorter steps"
    ))
}

#[cold]
fn bad_value(function: &str, v: &Variable, reason: String) -> FmiError {
    FmiError::error(format!("{function}: '{}': {reason}", v.name))
}

impl<M: Model> Core<M> {
    /// A new core at the start values, logging every category when `logging_on`, else the
    /// error and fatal ones.
    pub(crate) fn new(name: &str, facts: &'static ModelFacts, logging_on: bool) -> Self {
        Core {
            name: name.to_owned(),
            facts,
            resources: None,
            s: State::start(),
            log_mask: if logging_on {
                u32::MAX
            } else {
                (1 << Category::Error as u32) | (1 << Category::Fatal as u32)
            },
            log: Vec::new(),
            messages: Messages::default(),
        }
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The facts of the model type.
    pub fn facts(&self) -> &'static ModelFacts {
        self.facts
    }

    /// Sets the FMU's resources folder the model is built with (`None`: no folder).
    pub fn set_resources(&mut self, dir: Option<PathBuf>) {
        self.resources = dir;
    }

    /// The FMU's resources folder, if the host gave one.
    pub fn resources(&self) -> Option<&Path> {
        self.resources.as_deref()
    }

    /// The current communication time (s).
    pub fn time(&self) -> f64 {
        self.s.time
    }

    /// The model, once built.
    pub fn model(&self) -> Option<&M> {
        self.s.model.as_ref()
    }

    /// Whether messages are waiting for [`Core::take_log`].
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

    /// Switches log categories on or off: with no names every category, otherwise the named
    /// ones (`logAll`: every category).
    pub(crate) fn set_log_categories(
        &mut self,
        function: &str,
        on: bool,
        categories: &[&str],
    ) -> Result<(), FmiError> {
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
                        "{function}: unknown log category '{c}' (known: {}, logAll)",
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

    /// Sets the start time and the optional stop time (s) of the experiment.
    pub(crate) fn set_experiment(
        &mut self,
        function: &str,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), FmiError> {
        if !start.is_finite() {
            return Err(FmiError::error(format!(
                "{function}: startTime {start} is not finite"
            )));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(FmiError::error(format!(
                "{function}: stopTime {stop} is not a finite time >= startTime {start}"
            )));
        }
        self.s.time = start;
        self.s.stop_time = stop;
        Ok(())
    }

    /// Initialisation begins: the model is (re)built from the parameters before it is used.
    pub(crate) fn begin_initialization(&mut self) {
        self.s.model_stale = true;
    }

    /// Back to the start values, without a model.
    pub(crate) fn reset(&mut self) {
        self.s = State::start();
    }

    /// Builds the model from the current parameters if they changed (initialisation), and
    /// brings the outputs up to date with the inputs.
    #[inline]
    pub(crate) fn refresh(&mut self, at: At) -> Result<(), Fault> {
        if at.stage == Stage::Initializing && (self.s.model_stale || self.s.model.is_none()) {
            self.build_model(at.function)?;
        }
        if self.s.outputs_stale
            && let Some(model) = &self.s.model
        {
            model.calculate(&mut self.s.values);
            let reals = &self.s.values.reals;
            if let Some(&vr) = self
                .facts
                .computed
                .iter()
                .find(|&&vr| !reals[vr as usize].is_finite())
            {
                return Err(Fault::Failed(self.not_finite(at.function, vr)));
            }
            self.s.outputs_stale = false;
        }
        Ok(())
    }

    /// A computed value that is not finite (the model left its domain). The outputs stay
    /// stale, so every later read computes and checks them again and fails the same way: no
    /// NaN or infinity is ever returned with fmi2OK.
    #[cold]
    fn not_finite(&self, function: &str, vr: u32) -> FmiError {
        let v = &M::VARIABLES[vr as usize];
        let x = self.s.values.reals[vr as usize];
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

    /// Reads the values of `vrs` of one kind into `out` via `read` (given the values and a
    /// vr), after bringing the model and the outputs up to date.
    #[inline]
    pub(crate) fn get<T>(
        &mut self,
        at: At,
        vrs: &[u32],
        out: &mut [T],
        kind: &Kind,
        read: impl Fn(&Values, usize) -> T,
    ) -> Result<(), Fault> {
        if vrs.len() != out.len() {
            return Err(length_mismatch(at.function, vrs.len(), out.len()).into());
        }
        let tag = kind_tag(kind);
        let slots = &self.facts.slots;
        if let Some(&bad) = vrs
            .iter()
            .find(|&&vr| slots.get(vr as usize).is_none_or(|s| s.kind != tag))
        {
            self.variable(bad, kind, at.function)?;
        }
        self.refresh(at)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = read(&self.s.values, vr as usize);
        }
        Ok(())
    }

    /// Checks every (vr, value) pair first (type, causality, range), then writes them all with
    /// `write`, so that a rejected call writes nothing and the hot path never allocates.
    /// `number` gives the value to check against the variable's range (None: no range). A
    /// refusal is only marked here: the facade asks [`Self::set_refusal`] why, so that the
    /// names a message needs are looked up on the cold path only.
    #[inline]
    pub(crate) fn set<T: Copy>(
        &mut self,
        stage: Stage,
        vrs: &[u32],
        xs: &[T],
        kind: &Kind,
        number: impl Fn(T) -> Option<f64>,
        write: impl Fn(&mut Values, usize, T),
    ) -> Result<(), Refused> {
        if vrs.len() != xs.len() {
            return Err(Refused);
        }
        let initialized = stage == Stage::Running;
        let tag = kind_tag(kind);
        let accepted = vrs.iter().zip(xs).all(|(&vr, &x)| {
            self.facts.slots.get(vr as usize).is_some_and(|s| {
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
            return Err(Refused);
        }
        for (&vr, &x) in vrs.iter().zip(xs) {
            write(&mut self.s.values, vr as usize, x);
        }
        if stage == Stage::Initializing {
            self.s.model_stale = true;
        }
        self.s.outputs_stale = true;
        Ok(())
    }

    /// Why [`Self::set`] refuses: the first (vr, value) pair at fault, from the variable table.
    #[cold]
    pub(crate) fn set_refusal<T: Copy>(
        &self,
        at: At,
        vrs: &[u32],
        xs: &[T],
        kind: &Kind,
        number: impl Fn(T) -> Option<f64>,
    ) -> FmiError {
        if vrs.len() != xs.len() {
            return length_mismatch(at.function, vrs.len(), xs.len());
        }
        let initialized = at.stage == Stage::Running;
        for (&vr, &x) in vrs.iter().zip(xs) {
            let v = match self.variable(vr, kind, at.function) {
                Ok(v) => v,
                Err(e) => return e,
            };
            if !v.settable(initialized) {
                return not_settable(at, v);
            }
            if let Some(Err(e)) = number(x).map(|x| v.range.check(x)) {
                return bad_value(at.function, v, e);
            }
        }
        FmiError::error(format!("{}: refused", at.function))
    }

    /// A communication step from `t` (s) by `h` (s) of an initialised model. `t` must equal
    /// the time up to rounding (1e-9 relative to max(1 s, |t|)), the step may not pass the stop
    /// time, and it may need at most [`MAX_INTERNAL_STEPS`] internal steps of the model
    /// ([`Model::internal_steps`]); a refused step changes nothing. The time becomes `t + h`.
    #[inline]
    pub(crate) fn step(&mut self, function: &str, t: f64, h: f64) -> Result<(), Fault> {
        let time = self.s.time;
        let step_ok = h.is_finite() && h > 0.0;
        let start_ok = t.is_finite() && (t - time).abs() <= 1e-9 * time.abs().max(1.0);
        let stop_ok = self
            .s
            .stop_time
            .is_none_or(|stop| t + h <= stop + 1e-9 * stop.abs().max(1.0));
        if !(step_ok && start_ok && stop_ok) {
            return Err(self
                .step_argument_error(function, t, h, step_ok, start_ok)
                .into());
        }
        let model = self
            .s
            .model
            .as_mut()
            .expect("a model exists once initialised");
        let internal = model.internal_steps(h);
        // (NaN, which no model should give, is refused too.)
        if internal.is_nan() || internal > MAX_INTERNAL_STEPS as f64 {
            return Err(too_many_internal_steps(function, h, internal).into());
        }
        let result = model.do_step(&self.s.values, t, h, &mut self.messages);
        self.forward();
        if let Err(e) = result {
            return Err(Fault::Failed(step_failed(function, t, e)));
        }
        self.s.time = t + h;
        self.s.outputs_stale = true;
        Ok(())
    }

    /// Why a step refuses (t, h), given which of the checks of [`Self::step`] held (when both
    /// did, the step passes the stop time).
    #[cold]
    fn step_argument_error(
        &self,
        function: &str,
        t: f64,
        h: f64,
        step_ok: bool,
        start_ok: bool,
    ) -> FmiError {
        FmiError::error(if !step_ok {
            format!("{function}: communicationStepSize {h} is not a positive finite number")
        } else if !start_ok {
            format!(
                "{function}: currentCommunicationPoint {t} s does not match the FMU's time {} s",
                self.s.time
            )
        } else {
            format!(
                "{function}: step to {} s passes stopTime {} s",
                t + h,
                self.s.stop_time.unwrap_or(f64::NAN)
            )
        })
    }
}

/// A model failure during a step.
#[cold]
fn step_failed(function: &str, t: f64, reason: String) -> FmiError {
    FmiError::error(format!("{function} at t = {t} s: {reason}"))
}
