//! A component of one srths model passed to another model's C functions is refused with
//! fmi2Error and left untouched, even when the two components have the same memory layout (here
//! the test model and its twin, a newtype of it: only the per-model tag in the component's
//! header tells them apart).

mod common;

use common::{Host, Lag, U, Y};
use serde::{Deserialize, Serialize};
use srths_fmi::abi::sys::{fmi2Error as ERROR, fmi2OK as OK, fmi2Terminated};
use srths_fmi::abi::{self, Component, FmuState};
use srths_fmi::{Messages, Model, ModelInfo, Values, Variable};

const H: f64 = 0.0078125;

/// The test model under another identity: the same variables, the same behaviour, the same
/// layout of its instances.
#[derive(Serialize, Deserialize)]
struct Twin(Lag);

impl Model for Twin {
    const INFO: ModelInfo = ModelInfo {
        model_name: "test.Twin",
        model_identifier: "test_twin",
        ..Lag::INFO
    };
    const VARIABLES: &'static [Variable] = Lag::VARIABLES;

    fn initialize(values: &Values, msg: &mut Messages) -> Result<Self, String> {
        Lag::initialize(values, msg).map(Twin)
    }

    fn calculate(&self, values: &mut Values) {
        self.0.calculate(values)
    }

    fn do_step(
        &mut self,
        values: &Values,
        t: f64,
        h: f64,
        msg: &mut Messages,
    ) -> Result<(), String> {
        self.0.do_step(values, t, h, msg)
    }
}

impl Host {
    /// One initialised instance of `M` with its callbacks and log.
    fn new<M: Model>() -> Host {
        let host = Host::instantiate::<M>(c"inst");
        unsafe {
            assert_eq!(abi::setup_experiment::<M>(host.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(abi::enter_initialization_mode::<M>(host.c), OK);
            assert_eq!(abi::exit_initialization_mode::<M>(host.c), OK);
        }
        host.env.take();
        host
    }

    /// Sets u, steps from `t`, returns y (fmi2OK asserted), as model `M`.
    fn step<M: Model>(&self, t: f64, u: f64) -> f64 {
        let mut y = f64::NAN;
        unsafe {
            assert_eq!(abi::set_real::<M>(self.c, &U.vr, 1, &u), OK);
            assert_eq!(abi::do_step::<M>(self.c, t, H, 0), OK);
            assert_eq!(abi::get_real::<M>(self.c, &Y.vr, 1, &mut y), OK);
        }
        y
    }
}

#[test]
fn a_component_of_another_model_with_the_same_layout_is_refused() {
    assert_eq!(
        std::mem::size_of::<srths_fmi::Instance<Lag>>(),
        std::mem::size_of::<srths_fmi::Instance<Twin>>(),
        "the twin's instances have the lag's layout"
    );
    let reference = Host::new::<Lag>();
    let expected: Vec<u64> = (0..4)
        .map(|k| reference.step::<Lag>(k as f64 * H, 1.0).to_bits())
        .collect();

    let lag = Host::new::<Lag>();
    lag.step::<Lag>(0.0, 1.0);
    let c = lag.c;
    let (mut x, mut st, mut size): (f64, FmuState, usize) = (0.0, std::ptr::null_mut(), 0);
    let (one, mut flag) = (1.0, 0);
    let statuses = unsafe {
        [
            ("fmi2DoStep", abi::do_step::<Twin>(c, H, H, 0)),
            ("fmi2GetReal", abi::get_real::<Twin>(c, &Y.vr, 1, &mut x)),
            ("fmi2SetReal", abi::set_real::<Twin>(c, &U.vr, 1, &one)),
            ("fmi2Reset", abi::reset::<Twin>(c)),
            ("fmi2GetFMUstate", abi::get_fmu_state::<Twin>(c, &mut st)),
            ("fmi2SerializedFMUstateSize", {
                abi::serialized_fmu_state_size::<Twin>(c, st, &mut size)
            }),
            ("fmi2GetBooleanStatus", {
                abi::get_boolean_status::<Twin>(c, fmi2Terminated, &mut flag)
            }),
            ("fmi2Terminate", abi::terminate::<Twin>(c)),
        ]
    };
    for (function, status) in statuses {
        assert_eq!(
            status, ERROR,
            "{function} of the twin took the lag's component"
        );
    }
    assert!(st.is_null(), "the twin made a state of the lag's component");
    unsafe { abi::free_instance::<Twin>(c) };
    let log = lag.env.take();
    assert!(
        log.is_empty(),
        "the twin logged through the lag's logger: {log:#?}"
    );
    // The lag's instance is unchanged and alive: it steps on with the reference results.
    let after: Vec<u64> = (1..4)
        .map(|k| lag.step::<Lag>(k as f64 * H, 1.0).to_bits())
        .collect();
    assert_eq!(after, expected[1..], "the lag's instance changed");
    unsafe {
        abi::free_instance::<Lag>(lag.c);
        abi::free_instance::<Lag>(reference.c);
    }
}

#[test]
fn a_pointer_that_is_not_a_component_is_refused() {
    // Zeroed, misaligned and arbitrary memory of a component's size: no header, no call.
    let zeros = [0u64; 64];
    let mut bytes = [0xa5u8; 520];
    let candidates: [Component; 3] = [
        zeros.as_ptr() as Component,
        bytes[1..].as_mut_ptr().cast(),
        bytes.as_mut_ptr().cast(),
    ];
    for c in candidates {
        unsafe {
            assert_eq!(abi::do_step::<Lag>(c, 0.0, H, 0), ERROR);
            assert_eq!(abi::terminate::<Lag>(c), ERROR);
            abi::free_instance::<Lag>(c);
        }
    }
    assert!(zeros.iter().all(|&w| w == 0) && bytes.iter().all(|&b| b == 0xa5));
}
