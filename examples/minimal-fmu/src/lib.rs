//! The smallest complete FMU written with [`srths_fmi`]: a first-order lag
//!
//! ```text
//! T dy/dt + y = K u,   y(0) = y0
//! ```
//!
//! as an FMI 2.0 Co-Simulation model. It is a template: copy `examples/minimal-fmu/` (this
//! model crate) and `examples/minimal-fmu/fmu/` (the cdylib with the C exports), rename, and
//! replace the variables and the three methods of [`Model`].
//!
//! What a model provides, and what the layer does with it:
//!
//! * a **variable table** ([`Model::VARIABLES`]), declared once with [`srths_fmi::variables!`]:
//!   one [`Variable`] per scalar (the model code holds a typed handle on it), with its causality, unit, start value and physical range; its
//!   value reference is its position in the table, counted by the macro.
//!   The model description is generated from it ([`srths_fmi::model_description`]); the layer
//!   checks every value the environment sets against its type and range, so the model never
//!   sees a non-finite time constant or a Real written into an Integer;
//! * [`Model::initialize`]: build the model from the parameter values (fmi2ExitInitializationMode);
//! * [`Model::calculate`]: write the calculated parameters and the outputs for the current
//!   state and inputs (the layer calls it whenever an output may have changed);
//! * [`Model::do_step`]: advance from `t` by `h` with the inputs held over the step (fmi2DoStep).
//!
//! The model is `Serialize + Deserialize`: that is how the layer implements
//! fmi2GetFMUstate / fmi2SetFMUstate and the serialized FMU states.
//!
//! The model can be run in-process, without the C ABI, through [`srths_fmi::Instance`]; the
//! FMI call sequence of a step response:
//!
//! ```
//! use example_lag::{K, Lag, T, U, Y};
//! use srths_fmi::{FmiError, Instance, description::guid};
//!
//! let mut fmu = Instance::<Lag>::new("lag", &guid::<Lag>(), true, false).map_err(FmiError::error)?;
//! fmu.setup_experiment(0.0, None)?;
//! fmu.enter_initialization_mode()?;
//! fmu.set_real(&[T.vr, K.vr], &[0.5, 2.0])?; // T = 0.5 s, K = 2
//! fmu.set_real(&[U.vr], &[1.0])?; // a unit step at t = 0
//! fmu.exit_initialization_mode()?;
//! let h = 1.0 / 64.0;
//! for k in 0..64 {
//!     fmu.do_step(k as f64 * h, h)?;
//! }
//! let mut y = [0.0];
//! fmu.get_real(&[Y.vr], &mut y)?;
//! // y(1 s) = K u (1 - exp(-t / T)), exact to rounding (the step is exact for a held input).
//! assert!((y[0] - 2.0 * (1.0 - (-1.0f64 / 0.5).exp())).abs() < 1e-12);
//! # Ok::<(), FmiError>(())
//! ```
//!
//! Building and packaging the FMU (from the workspace root; the archive goes to its own folder,
//! away from the product's `build/fmus`):
//!
//! ```sh
//! cargo build --release -p example-lag-fmu          # target/release/libsrths_example_lag.so
//! cargo run --release -p example-lag --bin package-example-lag -- target build/examples
//! ```
//!
//! `tests/example/test_minimal_fmu.py` does this, validates the archive with `fmpy validate`
//! and checks fmpy's step response against the analytic solution.

// Every public item of a model crate should say what it is, with its unit.
#![deny(missing_docs)]

use serde::{Deserialize, Serialize};
use srths_fmi::{Messages, Model, ModelInfo, Range, Values, Variable};

// ---- The variable table ----------------------------------------------------------------------
//
// One line per variable, in `srths_fmi::variables!`: it defines a typed handle per variable
// (`Real`, `Integer`, `Boolean` or `Str`, from the constructor), so the model reads and writes
// its values by name (`values.real(T)`), never by a bare number, and reading a variable as
// another type than its own does not compile; the
// value references (the positions, in the order written); `VARIABLES`, the whole table; and,
// from the `params` line and the `=> field` annotations, `Lag::from_values`. A bad table (two
// variables with one name, a dependency on a name that is not an input, a start value out of
// its range, an unknown unit) fails `cargo build`. Units must be in `srths_fmi::units::UNITS`
// (the model description carries their SI base units); `None` means dimensionless. The
// description strings go into the model description: state the unit there too, tools show it
// to users.

srths_fmi::variables! {
    // `Lag::from_values` fills every field of `Lag` from the parameter that names it
    // (`=> field`): a field no parameter names, or a parameter naming no field, fails the build.
    params Lag;
    /// Time constant T (s): a parameter. Every Real parameter declares its physical range: the
    /// layer rejects values outside it (and non-finite ones) when they are set, and the model
    /// description carries it as min and max, so hosts see it too (the C-ABI checks of
    /// tests/abi test both bounds of every parameter of a registered FMU).
    pub T => t = parameter("T", 1.0, Some("s"), Range::Between(1e-6, 1e6), "Time constant, s");
    /// Static gain K (dimensionless): a parameter.
    pub K => k = parameter("K", 1.0, None, Range::Between(-1e6, 1e6), "Static gain from u to y, dimensionless");
    /// Initial output y0 (m): a parameter.
    pub Y0 => y = parameter("y0", 0.0, Some("m"), Range::Between(-1e6, 1e6), "Output at the start time, m");
    /// Corner frequency 1/T (rad/s): a calculated parameter, computed from T at initialisation.
    pub OMEGA_C = calculated_parameter("omega_c", Some("rad/s"), "Corner frequency 1/T, rad/s");
    /// Input u (m), held constant over each communication step.
    pub U = input("u", 0.0, Some("m"), "Input, m");
    /// Output y (m). It depends on the state only: no direct feedthrough from u (`[]`).
    pub Y = output("y", Some("m"), [], "Output, m");
    /// Output dy/dt (m/s) = (K u - y) / T. It depends on u at the same communication point:
    /// direct feedthrough, declared by naming u.
    pub DY = output("dy", Some("m/s"), [U], "Rate of change of the output, m/s");
}

// ---- The model -------------------------------------------------------------------------------

/// The state of one instance: the parameters it needs after initialisation and the output.
/// Everything here is serialised into an FMU state, so keep it plain data.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Lag {
    /// Time constant (s).
    t: f64,
    /// Static gain (dimensionless).
    k: f64,
    /// Output (m): the only state.
    y: f64,
}

impl Model for Lag {
    // Static facts for the model description and the archive.
    const INFO: ModelInfo = ModelInfo {
        model_name: "srths.examples.Lag",
        // The shared library's and the archive's name: must equal the cdylib's [lib] name.
        model_identifier: "srths_example_lag",
        description: "First-order lag T dy/dt + y = K u (srths-fmi example)",
        version: env!("CARGO_PKG_VERSION"),
        // The archive's documentation/index.html.
        documentation: "<!DOCTYPE html><html><head><title>srths_example_lag</title></head><body>\
            <h1>srths_example_lag</h1><p>First-order lag T dy/dt + y = K u, y(0) = y0. Over a \
            communication step of length h with u held, y advances by the exact solution \
            y &larr; K u + (y - K u) exp(-h/T), so a step response is exact at every \
            communication point, for any h.</p></body></html>",
        // DefaultExperiment stepSize (s). A power of two keeps k * h exact in binary.
        default_step: 1.0 / 64.0,
    };

    // The table that `variables!` generated, in value-reference order.
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn initialize(values: &Values, msg: &mut Messages) -> Result<Self, String> {
        // Each value has already been checked against its own range. Checks that involve
        // several parameters go here and return Err naming them (fmi2ExitInitializationMode
        // then fails with that message).
        let lag = Lag::from_values(values);
        msg.event(format!("corner frequency {:.4} rad/s", 1.0 / lag.t));
        Ok(lag)
    }

    fn calculate(&self, values: &mut Values) {
        // Calculated parameters and outputs, for the current state and the current inputs.
        values.set_real(OMEGA_C, 1.0 / self.t);
        values.set_real(Y, self.y);
        values.set_real(DY, (self.k * values.real(U) - self.y) / self.t);
    }

    fn do_step(
        &mut self,
        values: &Values,
        _t: f64,
        h: f64,
        _msg: &mut Messages,
    ) -> Result<(), String> {
        // The exact solution over the step for the held input (zero-order hold).
        let target = self.k * values.real(U);
        self.y = target + (self.y - target) * (-h / self.t).exp();
        // An Err here moves the instance to the FMI Error state with this message.
        if !self.y.is_finite() {
            return Err("the output is no longer finite".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The variable table obeys the FMI rules, and the committed `modelDescription.xml` beside
    /// this crate's manifest is the generated one. After changing the table, rewrite it with
    /// `SRTHS_BLESS=1 cargo test -p example-lag` and commit it: a reviewer then sees every
    /// change of the FMU's interface as a diff.
    #[test]
    fn variable_table_and_committed_model_description_agree() {
        if let Err(e) = srths_fmi::variable::check_table(Lag::VARIABLES) {
            panic!("{e}");
        }
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml");
        srths_fmi::description::assert_committed_description::<Lag>(&path);
    }
}
