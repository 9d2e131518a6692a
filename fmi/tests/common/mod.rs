//! A small test model for the layer: a first-order lag with a variable of every FMI type and
//! inputs that make the model fail or panic on request; plus a second model for foreign
//! states.

#![allow(dead_code)]

use std::ffi::{CStr, CString};

use serde::{Deserialize, Serialize};
use srths_abi_tests::LogEnv;
use srths_fmi::abi::sys::fmi2CoSimulation;
use srths_fmi::abi::{self, CallbackFunctions, Component};
use srths_fmi::{
    Boolean, Causality, Initial, Integer, Kind, Messages, Model, ModelInfo, Range, Real, Str,
    Values, Variability, Variable,
};

/// A String variable (the layer has no constructor for one; the fields are public).
const fn string_var(
    vr: u32,
    name: &'static str,
    start: Option<&'static str>,
    causality: Causality,
    description: &'static str,
) -> Variable {
    let (variability, initial) = match causality {
        Causality::Parameter => (Variability::Fixed, Some(Initial::Exact)),
        Causality::Input => (Variability::Discrete, None),
        _ => (Variability::Discrete, Some(Initial::Calculated)),
    };
    Variable {
        name,
        vr,
        kind: Kind::String(start),
        causality,
        variability,
        initial,
        unit: None,
        range: Range::Any,
        description,
        depends_on: &[],
    }
}

/// A discrete Integer or Boolean input.
const fn discrete_input(
    vr: u32,
    name: &'static str,
    kind: Kind,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        kind,
        causality: Causality::Input,
        variability: Variability::Discrete,
        initial: None,
        unit: None,
        range: Range::Any,
        description,
        depends_on: &[],
    }
}

pub const TAU: Real = Real::new(Variable::parameter(
    0,
    "tau",
    0.1,
    Some("s"),
    Range::Positive,
    "Time constant, s",
));
pub const K: Real = Real::new(Variable::parameter(
    1,
    "k",
    2.0,
    None,
    Range::Between(-10.0, 10.0),
    "Gain <&>\"' 100%",
));
pub const COUNT_START: Integer = Integer::new(Variable::integer_parameter(
    2,
    "count_start",
    5,
    Range::Between(0.0, 1000.0),
    "First value of the step counter",
));
pub const FROZEN: Boolean = Boolean::new(Variable::boolean_parameter(
    3,
    "frozen",
    false,
    "The output stays at zero when true",
));
pub const LABEL: Str = Str::new(string_var(
    4,
    "label",
    Some("lag"),
    Causality::Parameter,
    "A label echoed in the output",
));
pub const POLE: Real = Real::new(Variable::calculated_parameter(
    5,
    "pole",
    Some("1/s"),
    "The pole -1/tau, 1/s",
));
pub const U: Real = Real::new(Variable::input(
    6,
    "u",
    0.0,
    None,
    "Input, held over the step",
));
pub const MODE: Integer = Integer::new(discrete_input(
    7,
    "mode",
    Kind::Integer(Some(0)),
    "0 normal, 1 the step fails, 2 the step panics",
));
pub const HOLD: Boolean = Boolean::new(discrete_input(
    8,
    "hold",
    Kind::Boolean(Some(false)),
    "Hold the output over the step",
));
pub const TAG: Str = Str::new(string_var(
    9,
    "tag",
    Some("t0"),
    Causality::Input,
    "A tag echoed in the output",
));
pub const Y: Real = Real::new(Variable::output(10, "y", None, &[], "Lag output"));
pub const ERR: Real = Real::new(Variable::output(
    11,
    "err",
    None,
    &[6],
    "k u - y (direct feedthrough)",
));
pub const STEPS: Integer = Integer::new(Variable::integer_output(
    12,
    "steps",
    "count_start + steps done",
));
pub const SETTLED: Boolean =
    Boolean::new(Variable::boolean_output(13, "settled", "|k u - y| < 1e-3"));
pub const ECHO: Str = Str::new(string_var(14, "echo", None, Causality::Output, "label:tag"));

/// y' = (k u - y) / tau, advanced exactly over each step with u held.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Lag {
    tau: f64,
    k: f64,
    frozen: bool,
    label: String,
    y: f64,
    steps: i32,
}

impl Model for Lag {
    const INFO: ModelInfo = ModelInfo {
        model_name: "test.Lag",
        model_identifier: "test_lag",
        description: "First-order lag for the layer's tests",
        version: "0.0.1",
        documentation: "<html><body>test</body></html>",
        default_step: 0.0078125,
    };
    const VARIABLES: &'static [Variable] = &[
        *TAU.variable(),
        *K.variable(),
        *COUNT_START.variable(),
        *FROZEN.variable(),
        *LABEL.variable(),
        *POLE.variable(),
        *U.variable(),
        *MODE.variable(),
        *HOLD.variable(),
        *TAG.variable(),
        *Y.variable(),
        *ERR.variable(),
        *STEPS.variable(),
        *SETTLED.variable(),
        *ECHO.variable(),
    ];

    fn initialize(values: &Values, msg: &mut Messages) -> Result<Self, String> {
        let (k, frozen) = (values.real(K), values.boolean(FROZEN));
        if frozen && k == 0.0 {
            return Err("frozen = true needs k != 0 (nothing to freeze otherwise)".into());
        }
        msg.event("lag built");
        Ok(Lag {
            tau: values.real(TAU),
            k,
            frozen,
            label: values.string(LABEL).to_owned(),
            y: 0.0,
            steps: values.integer(COUNT_START),
        })
    }

    fn calculate(&self, values: &mut Values) {
        let u = values.real(U);
        values.set_real(POLE, -1.0 / self.tau);
        values.set_real(Y, self.y);
        values.set_real(ERR, self.k * u - self.y);
        values.set_integer(STEPS, self.steps);
        values.set_boolean(SETTLED, (self.k * u - self.y).abs() < 1e-3);
        let tag = values.string(TAG).to_owned();
        if tag == "panic" {
            panic!("tag 'panic' requests a panic while computing the outputs");
        }
        let echo = format!("{}:{}", self.label, tag);
        values.set_string(ECHO, &echo);
    }

    fn do_step(
        &mut self,
        values: &Values,
        _t: f64,
        h: f64,
        msg: &mut Messages,
    ) -> Result<(), String> {
        match values.integer(MODE) {
            1 => return Err("mode 1 requests a model failure".into()),
            2 => panic!("mode 2 requests a panic"),
            _ => {}
        }
        let u = values.real(U);
        if u.abs() > 100.0 {
            msg.warning(format!("|u| = {u} exceeds 100"));
        }
        if !self.frozen && !values.boolean(HOLD) {
            let target = self.k * u;
            self.y = target + (self.y - target) * (-h / self.tau).exp();
        }
        self.steps += 1;
        Ok(())
    }
}

/// The internal step of [`Counter`] (s).
pub const COUNTER_TICK: f64 = 1.0 / 4096.0;

/// A second model, for states that come from another FMU.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Counter {
    n: u32,
}

impl Counter {
    /// Steps taken so far.
    pub fn steps(&self) -> u32 {
        self.n
    }
}

impl Model for Counter {
    const INFO: ModelInfo = ModelInfo {
        model_name: "test.Counter",
        model_identifier: "test_counter",
        description: "Counts steps",
        version: "0.0.1",
        documentation: "<html><body>test</body></html>",
        default_step: 0.0078125,
    };
    const VARIABLES: &'static [Variable] = &[
        Variable::input(0, "u", 0.0, None, "unused input"),
        Variable::output(1, "n", None, &[], "steps done"),
    ];

    fn initialize(_: &Values, _: &mut Messages) -> Result<Self, String> {
        Ok(Counter { n: 0 })
    }

    fn calculate(&self, values: &mut Values) {
        values.set_real(Real::new(Self::VARIABLES[1]), self.n as f64);
    }

    /// One internal step per [`COUNTER_TICK`] of the communication step (as a sub-stepping
    /// integrator counts), so that the layer's cap on internal steps can be tested.
    fn internal_steps(&self, h: f64) -> f64 {
        (h / COUNTER_TICK).ceil()
    }

    fn do_step(&mut self, _: &Values, _: f64, _: f64, _: &mut Messages) -> Result<(), String> {
        self.n += 1;
        Ok(())
    }
}

/// One instance made through `abi::instantiate`, as a host makes it: logging on, through the
/// test host's variadic C logger into `env`.
pub struct Host {
    /// The component.
    pub c: Component,
    /// The messages logged.
    pub env: Box<LogEnv>,
    _callbacks: Box<CallbackFunctions>,
}

impl Host {
    /// fmi2Instantiate of model `M` as `name` (asserted to succeed).
    pub fn instantiate<M: Model>(name: &CStr) -> Host {
        let env = LogEnv::new();
        let callbacks = Box::new(srths_abi_tests::fmu::callbacks(&env, true, false));
        let guid = CString::new(srths_fmi::guid::<M>()).expect("no NUL");
        let c = unsafe {
            abi::instantiate::<M>(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                0,
                1,
            )
        };
        assert!(!c.is_null(), "{:#?}", env.take());
        Host {
            c,
            env,
            _callbacks: callbacks,
        }
    }
}
