//! Pins the SI damper constants to the paper's cm-based values (a cm/m slip silently drops the
//! mean damper force about 20 times).

use fmu_damper::DamperParams;
use fmu_damper::params::{self, paper};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

#[test]
fn si_constants_are_the_papers_cm_values_times_100() {
    let p = DamperParams::NOMINAL;
    // The paper prints 9.78 Ns/cm, 40.75 Ns/(cm V), 47.95 1/cm; the SI column of docs/model.md section 3.1.
    assert!(close(p.k_xa, 978.0), "k_xa = {} Ns/m", p.k_xa);
    assert!(close(p.k_xb, 4075.0), "k_xb = {} Ns/(m V)", p.k_xb);
    assert!(close(p.rho, 4795.0), "rho = {} 1/m", p.rho);
    assert_eq!(p.k_wa, 60.11);
    assert_eq!(p.k_wb, 344.78);
    // Back to the paper's units: per cm = per m / 100.
    assert!(close(p.k_xa / 100.0, 9.78));
    assert!(close(p.k_xb / 100.0, 40.75));
    assert!(close(p.rho / 100.0, 47.95));
    // The named paper constants are the printed ones.
    assert_eq!(paper::K_XA_NS_PER_CM, 9.78);
    assert_eq!(paper::K_XB_NS_PER_CM_V, 40.75);
    assert_eq!(paper::RHO_PER_CM, 47.95);
    assert_eq!(params::CM_PER_M, 100.0);
}

#[test]
fn nominal_decisions_and_actuator() {
    let p = DamperParams::NOMINAL;
    assert_eq!(p.v_min, 0.0);
    assert_eq!(p.v_max, 2.25);
    assert_eq!(p.sigma_f, 2.18);
    assert_eq!(p.noise_seed, params::DEFAULT_NOISE_SEED);
    assert!(p.noise_on);
    assert_eq!(p.actuator.b0, 3060.0);
    assert_eq!(p.actuator.a1, 267.0);
    assert_eq!(p.actuator.a0, 3060.0);
    assert_eq!(DamperParams::default(), p);
    assert_eq!(p.validate(), Ok(()));
}

#[test]
fn mean_force_scale_is_si() {
    // At 0.05 m/s, fully developed Dahl state, 2.25 V: 10146.75 Ns/m * 0.05 m/s + 835.865 N.
    // With the cm values taken as per-m values it would be 101.4675 * 0.05 + 835.865 N.
    let p = DamperParams::NOMINAL;
    let f = fmu_damper::dahl::force(&p, 0.05, 1.0, 2.25);
    assert!((f - (10146.75 * 0.05 + 835.865)).abs() < 1e-9, "f = {f} N");
}
