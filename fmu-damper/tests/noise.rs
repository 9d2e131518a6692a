//! Load-cell noise: statistics, seeding, and rollback through serde.

use fmu_damper::noise::LoadCellNoise;
use fmu_damper::{Damper, DamperParams};
use srths_numerics::SIM_STEP;

const P: DamperParams = DamperParams::NOMINAL;

#[test]
fn noise_mean_and_std_are_within_4_sigma_bounds() {
    // Through the full damper at rest (u = 0 keeps the state, and so the force, at exactly 0).
    let n = 100_000;
    let mut d = Damper::new(&P).unwrap();
    let (mut sum, mut sum_sq) = (0.0, 0.0);
    for _ in 0..n {
        d.step(0.0, SIM_STEP).unwrap();
        assert_eq!(d.force(), 0.0);
        let x = d.measured_force();
        sum += x;
        sum_sq += x * x;
    }
    let nf = n as f64;
    let mean = sum / nf;
    let std = ((sum_sq - nf * mean * mean) / (nf - 1.0)).sqrt();
    let s = P.sigma_f;
    eprintln!("noise over {n} draws: mean {mean:.5} N, std {std:.5} N (sigma_f {s} N)");
    assert!(mean.abs() < 4.0 * s / nf.sqrt(), "mean {mean}");
    assert!((std - s).abs() < 4.0 * s / (2.0 * nf).sqrt(), "std {std}");
}

fn draws(seed: u64, n: usize) -> Vec<f64> {
    let mut noise = LoadCellNoise::new(seed, P.sigma_f, true);
    (0..n).map(|_| noise.advance()).collect()
}

#[test]
fn same_seed_same_sequence_other_seed_other_sequence() {
    let a = draws(P.noise_seed, 1000);
    let b = draws(P.noise_seed, 1000);
    let c = draws(P.noise_seed + 1, 1000);
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(a.iter().zip(&c).all(|(x, y)| x != y));
}

/// A deterministic drive with reversals, voltage switching and a w that saturates.
fn command(k: usize) -> f64 {
    let t = k as f64 * SIM_STEP;
    2e-3 * (2.0 * std::f64::consts::PI * 3.6 * t).sin() + 5e-4 * (37.0 * t).cos()
}

/// Steps from step `from` to `to`, recording the bit patterns of every output.
fn record(d: &mut Damper, from: usize, to: usize) -> Vec<[u64; 6]> {
    (from..to)
        .map(|k| {
            d.step(command(k), SIM_STEP).unwrap();
            [
                d.displacement(),
                d.velocity(),
                d.dahl_state(),
                d.voltage(),
                d.force(),
                d.measured_force(),
            ]
            .map(f64::to_bits)
        })
        .collect()
}

#[test]
fn serde_round_trip_mid_run_replays_bit_for_bit() {
    let mut d = Damper::new(&P).unwrap();
    record(&mut d, 0, 1500);
    let json = serde_json::to_string(&d).unwrap();
    let bytes = postcard::to_allocvec(&d).unwrap();
    let first = record(&mut d, 1500, 4000);
    for (format, mut restored) in [
        ("json", serde_json::from_str::<Damper>(&json).unwrap()),
        ("postcard", postcard::from_bytes::<Damper>(&bytes).unwrap()),
    ] {
        let again = record(&mut restored, 1500, 4000);
        let mismatch = first.iter().zip(&again).position(|(a, b)| a != b);
        assert_eq!(
            mismatch, None,
            "{format}: first mismatch at step {mismatch:?}"
        );
        assert_eq!(restored, d, "{format}");
    }
    // And a fresh run from t = 0 is the same run.
    let mut fresh = Damper::new(&P).unwrap();
    record(&mut fresh, 0, 1500);
    assert_eq!(record(&mut fresh, 1500, 4000), first);
}

#[test]
fn noise_off_reports_the_generated_force_and_keeps_drawing() {
    let quiet = DamperParams {
        noise_on: false,
        ..P
    };
    let mut off = Damper::new(&quiet).unwrap();
    let mut on = Damper::new(&P).unwrap();
    let mut differs = 0;
    for k in 0..3000 {
        off.step(command(k), SIM_STEP).unwrap();
        on.step(command(k), SIM_STEP).unwrap();
        assert_eq!(off.measured_force().to_bits(), off.force().to_bits());
        assert_eq!(off.noise_sample(), 0.0);
        assert_eq!(off.force(), on.force());
        if on.measured_force() != on.force() {
            differs += 1;
        }
    }
    assert_eq!(differs, 3000);
    // The generator advanced in step with the noisy run: the serialised generators agree.
    let gen_of = |d: &Damper| serde_json::to_value(d).unwrap()["noise"]["rng"].clone();
    assert_eq!(gen_of(&off), gen_of(&on));
    assert_ne!(gen_of(&on), gen_of(&Damper::new(&P).unwrap()));
}

#[test]
fn a_tampered_snapshot_is_rejected() {
    let d = Damper::new(&P).unwrap();
    let mut value = serde_json::to_value(&d).unwrap();
    value["params"]["rho"] = serde_json::json!(-1.0);
    let err = serde_json::from_value::<Damper>(value)
        .unwrap_err()
        .to_string();
    assert!(err.contains("rho"), "{err}");
    let mut value = serde_json::to_value(&d).unwrap();
    value["state"][2] = serde_json::json!(1.5);
    let err = serde_json::from_value::<Damper>(value)
        .unwrap_err()
        .to_string();
    assert!(err.contains("|w| <= 1"), "{err}");
    let mut value = serde_json::to_value(&d).unwrap();
    value["voltage"] = serde_json::json!(7.0);
    let err = serde_json::from_value::<Damper>(value)
        .unwrap_err()
        .to_string();
    assert!(err.contains("voltage"), "{err}");
}
