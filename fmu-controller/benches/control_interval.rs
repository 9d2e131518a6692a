//! Controller work per control interval in the closed loop (Jacobi, 4096 Hz, paper actuator as
//! the plant), single thread: El Centro S00E at 40 % (full record plus a 10 s tail) and, for the
//! constrained path, a 50 mm 2 Hz sine that rides the velocity limit. Budget: one control
//! interval, 977 us (one simulation step: 244 us); aims: p99 under 50 us overall, and on the
//! saturated run p99.9 under 50 us and max under 100 us per constrained update. Prints mean, p50,
//! p99, p99.9, max and the share of intervals that needed the constrained QP, in wall-clock time
//! and in thread CPU time (the machine is shared: CPU time leaves out preemption; its clock costs
//! a system call, whose cost is printed too). The saturated run is made twice in one loop, with
//! the active-set method (the default) and with clarabel alone, each with its own plant, stepped
//! alternately so that both see the same machine load; the constrained updates' times are printed
//! side by side.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{H, elcentro_target, sine};
use fmu_controller::{ConstrainedSolver, Controller, ControllerParams, TrackingMetrics};
use fmu_damper::actuator::{Actuator, ActuatorModel};
use std::time::Instant;

/// CPU time consumed by the calling thread (s).
fn thread_cpu_time() -> f64 {
    cpu_time::ThreadTime::now().as_duration().as_secs_f64()
}

/// Per-interval controller work (us), wall clock and thread CPU time, of every control update and
/// of the constrained ones, and the run's measured displacement.
#[derive(Default)]
struct Timings {
    wall: Vec<f64>,
    cpu: Vec<f64>,
    constrained_wall: Vec<f64>,
    constrained_cpu: Vec<f64>,
    measured: Vec<f64>,
    /// The QPs (q, b) of the constrained updates, when recorded.
    instances: Vec<(Vec<f64>, Vec<f64>)>,
}

/// One closed loop: a controller, its plant and its timings.
struct Loop {
    controller: Controller,
    actuator: Actuator,
    applied: f64,
    times: Timings,
    record_instances: bool,
}

impl Loop {
    fn new(solver: ConstrainedSolver) -> Self {
        Loop {
            controller: Controller::with_solver(&ControllerParams::NOMINAL, solver)
                .expect("controller"),
            actuator: Actuator::new(ActuatorModel::PAPER),
            applied: 0.0,
            times: Timings::default(),
            record_instances: false,
        }
    }

    /// One communication step; times the controller step when it contains a control update.
    fn step(&mut self, x_t: f64) {
        let x_m = self.actuator.displacement();
        self.times.measured.push(x_m);
        let before = self.controller.control_updates();
        let cpu_start = thread_cpu_time();
        let start = Instant::now();
        self.controller.step(x_t, x_m, H).expect("step");
        let elapsed = start.elapsed();
        let cpu = thread_cpu_time() - cpu_start;
        if self.controller.control_updates() > before {
            let (wall, cpu) = (elapsed.as_secs_f64() * 1e6, cpu * 1e6);
            self.times.wall.push(wall);
            self.times.cpu.push(cpu);
            if self.controller.constraint_active() {
                self.times.constrained_wall.push(wall);
                self.times.constrained_cpu.push(cpu);
                if self.record_instances {
                    self.times.instances.push(self.controller.last_qp());
                }
            }
        }
        self.actuator.step(self.applied, H);
        self.applied = self.controller.command();
    }
}

/// Runs the given loops over `target`, stepped alternately; the first one records its constrained
/// QPs when `record` is set.
fn run(target: &[f64], solvers: &[ConstrainedSolver], record: bool) -> Vec<Loop> {
    let mut loops: Vec<Loop> = solvers.iter().map(|&s| Loop::new(s)).collect();
    loops[0].record_instances = record;
    for &x_t in target {
        for l in loops.iter_mut() {
            l.step(x_t);
        }
    }
    loops
}

/// (mean, p50, p99, p99.9, max) of the sorted times; a percentile is the smallest sample with at
/// least that fraction of the samples at or below it.
fn stats(times: &mut [f64]) -> [f64; 5] {
    times.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    let n = times.len();
    if n == 0 {
        return [f64::NAN; 5];
    }
    let mean = times.iter().sum::<f64>() / n as f64;
    let pct = |p: f64| times[((p * n as f64).ceil() as usize).clamp(1, n) - 1];
    [mean, pct(0.5), pct(0.99), pct(0.999), times[n - 1]]
}

fn summary(times: &mut [f64]) -> String {
    let [mean, p50, p99, p999, max] = stats(times);
    format!(
        "mean {mean:.2} us, p50 {p50:.2} us, p99 {p99:.2} us, p99.9 {p999:.2} us, max {max:.2} us"
    )
}

fn report(name: &str, target: &[f64], l: &mut Loop) {
    let (controller, times) = (&l.controller, &mut l.times);
    let m = TrackingMetrics::compute(&times.measured, target, H).expect("metrics");
    let constrained = controller.constrained_solves();
    let total = constrained + controller.fast_path_solves();
    let (iterations, max_iterations) = controller.active_set_iterations();
    println!(
        "{name}: J1 {:.4} ms, J2 {:.4} %, J3 {:.4} %\n  \
         {} control intervals, constrained {constrained} of {total} ({:.3} %): active set {} \
         ({:.2} iterations on average, at most {max_iterations}), clarabel {}, failures {}\n  \
         wall clock: {}\n  thread CPU: {}\n  (budget 977 us, aim p99 < 50 us)",
        m.j1_delay_ms,
        m.j2_rms_error_percent,
        m.j3_peak_error_percent,
        times.wall.len(),
        100.0 * constrained as f64 / total as f64,
        controller.active_set_solves(),
        iterations as f64 / controller.active_set_solves().max(1) as f64,
        controller.clarabel_runs(),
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

    // Full record (53.76 s) plus the 10 s zero tail of docs/model.md sections 5 to 7.
    let target = elcentro_target(63.76);
    // Warm-up run, then the measured one.
    let _ = run(&target[..40_960], &[ConstrainedSolver::ActiveSet], false);
    let mut loops = run(&target, &[ConstrainedSolver::ActiveSet], false);
    let noise = loops[0].times.cpu.iter().filter(|&&t| t > 50.0).count();
    report("El Centro 40 %, 63.76 s", &target, &mut loops[0]);
    println!(
        "  (the machine's noise: {noise} of these updates, 0.3 us of work each, took over 50 us \
         of thread CPU time)"
    );

    // The saturated benchmark: 16 s (16384 control updates, 32 cycles), after a 1 s warm-up.
    let solvers = [
        ConstrainedSolver::ActiveSet,
        ConstrainedSolver::ClarabelOnly,
    ];
    let target = sine(0.05, 2.0, 16 * 4096);
    let _ = run(&target[..4096], &solvers, false);
    let mut loops = run(&target, &solvers, true);
    for (l, name) in loops.iter_mut().zip(["active set", "clarabel"]) {
        report(
            &format!("50 mm 2 Hz sine (velocity-limited), 16 s, {name}"),
            &target,
            l,
        );
    }
    let largest_difference = loops[0]
        .times
        .measured
        .iter()
        .zip(&loops[1].times.measured)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!(
        "saturated run: largest difference of the measured displacement between the two loops \
         {largest_difference:.3e} m"
    );
    println!(
        "saturated controller update (constrained updates only; aim p99.9 < 50 us, max < 100 us):"
    );
    println!(
        "  {:<24} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "thread CPU (us)", "updates", "mean", "p50", "p99", "p99.9", "max"
    );
    let mut wall_rows = Vec::new();
    let mut over = Vec::new();
    for (l, name) in loops.iter_mut().zip(["active set", "clarabel"]) {
        let n = l.times.constrained_cpu.len();
        let count = |limit: f64| {
            l.times
                .constrained_cpu
                .iter()
                .filter(|&&t| t > limit)
                .count()
        };
        over.push((name, count(50.0), count(100.0)));
        let [mean, p50, p99, p999, max] = stats(&mut l.times.constrained_cpu);
        println!("  {name:<24} {n:>8} {mean:>9.2} {p50:>9.2} {p99:>9.2} {p999:>9.2} {max:>9.2}");
        wall_rows.push((name, n, stats(&mut l.times.constrained_wall)));
    }
    println!(
        "  {:<24} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "wall clock (us)", "updates", "mean", "p50", "p99", "p99.9", "max"
    );
    for (name, n, [mean, p50, p99, p999, max]) in wall_rows {
        println!("  {name:<24} {n:>8} {mean:>9.2} {p50:>9.2} {p99:>9.2} {p999:>9.2} {max:>9.2}");
    }
    for (name, over_50, over_100) in over {
        println!(
            "  {name}: {over_50} updates over 50 us of thread CPU time, {over_100} over 100 us"
        );
    }
    solver_alone(&loops[0]);
}

/// The QP solve alone on each recorded instance of the saturated run, repeated, the fastest of
/// the repeats per instance (the instance's own cost, free of the machine's interruptions, which
/// hit single measurements at random): the distribution over instances, for both solvers.
fn solver_alone(l: &Loop) {
    let qp = l.controller.mpc().qp();
    let mut ws = qp.workspace();
    // Warm-up (first touch of the workspace and the code).
    if let Some((q, b)) = l.times.instances.first() {
        let _ = qp.solve_active_set(q, b, &mut ws);
    }
    let (mut active_set, mut clarabel) = (Vec::new(), Vec::new());
    for (q, b) in &l.times.instances {
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t = thread_cpu_time();
            let status = qp.solve_active_set(q, b, &mut ws);
            best = best.min(thread_cpu_time() - t);
            assert!(status.is_solved(), "{status:?}");
        }
        active_set.push(best * 1e6);
        let (qv, bv) = (
            nalgebra::DVector::from_column_slice(q),
            nalgebra::DVector::from_column_slice(b),
        );
        let mut best = f64::INFINITY;
        for _ in 0..2 {
            let t = thread_cpu_time();
            let s = qp.solve_clarabel(&qv, &bv).expect("clarabel");
            best = best.min(thread_cpu_time() - t);
            assert!(s.is_usable(), "{:?}", s.status);
        }
        clarabel.push(best * 1e6);
    }
    println!(
        "QP solve alone on the {} saturated instances, fastest of 5 (active set) and 2 (clarabel) \
         repeats per instance, thread CPU (us; includes one clock read, about 0.2 us):",
        l.times.instances.len()
    );
    println!(
        "  {:<24} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "", "mean", "p50", "p99", "p99.9", "max"
    );
    for (name, times) in [("active set", &mut active_set), ("clarabel", &mut clarabel)] {
        let [mean, p50, p99, p999, max] = stats(times);
        println!("  {name:<24} {mean:>9.2} {p50:>9.2} {p99:>9.2} {p999:>9.2} {max:>9.2}");
    }
    // Control: the slowest instance, solved as many times as there are instances, each timed
    // once as in the closed loop. Its work is identical every time, so its tail is the machine's.
    let (q, b) = l
        .times
        .instances
        .iter()
        .max_by_key(|(q, b)| qp.solve_active_set(q, b, &mut ws).iterations().unwrap_or(0))
        .expect("instances");
    let mut repeated: Vec<f64> = (0..l.times.instances.len())
        .map(|_| {
            let t = thread_cpu_time();
            let _ = qp.solve_active_set(q, b, &mut ws);
            (thread_cpu_time() - t) * 1e6
        })
        .collect();
    let over_50 = repeated.iter().filter(|&&t| t > 50.0).count();
    let [mean, p50, p99, p999, max] = stats(&mut repeated);
    println!(
        "  {:<24} {mean:>9.2} {p50:>9.2} {p99:>9.2} {p999:>9.2} {max:>9.2}  ({over_50} over 50 us)",
        "one instance, repeated"
    );
    println!(
        "  (the instance with the most iterations, solved {} times and timed once each as in the \
         closed loop: identical work, so its tail above the p50 is the machine's)",
        l.times.instances.len()
    );
}
