//! Host-side call-order tracking: the states of an FMI 2.0 Co-Simulation instance, the calls
//! each state allows and the state each call leads to.
//!
//! The table is the one of the FMI 2.0.4 standard, section 4.2.4 ("state machine of calling
//! sequence from master to slave"), written once below in [`calls!`]; an [`Instance`] checks it
//! before every call and refuses a forbidden call with [`ImportError::CallOrder`] without calling
//! the FMU. The table's footnotes are not tracked: a getter the standard allows "for debugging
//! only" (in the error state, after a failed or canceled step) is allowed, and which variables a
//! setter may set in each state (by causality and `initial`) is left to the FMU.
//!
//! [`Instance`]: crate::Instance
//! [`ImportError::CallOrder`]: crate::ImportError::CallOrder

use std::fmt;

use crate::error::Status;

/// The state of an FMI 2.0 CS instance as the importer tracks it (standard names in `Display`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u16)]
pub enum InstanceState {
    /// After fmi2Instantiate or fmi2Reset: setup, parameters, start values.
    Instantiated = 1 << 0,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = 1 << 1,
    /// After fmi2ExitInitializationMode or a successful fmi2DoStep: the next step may start.
    StepComplete = 1 << 2,
    /// fmi2DoStep returned fmi2Pending (asynchronous step, not used by the master).
    StepInProgress = 1 << 3,
    /// fmi2DoStep returned fmi2Discard.
    StepFailed = 1 << 4,
    /// After fmi2CancelStep.
    StepCanceled = 1 << 5,
    /// After fmi2Terminate.
    Terminated = 1 << 6,
    /// A call returned fmi2Error: only reset, restoring a state, getters and freeing remain.
    Error = 1 << 7,
    /// A call returned fmi2Fatal: the FMU may not be called again.
    Fatal = 1 << 8,
}

impl InstanceState {
    const ALL: [InstanceState; 9] = [
        InstanceState::Instantiated,
        InstanceState::InitializationMode,
        InstanceState::StepComplete,
        InstanceState::StepInProgress,
        InstanceState::StepFailed,
        InstanceState::StepCanceled,
        InstanceState::Terminated,
        InstanceState::Error,
        InstanceState::Fatal,
    ];

    /// The state's name in the standard.
    pub const fn name(self) -> &'static str {
        match self {
            InstanceState::Instantiated => "instantiated",
            InstanceState::InitializationMode => "initializationMode",
            InstanceState::StepComplete => "stepComplete",
            InstanceState::StepInProgress => "stepInProgress",
            InstanceState::StepFailed => "stepFailed",
            InstanceState::StepCanceled => "stepCanceled",
            InstanceState::Terminated => "terminated",
            InstanceState::Error => "error",
            InstanceState::Fatal => "fatal",
        }
    }
}

impl fmt::Display for InstanceState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Declares [`Call`] with, per function, its C name and the states that allow it.
macro_rules! calls {
    ($($call:ident = $name:literal in [$($state:ident),* $(,)?];)*) => {
        /// An FMI 2.0 CS function the importer calls on an instance.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Call {
            $(
                #[doc = concat!("`", $name, "`")]
                $call,
            )*
        }

        impl Call {
            /// The C name of the function (`fmi2DoStep`, ...).
            pub const fn name(self) -> &'static str {
                match self {
                    $(Call::$call => $name,)*
                }
            }

            /// The states that allow the call, as a mask of `InstanceState` bits.
            const fn allowed_mask(self) -> u16 {
                match self {
                    $(Call::$call => 0 $(| InstanceState::$state as u16)*,)*
                }
            }
        }
    };
}

// The table of section 4.2.4 of FMI 2.0.4 (Co-Simulation). fmi2FreeInstance is called only by
// `Drop` (never after fmi2Fatal, and the master never leaves a step pending).
calls! {
    Instantiate = "fmi2Instantiate" in [];
    SetDebugLogging = "fmi2SetDebugLogging" in [Instantiated, InitializationMode, StepComplete,
        StepInProgress, StepFailed, StepCanceled, Terminated, Error];
    SetupExperiment = "fmi2SetupExperiment" in [Instantiated];
    EnterInitializationMode = "fmi2EnterInitializationMode" in [Instantiated];
    ExitInitializationMode = "fmi2ExitInitializationMode" in [InitializationMode];
    Terminate = "fmi2Terminate" in [StepComplete, StepFailed];
    Reset = "fmi2Reset" in [Instantiated, InitializationMode, StepComplete, StepFailed,
        StepCanceled, Terminated, Error];
    FreeInstance = "fmi2FreeInstance" in [Instantiated, InitializationMode, StepComplete,
        StepFailed, StepCanceled, Terminated, Error];
    GetReal = "fmi2GetReal" in [InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error];
    GetInteger = "fmi2GetInteger" in [InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error];
    GetBoolean = "fmi2GetBoolean" in [InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error];
    GetString = "fmi2GetString" in [InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error];
    SetReal = "fmi2SetReal" in [Instantiated, InitializationMode, StepComplete];
    SetInteger = "fmi2SetInteger" in [Instantiated, InitializationMode, StepComplete];
    SetBoolean = "fmi2SetBoolean" in [Instantiated, InitializationMode, StepComplete];
    SetString = "fmi2SetString" in [Instantiated, InitializationMode, StepComplete];
    GetFmuState = "fmi2GetFMUstate" in [Instantiated, InitializationMode, StepComplete,
        StepFailed, StepCanceled, Terminated, Error];
    SetFmuState = "fmi2SetFMUstate" in [Instantiated, InitializationMode, StepComplete,
        StepFailed, StepCanceled, Terminated, Error];
    FreeFmuState = "fmi2FreeFMUstate" in [Instantiated, InitializationMode, StepComplete,
        StepFailed, StepCanceled, Terminated, Error];
    SerializedFmuStateSize = "fmi2SerializedFMUstateSize" in [Instantiated, InitializationMode,
        StepComplete, StepFailed, StepCanceled, Terminated, Error];
    SerializeFmuState = "fmi2SerializeFMUstate" in [Instantiated, InitializationMode,
        StepComplete, StepFailed, StepCanceled, Terminated, Error];
    DeSerializeFmuState = "fmi2DeSerializeFMUstate" in [Instantiated, InitializationMode,
        StepComplete, StepFailed, StepCanceled, Terminated, Error];
    GetDirectionalDerivative = "fmi2GetDirectionalDerivative" in [InitializationMode,
        StepComplete, StepFailed, StepCanceled, Terminated, Error];
    SetRealInputDerivatives = "fmi2SetRealInputDerivatives" in [Instantiated,
        InitializationMode, StepComplete];
    GetRealOutputDerivatives = "fmi2GetRealOutputDerivatives" in [StepComplete, StepFailed,
        StepCanceled, Terminated, Error];
    DoStep = "fmi2DoStep" in [StepComplete];
    CancelStep = "fmi2CancelStep" in [StepInProgress];
    GetStatus = "fmi2GetStatus" in [StepComplete, StepInProgress, StepFailed, Terminated];
    GetRealStatus = "fmi2GetRealStatus" in [StepComplete, StepInProgress, StepFailed, Terminated];
    GetIntegerStatus = "fmi2GetIntegerStatus" in [StepComplete, StepInProgress, StepFailed,
        Terminated];
    GetBooleanStatus = "fmi2GetBooleanStatus" in [StepComplete, StepInProgress, StepFailed,
        Terminated];
    GetStringStatus = "fmi2GetStringStatus" in [StepComplete, StepInProgress, StepFailed,
        Terminated];
}

impl Call {
    /// Whether the standard allows the call in `state`.
    #[inline(always)]
    pub const fn allowed_in(self, state: InstanceState) -> bool {
        self.allowed_mask() & state as u16 != 0
    }

    /// The states that allow the call, comma-separated standard names (for error messages).
    pub fn allowed_states(self) -> String {
        let names: Vec<&str> = InstanceState::ALL
            .iter()
            .filter(|s| self.allowed_in(**s))
            .map(|s| s.name())
            .collect();
        if names.is_empty() {
            "no state of an instance".to_owned()
        } else {
            names.join(", ")
        }
    }

    /// The state after the call returned `status` in `state`. `fmi2SetFMUstate` is handled by
    /// the instance (the state it restores was recorded with the saved FMU state).
    #[inline(always)]
    pub(crate) fn next(self, state: InstanceState, status: Status) -> InstanceState {
        match (status, self) {
            (Status::Fatal, _) => InstanceState::Fatal,
            (Status::Error, _) => InstanceState::Error,
            (Status::Ok | Status::Warning, Call::EnterInitializationMode) => {
                InstanceState::InitializationMode
            }
            (Status::Ok | Status::Warning, Call::ExitInitializationMode | Call::DoStep) => {
                InstanceState::StepComplete
            }
            (Status::Ok | Status::Warning, Call::Terminate) => InstanceState::Terminated,
            (Status::Ok | Status::Warning, Call::Reset) => InstanceState::Instantiated,
            (Status::Ok | Status::Warning, Call::CancelStep) => InstanceState::StepCanceled,
            (Status::Discard, Call::DoStep) => InstanceState::StepFailed,
            (Status::Pending, Call::DoStep) => InstanceState::StepInProgress,
            _ => state,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Call, InstanceState};
    use crate::error::Status;

    #[test]
    fn the_table_follows_the_standard_on_the_life_cycle() {
        assert!(Call::DoStep.allowed_in(InstanceState::StepComplete));
        for state in [
            InstanceState::Instantiated,
            InstanceState::InitializationMode,
            InstanceState::Terminated,
            InstanceState::Error,
            InstanceState::Fatal,
        ] {
            assert!(!Call::DoStep.allowed_in(state), "fmi2DoStep in {state}");
        }
        assert!(!Call::GetReal.allowed_in(InstanceState::Instantiated));
        assert!(!Call::SetReal.allowed_in(InstanceState::Terminated));
        assert_eq!(Call::SetupExperiment.allowed_states(), "instantiated");
        assert_eq!(Call::Terminate.allowed_states(), "stepComplete, stepFailed");
        assert_eq!(
            Call::DoStep.next(InstanceState::StepComplete, Status::Discard),
            InstanceState::StepFailed
        );
        assert_eq!(
            Call::SetReal.next(InstanceState::StepComplete, Status::Error),
            InstanceState::Error
        );
        assert_eq!(
            Call::Reset.next(InstanceState::Error, Status::Ok),
            InstanceState::Instantiated
        );
    }
}
