//! Issue 12, item 9, for the damper FMU model through the layer's `Instance` (the code behind
//! the C ABI): parameters outside their physical range are refused when set, and a run driven
//! out of the model's domain enters the Error state with a message naming the quantity instead
//! of returning NaN or infinity with fmi2OK.

use fmu_damper::fmu::{A0, A1, B0, DamperFmu, F, RHO, U, V_M, W, X_M};
use srths_fmi::{Instance, Phase, guid};

const H: f64 = 1.0 / 4096.0;

fn damper() -> Instance<DamperFmu> {
    let mut i = Instance::new("d", &guid::<DamperFmu>(), true, false).unwrap();
    i.enter_initialization_mode().unwrap();
    i
}

#[test]
fn an_absurd_actuator_coefficient_is_refused_when_set() {
    let mut i = damper();
    for a1 in [1e300, 1e5, 0.0, -267.0] {
        let e = i.set_real(&[A1.vr], &[a1]).unwrap_err();
        assert!(
            e.message.contains("'actuator.a1'") && e.message.contains("outside [0.001, 10000]"),
            "{}",
            e.message
        );
    }
    // The largest coefficients in range still integrate stably (|s| h <= 2.44 < 2.6).
    i.set_real(&[A1.vr, A0.vr, B0.vr], &[1e4, 1e8, 1e8])
        .unwrap();
    i.exit_initialization_mode().unwrap();
    i.set_real(&[U.vr], &[1e-3]).unwrap();
    let mut x = [0.0; 4];
    for k in 0..4096 {
        i.do_step(k as f64 * H, H).unwrap();
    }
    i.get_real(&[X_M.vr, V_M.vr, F.vr, W.vr], &mut x).unwrap();
    assert!(x.iter().all(|x| x.is_finite()), "{x:?}");
    // Unit DC gain (b0 = a0): the piston settles on the command.
    assert!((x[0] - 1e-3).abs() < 1e-9, "x_m = {}", x[0]);
}

#[test]
fn a_state_driven_out_of_its_domain_is_an_error_naming_it() {
    let mut i = damper();
    // In range, but a DC gain of 1e11 and the stiffest Dahl state: an absurd but legal damper.
    i.set_real(&[B0.vr, A0.vr, RHO.vr], &[1e8, 1e-3, 1e7])
        .unwrap();
    i.exit_initialization_mode().unwrap();
    i.set_real(&[U.vr], &[1e300]).unwrap();
    let mut x = [0.0; 4];
    let mut t = 0.0;
    let e = loop {
        if let Err(e) = i.do_step(t, H) {
            break e;
        }
        t += H;
        if let Err(e) = i.get_real(&[X_M.vr, V_M.vr, F.vr, W.vr], &mut x) {
            break e;
        }
        assert!(
            x.iter().all(|x| x.is_finite()),
            "{x:?} with fmi2OK at t = {t} s"
        );
        assert!(t < 1.0, "stayed finite for 1 s");
    };
    assert!(e.message.contains("not finite"), "{}", e.message);
    assert!(
        ["x_m", "v_m", "'f'", "f_measured", "w"]
            .iter()
            .any(|n| e.message.contains(n)),
        "{}",
        e.message
    );
    assert_eq!(i.phase(), Phase::Error);
}
