//! What the FMUs of this layer can do, declared once: the attributes of `<CoSimulation>` in the
//! model description ([`crate::description`]) and the answers of the C functions they concern
//! ([`crate::abi`]: a function the flags say is not provided answers fmi2Error naming its flag,
//! and a compile-time assertion next to it fails the build if the flag is turned on without the
//! function being written).

/// The capability flags of the `<CoSimulation>` element (FMI 2.0, section 4.3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs` (fmi2SetRealInputDerivatives).
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder` (fmi2GetRealOutputDerivatives; 0: none).
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (sic, the standard's spelling; fmi2CancelStep, fmi2Pending).
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative` (fmi2GetDirectionalDerivative).
    pub provides_directional_derivative: bool,
}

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

impl Capabilities {
    /// Each attribute's name and value as written in the model description, in the order of
    /// the standard's table.
    pub fn attributes(&self) -> [(&'static str, String); 10] {
        [
            ("needsExecutionTool", self.needs_execution_tool.to_string()),
            (
                "canHandleVariableCommunicationStepSize",
                self.can_handle_variable_communication_step_size.to_string(),
            ),
            (
                "canInterpolateInputs",
                self.can_interpolate_inputs.to_string(),
            ),
            (
                "maxOutputDerivativeOrder",
                self.max_output_derivative_order.to_string(),
            ),
            (
                "canRunAsynchronuously",
                self.can_run_asynchronuously.to_string(),
            ),
            (
                "canBeInstantiatedOnlyOncePerProcess",
                self.can_be_instantiated_only_once_per_process.to_string(),
            ),
            (
                "canNotUseMemoryManagementFunctions",
                self.can_not_use_memory_management_functions.to_string(),
            ),
            (
                "canGetAndSetFMUstate",
                self.can_get_and_set_fmu_state.to_string(),
            ),
            (
                "canSerializeFMUstate",
                self.can_serialize_fmu_state.to_string(),
            ),
            (
                "providesDirectionalDerivative",
                self.provides_directional_derivative.to_string(),
            ),
        ]
    }

    /// The attributes as XML, `name="value"` separated by spaces.
    pub fn xml_attributes(&self) -> String {
        self.attributes()
            .iter()
            .map(|(name, value)| format!("{name}=\"{value}\""))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// One attribute as XML, `name="value"` (for the messages that cite a flag).
    ///
    /// # Panics
    /// If `name` is not one of [`Capabilities::attributes`] (a typo in the layer's source).
    pub fn xml_attribute(&self, name: &str) -> String {
        let (name, value) = self
            .attributes()
            .into_iter()
            .find(|(n, _)| *n == name)
            .unwrap_or_else(|| panic!("{name} is not a capability flag"));
        format!("{name}=\"{value}\"")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_attributes_are_written_as_the_model_descriptions_carry_them() {
        assert_eq!(
            CAPABILITIES.xml_attributes(),
            r#"needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false""#
        );
        assert_eq!(
            CAPABILITIES.xml_attribute("canInterpolateInputs"),
            r#"canInterpolateInputs="false""#
        );
    }
}
