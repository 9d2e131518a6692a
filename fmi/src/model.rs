//! The safe trait a model implements to become an FMI 2.0 Co-Simulation FMU. A model never sees
//! a C pointer: it reads and writes [`Values`] and reports errors as `Err(String)`.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::values::Values;
use crate::variable::Variable;

/// Static facts about a model that go into its model description and its FMU.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    /// `modelName` of the model description.
    pub model_name: &'static str,
    /// `modelIdentifier`: the name of the shared library and of the `.fmu` file.
    pub model_identifier: &'static str,
    /// One-line description of the model.
    pub description: &'static str,
    /// Model version (the crate version).
    pub version: &'static str,
    /// The FMU's `documentation/index.html`: what the model computes and every decision it takes.
    pub documentation: &'static str,
    /// Default communication step of the DefaultExperiment (s).
    pub default_step: f64,
}

/// The most internal steps (integrator substeps, control updates) one fmi2DoStep may take:
/// 2^20 = 1,048,576, that is 256 s of model time at the 4096 Hz internal step of the srths
/// models (1024 s for the controller at its nominal 1024 Hz), more than any shipped record with
/// its tail in a single call. A step needing more (say h = 1e6 s, which would take minutes, or
/// h = 1e300 s, which would never return) is refused with fmi2Error before the model runs: the
/// instance keeps its state and stays usable, and the host can split the step. At the cap one
/// call takes under 0.1 s of CPU in the structure or the damper (measured: 0.057 s and 0.034 s
/// for a 256 s step through fmpy), and in the controller at its nominal horizon about 0.1 s
/// unconstrained, up to about 5 s if every update needs the constrained QP (5 us each).
pub const MAX_INTERNAL_STEPS: u64 = 1 << 20;

/// Messages a model emits during a call, forwarded to the FMU's logger by the layer.
#[derive(Debug, Default)]
pub struct Messages {
    pub(crate) events: Vec<String>,
    pub(crate) warnings: Vec<String>,
}

impl Messages {
    /// An informational message (log category `logEvents`).
    pub fn event(&mut self, msg: impl Into<String>) {
        self.events.push(msg.into());
    }

    /// A warning (log category `logStatusWarning`); the call still returns fmi2OK.
    pub fn warning(&mut self, msg: impl Into<String>) {
        self.warnings.push(msg.into());
    }
}

/// A co-simulation model. The layer owns the instance, its values and the FMI state machine;
/// the model only builds itself from parameters, computes outputs and advances in time.
pub trait Model: Sized + Send + Serialize + DeserializeOwned + 'static {
    /// Static facts for the model description.
    const INFO: ModelInfo;
    /// The variable table (value reference = position).
    const VARIABLES: &'static [Variable];

    /// Builds the model from the parameter and input values (each already checked against its
    /// range). Checks that involve several parameters belong here; the error names them.
    fn initialize(values: &Values, msg: &mut Messages) -> Result<Self, String>;

    /// Builds the model as [`Model::initialize`] does, given the FMU's `resources/` folder
    /// (from the host's fmuResourceLocation, see [`crate::resources::resource_dir`]; `None`
    /// when the host gave none or not a local `file:` URI). The layer calls this one; the
    /// default ignores the folder. A model that reads files from its resources overrides it.
    fn initialize_with_resources(
        values: &Values,
        resources: Option<&Path>,
        msg: &mut Messages,
    ) -> Result<Self, String> {
        let _ = resources;
        Self::initialize(values, msg)
    }

    /// Writes the calculated parameters and the outputs at the current state for the current
    /// inputs into `values`.
    fn calculate(&self, values: &mut Values);

    /// An upper bound of the number of internal steps (integrator substeps, control updates)
    /// that [`Model::do_step`] takes over a communication step of `h` seconds (positive and
    /// finite), as an `f64` so that no `h` can overflow it. The layer refuses a step for which it
    /// exceeds [`MAX_INTERNAL_STEPS`] before calling `do_step`. The default, 1, is for a model
    /// whose work per step does not grow with `h` (an exact solution over the step); a model that
    /// sub-steps must override it.
    fn internal_steps(&self, h: f64) -> f64 {
        let _ = h;
        1.0
    }

    /// Advances from communication point `t` (s) by `h` (s, positive) with the inputs in
    /// `values` held over the step.
    fn do_step(
        &mut self,
        values: &Values,
        t: f64,
        h: f64,
        msg: &mut Messages,
    ) -> Result<(), String>;
}
