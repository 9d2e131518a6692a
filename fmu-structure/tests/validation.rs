//! Invalid parameters give an error naming the parameter, never a panic.

use fmu_structure::{FrameMatrices, Structure, StructureParams};

#[test]
fn nominal_is_valid_and_default() {
    assert_eq!(StructureParams::default(), StructureParams::NOMINAL);
    assert!(StructureParams::NOMINAL.validate().is_ok());
}

#[test]
fn bad_parameters_are_rejected_by_name() {
    type Setter = fn(&mut StructureParams, f64);
    let fields: [(&str, Setter); 7] = [
        ("l_b", |p, v| p.l_b = v),
        ("l_c", |p, v| p.l_c = v),
        ("m", |p, v| p.m = v),
        ("zeta", |p, v| p.zeta = v),
        ("e", |p, v| p.e = v),
        ("i_c", |p, v| p.i_c = v),
        ("i_b", |p, v| p.i_b = v),
    ];
    for (name, set) in fields {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let mut p = StructureParams::NOMINAL;
            set(&mut p, bad);
            let prefix = format!("structure parameter {name} ");
            for err in [
                p.validate().unwrap_err(),
                FrameMatrices::new(&p).unwrap_err(),
                Structure::new(&p).unwrap_err(),
            ] {
                assert!(
                    err.starts_with(&prefix),
                    "{name} = {bad}: message {err:?} does not name the parameter"
                );
            }
        }
    }
}

#[test]
fn bad_step_inputs_are_rejected() {
    let mut s = Structure::new(&StructureParams::NOMINAL).unwrap();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(s.checked_step(0.0, 0.0, h).unwrap_err().contains("step h"));
    }
    assert!(
        s.checked_step(f64::NAN, 0.0, 1e-3)
            .unwrap_err()
            .contains("a_g")
    );
    assert!(
        s.checked_step(0.0, f64::INFINITY, 1e-3)
            .unwrap_err()
            .contains("force f")
    );
    assert_eq!(s.state(), nalgebra::Vector6::zeros());
    assert!(s.checked_step(1.0, 10.0, 1e-3).is_ok());
}
