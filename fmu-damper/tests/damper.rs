//! The full substructure: actuator-driven Dahl state, bang-bang voltage, force outputs.

use fmu_damper::voltage::bang_bang;
use fmu_damper::{Damper, DamperParams};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use srths_numerics::SIM_STEP;
use std::f64::consts::PI;

const P: DamperParams = DamperParams::NOMINAL;

#[test]
fn bang_bang_gives_v_max_exactly_when_moving_away_from_centre() {
    let (lo, hi) = (P.v_min, P.v_max);
    for x in [-2e-3, -1e-300, -0.0, 0.0, 1e-300, 2e-3] {
        for v in [-0.05, -1e-300, -0.0, 0.0, 1e-300, 0.05] {
            let away = (x > 0.0 && v > 0.0) || (x < 0.0 && v < 0.0);
            let expected = if away { hi } else { lo };
            assert_eq!(bang_bang(x, v, lo, hi), expected, "x {x} v {v}");
        }
    }
    assert_eq!(bang_bang(f64::NAN, 1.0, lo, hi), lo);
}

#[test]
fn initial_state_is_at_rest_at_v_min() {
    let d = Damper::new(&P).unwrap();
    assert_eq!(
        (d.displacement(), d.velocity(), d.dahl_state()),
        (0.0, 0.0, 0.0)
    );
    assert_eq!(d.voltage(), P.v_min);
    assert_eq!(d.force(), 0.0);
    assert_eq!(d.measured_force(), d.noise_sample());
    assert!(
        d.noise_sample() != 0.0,
        "t = 0 already carries a noise sample"
    );
}

#[test]
fn voltage_is_the_rule_at_the_start_of_the_last_internal_step() {
    let mut d = Damper::new(&P).unwrap();
    let mut switches = 0;
    for k in 0..8192 {
        let before = d.clone();
        let u = 2e-3 * (2.0 * PI * 3.6 * k as f64 * SIM_STEP).sin();
        d.step(u, SIM_STEP).unwrap();
        let rule = bang_bang(before.displacement(), before.velocity(), P.v_min, P.v_max);
        assert_eq!(d.voltage(), rule);
        // The reported force uses that held voltage.
        let f = (P.k_xa + P.k_xb * rule) * d.velocity() + (P.k_wa + P.k_wb * rule) * d.dahl_state();
        assert_eq!(d.force(), f);
        if d.voltage() != before.voltage() {
            switches += 1;
        }
    }
    // Two seconds of a 3.6 Hz motion: four switches per cycle.
    assert!((26..=30).contains(&switches), "{switches} switches");
}

#[test]
fn long_communication_steps_are_split_into_sim_steps() {
    // One step of 4 SIM_STEP is four internal steps of exactly SIM_STEP: same state and voltage
    // as four communication steps of SIM_STEP (only the number of noise draws differs).
    let mut one = Damper::new(&P).unwrap();
    let mut four = Damper::new(&P).unwrap();
    for k in 0..2000 {
        let u = 3e-3 * (0.01 * k as f64).sin();
        one.step(u, 4.0 * SIM_STEP).unwrap();
        for _ in 0..4 {
            four.step(u, SIM_STEP).unwrap();
        }
        assert_eq!(one.displacement(), four.displacement());
        assert_eq!(one.velocity(), four.velocity());
        assert_eq!(one.dahl_state(), four.dahl_state());
        assert_eq!(one.voltage(), four.voltage());
        assert_eq!(one.force(), four.force());
    }
}

#[test]
fn constant_piston_velocity_through_the_full_model() {
    // A ramp command u = c t: after the actuator transient (slow pole 12 rad/s, 3 s: e^-36) the
    // piston moves at c, away from the centre, so V = V_max and w -> sign(c). The held command
    // is a staircase; its ripple reaches the velocity attenuated to about c h a0 / (2 omega_s)
    // = 1.5e-5 c (omega_s = 2 pi 4096 rad/s), hence the 1e-4 tolerance on the velocity.
    for c in [0.05, -0.05] {
        let mut d = Damper::new(&P).unwrap();
        let steps = 3 * 4096;
        for k in 0..steps {
            d.step(c * (k as f64 + 0.5) * SIM_STEP, SIM_STEP).unwrap();
        }
        let v_d = d.velocity();
        assert!((v_d - c).abs() < 1e-4 * c.abs(), "v_d {v_d} vs {c}");
        assert!(
            (d.dahl_state() - c.signum()).abs() < 1e-12,
            "w {}",
            d.dahl_state()
        );
        assert_eq!(d.voltage(), P.v_max);
        let (cv, fw) = (P.k_xa + P.k_xb * P.v_max, P.k_wa + P.k_wb * P.v_max);
        let f_state = cv * v_d + fw * c.signum();
        assert!((d.force() - f_state).abs() < 1e-9 * f_state.abs());
        let f_nominal = cv * c + fw * c.signum();
        assert!((d.force() - f_nominal).abs() < 1e-4 * f_nominal.abs());
    }
}

fn assert_w_bounded(d: &mut Damper, commands: impl Iterator<Item = f64>) -> f64 {
    let mut peak: f64 = 0.0;
    for u in commands {
        d.step(u, SIM_STEP).unwrap();
        assert!(
            d.dahl_state().abs() <= 1.0,
            "|w| = {}",
            d.dahl_state().abs()
        );
        peak = peak.max(d.dahl_state().abs());
    }
    peak
}

#[test]
fn w_never_exceeds_one_under_random_and_sinusoidal_drives() {
    // Random commands up to +-20 mm held for 1 to 200 steps: piston velocities well past the
    // actuator's 100 mm/s limit and frequent reversals.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut commands = Vec::with_capacity(60_000);
    while commands.len() < 60_000 {
        let u: f64 = rng.random_range(-0.02..0.02);
        let hold = rng.random_range(1..=200);
        commands.extend(std::iter::repeat_n(u, hold));
    }
    let mut d = Damper::new(&P).unwrap();
    let peak = assert_w_bounded(&mut d, commands.into_iter());
    assert!(peak > 0.999, "the drive should saturate w, peak {peak}");
    // Sines at the structure's three natural frequencies and 1 Hz.
    for f_hz in [1.0, 3.61, 16.0, 38.09] {
        let mut d = Damper::new(&P).unwrap();
        let w = 2.0 * PI * f_hz;
        let peak = assert_w_bounded(
            &mut d,
            (0..20_000).map(|k| 5e-3 * (w * k as f64 * SIM_STEP).sin()),
        );
        assert!(
            peak > 0.5,
            "{f_hz} Hz: the drive should exercise w, peak {peak}"
        );
    }
}
