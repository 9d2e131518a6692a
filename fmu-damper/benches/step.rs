//! Cost of one communication step of the damper substructure (a release-mode benchmark).
//!
//! Runs the nominal damper for 65 s at 4096 Hz (one hybrid run) under a 2 mm, 3.6 Hz sine command
//! and prints the wall time per communication step, with the load-cell noise on and off.

use fmu_damper::{Damper, DamperParams};
use srths_numerics::SIM_STEP;
use std::hint::black_box;
use std::time::Instant;

fn run(params: &DamperParams, steps: usize) -> f64 {
    let mut damper = Damper::new(params).expect("nominal parameters are valid");
    let omega = 2.0 * std::f64::consts::PI * 3.6;
    let mut sum = 0.0;
    for k in 0..steps {
        let u = 2e-3 * (omega * k as f64 * SIM_STEP).sin();
        damper.step(black_box(u), SIM_STEP).expect("valid step");
        sum += damper.measured_force();
    }
    black_box(sum)
}

fn main() {
    let steps = (65.0 / SIM_STEP) as usize;
    for (label, noise_on) in [("noise on ", true), ("noise off", false)] {
        let params = DamperParams {
            noise_on,
            ..DamperParams::NOMINAL
        };
        run(&params, steps / 10); // warm-up
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let start = Instant::now();
            run(&params, steps);
            best = best.min(start.elapsed().as_secs_f64());
        }
        println!(
            "damper step ({label}): {:.1} ns per communication step (best of 5 runs of {steps} steps, {:.1} ms per 65 s run)",
            best / steps as f64 * 1e9,
            best * 1e3
        );
    }
}
