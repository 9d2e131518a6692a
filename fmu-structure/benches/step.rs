//! Cost of one RK4 step of the frame at the simulation rate, and of a full campaign's worth.
//!
//! `cargo bench -p fmu-structure` prints ns per step; the master needs 200 runs x ~65 s x 4096 Hz.
//! The machine is shared, so the figures are per thread CPU time (not wall time, which counts
//! the time the thread waits for a core), best of three passes.

use fmu_structure::{Structure, StructureParams};
use srths_numerics::SIM_STEP;
use std::hint::black_box;

/// CPU time consumed by the calling thread (s).
fn thread_cpu_seconds() -> f64 {
    cpu_time::ThreadTime::now().as_duration().as_secs_f64()
}

fn main() {
    let mut s = Structure::new(&StructureParams::NOMINAL).unwrap();
    let steps: usize = 4_000_000;
    // Warm-up, then the best of three timed passes.
    for n in 0..100_000 {
        s.step(
            black_box((n as f64 * 1e-3).sin()),
            black_box(100.0),
            SIM_STEP,
        );
    }
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = thread_cpu_seconds();
        for n in 0..steps {
            let a_g = black_box((n & 1023) as f64 * 1e-3 - 0.5);
            s.step(a_g, black_box(50.0), black_box(SIM_STEP));
        }
        black_box(s.displacements());
        best = best.min((thread_cpu_seconds() - start) / steps as f64);
    }
    let campaign_steps = 200.0 * 65.0 * 4096.0;
    println!("structure RK4 step: {:.1} ns/step", best * 1e9);
    println!(
        "structure share of a 200-run x 65 s campaign at 4096 Hz: {:.2} s on one core",
        best * campaign_steps
    );
    // Building a structure (assembly, condensation, eigen-decomposition) per campaign sample.
    let start = thread_cpu_seconds();
    let builds = 100_000;
    for n in 0..builds {
        let p = StructureParams {
            l_c: 0.635 + n as f64 * 1e-9,
            ..StructureParams::NOMINAL
        };
        black_box(Structure::new(black_box(&p)).unwrap());
    }
    println!(
        "Structure::new: {:.2} us",
        (thread_cpu_seconds() - start) / builds as f64 * 1e6
    );
}
