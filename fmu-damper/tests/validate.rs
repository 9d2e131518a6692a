//! Bad parameters are rejected with a message naming the parameter; bad step arguments too.

use fmu_damper::{Damper, DamperParams};
use srths_numerics::SIM_STEP;

fn rejects(p: DamperParams, name: &str) {
    let err = p.validate().expect_err(name);
    assert!(err.contains(name), "error {err:?} does not name {name}");
    let err = Damper::new(&p).expect_err(name);
    assert!(err.contains(name), "error {err:?} does not name {name}");
}

#[test]
fn invalid_parameters_are_named() {
    let n = DamperParams::NOMINAL;
    rejects(DamperParams { rho: -1.0, ..n }, "rho");
    rejects(DamperParams { k_xa: -1.0, ..n }, "k_xa");
    rejects(DamperParams { k_xb: -1e-9, ..n }, "k_xb");
    rejects(DamperParams { k_wa: -60.0, ..n }, "k_wa");
    rejects(DamperParams { k_wb: -1.0, ..n }, "k_wb");
    rejects(
        DamperParams {
            sigma_f: -2.18,
            ..n
        },
        "sigma_f",
    );
    rejects(DamperParams { v_min: -0.5, ..n }, "v_min");
    rejects(
        DamperParams {
            v_min: 2.0,
            v_max: 1.0,
            ..n
        },
        "v_max",
    );
    for (name, value) in [("k_xa", f64::NAN), ("rho", f64::INFINITY)] {
        let mut p = n;
        match name {
            "k_xa" => p.k_xa = value,
            _ => p.rho = value,
        }
        rejects(p, name);
    }
    rejects(
        DamperParams {
            sigma_f: f64::NEG_INFINITY,
            ..n
        },
        "sigma_f",
    );
    rejects(
        DamperParams {
            v_max: f64::NAN,
            ..n
        },
        "v_max",
    );
    for (coef, value) in [("b0", 0.0), ("a1", -267.0), ("a0", f64::NAN)] {
        let mut p = n;
        match coef {
            "b0" => p.actuator.b0 = value,
            "a1" => p.actuator.a1 = value,
            _ => p.actuator.a0 = value,
        }
        rejects(p, coef);
    }
}

#[test]
fn boundary_values_are_accepted() {
    let n = DamperParams::NOMINAL;
    let edge = DamperParams {
        rho: 0.0,
        k_xa: 0.0,
        k_xb: 0.0,
        k_wa: 0.0,
        k_wb: 0.0,
        sigma_f: 0.0,
        v_min: 1.0,
        v_max: 1.0,
        ..n
    };
    assert_eq!(edge.validate(), Ok(()));
}

#[test]
fn bad_step_arguments_leave_the_state_unchanged() {
    let mut d = Damper::new(&DamperParams::NOMINAL).unwrap();
    for _ in 0..10 {
        d.step(1e-3, SIM_STEP).unwrap();
    }
    let before = d.clone();
    for h in [0.0, -SIM_STEP, f64::NAN, f64::INFINITY] {
        let err = d.step(1e-3, h).expect_err("bad h");
        assert!(err.contains("step h"), "{err}");
    }
    for u in [f64::NAN, f64::INFINITY] {
        let err = d.step(u, SIM_STEP).expect_err("bad u");
        assert!(err.contains("command u"), "{err}");
    }
    assert_eq!(d, before);
}
