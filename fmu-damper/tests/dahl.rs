//! The viscous + Dahl model driven by a prescribed piston velocity.

use fmu_damper::DamperParams;
use fmu_damper::dahl::{advance_dahl, dahl_rate, force};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use srths_numerics::{SIM_STEP, rk4_step};
use std::f64::consts::PI;

const P: DamperParams = DamperParams::NOMINAL;

#[test]
fn constant_velocity_drives_w_to_its_sign_and_f_to_the_static_curve() {
    for v_d in [0.05, -0.05, 0.002, -0.1] {
        let s = f64::signum(v_d);
        for w0 in [0.0, -1.0, 0.5] {
            // Exact: w(t) = s + (w0 - s) exp(-z n) after n steps, z = rho |v_d| dt. RK4 on this
            // linear equation gives s + (w0 - s) R^n exactly, R = 1 - z + z^2/2 - z^3/6 + z^4/24,
            // so |error| <= n |R - e^-z| |w0 - s| (mean value theorem, R and e^-z in (0, 1)).
            let lambda = P.rho * v_d.abs();
            let z = lambda * SIM_STEP;
            let r = 1.0 - z + z * z / 2.0 - z.powi(3) / 6.0 + z.powi(4) / 24.0;
            let mut w = w0;
            let mut t = 0.0;
            let steps = (40.0 / z).ceil() as usize;
            for n in 1..=steps {
                w = advance_dahl(P.rho, w, |_| v_d, t, SIM_STEP);
                t += SIM_STEP;
                let rk4 = s + (w0 - s) * r.powi(n as i32);
                assert!(
                    (w - rk4).abs() < 1e-13,
                    "v_d {v_d} w0 {w0} n {n}: {w} vs {rk4}"
                );
                let exact = s + (w0 - s) * (-z * n as f64).exp();
                let bound = n as f64 * (r - (-z).exp()).abs() * (w0 - s).abs() + 1e-15;
                assert!(
                    (w - exact).abs() <= bound,
                    "v_d {v_d} w0 {w0} n {n}: {w} vs {exact}"
                );
            }
            assert!((w - s).abs() < 1e-12, "w = {w} after e^-40");
            for v in [0.0, 1.0, 2.25] {
                let f = force(&P, v_d, w, v);
                let f_static = (P.k_xa + P.k_xb * v) * v_d + (P.k_wa + P.k_wb * v) * s;
                assert!(
                    (f - f_static).abs() < 1e-9 * f_static.abs(),
                    "{f} vs {f_static}"
                );
            }
        }
    }
}

#[test]
fn w_stays_within_unit_bounds_under_random_prescribed_velocity() {
    // A new random velocity every step, up to 1 m/s (10 times the actuator's velocity limit),
    // lambda dt up to 1.17: RK4's amplification factor stays in (0, 1).
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut w = 0.0;
    let mut t = 0.0;
    let mut peak: f64 = 0.0;
    for _ in 0..100_000 {
        let v_d: f64 = rng.random_range(-1.0..1.0);
        w = advance_dahl(P.rho, w, |_| v_d, t, SIM_STEP);
        t += SIM_STEP;
        assert!(w.abs() <= 1.0, "|w| = {} > 1", w.abs());
        peak = peak.max(w.abs());
    }
    assert!(peak > 0.999, "the drive should saturate w, peak {peak}");
}

#[test]
fn dahl_rate_points_to_sign_of_velocity() {
    assert_eq!(dahl_rate(P.rho, 0.1, 1.0), 0.0);
    assert_eq!(dahl_rate(P.rho, -0.1, -1.0), 0.0);
    assert!(dahl_rate(P.rho, 0.1, 0.3) > 0.0);
    assert!(dahl_rate(P.rho, -0.1, 0.3) < 0.0);
    assert_eq!(dahl_rate(P.rho, 0.0, 0.3), 0.0);
}

/// Energy (J) the damper dissipates over one cycle of x = X sin(omega t) at fixed voltage v, in
/// steady state, integrated with RK4 on [w, t, E] with E' = f v_d.
fn dissipated_per_cycle(x_amp: f64, omega: f64, v: f64) -> f64 {
    // The start-up transient of w fades as exp(-rho * travel), 4 X of travel per cycle: settle
    // until it is below e^-40.
    let settle = (40.0 / (4.0 * P.rho * x_amp)).ceil() as usize + 1;
    let steps_per_cycle = 1024; // dt = 0.27 ms, about SIM_STEP
    let dt = 2.0 * PI / omega / steps_per_cycle as f64;
    let rate = |z: &Vector3<f64>| {
        let v_d = x_amp * omega * (omega * z[1]).cos();
        Vector3::new(
            dahl_rate(P.rho, v_d, z[0]),
            1.0,
            force(&P, v_d, z[0], v) * v_d,
        )
    };
    let mut z = Vector3::zeros();
    let mut start_energy = 0.0;
    for k in 0..(settle + 1) * steps_per_cycle {
        if k == settle * steps_per_cycle {
            start_energy = z[2];
        }
        z = rk4_step(rate, &z, dt);
        assert!(z[0].abs() <= 1.0);
    }
    z[2] - start_energy
}

/// Closed-form steady-state dissipation per cycle: viscous pi c omega X^2, plus the Dahl loop
/// 2 F (2 X - (1 + a)(1 - e^{-2 rho X}) / rho) with a = tanh(rho X), the turning-point value of w
/// (w obeys dw/dx = rho (1 - sign(v_d) w), rate independent).
fn dissipated_closed_form(x_amp: f64, omega: f64, v: f64) -> f64 {
    let c = P.k_xa + P.k_xb * v;
    let f_dahl = P.k_wa + P.k_wb * v;
    let a = (P.rho * x_amp).tanh();
    let branch = 2.0 * x_amp - (1.0 + a) * (1.0 - (-2.0 * P.rho * x_amp).exp()) / P.rho;
    PI * c * omega * x_amp * x_amp + 2.0 * f_dahl * branch
}

#[test]
fn hysteresis_loop_dissipates_energy_at_every_voltage() {
    // 2 mm at 3.6 Hz (45 mm/s peak piston velocity), and a small 0.1 mm stroke (rho X = 0.48)
    // where the Dahl loop is far from rectangular.
    let omega = 2.0 * PI * 3.6;
    for x_amp in [2e-3, 1e-4] {
        let mut previous = 0.0;
        for v in [0.0, 1.0, 2.25] {
            let e = dissipated_per_cycle(x_amp, omega, v);
            let exact = dissipated_closed_form(x_amp, omega, v);
            eprintln!(
                "X = {x_amp} m, 3.6 Hz, {v} V: {e:.6} J per cycle (closed form {exact:.6} J, rel. diff {:.1e})",
                (e - exact).abs() / exact
            );
            assert!(e > 0.0);
            assert!((e - exact).abs() < 1e-9 * exact, "{e} vs {exact}");
            // Bounded by the viscous loop plus a rectangular friction loop 4 F X.
            let viscous = PI * (P.k_xa + P.k_xb * v) * omega * x_amp * x_amp;
            assert!(e > viscous && e < viscous + 4.0 * (P.k_wa + P.k_wb * v) * x_amp);
            assert!(e > previous, "more voltage must dissipate more");
            previous = e;
        }
    }
}
