//! Time integration of the frame: RK4 against the exact held-input solution, fourth-order
//! convergence, energy decay, input signs, sub-stepping and state snapshots.

use fmu_structure::{Structure, StructureParams};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};
use srths_numerics::SIM_STEP;

type Matrix7 = SMatrix<f64, 7, 7>;

/// The augmented state matrix [[A, b], [0, 0]] of z' = A z + b for held inputs, built here from
/// M, K, C alone (independently of the crate's precomputed coefficients).
fn augmented_state_matrix(s: &Structure, a_g: f64, f: f64) -> Matrix7 {
    let m = s.matrices();
    let minv = m.mass.try_inverse().unwrap();
    let mut a = Matrix7::zeros();
    a.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&Matrix3::identity());
    a.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(-minv * m.stiffness));
    a.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(-minv * m.damping));
    let b = minv * (-m.mass * Vector3::repeat(a_g) - Vector3::new(f, 0.0, 0.0));
    a.fixed_view_mut::<3, 1>(3, 6).copy_from(&b);
    a
}

/// exp(A) by scaling, a 30-term Taylor series and squaring: an implementation independent of
/// nalgebra's Pade-based `exp`, used to verify it.
fn taylor_exp(a: &Matrix7) -> Matrix7 {
    let norm = a.abs().row_sum().max();
    let squarings = (norm.log2().ceil() + 4.0).max(0.0) as i32;
    let scaled = a / 2f64.powi(squarings);
    let mut term = Matrix7::identity();
    let mut sum = Matrix7::identity();
    for k in 1..=30 {
        term = term * scaled / k as f64;
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

/// Diagonal similarity scaling that balances the augmented state matrix: velocities divided by
/// the highest natural frequency, the unit input by its square. Exponentials of the unbalanced
/// matrix (entries from 1 to 3e4) lose digits; of the balanced one (entries up to a few hundred)
/// they do not.
fn balancing(s: &Structure) -> SVector<f64, 7> {
    let w = s.matrices().omega[2];
    SVector::<f64, 7>::from_column_slice(&[1.0, 1.0, 1.0, 1.0 / w, 1.0 / w, 1.0 / w, 1.0 / (w * w)])
}

/// The balanced matrix D A D^-1 and the balanced augmented initial state D [z0; 1].
fn balanced_problem(
    s: &Structure,
    z0: &Vector6<f64>,
    a_g: f64,
    f: f64,
) -> (Matrix7, SVector<f64, 7>, SVector<f64, 7>) {
    let d = balancing(s);
    let a = augmented_state_matrix(s, a_g, f);
    let ab = Matrix7::from_fn(|i, j| d[i] * a[(i, j)] / d[j]);
    let mut w = SVector::<f64, 7>::zeros();
    w.fixed_rows_mut::<6>(0).copy_from(z0);
    w[6] = 1.0;
    (ab, w.component_mul(&d), d)
}

/// The state after `t` seconds from `z0` with the inputs held, by a matrix exponential
/// (`exponential` is nalgebra's Pade `exp` or the independent Taylor series).
fn exponential_state(
    s: &Structure,
    z0: &Vector6<f64>,
    a_g: f64,
    f: f64,
    t: f64,
    exponential: impl Fn(&Matrix7) -> Matrix7,
) -> Vector6<f64> {
    let (ab, wb, d) = balanced_problem(s, z0, a_g, f);
    let w = (exponential(&(ab * t)) * wb).component_div(&d);
    w.fixed_rows::<6>(0).into_owned()
}

/// The exact state after `t` seconds from `z0` with the inputs held.
fn exact_state(s: &Structure, z0: &Vector6<f64>, a_g: f64, f: f64, t: f64) -> Vector6<f64> {
    exponential_state(s, z0, a_g, f, t, |m| m.exp())
}

/// Length of the RK4-against-exact runs (s): about 1, 4 and 9.5 periods of the three modes.
const RK4_TEST_DURATION: f64 = 0.25;

fn initial_state() -> Vector6<f64> {
    Vector6::new(1e-3, -0.5e-3, 2e-3, 0.05, 0.0, -0.08)
}

#[test]
fn matrix_exponential_is_verified_independently() {
    let s = Structure::new(&StructureParams::NOMINAL).unwrap();
    let z0 = initial_state();
    for t in [SIM_STEP, 0.01, RK4_TEST_DURATION] {
        let pade = exact_state(&s, &z0, 1.5, 800.0, t);
        let taylor = exponential_state(&s, &z0, 1.5, 800.0, t, taylor_exp);
        // Displacements and velocities have scales a frequency apart: compare each block
        // relative to its own size. 1e-11 is 0.1 % of the smallest RK4 error measured against
        // this reference below, so the reference is exact enough to show the RK4 order.
        for (block, name) in [(0, "displacement"), (3, "velocity")] {
            let p = pade.fixed_rows::<3>(block);
            let d = (p - taylor.fixed_rows::<3>(block)).amax() / p.amax();
            println!("t = {t} s: {name} relative difference {d:.2e}");
            assert!(
                d <= 1e-11,
                "t = {t}: Pade and Taylor {name}s differ by {d:e}"
            );
        }
    }
}

/// Max-norm error of the displacements (m) and velocities (m/s) after `t` seconds of RK4 steps
/// of `dt`, relative to the exact solution's norm.
fn rk4_error(params: &StructureParams, dt: f64, t: f64, a_g: f64, f: f64) -> f64 {
    let mut s = Structure::new(params).unwrap();
    let z0 = initial_state();
    s.set_state(z0);
    let n = (t / dt).round() as usize;
    for _ in 0..n {
        s.step(a_g, f, dt);
    }
    let exact = exact_state(&s, &z0, a_g, f, n as f64 * dt);
    let err = s.state() - exact;
    let rel = |e: f64, x: f64| e / x;
    let dx = err.fixed_rows::<3>(0).amax();
    let dv = err.fixed_rows::<3>(3).amax();
    rel(dx, exact.fixed_rows::<3>(0).amax()).max(rel(dv, exact.fixed_rows::<3>(3).amax()))
}

#[test]
fn rk4_matches_exact_solution_with_fourth_order_convergence() {
    // Constant ground acceleration and damper force; all three modes excited by the initial state.
    let (a_g, f, t) = (1.5, 800.0, RK4_TEST_DURATION);
    let p = StructureParams::NOMINAL;
    let dts = [SIM_STEP, SIM_STEP / 2.0, SIM_STEP / 4.0];
    let errors: Vec<f64> = dts.iter().map(|&dt| rk4_error(&p, dt, t, a_g, f)).collect();
    println!("relative errors at dt = 1/4096, 1/8192, 1/16384 s: {errors:?}");
    // At the simulation rate RK4 is accurate far beyond what the hybrid loop needs.
    assert!(errors[0] < 1e-5, "error at SIM_STEP {}", errors[0]);
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        println!("error ratio per halving: {ratio:.2}");
        assert!((ratio - 16.0).abs() < 1.5, "ratio {ratio} is not ~16");
    }
}

#[test]
fn rk4_is_accurate_at_the_stiffest_campaign_corner() {
    // The campaign's lognormals (CV 20 %, docs/model.md section 8) at their 3-sigma low quantile,
    // mean x exp(-sigma_ln^2 / 2 - 3 sigma_ln) = 0.541 mean: short columns and beams, light
    // floors, low damping give the highest frequencies RK4 sees at the simulation rate.
    let low = 0.541;
    let p = StructureParams {
        l_b: 0.762 * low,
        l_c: 0.635 * low,
        m: 1000.0 * low,
        zeta: 0.05 * low,
        ..StructureParams::NOMINAL
    };
    let omega_max = Structure::new(&p).unwrap().matrices().omega[2];
    println!(
        "highest frequency {omega_max:.1} rad/s, omega h = {:.3}",
        omega_max * SIM_STEP
    );
    let error = rk4_error(&p, SIM_STEP, RK4_TEST_DURATION, 1.5, 800.0);
    println!("relative error after {RK4_TEST_DURATION} s: {error:.2e}");
    assert!(error < 1e-3, "relative error {error}");
}

#[test]
fn free_vibration_energy_never_increases() {
    let mut s = Structure::new(&StructureParams::NOMINAL).unwrap();
    s.set_state(initial_state());
    let e0 = s.mechanical_energy();
    let mut previous = e0;
    let steps = (2.0 / SIM_STEP) as usize;
    for n in 0..steps {
        s.step(0.0, 0.0, SIM_STEP);
        let e = s.mechanical_energy();
        assert!(
            e <= previous,
            "energy rose at step {n}: {previous} -> {e} J"
        );
        previous = e;
    }
    // 2 s is 7 periods of the first mode: most of the energy is gone.
    assert!(previous < 0.05 * e0, "energy {previous} J of {e0} J left");
}

#[test]
fn inputs_act_with_the_equation_of_motion_signs() {
    let p = StructureParams::NOMINAL;
    let s = Structure::new(&p).unwrap();
    // At rest: x'' = -1 a_g - M^-1 e1 f.
    assert_eq!(s.accelerations(2.0, 0.0), [-2.0; 3]);
    assert_eq!(s.accelerations(0.0, 500.0), [-500.0 / p.m, 0.0, 0.0]);
    // A positive damper force pushes floor 1 towards negative displacement.
    let mut s = s;
    s.step(0.0, 500.0, 0.01);
    assert!(s.displacements()[0] < 0.0 && s.velocities()[0] < 0.0);
    // Away from rest: M x'' = -C x' - K x at zero input.
    s.set_state(initial_state());
    let m = s.matrices().clone();
    let z = initial_state();
    let x = z.fixed_rows::<3>(0);
    let v = z.fixed_rows::<3>(3);
    let expected = m.mass.try_inverse().unwrap() * (-m.damping * v - m.stiffness * x);
    let got = Vector3::from(s.accelerations(0.0, 0.0));
    assert!((got - expected).amax() <= 1e-12 * expected.amax());
}

#[test]
fn long_steps_are_split_into_equal_substeps() {
    let mut one = Structure::new(&StructureParams::NOMINAL).unwrap();
    one.set_state(initial_state());
    let mut many = one.clone();
    one.step(1.0, 100.0, 4.0 * SIM_STEP);
    for _ in 0..4 {
        many.step(1.0, 100.0, SIM_STEP);
    }
    assert_eq!(one.state(), many.state());
    // 1 ms is 4.096 simulation steps: 5 equal steps of 0.2 ms.
    let mut one_ms = Structure::new(&StructureParams::NOMINAL).unwrap();
    let mut fifths = one_ms.clone();
    one_ms.step(1.0, 100.0, 1e-3);
    for _ in 0..5 {
        fifths.step(1.0, 100.0, 1e-3 / 5.0);
    }
    assert_eq!(one_ms.state(), fifths.state());
}

#[test]
fn serialised_snapshot_resumes_bit_for_bit() {
    let mut s = Structure::new(&StructureParams::NOMINAL).unwrap();
    for n in 0..100 {
        s.step((n as f64 * 0.1).sin(), 50.0, SIM_STEP);
    }
    // A binary snapshot (as an FMU state would be stored) restores every bit.
    let bytes = postcard::to_allocvec(&s).unwrap();
    let mut restored: Structure = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(restored, s);
    for _ in 0..100 {
        s.step(0.7, -20.0, SIM_STEP);
        restored.step(0.7, -20.0, SIM_STEP);
    }
    assert_eq!(restored.state(), s.state());
}
