//! The frame matrices at nominal parameters against the paper and the 12x12 sanity checks
//! (docs/model.md section 2).

use fmu_structure::frame::{FULL_DOFS, full_stiffness, rotation_dof, translation_dof};
use fmu_structure::{FrameMatrices, StructureParams};
use nalgebra::Matrix3;

/// Asserts that every entry of `actual / scale` rounds to the printed 3-decimal value, i.e. lies
/// within half a unit of the last printed digit.
fn assert_printed(name: &str, actual: &Matrix3<f64>, scale: f64, printed: [[f64; 3]; 3]) {
    for i in 0..3 {
        for j in 0..3 {
            let a = actual[(i, j)] / scale;
            let p = printed[i][j];
            assert!(
                (a - p).abs() <= 0.0005,
                "{name}[{i}][{j}] = {a:.5} (x{scale:e}) does not round to the paper's {p}"
            );
        }
    }
}

#[test]
fn nominal_stiffness_matches_paper() {
    let m = FrameMatrices::new(&StructureParams::NOMINAL).unwrap();
    println!("K / 1e7 = {:.5}", m.stiffness / 1e7);
    assert_printed(
        "K",
        &m.stiffness,
        1e7,
        [
            [2.605, -2.313, 0.594],
            [-2.313, 3.256, -1.442],
            [0.594, -1.442, 0.927],
        ],
    );
}

#[test]
fn nominal_damping_matches_paper() {
    let m = FrameMatrices::new(&StructureParams::NOMINAL).unwrap();
    println!("C / 1e4 = {:.5}", m.damping / 1e4);
    assert_printed(
        "C",
        &m.damping,
        1e4,
        [
            [1.408, -0.787, 0.044],
            [-0.787, 1.494, -0.635],
            [0.044, -0.635, 0.722],
        ],
    );
}

#[test]
fn nominal_frequencies_match_paper() {
    let m = FrameMatrices::new(&StructureParams::NOMINAL).unwrap();
    println!("omega = {:.4} rad/s", m.omega);
    for (i, expected) in [22.70, 100.51, 239.30].into_iter().enumerate() {
        assert!(
            (m.omega[i] - expected).abs() <= 0.01,
            "omega[{i}] = {} rad/s, paper {expected}",
            m.omega[i]
        );
    }
}

#[test]
fn full_stiffness_diagonal_sanity() {
    let p = StructureParams::NOMINAL;
    let k = full_stiffness(&p).unwrap();
    let eic = p.e * p.i_c;
    let eib = p.e * p.i_b;
    let (h, l) = (p.l_c, p.l_b);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    for (floor, factor) in [(1, 45.0), (2, 72.0), (3, 36.0)] {
        let i = translation_dof(floor);
        assert!(
            close(k[(i, i)], factor * eic / h.powi(3)),
            "lateral {floor}"
        );
    }
    for (floor, column_factor) in [(1, 7.0), (2, 8.0), (3, 4.0)] {
        for (line, beam_factor) in [(0, 4.0), (1, 8.0), (2, 4.0)] {
            let i = rotation_dof(floor, line);
            let expected = column_factor * eic / h + beam_factor * eib / l;
            assert!(
                close(k[(i, i)], expected),
                "rotation floor {floor} line {line}"
            );
        }
    }
    // Symmetric, and every DOF is indexed once.
    assert_eq!(k, k.transpose());
    let mut seen = [false; FULL_DOFS];
    for floor in 1..=3 {
        seen[translation_dof(floor)] = true;
        for line in 0..3 {
            seen[rotation_dof(floor, line)] = true;
        }
    }
    assert!(seen.iter().all(|&s| s));
}

#[test]
fn modes_are_mass_normalised_and_damping_is_classical() {
    // Off-nominal parameters too: the identities hold for any valid frame.
    let other = StructureParams {
        l_b: 0.9,
        l_c: 0.5,
        m: 1300.0,
        zeta: 0.02,
        ..StructureParams::NOMINAL
    };
    for p in [StructureParams::NOMINAL, other] {
        let m = FrameMatrices::new(&p).unwrap();
        let phi = m.modes;
        let generalised_mass = phi.transpose() * m.mass * phi;
        let generalised_stiffness = phi.transpose() * m.stiffness * phi;
        let generalised_damping = phi.transpose() * m.damping * phi;
        assert!(m.omega[0] < m.omega[1] && m.omega[1] < m.omega[2]);
        for i in 0..3 {
            assert!((generalised_mass[(i, i)] - 1.0).abs() < 1e-12);
            let w2 = m.omega[i].powi(2);
            assert!((generalised_stiffness[(i, i)] - w2).abs() < 1e-12 * w2);
            let zeta_i = generalised_damping[(i, i)] / (2.0 * m.omega[i]);
            assert!(
                (zeta_i - p.zeta).abs() <= 1e-12 * p.zeta,
                "mode {i}: damping ratio {zeta_i}, expected {}",
                p.zeta
            );
            for j in 0..3 {
                if i != j {
                    assert!(generalised_mass[(i, j)].abs() < 1e-12);
                    assert!(generalised_stiffness[(i, j)].abs() < 1e-9 * m.omega[2].powi(2));
                    assert!(
                        generalised_damping[(i, j)].abs() < 1e-12 * generalised_damping[(2, 2)],
                        "modal damping ({i},{j}) = {}",
                        generalised_damping[(i, j)]
                    );
                }
            }
        }
    }
}
