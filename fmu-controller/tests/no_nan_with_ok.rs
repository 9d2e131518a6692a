//! Issue 12, item 9: no call of any srths FMU model returns a NaN or an infinity with fmi2OK,
//! whatever the parameters (random vectors inside, on and outside the declared ranges) and the
//! inputs (physical magnitudes and absurd finite ones). Before the fix, 109 of 1500 random
//! structure vectors and 877 of 1500 damper vectors (`actuator.a1 = 1e300`, `m = 1e300`) gave
//! non-finite outputs with fmi2OK.
//!
//! The three models run through the layer's `Instance` (the code behind the C ABI): a set
//! outside a declared range must be refused, an initialisation or a step may fail (then the
//! instance is in the Error state), but every value read with fmi2OK must be finite.

use fmu_controller::fmu::ControllerFmu;
use fmu_damper::fmu::DamperFmu;
use fmu_structure::fmu::StructureFmu;
use proptest::prelude::*;
use srths_fmi::{Causality, Instance, Kind, Model, Phase, guid};

/// Communication steps per case (1/4096 s each, the hybrid loop's step).
const STEPS: usize = 24;
const H: f64 = 1.0 / 4096.0;

/// A parameter value: one of `Real`, `Integer`, `Boolean` by the variable's kind.
#[derive(Clone, Copy, Debug)]
enum P {
    R(f64),
    I(i32),
    B(bool),
}

/// Values inside [lo, hi] (log-uniform for a positive range), its bounds, and values outside.
fn real_value(lo: f64, hi: f64) -> BoxedStrategy<f64> {
    let inside = (0.0..=1.0f64).prop_map(move |u| {
        if lo > 0.0 {
            (lo.ln() + u * (hi.ln() - lo.ln())).exp().clamp(lo, hi)
        } else {
            lo + u * (hi - lo)
        }
    });
    let outside = prop_oneof![
        any::<f64>(),
        Just(1e300),
        Just(-1e300),
        Just(f64::MAX),
        Just(f64::from_bits(1)),
        Just(0.0),
        (1.0..1e6f64).prop_map(move |k| hi * k),
        (1.0..1e6f64).prop_map(move |k| lo / k),
    ];
    prop_oneof![6 => inside, 1 => Just(lo), 1 => Just(hi), 3 => outside].boxed()
}

/// One strategy per parameter of `M`, in table order.
fn parameters<M: Model>() -> Vec<BoxedStrategy<P>> {
    M::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| {
            let (lo, hi) = v.range.interval();
            match v.kind {
                Kind::Real(_) => real_value(lo, hi).prop_map(P::R).boxed(),
                Kind::Integer(_) => {
                    let (lo, hi) = (
                        lo.max(i32::MIN as f64) as i32,
                        hi.min(i32::MAX as f64) as i32,
                    );
                    prop_oneof![4 => lo..=hi, 1 => any::<i32>()]
                        .prop_map(P::I)
                        .boxed()
                }
                Kind::Boolean(_) => any::<bool>().prop_map(P::B).boxed(),
                Kind::String(_) => unreachable!("no String parameters"),
            }
        })
        .collect()
}

/// An input value: mostly physical magnitudes (1e-6 to 1e3 in SI), sometimes any finite value.
fn input_value() -> BoxedStrategy<f64> {
    prop_oneof![
        8 => (-1.0..1.0f64, -6..=3i32).prop_map(|(x, e)| x * 10f64.powi(e)),
        1 => any::<f64>().prop_filter("finite", |x| x.is_finite()),
        1 => prop_oneof![Just(1e300), Just(-1e300), Just(f64::MAX)],
    ]
    .boxed()
}

/// Reads every Real the model computes; with fmi2OK all must be finite.
fn check_reals<M: Model>(inst: &mut Instance<M>, when: &str) -> Result<(), TestCaseError> {
    let vrs: Vec<u32> = M::VARIABLES
        .iter()
        .filter(|v| matches!(v.kind, Kind::Real(_)))
        .map(|v| v.vr)
        .collect();
    let mut out = vec![0.0; vrs.len()];
    match inst.get_real(&vrs, &mut out) {
        Ok(()) => {
            for (v, x) in vrs.iter().zip(&out) {
                prop_assert!(
                    x.is_finite(),
                    "{}: '{}' = {x} with fmi2OK {when}",
                    M::INFO.model_name,
                    M::VARIABLES[*v as usize].name
                );
            }
        }
        Err(e) => prop_assert_eq!(inst.phase(), Phase::Error, "{}", e.message),
    }
    Ok(())
}

/// One case: set the parameters (a value outside its range must be refused), initialise, run
/// STEPS steps with the given inputs; every value read with fmi2OK is finite.
fn run<M: Model>(params: &[P], inputs: &[Vec<f64>]) -> Result<(), TestCaseError> {
    let mut inst = Instance::<M>::new("p", &guid::<M>(), true, false).expect("instantiate");
    inst.enter_initialization_mode().expect("enter");
    let vars = M::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter);
    for (v, &p) in vars.zip(params) {
        let (lo, hi) = v.range.interval();
        let (set, inside) = match p {
            P::R(x) => (inst.set_real(&[v.vr], &[x]), lo <= x && x <= hi),
            P::I(i) => (
                inst.set_integer(&[v.vr], &[i]),
                lo <= i as f64 && i as f64 <= hi,
            ),
            P::B(b) => (inst.set_boolean(&[v.vr], &[b]), true),
        };
        prop_assert_eq!(set.is_ok(), inside, "{} = {:?}", v.name, p);
    }
    if inst.exit_initialization_mode().is_err() {
        return Ok(());
    }
    check_reals(&mut inst, "after initialisation")?;
    let input_vrs: Vec<u32> = M::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .map(|v| v.vr)
        .collect();
    for (k, u) in inputs.iter().enumerate() {
        if inst.phase() != Phase::StepComplete {
            break;
        }
        inst.set_real(&input_vrs, &u[..input_vrs.len()])
            .expect("finite inputs are accepted");
        check_reals(&mut inst, &format!("after setting the inputs at step {k}"))?;
        if inst.do_step(k as f64 * H, H).is_err() {
            prop_assert_eq!(inst.phase(), Phase::Error);
        }
        check_reals(&mut inst, &format!("after step {k}"))?;
    }
    Ok(())
}

/// The inputs of STEPS steps (two values per step: the most inputs a model has).
fn inputs() -> impl Strategy<Value = Vec<Vec<f64>>> {
    proptest::collection::vec(proptest::collection::vec(input_value(), 2), STEPS)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn structure_never_returns_nan_with_ok(p in parameters::<StructureFmu>(), u in inputs()) {
        run::<StructureFmu>(&p, &u)?;
    }

    #[test]
    fn damper_never_returns_nan_with_ok(p in parameters::<DamperFmu>(), u in inputs()) {
        run::<DamperFmu>(&p, &u)?;
    }
}

proptest! {
    // The controller's design (Riccati equation, the condensed QP) costs up to a few
    // milliseconds at the largest horizon: fewer cases.
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn controller_never_returns_nan_with_ok(p in parameters::<ControllerFmu>(), u in inputs()) {
        run::<ControllerFmu>(&p, &u)?;
    }
}
