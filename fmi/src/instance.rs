//! The FMI 2.0 Co-Simulation facade of an FMU instance: its state machine, whose rules are one
//! table ([`RULES`], section 4.2.4 of the standard) that every method of [`Instance`] consults
//! (the C ABI's own answers, such as the unsupported calls, can through
//! [`Instance::check_call`]), and the names of its calls ([`Call`]). The values, their checks,
//! the model's life cycle and the log are the version-neutral [`crate::core`]; the FMU-state
//! bytes are [`crate::state_codec`]; the C ABI in [`crate::abi`] only converts pointers and
//! statuses.
//!
//! Error policy: a call that is illegal in the current state, names an unknown value reference,
//! has the wrong type, carries a value outside its range, or asks for a step longer than the
//! model may take in one call ([`crate::model::MAX_INTERNAL_STEPS`]) is rejected with fmi2Error and
//! changes nothing (the instance stays usable). A failure of the model itself during a step,
//! and a computed value (output, calculated parameter) that is not finite, move the instance
//! to the Error state (no NaN or infinity is ever returned with fmi2OK), from which only
//! getters, fmi2SetFMUstate, fmi2Reset and fmi2FreeInstance are accepted. A panic inside the
//! model moves it to the Fatal state.

use serde::{Deserialize, Serialize};

use crate::core::{At, Core, Fault, ModelFacts, Refused, Stage, State};
pub use crate::core::{Category, FmiError, LOG_CATEGORIES, LogRecord, Status};
use crate::model::Model;
use crate::state_codec;
use crate::values::Values;
use crate::variable::Kind;

/// The states of the FMI 2.0 Co-Simulation state machine that these FMUs can be in (they
/// never return fmi2Pending or fmi2Discard, so stepInProgress, stepFailed and stepCanceled do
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
    /// Every phase, in order.
    pub const ALL: [Phase; 6] = [
        Phase::Instantiated,
        Phase::Initialization,
        Phase::StepComplete,
        Phase::Terminated,
        Phase::Error,
        Phase::Fatal,
    ];

    /// The name in messages.
    pub const fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::Initialization => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }

    /// Where the phase is in the model's life cycle (a table indexed by the phase, which
    /// compiles to one load where a `match` gave a jump table on every value access).
    #[inline(always)]
    const fn stage(self) -> Stage {
        const STAGES: [Stage; 6] = [
            Stage::Configuring,  // Instantiated
            Stage::Initializing, // Initialization
            Stage::Running,      // StepComplete
            Stage::Stopped,      // Terminated
            Stage::Stopped,      // Error
            Stage::Stopped,      // Fatal
        ];
        STAGES[self as usize]
    }
}

/// A set of phases as a bit mask (bit `phase as u8`), so that a state check is one test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Phases(u8);

impl Phases {
    /// The set of the phases in `list`.
    pub const fn of(list: &[Phase]) -> Phases {
        let mut mask = 0u8;
        let mut i = 0;
        while i < list.len() {
            mask |= 1 << list[i] as u8;
            i += 1;
        }
        Phases(mask)
    }

    /// Whether `phase` is in the set.
    #[inline(always)]
    pub const fn contains(self, phase: Phase) -> bool {
        self.0 & (1 << phase as u8) != 0
    }

    /// The phases of the set, in the order of [`Phase::ALL`].
    pub fn iter(self) -> impl Iterator<Item = Phase> {
        Phase::ALL.into_iter().filter(move |p| self.contains(*p))
    }
}

/// Declares the calls once: the variant is the C function's name without its `fmi2` prefix.
macro_rules! calls {
    ($($(#[$doc:meta])* $call:ident,)*) => {
        /// The functions of the FMI 2.0 Co-Simulation C API (all 34).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Call {
            $($(#[$doc])* $call,)*
        }

        impl Call {
            /// Every call, in the order of [`RULES`] (that of the standard's table).
            pub const ALL: [Call; [$(Call::$call),*].len()] = [$(Call::$call),*];

            /// The C function's name, e.g. `"fmi2GetReal"`.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Call::$call => concat!("fmi2", stringify!($call)),)*
                }
            }
        }
    };
}

calls! {
    /// fmi2GetTypesPlatform.
    GetTypesPlatform,
    /// fmi2GetVersion.
    GetVersion,
    /// fmi2SetDebugLogging.
    SetDebugLogging,
    /// fmi2Instantiate.
    Instantiate,
    /// fmi2FreeInstance.
    FreeInstance,
    /// fmi2SetupExperiment.
    SetupExperiment,
    /// fmi2EnterInitializationMode.
    EnterInitializationMode,
    /// fmi2ExitInitializationMode.
    ExitInitializationMode,
    /// fmi2Terminate.
    Terminate,
    /// fmi2Reset.
    Reset,
    /// fmi2GetReal.
    GetReal,
    /// fmi2GetInteger.
    GetInteger,
    /// fmi2GetBoolean.
    GetBoolean,
    /// fmi2GetString.
    GetString,
    /// fmi2SetReal.
    SetReal,
    /// fmi2SetInteger.
    SetInteger,
    /// fmi2SetBoolean.
    SetBoolean,
    /// fmi2SetString.
    SetString,
    /// fmi2GetFMUstate.
    GetFMUstate,
    /// fmi2SetFMUstate.
    SetFMUstate,
    /// fmi2FreeFMUstate.
    FreeFMUstate,
    /// fmi2SerializedFMUstateSize.
    SerializedFMUstateSize,
    /// fmi2SerializeFMUstate.
    SerializeFMUstate,
    /// fmi2DeSerializeFMUstate.
    DeSerializeFMUstate,
    /// fmi2GetDirectionalDerivative.
    GetDirectionalDerivative,
    /// fmi2SetRealInputDerivatives.
    SetRealInputDerivatives,
    /// fmi2GetRealOutputDerivatives.
    GetRealOutputDerivatives,
    /// fmi2DoStep.
    DoStep,
    /// fmi2CancelStep.
    CancelStep,
    /// fmi2GetStatus.
    GetStatus,
    /// fmi2GetRealStatus.
    GetRealStatus,
    /// fmi2GetIntegerStatus.
    GetIntegerStatus,
    /// fmi2GetBooleanStatus.
    GetBooleanStatus,
    /// fmi2GetStringStatus.
    GetStringStatus,
}

/// The phase after a call that succeeded. A refused call changes nothing; a model failure
/// (a failed step, a computed value that is not finite) enters [`Phase::Error`] and a caught
/// panic [`Phase::Fatal`], whatever the call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Next {
    /// The phase does not change.
    Stay,
    /// This phase.
    To(Phase),
    /// The phase saved in the FMU state the call restores (fmi2SetFMUstate).
    Restored,
    /// The instance is gone (fmi2FreeInstance).
    Freed,
}

/// One row of [`RULES`]: the phases a call is allowed in and the phase it leads to.
#[derive(Clone, Copy, Debug)]
pub struct Rule {
    /// The call.
    pub call: Call,
    /// The phases in which the call is legal.
    pub allowed: Phases,
    /// The phase after it succeeded.
    pub next: Next,
}

const fn rule(call: Call, allowed: &[Phase], next: Next) -> Rule {
    Rule {
        call,
        allowed: Phases::of(allowed),
        next,
    }
}

use Phase::{Error, Fatal, Initialization, Instantiated, StepComplete, Terminated};
/// Every phase of an instance that has not failed fatally.
const ALIVE: &[Phase] = &[
    Instantiated,
    Initialization,
    StepComplete,
    Terminated,
    Error,
];
/// Where values can be read.
const GETTABLE: &[Phase] = &[Initialization, StepComplete, Terminated, Error];
/// Where values can be set.
const SETTABLE: &[Phase] = &[Instantiated, Initialization, StepComplete];
/// Where the step-status getters answer.
const STEPPED: &[Phase] = &[StepComplete, Terminated];

/// The call rules of FMI 2.0 Co-Simulation: the table of section 4.2.4 ("State Machine of
/// Calling Sequence from Master to Slave") restricted to the phases these FMUs have, one row per
/// [`Call`] in the standard's order. One deviation: fmi2FreeInstance is accepted in the Fatal
/// state too (the standard allows no call after fmi2Fatal; freeing the memory is harmless).
/// fmi2GetTypesPlatform, fmi2GetVersion and fmi2Instantiate have no instance to check; their
/// rows record the standard's rule. The rows of the calls that [`crate::abi`] answers without a
/// method of [`Instance`] (fmi2FreeInstance, the FMU-state handles and byte counts, the
/// unsupported derivative and step-status calls) hold for [`Instance::check_call`].
pub const RULES: [Rule; Call::ALL.len()] = [
    rule(Call::GetTypesPlatform, ALIVE, Next::Stay),
    rule(Call::GetVersion, ALIVE, Next::Stay),
    rule(Call::SetDebugLogging, ALIVE, Next::Stay),
    rule(Call::Instantiate, &[], Next::To(Instantiated)),
    rule(Call::FreeInstance, &Phase::ALL, Next::Freed),
    rule(Call::SetupExperiment, &[Instantiated], Next::Stay),
    rule(
        Call::EnterInitializationMode,
        &[Instantiated],
        Next::To(Initialization),
    ),
    rule(
        Call::ExitInitializationMode,
        &[Initialization],
        Next::To(StepComplete),
    ),
    rule(Call::Terminate, &[StepComplete], Next::To(Terminated)),
    rule(Call::Reset, ALIVE, Next::To(Instantiated)),
    rule(Call::GetReal, GETTABLE, Next::Stay),
    rule(Call::GetInteger, GETTABLE, Next::Stay),
    rule(Call::GetBoolean, GETTABLE, Next::Stay),
    rule(Call::GetString, GETTABLE, Next::Stay),
    rule(Call::SetReal, SETTABLE, Next::Stay),
    rule(Call::SetInteger, SETTABLE, Next::Stay),
    rule(Call::SetBoolean, SETTABLE, Next::Stay),
    rule(Call::SetString, SETTABLE, Next::Stay),
    rule(Call::GetFMUstate, ALIVE, Next::Stay),
    rule(Call::SetFMUstate, ALIVE, Next::Restored),
    rule(Call::FreeFMUstate, ALIVE, Next::Stay),
    rule(Call::SerializedFMUstateSize, ALIVE, Next::Stay),
    rule(Call::SerializeFMUstate, ALIVE, Next::Stay),
    rule(Call::DeSerializeFMUstate, ALIVE, Next::Stay),
    rule(Call::GetDirectionalDerivative, GETTABLE, Next::Stay),
    rule(Call::SetRealInputDerivatives, SETTABLE, Next::Stay),
    rule(
        Call::GetRealOutputDerivatives,
        &[StepComplete, Terminated, Error],
        Next::Stay,
    ),
    rule(Call::DoStep, &[StepComplete], Next::Stay),
    // Only while a step is pending (stepInProgress), which never happens here.
    rule(Call::CancelStep, &[], Next::Stay),
    rule(Call::GetStatus, STEPPED, Next::Stay),
    rule(Call::GetRealStatus, STEPPED, Next::Stay),
    rule(Call::GetIntegerStatus, STEPPED, Next::Stay),
    rule(Call::GetBooleanStatus, STEPPED, Next::Stay),
    rule(Call::GetStringStatus, STEPPED, Next::Stay),
];

// Row i of RULES is the rule of Call::ALL[i], so that a call finds its row by its number.
const _: () = {
    let mut i = 0;
    while i < RULES.len() {
        assert!(
            RULES[i].call as usize == i && Call::ALL[i] as usize == i,
            "RULES is not in the order of Call"
        );
        i += 1;
    }
};

/// The phase of a new instance (the row of fmi2Instantiate).
const START: Phase = match Call::Instantiate.rule().next {
    Next::To(p) => p,
    _ => panic!("the row of Call::Instantiate names no phase"),
};

impl Call {
    /// The call's row of [`RULES`].
    #[inline(always)]
    pub const fn rule(self) -> &'static Rule {
        &RULES[self as usize]
    }
}

#[cold]
fn illegal_call(phase: Phase, call: Call) -> FmiError {
    FmiError::error(format!(
        "{}: illegal call in state {} (allowed in: {})",
        call.name(),
        phase.name(),
        call.rule()
            .allowed
            .iter()
            .map(Phase::name)
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// One FMU instance.
pub struct Instance<M: Model> {
    phase: Phase,
    core: Core<M>,
}

impl<M: Model> Instance<M> {
    /// A new instance at its start values, after the checks of fmi2Instantiate: the variable
    /// table obeys the rules, the type is Co-Simulation and the GUID matches. The table check
    /// and the GUID are made once per model type ([`ModelFacts`]).
    pub fn new(
        name: &str,
        guid: &str,
        co_simulation: bool,
        logging_on: bool,
    ) -> Result<Self, String> {
        let facts = ModelFacts::of::<M>()?;
        if !co_simulation {
            return Err(
                "this FMU supports Co-Simulation only (fmuType must be fmi2CoSimulation)".into(),
            );
        }
        if guid != facts.guid {
            return Err(format!(
                "GUID mismatch: the host passed {guid}, this binary is {}",
                facts.guid
            ));
        }
        if name.is_empty() {
            return Err("instanceName is empty".into());
        }
        Ok(Instance {
            phase: START,
            core: Core::new(name, facts, logging_on),
        })
    }

    /// Checks that `call` is legal in the current phase ([`RULES`]); the C ABI uses it for the
    /// calls it answers itself.
    #[inline(always)]
    pub fn check_call(&self, call: Call) -> Result<(), FmiError> {
        if call.rule().allowed.contains(self.phase) {
            Ok(())
        } else {
            Err(illegal_call(self.phase, call))
        }
    }

    /// Moves to the phase that `call` leads to when it succeeded.
    #[inline(always)]
    fn done(&mut self, call: Call) {
        if let Some(p) = call.rule().next.phase() {
            self.phase = p;
        }
    }

    /// The context of `call` for the core.
    #[inline(always)]
    fn at(&self, call: Call) -> At {
        At {
            function: call.name(),
            state: self.phase.name(),
            stage: self.phase.stage(),
        }
    }

    /// The error of a core operation: a model failure enters the Error state.
    #[cold]
    fn fault(&mut self, f: Fault) -> FmiError {
        match f {
            Fault::Refused(e) => e,
            Fault::Failed(e) => {
                self.phase = Error;
                e
            }
        }
    }

    /// Sets the FMU's resources folder the model is built with (fmi2Instantiate passes the
    /// folder of its fmuResourceLocation; `None`: no folder).
    pub fn set_resources(&mut self, dir: Option<std::path::PathBuf>) {
        self.core.set_resources(dir);
    }

    /// The FMU's resources folder, if the host gave one.
    pub fn resources(&self) -> Option<&std::path::Path> {
        self.core.resources()
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        self.core.name()
    }

    /// The current state of the state machine.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The current communication time (s).
    pub fn time(&self) -> f64 {
        self.core.time()
    }

    /// The model, once initialised.
    pub fn model(&self) -> Option<&M> {
        self.core.model()
    }

    /// Whether messages are waiting for [`Instance::take_log`].
    #[inline]
    pub fn has_log(&self) -> bool {
        self.core.has_log()
    }

    /// Takes the messages collected since the last call (already filtered by the log mask).
    pub fn take_log(&mut self) -> Vec<LogRecord> {
        self.core.take_log()
    }

    /// Records a message if its category is enabled.
    pub fn log(&mut self, status: Status, category: Category, message: String) {
        self.core.log(status, category, message);
    }

    /// Marks the instance Fatal after a caught panic.
    pub fn set_fatal(&mut self) {
        self.phase = Fatal;
    }

    /// fmi2SetDebugLogging: with no categories, switches every category; otherwise the named ones.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), FmiError> {
        let call = Call::SetDebugLogging;
        self.check_call(call)?;
        self.core.set_log_categories(call.name(), on, categories)
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmiError> {
        let call = Call::SetupExperiment;
        self.check_call(call)?;
        self.core.set_experiment(call.name(), start, stop)
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<(), FmiError> {
        let call = Call::EnterInitializationMode;
        self.check_call(call)?;
        self.done(call);
        self.core.begin_initialization();
        Ok(())
    }

    /// fmi2ExitInitializationMode: builds the model (errors name the offending parameters).
    pub fn exit_initialization_mode(&mut self) -> Result<(), FmiError> {
        let call = Call::ExitInitializationMode;
        self.check_call(call)?;
        let at = self.at(call);
        self.core.refresh(at).map_err(|f| self.fault(f))?;
        self.done(call);
        let info = format!(
            "initialised {} at t = {} s",
            M::INFO.model_name,
            self.core.time()
        );
        self.core.log(Status::Ok, Category::Events, info);
        Ok(())
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<(), FmiError> {
        self.check_call(Call::Terminate)?;
        self.done(Call::Terminate);
        Ok(())
    }

    /// fmi2Reset: back to the start values in the Instantiated state.
    pub fn reset(&mut self) -> Result<(), FmiError> {
        self.check_call(Call::Reset)?;
        self.core.reset();
        self.done(Call::Reset);
        self.core
            .log(Status::Ok, Category::Events, "reset to start values".into());
        Ok(())
    }

    /// A getter: the values of `vrs` of one kind into `out` via `read`.
    #[inline]
    fn get<T>(
        &mut self,
        call: Call,
        vrs: &[u32],
        out: &mut [T],
        kind: &Kind,
        read: impl Fn(&Values, usize) -> T,
    ) -> Result<(), FmiError> {
        self.check_call(call)?;
        let at = self.at(call);
        match self.core.get(at, vrs, out, kind, read) {
            Ok(()) => Ok(()),
            Err(f) => Err(self.fault(f)),
        }
    }

    /// A setter: all of `xs` or nothing (see the core's checks).
    #[inline]
    fn set<T: Copy>(
        &mut self,
        call: Call,
        vrs: &[u32],
        xs: &[T],
        kind: &Kind,
        number: impl Fn(T) -> Option<f64> + Copy,
        write: impl Fn(&mut Values, usize, T),
    ) -> Result<(), FmiError> {
        self.check_call(call)?;
        match self
            .core
            .set(self.phase.stage(), vrs, xs, kind, number, write)
        {
            Ok(()) => Ok(()),
            Err(Refused) => Err(self.core.set_refusal(self.at(call), vrs, xs, kind, number)),
        }
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        self.get(Call::GetReal, vrs, out, &Kind::Real(None), |v, i| {
            v.reals[i]
        })
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmiError> {
        self.get(Call::GetInteger, vrs, out, &Kind::Integer(None), |v, i| {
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
        self.get(Call::GetBoolean, vrs, out, &Kind::Boolean(None), |v, i| {
            T::from(v.booleans[i])
        })
    }

    /// fmi2GetString (copies; the ABI keeps the C strings alive until the next call).
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<(), FmiError> {
        self.get(Call::GetString, vrs, out, &Kind::String(None), |v, i| {
            v.strings[i].clone()
        })
    }

    /// fmi2SetReal: every value must be finite and inside its variable's range.
    pub fn set_real(&mut self, vrs: &[u32], xs: &[f64]) -> Result<(), FmiError> {
        self.set(
            Call::SetReal,
            vrs,
            xs,
            &Kind::Real(None),
            Some,
            |v, i, x| v.reals[i] = x,
        )
    }

    /// fmi2SetInteger: every value must be inside its variable's range.
    pub fn set_integer(&mut self, vrs: &[u32], xs: &[i32]) -> Result<(), FmiError> {
        self.set(
            Call::SetInteger,
            vrs,
            xs,
            &Kind::Integer(None),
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
            Call::SetBoolean,
            vrs,
            xs,
            &Kind::Boolean(None),
            |_| None,
            |v, i, x| v.booleans[i] = x != T::from(false),
        )
    }

    /// fmi2SetString.
    pub fn set_string(&mut self, vrs: &[u32], xs: &[&str]) -> Result<(), FmiError> {
        self.set(
            Call::SetString,
            vrs,
            xs,
            &Kind::String(None),
            |_| None,
            |v, i, x| x.clone_into(&mut v.strings[i]),
        )
    }

    /// fmi2DoStep from `t` (s) by `h` (s). `t` must equal the FMU's time up to rounding
    /// (1e-9 relative to max(1 s, |t|)), and the step may need at most
    /// [`crate::model::MAX_INTERNAL_STEPS`] internal steps of the model
    /// ([`Model::internal_steps`]); a refused step changes nothing. The FMU's time becomes
    /// `t + h`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmiError> {
        let call = Call::DoStep;
        self.check_call(call)?;
        match self.core.step(call.name(), t, h) {
            Ok(()) => Ok(()),
            Err(f) => Err(self.fault(f)),
        }
    }

    /// The last successful communication time, for fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> Result<f64, FmiError> {
        self.check_call(Call::GetRealStatus)?;
        Ok(self.core.time())
    }

    /// Serialises the complete instance state (time, values, model, state-machine state) into a
    /// self-checking byte string ([`crate::state_codec`]).
    pub fn serialize_state(&self) -> Result<Vec<u8>, FmiError> {
        let call = Call::GetFMUstate;
        self.check_call(call)?;
        let digest = &self.core.facts().digest;
        state_codec::encode(call.name(), digest, &(self.phase, &self.core.s))
    }

    /// Decodes and checks state bytes for `call` without applying them.
    fn decode(&self, call: Call, bytes: &[u8]) -> Result<(Phase, State<M>), FmiError> {
        self.check_call(call)?;
        state_codec::decode(call.name(), &self.core.facts().digest, bytes)
    }

    /// Restores a state made by [`Instance::serialize_state`] (fmi2SetFMUstate); a corrupted,
    /// truncated or foreign byte string is rejected and changes nothing.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<(), FmiError> {
        let (phase, s) = self.decode(Call::SetFMUstate, bytes)?;
        debug_assert_eq!(Call::SetFMUstate.rule().next, Next::Restored);
        self.phase = phase;
        self.core.s = s;
        Ok(())
    }

    /// Checks that a state byte string would be accepted (fmi2DeSerializeFMUstate), without
    /// applying it.
    pub fn check_state(&self, bytes: &[u8]) -> Result<(), FmiError> {
        self.decode(Call::DeSerializeFMUstate, bytes).map(drop)
    }
}

impl Next {
    /// The phase it names, if it names one.
    #[inline(always)]
    pub const fn phase(self) -> Option<Phase> {
        match self {
            Next::To(p) => Some(p),
            Next::Stay | Next::Restored | Next::Freed => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_phase_has_its_stage() {
        for p in Phase::ALL {
            let expected = match p {
                Phase::Instantiated => Stage::Configuring,
                Phase::Initialization => Stage::Initializing,
                Phase::StepComplete => Stage::Running,
                Phase::Terminated | Phase::Error | Phase::Fatal => Stage::Stopped,
            };
            assert_eq!(p.stage(), expected, "{p:?}");
        }
    }
}
