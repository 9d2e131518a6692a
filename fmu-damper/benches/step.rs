//! Cost of one communication step of the damper substructure (a release-mode benchmark).
//!
//! Runs the nominal damper for 65 s at 4096 Hz (one hybrid run) under a 2 mm, 3.6 Hz sine command
//! (precomputed, so the sine's cost is not counted) and prints the thread CPU time per
//! communication step, with the load-cell noise on and off, next to the standalone actuator's
//! RK4 step as a reference.

use cpu_time::ThreadTime;
use fmu_damper::actuator::{Actuator, ActuatorModel};
use fmu_damper::noise::LoadCellNoise;
use fmu_damper::{Damper, DamperParams};
use srths_numerics::SIM_STEP;
use std::hint::black_box;

/// Best (smallest) thread CPU time in ns per step of `run` over five repetitions.
fn best_ns_per_step(steps: usize, mut run: impl FnMut() -> f64) -> f64 {
    black_box(run()); // warm-up
    (0..5)
        .map(|_| {
            let start = ThreadTime::now();
            black_box(run());
            start.elapsed().as_secs_f64() * 1e9 / steps as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let steps = (65.0 / SIM_STEP) as usize;
    let omega = 2.0 * std::f64::consts::PI * 3.6;
    let commands: Vec<f64> = (0..steps)
        .map(|k| 2e-3 * (omega * k as f64 * SIM_STEP).sin())
        .collect();

    let actuator_ns = best_ns_per_step(steps, || {
        let mut act = Actuator::new(ActuatorModel::PAPER);
        for &u in &commands {
            act.step(black_box(u), SIM_STEP);
        }
        act.displacement()
    });
    println!("actuator alone (RK4, 2 states): {actuator_ns:.1} ns per step");

    let noise_ns = best_ns_per_step(steps, || {
        let mut noise = LoadCellNoise::new(1940, 2.18, true);
        (0..steps).map(|_| noise.advance()).sum()
    });
    println!("load-cell noise draw alone: {noise_ns:.1} ns per draw");

    for (label, noise_on) in [("noise on ", true), ("noise off", false)] {
        let params = DamperParams {
            noise_on,
            ..DamperParams::NOMINAL
        };
        let ns = best_ns_per_step(steps, || {
            let mut damper = Damper::new(&params).expect("nominal parameters are valid");
            let mut sum = 0.0;
            for &u in &commands {
                damper.step(black_box(u), SIM_STEP).expect("valid step");
                sum += damper.measured_force();
            }
            sum
        });
        println!(
            "damper step ({label}): {ns:.1} ns per communication step ({:.2} x the actuator alone; {:.1} ms CPU per 65 s run of {steps} steps)",
            ns / actuator_ns,
            ns * steps as f64 * 1e-6
        );
    }
}
