//! The actuator against its closed-form responses.

use fmu_damper::actuator::{Actuator, ActuatorModel};
use fmu_damper::{Damper, DamperParams};
use nalgebra::{Complex, Matrix3, Vector3};
use srths_numerics::SIM_STEP;

const PAPER: ActuatorModel = ActuatorModel::PAPER;

/// The two real poles (rad/s), computed from a1 and a0 (not taken from the model's `poles`).
fn real_poles(m: &ActuatorModel) -> (f64, f64) {
    let disc = (m.a1 * m.a1 - 4.0 * m.a0).sqrt();
    ((-m.a1 + disc) / 2.0, (-m.a1 - disc) / 2.0)
}

#[test]
fn poles_are_real_near_minus_12_and_minus_255() {
    let (p1, p2) = real_poles(&PAPER);
    assert!(
        (p1 + 12.0).abs() < 1e-12 && (p2 + 255.0).abs() < 1e-12,
        "{p1} {p2}"
    );
    let [s1, s2] = PAPER.poles();
    assert_eq!(s1.im, 0.0);
    assert_eq!(s2.im, 0.0);
    assert!((s1.re - p1).abs() < 1e-12 && (s2.re - p2).abs() < 1e-12);
}

/// Closed-form unit-step response of b0 / ((s - p1)(s - p2)): displacement and velocity.
fn step_response(m: &ActuatorModel, t: f64) -> (f64, f64) {
    let (p1, p2) = real_poles(m);
    let g = m.b0 / m.a0;
    let (e1, e2) = ((p1 * t).exp(), (p2 * t).exp());
    let x = g * (1.0 + (p2 * e1 - p1 * e2) / (p1 - p2));
    let v = g * p1 * p2 * (e1 - e2) / (p1 - p2);
    (x, v)
}

#[test]
fn step_response_matches_the_two_real_poles() {
    // dt = SIM_STEP / 8: RK4's global error on the fast mode is about
    // (255 dt)^4 / (120 e) * 0.05 ~ 1e-14 here (2e-9 at SIM_STEP itself), far below 1e-9.
    let dt = SIM_STEP / 8.0;
    let mut act = Actuator::new(PAPER);
    let mut worst: f64 = 0.0;
    for k in 1..=(8 * 4096) {
        act.step(1.0, dt);
        let (x, v) = step_response(&PAPER, k as f64 * dt);
        worst = worst.max((act.displacement() - x).abs());
        // The velocity error, divided by the fast pole's rate, in displacement units.
        worst = worst.max((act.velocity() - v).abs() / 255.0);
    }
    eprintln!("max step-response error at dt = SIM_STEP / 8: {worst:e} m per m of command");
    assert!(worst < 1e-9, "max step-response error {worst:e}");
}

#[test]
fn unit_dc_gain() {
    assert_eq!(PAPER.dc_gain(), 1.0);
    assert_eq!(PAPER.frequency_response(0.0), Complex::new(1.0, 0.0));
    // After 4 s the slow mode has decayed by e^-48: the piston sits at the command.
    let mut act = Actuator::new(PAPER);
    for _ in 0..(4 * 4096) {
        act.step(0.01, SIM_STEP);
    }
    assert!(
        (act.displacement() - 0.01).abs() < 1e-15,
        "{}",
        act.displacement()
    );
    assert!(act.velocity().abs() < 1e-14, "{}", act.velocity());
}

/// Least-squares fit of y = a sin(w t) + b cos(w t) + c; returns a + j b, the complex amplitude.
fn fit_sine(samples: &[(f64, f64)], omega: f64) -> Complex<f64> {
    let mut ata = Matrix3::zeros();
    let mut aty = Vector3::zeros();
    for &(t, y) in samples {
        let row = Vector3::new((omega * t).sin(), (omega * t).cos(), 1.0);
        ata += row * row.transpose();
        aty += row * y;
    }
    let coef = ata.lu().solve(&aty).expect("regular normal equations");
    Complex::new(coef[0], coef[1])
}

#[test]
fn gain_and_phase_at_3_6_hz_match_g_of_j_omega() {
    let omega = 2.0 * std::f64::consts::PI * 3.6;
    let g = PAPER.frequency_response(omega);
    assert!((g.norm() - 0.4668).abs() < 1e-4, "|G| = {}", g.norm());
    // Command u = sin(w t_k) held over each step h: the zero-order hold multiplies the fundamental
    // by sinc(w h / 2) e^{-j w h / 2}. With h = SIM_STEP / 16 the remaining effects (aliased
    // images through G, RK4 error, the slow transient after 2.5 s: e^-30) are below 1e-10.
    let h = SIM_STEP / 16.0;
    let hold = {
        let x = 0.5 * omega * h;
        Complex::from_polar(x.sin() / x, -x)
    };
    let settle = (2.5 / h).round() as usize;
    let periods = 2.0;
    let fit_len = (periods * 2.0 * std::f64::consts::PI / omega / h).round() as usize;
    let mut act = Actuator::new(PAPER);
    let mut samples = Vec::with_capacity(fit_len);
    for k in 0..settle + fit_len {
        act.step((omega * k as f64 * h).sin(), h);
        if k >= settle {
            samples.push(((k + 1) as f64 * h, act.displacement()));
        }
    }
    let measured = fit_sine(&samples, omega);
    let expected = g * hold;
    let err = (measured - expected).norm() / expected.norm();
    assert!(err < 1e-8, "relative error {err:e}");
    eprintln!(
        "G(j 2 pi 3.6) = {:.6} at {:.4} deg; simulated {:.6} at {:.4} deg (hold {:.4} deg)",
        g.norm(),
        g.arg().to_degrees(),
        measured.norm(),
        measured.arg().to_degrees(),
        hold.arg().to_degrees()
    );
}

#[test]
fn damper_piston_follows_the_standalone_actuator_bit_for_bit() {
    let mut act = Actuator::new(PAPER);
    let mut damper = Damper::new(&DamperParams::NOMINAL).unwrap();
    for k in 0..4096 {
        let u = 3e-3 * (0.02 * k as f64).sin();
        act.step(u, SIM_STEP);
        damper.step(u, SIM_STEP).unwrap();
        assert_eq!(damper.displacement(), act.displacement());
        assert_eq!(damper.velocity(), act.velocity());
    }
}
