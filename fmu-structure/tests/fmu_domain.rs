//! Issue 12, item 9, for the structure FMU model through the layer's `Instance` (the code
//! behind the C ABI): parameters outside their physical range are refused when set, and a run
//! driven out of the model's domain enters the Error state with a message naming the quantity
//! instead of returning NaN or infinity with fmi2OK.

use fmu_structure::fmu::{A, A_G, F, M, StructureFmu};
use srths_fmi::{Instance, Phase, guid};

const H: f64 = 1.0 / 4096.0;

fn structure() -> Instance<StructureFmu> {
    let mut i = Instance::new("s", &guid::<StructureFmu>(), true, false).unwrap();
    i.enter_initialization_mode().unwrap();
    i
}

#[test]
fn an_absurd_mass_is_refused_when_set() {
    let mut i = structure();
    for m in [1e300, 1e9, 0.5, 0.0] {
        let e = i.set_real(&[M.vr], &[m]).unwrap_err();
        assert!(
            e.message.contains("'m'") && e.message.contains("outside [1, 100000000]"),
            "{}",
            e.message
        );
    }
    i.set_real(&[M.vr], &[1e8]).unwrap();
    i.exit_initialization_mode().unwrap();
}

#[test]
fn an_infinite_acceleration_output_is_an_error_naming_it() {
    let mut i = structure();
    i.exit_initialization_mode().unwrap();
    // Both finite, so both accepted; a[1] = -a_g - f/m overflows.
    i.set_real(&[A_G.vr, F.vr], &[-f64::MAX, -f64::MAX])
        .unwrap();
    let mut a = [0.0; 1];
    let e = i.get_real(&[A[0].vr], &mut a).unwrap_err();
    assert!(
        e.message.contains("'a[1]'") && e.message.contains("not a finite number"),
        "{}",
        e.message
    );
    assert_eq!(i.phase(), Phase::Error);
    // Every later read fails the same way: no NaN or infinity with fmi2OK.
    assert!(i.get_real(&[A[0].vr], &mut a).is_err());
}

#[test]
fn a_state_driven_to_infinity_is_an_error_naming_it() {
    let mut i = structure();
    i.exit_initialization_mode().unwrap();
    i.set_real(&[A_G.vr], &[f64::MAX]).unwrap();
    let mut t = 0.0;
    let e = loop {
        match i.do_step(t, H) {
            Ok(()) => t += H,
            Err(e) => break e,
        }
        assert!(
            t < 1.0,
            "the state stayed finite for 1 s under a_g = f64::MAX"
        );
    };
    assert!(
        e.message.contains("the structure's state") && e.message.contains("not finite"),
        "{}",
        e.message
    );
    assert!(
        ["x[1]", "x[2]", "x[3]", "v[1]", "v[2]", "v[3]"]
            .iter()
            .any(|n| e.message.contains(n)),
        "{}",
        e.message
    );
    assert_eq!(i.phase(), Phase::Error);
}
