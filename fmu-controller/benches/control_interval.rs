//! Controller work per control interval in the closed loop (Jacobi, 4096 Hz, paper actuator as
//! the plant), single thread: El Centro S00E at 40 % (full record plus a 10 s tail) and, for the
//! constrained path, a 50 mm 2 Hz sine that rides the velocity limit. Budget: one control
//! interval, 977 us; aim: p99 under 50 us. Prints mean, p50, p99, max and the share of intervals
//! that needed clarabel, in wall-clock time and in thread CPU time (the machine is shared: CPU
//! time leaves out preemption; its clock costs a system call, whose cost is printed too).

#[path = "../tests/common/mod.rs"]
mod common;

use common::{H, elcentro_target, sine};
use fmu_controller::{Controller, ControllerParams, TrackingMetrics};
use fmu_damper::actuator::{Actuator, ActuatorModel};
use std::time::Instant;

/// CPU time consumed by the calling thread (s).
fn thread_cpu_time() -> f64 {
    cpu_time::ThreadTime::now().as_duration().as_secs_f64()
}

/// Per-interval controller work (us), wall clock and thread CPU time, and the run's metrics.
#[derive(Default)]
struct Timings {
    wall: Vec<f64>,
    cpu: Vec<f64>,
    measured: Vec<f64>,
}

/// Runs the loop and times every controller step that contains a control update.
fn timed_loop(target: &[f64]) -> (Timings, Controller) {
    let mut controller = Controller::new(&ControllerParams::NOMINAL).expect("controller");
    let mut actuator = Actuator::new(ActuatorModel::PAPER);
    let mut applied = 0.0;
    let mut times = Timings::default();
    for &x_t in target {
        let x_m = actuator.displacement();
        times.measured.push(x_m);
        let before = controller.control_updates();
        let cpu_start = thread_cpu_time();
        let start = Instant::now();
        controller.step(x_t, x_m, H).expect("step");
        let elapsed = start.elapsed();
        let cpu = thread_cpu_time() - cpu_start;
        if controller.control_updates() > before {
            times.wall.push(elapsed.as_secs_f64() * 1e6);
            times.cpu.push(cpu * 1e6);
        }
        actuator.step(applied, H);
        applied = controller.command();
    }
    (times, controller)
}

fn summary(times: &mut [f64]) -> String {
    times.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    let n = times.len();
    let mean = times.iter().sum::<f64>() / n as f64;
    let pct = |p: f64| times[((p * n as f64).ceil() as usize).clamp(1, n) - 1];
    format!(
        "mean {mean:.2} us, p50 {:.2} us, p99 {:.2} us, max {:.2} us",
        pct(0.5),
        pct(0.99),
        times[n - 1]
    )
}

fn report(name: &str, target: &[f64], times: &mut Timings, controller: &Controller) {
    let m = TrackingMetrics::compute(&times.measured, target, H).expect("metrics");
    let clarabel = controller.clarabel_solves();
    let total = clarabel + controller.fast_path_solves();
    println!(
        "{name}: J1 {:.4} ms, J2 {:.4} %, J3 {:.4} %\n  \
         {} control intervals, clarabel {clarabel} of {total} ({:.3} %), failures {}\n  \
         wall clock: {}\n  thread CPU: {}\n  (budget 977 us, aim p99 < 50 us)",
        m.j1_delay_ms,
        m.j2_rms_error_percent,
        m.j3_peak_error_percent,
        times.wall.len(),
        100.0 * clarabel as f64 / total as f64,
        controller.solver_failures(),
        summary(&mut times.wall),
        summary(&mut times.cpu),
    );
}

fn main() {
    let mut overhead = (0..10_000)
        .map(|_| {
            let t = thread_cpu_time();
            (thread_cpu_time() - t) * 1e6
        })
        .collect::<Vec<_>>();
    println!("thread CPU clock read: {}", summary(&mut overhead));

    // Full record (53.76 s) plus the 10 s zero tail of MODEL.md section 4.
    let target = elcentro_target(63.76);
    // Warm-up run, then the measured one.
    let _ = timed_loop(&target[..40_960]);
    let (mut times, controller) = timed_loop(&target);
    report("El Centro 40 %, 63.76 s", &target, &mut times, &controller);

    let target = sine(0.05, 2.0, 4 * 4096);
    let (mut times, controller) = timed_loop(&target);
    report(
        "50 mm 2 Hz sine (velocity-limited)",
        &target,
        &mut times,
        &controller,
    );
}
