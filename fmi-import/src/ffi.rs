//! The C types of the FMI 2.0 Co-Simulation API, from their one declaration in
//! `srths-fmi-sys` (shared with the exporter and the ABI test host), under the importer's
//! names, and the C logger shim. Nothing here is safe to call directly: `library` resolves the
//! functions and `instance` wraps them.

pub use srths_fmi_sys::{
    fmi2Boolean as Fmi2Boolean, fmi2CallbackFunctions as Fmi2CallbackFunctions,
    fmi2CoSimulation as FMI2_CO_SIMULATION, fmi2Component as Fmi2Component,
    fmi2ComponentEnvironment as Fmi2ComponentEnvironment, fmi2FMUstate as Fmi2FmuState,
    fmi2False as FMI2_FALSE, fmi2OK as FMI2_OK, fmi2Status as Fmi2StatusRaw,
    fmi2String as Fmi2String, fmi2True as FMI2_TRUE,
};

pub use srths_fmi_sys::Fmi2Symbols;

// The function types the importer names (those of one signature share a name).
pub use srths_fmi_sys::{
    fmi2DeSerializeFMUstateTYPE as DeSerializeFmuState, fmi2DoStepTYPE as DoStep,
    fmi2FreeFMUstateTYPE as FreeFmuState, fmi2FreeInstanceTYPE as FreeInstance,
    fmi2GetBooleanStatusTYPE as GetBooleanStatus, fmi2GetBooleanTYPE as GetBoolean,
    fmi2GetDirectionalDerivativeTYPE as GetDirectionalDerivative,
    fmi2GetFMUstateTYPE as GetFmuState, fmi2GetIntegerStatusTYPE as GetIntegerStatus,
    fmi2GetIntegerTYPE as GetInteger, fmi2GetRealOutputDerivativesTYPE as GetRealOutputDerivatives,
    fmi2GetRealStatusTYPE as GetRealStatus, fmi2GetRealTYPE as GetReal,
    fmi2GetStatusTYPE as GetStatus, fmi2GetStringStatusTYPE as GetStringStatus,
    fmi2GetStringTYPE as GetString, fmi2GetTypesPlatformTYPE as GetTypesPlatform,
    fmi2GetVersionTYPE as GetVersion, fmi2InstantiateTYPE as Instantiate,
    fmi2SerializeFMUstateTYPE as SerializeFmuState,
    fmi2SerializedFMUstateSizeTYPE as SerializedFmuStateSize, fmi2SetBooleanTYPE as SetBoolean,
    fmi2SetDebugLoggingTYPE as SetDebugLogging, fmi2SetFMUstateTYPE as SetFmuState,
    fmi2SetIntegerTYPE as SetInteger, fmi2SetRealInputDerivativesTYPE as SetRealInputDerivatives,
    fmi2SetRealTYPE as SetReal, fmi2SetStringTYPE as SetString,
    fmi2SetupExperimentTYPE as SetupExperiment, fmi2TerminateTYPE as ComponentOnly,
};

unsafe extern "C" {
    /// The variadic fmi2CallbackLogger of `csrc/logger.c`: formats the message with vsnprintf,
    /// then calls the [`LogSink`](crate::LogSink) that heads the struct componentEnvironment
    /// points at (the importer's per-instance environment, or any `#[repr(C)]` struct whose
    /// first field is a `LogSink`; a NULL environment or sink is ignored).
    pub fn srths_fmi2_logger(
        component_environment: Fmi2ComponentEnvironment,
        instance_name: Fmi2String,
        status: Fmi2StatusRaw,
        category: Fmi2String,
        message: Fmi2String,
        ...
    );
}

// The shim's declaration has the standard's fmi2CallbackLogger type.
const _: srths_fmi_sys::fmi2CallbackLogger = Some(srths_fmi2_logger);
