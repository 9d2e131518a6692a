//! What the FMUs of this layer can do, declared once: the attributes of `<CoSimulation>` in the
//! model description ([`crate::description`]) and the answers of the C functions they concern
//! ([`crate::abi`]: a function the flags say is not provided answers fmi2Error naming its flag,
//! and a compile-time assertion next to it fails the build if the flag is turned on without the
//! function being written).

pub use srths_fmi_schema::fmi2::Capabilities;

/// The capabilities of every srths FMU.
pub const CAPABILITIES: Capabilities = Capabilities {
    needs_execution_tool: false,
    can_handle_variable_communication_step_size: true,
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
    can_run_asynchronuously: false,
    can_be_instantiated_only_once_per_process: false,
    can_not_use_memory_management_functions: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: false,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_attributes_are_written_as_the_model_descriptions_carry_them() {
        let written: Vec<String> = CAPABILITIES
            .attributes()
            .iter()
            .map(|(name, value)| format!("{name}=\"{value}\""))
            .collect();
        assert_eq!(
            written.join(" "),
            r#"needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false""#
        );
        assert_eq!(
            CAPABILITIES.xml_attribute("canInterpolateInputs"),
            r#"canInterpolateInputs="false""#
        );
    }
}
