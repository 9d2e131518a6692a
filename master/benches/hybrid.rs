//! Speed of the hybrid master, side by side in one run (`cargo bench -p srths --bench hybrid`):
//! - one nominal run through the FMUs: wall time and real-time factor (target >= 100x);
//! - the FMI overhead: that run over the same coupling in-process (target <= 1.1);
//! - the same Jacobi loop driven from Python by fmpy, per step, over the Rust master (target
//!   >= 50x; needs the venv of scripts/venv, or $SRTHS_PYTHON);
//! - campaign throughput on 1 and 2 workers and the parallel efficiency (target >= 1.8x).
//!
//! Needs the FMUs (`bash scripts/build-fmus`). Times are the best of `REPEATS` (shared machine).
//! Environment: SRTHS_BENCH_SAMPLES (campaign runs per measurement, default 8).

use common::thread_cpu;
use srths::campaign::{CampaignSpec, qoi_signals, run_campaign};
use srths::excitation::Excitation;
use srths::fmu_backend::default_fmu_dir;
use srths::hybrid::run_hybrid;
use srths::importer::Fmu;
use srths::run::write_series_csv;
use srths::study::Study;
use srths::{BackendKind, Session};
use std::ffi::{c_int, c_void};
use std::hint::black_box;
use std::path::PathBuf;
use std::process::Command;
use std::sync::Arc;
use std::time::Instant;

mod common;

const REPEATS: usize = 3;

/// CPU time (s) of the whole process, all threads.
fn process_cpu() -> f64 {
    cpu_time::ProcessTime::now().as_duration().as_secs_f64()
}

/// The paper's study (the default) with `sets` applied, through `kind`.
fn paper(kind: BackendKind, sets: &[&str]) -> Session {
    let mut study = Study::default_study(&default_fmu_dir()).expect("the built-in study");
    study
        .apply_sets(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>())
        .expect("settings");
    Session::open(study, kind).unwrap_or_else(|e| {
        panic!("{e:#}\n(the benchmark needs the FMUs: run `bash scripts/build-fmus` first)")
    })
}

/// Best (wall, thread CPU) time of a nominal run recording what a campaign run records: unit
/// instantiation and the coupled loop, as `srths run` reports it (opening the FMU files, once
/// per worker, is outside).
fn best_run(s: &Session, e: &Excitation) -> (f64, f64) {
    let accel = Arc::new(e.accel.clone());
    let probes = qoi_signals(&s.system);
    (0..REPEATS)
        .map(|_| {
            let mut factory = s.backend.factory().expect("unit factory");
            let c0 = thread_cpu();
            let start = Instant::now();
            run_hybrid(
                factory.as_mut(),
                &s.system.parameters,
                &accel,
                e.step,
                &s.system.study,
                &probes,
            )
            .expect("nominal run");
            (start.elapsed().as_secs_f64(), thread_cpu() - c0)
        })
        .fold((f64::INFINITY, f64::INFINITY), |a, b| {
            (a.0.min(b.0), a.1.min(b.1))
        })
}

/// An empty function with the C signature of fmi2SetReal and fmi2GetReal.
extern "C" fn empty_transfer(_: *mut c_void, _: *const u32, _: usize, _: *mut f64) -> c_int {
    0
}

/// An empty function with the C signature of fmi2DoStep.
extern "C" fn empty_step(_: *mut c_void, _: f64, _: f64, _: c_int) -> c_int {
    0
}

/// Thread CPU time (s) per step of the nine FMI calls a Jacobi step of three FMUs needs (per
/// unit set, step, get, one value each), best of three passes of `FLOOR_STEPS` steps:
/// (through the importer on three instances of the C test FMU, whose functions check nothing;
/// as bare indirect calls of empty C functions, no importer, no FMU).
fn call_floor() -> (f64, f64) {
    const FLOOR_STEPS: usize = 2_000_000;
    let folder = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::integrator_fmu(folder.path())).unwrap();
    let (u, x) = (fmu.real_ref("u").unwrap(), fmu.real_ref("x").unwrap());
    let mut units: Vec<_> = (0..3)
        .map(|i| common::initialized(&fmu, &format!("floor{i}")))
        .collect();
    let h = 1.0 / 4096.0;
    let mut out = [0.0];
    let importer = common::best_per_call(FLOOR_STEPS, |k| {
        for unit in &mut units {
            unit.set_real(&[u], &[black_box(1e-3)]).unwrap();
            unit.do_step(k as f64 * h, h).unwrap();
            unit.get_real(&[x], &mut out).unwrap();
            black_box(&out);
        }
    });
    type Transfer = extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int;
    type Step = extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
    let transfer = black_box(empty_transfer as Transfer);
    let step = black_box(empty_step as Step);
    let (component, vr, mut value) = (std::ptr::null_mut(), [u], [1e-3]);
    let bare = common::best_per_call(FLOOR_STEPS, |k| {
        for _ in 0..3 {
            black_box(transfer(component, vr.as_ptr(), 1, value.as_mut_ptr()));
            black_box(step(component, k as f64 * h, h, 0));
            black_box(transfer(component, vr.as_ptr(), 1, value.as_mut_ptr()));
        }
    });
    (importer, bare)
}

/// Best (wall, CPU) seconds per step of the fmpy-driven loop.
fn fmpy_seconds_per_step(short: &Session) -> Result<(f64, f64), String> {
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    let python = std::env::var_os("SRTHS_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(".venv/bin/python"));
    if !python.exists() {
        return Err(format!("{} missing (run scripts/venv)", python.display()));
    }
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let series = dir.path().join("series.csv");
    let out = short.nominal_run().map_err(|e| format!("{e:#}"))?;
    write_series_csv(&series, &out.series).map_err(|e| format!("{e:#}"))?;
    let mut best = (f64::INFINITY, f64::INFINITY);
    for _ in 0..REPEATS.min(2) {
        let o = Command::new(&python)
            .arg(root.join("tests/master/fmpy_coupling.py"))
            .arg("--fmu-dir")
            .arg(default_fmu_dir())
            .arg("--series")
            .arg(&series)
            .arg("--time")
            .output()
            .map_err(|e| e.to_string())?;
        if !o.status.success() {
            return Err(String::from_utf8_lossy(&o.stderr).into_owned());
        }
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).map_err(|e| e.to_string())?;
        let steps = v["steps"].as_f64().unwrap();
        best.0 = best.0.min(v["wall_time_s"].as_f64().unwrap() / steps);
        best.1 = best.1.min(v["cpu_time_s"].as_f64().unwrap() / steps);
    }
    Ok(best)
}

/// CPU time (s, all CPUs) the hypervisor gave to other guests so far: the `steal` column of
/// /proc/stat (0 where it is not reported).
fn host_steal() -> f64 {
    let stat = std::fs::read_to_string("/proc/stat").unwrap_or_default();
    let ticks: f64 = stat
        .lines()
        .find(|l| l.starts_with("cpu "))
        .and_then(|l| l.split_whitespace().nth(8))
        .and_then(|t| t.parse().ok())
        .unwrap_or(0.0);
    // SAFETY: sysconf only reads a configuration value.
    ticks / unsafe { libc::sysconf(libc::_SC_CLK_TCK) } as f64
}

/// A campaign's (wall, process CPU, host steal during it) seconds, of the fastest of three.
fn campaign_seconds(session: &Session, n: usize, workers: usize) -> (f64, f64, f64) {
    let mut c = session
        .system
        .study
        .campaign
        .clone()
        .expect("the paper's campaign");
    (c.samples, c.seed) = (n, 1);
    (0..REPEATS)
        .map(|_| {
            let dir = tempfile::tempdir().unwrap();
            let design = srths::campaign::design::design(&c);
            let (system, backend) = (&session.system, session.backend.as_ref());
            let spec = CampaignSpec {
                workers,
                ..CampaignSpec::new(system, &session.record, backend, design).expect("settings")
            };
            let start = Instant::now();
            let (c0, s0) = (process_cpu(), host_steal());
            let s = run_campaign(backend, &spec, dir.path()).expect("campaign");
            assert_eq!(s.n_failed, 0);
            (
                start.elapsed().as_secs_f64(),
                process_cpu() - c0,
                host_steal() - s0,
            )
        })
        .fold((f64::INFINITY, 0.0, 0.0), |best, run| {
            if run.0 < best.0 { run } else { best }
        })
}

fn main() {
    let fmus = paper(BackendKind::Fmu, &[]);
    let rust = paper(BackendKind::Rust, &[]);
    let full = Excitation::new(&fmus.record, &fmus.system.excitation_for(None)).unwrap();
    let sim = full.duration();
    let steps = full.n_steps() as f64;

    let (t_fmu, cpu_fmu) = best_run(&fmus, &full);
    let (t_rust, cpu_rust) = best_run(&rust, &full);
    println!(
        "hybrid master benchmark (best of {REPEATS}; {steps} steps, {sim:.2} s simulated; load average {})",
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
    println!(
        "  nominal run through the FMUs : {t_fmu:8.3} s wall, {:7.1}x faster than real time (target >= 100x); CPU {cpu_fmu:.3} s, {:.1}x",
        sim / t_fmu,
        sim / cpu_fmu
    );
    println!(
        "  same coupling in-process     : {t_rust:8.3} s wall, {:7.1}x faster than real time; CPU {cpu_rust:.3} s, {:.1}x",
        sim / t_rust,
        sim / cpu_rust
    );
    println!(
        "  FMI overhead (FMU / in-process): {:.3} wall, {:.3} CPU (target <= 1.1)",
        t_fmu / t_rust,
        cpu_fmu / cpu_rust
    );

    let (floor_importer, floor_bare) = call_floor();
    let (step_fmu, step_rust) = (cpu_fmu / steps, cpu_rust / steps);
    println!(
        "  FMI boundary per coupled step (CPU): ours {:.0} ns = FMU {:.0} - in-process {:.0}; the 10 % budget is {:.0} ns",
        (step_fmu - step_rust) * 1e9,
        step_fmu * 1e9,
        step_rust * 1e9,
        0.1 * step_rust * 1e9
    );
    println!(
        "    floor, nine calls per step: {:.1} ns through the importer to a C FMU that checks nothing (overhead {:.2}), {:.1} ns as bare empty C calls (overhead {:.2})",
        floor_importer * 1e9,
        1.0 + floor_importer / step_rust,
        floor_bare * 1e9,
        1.0 + floor_bare / step_rust
    );

    let short = paper(
        BackendKind::Rust,
        &["excitation.duration=10", "excitation.tail=0"],
    );
    let short_steps = Excitation::new(&short.record, &short.system.excitation_for(None))
        .unwrap()
        .n_steps();
    match fmpy_seconds_per_step(&short) {
        Ok((py, py_cpu)) => println!(
            "  fmpy-driven loop             : {:8.2} us/step wall, {:.2} CPU ({} steps); Rust master {:.2} wall, {:.2} CPU: {:.1}x faster wall, {:.1}x CPU (target >= 50x)",
            py * 1e6,
            py_cpu * 1e6,
            short_steps,
            t_fmu / steps * 1e6,
            cpu_fmu / steps * 1e6,
            py / (t_fmu / steps),
            py_cpu / (cpu_fmu / steps)
        ),
        Err(e) => println!("  fmpy-driven loop             : not measured: {e}"),
    }

    let n: usize = std::env::var("SRTHS_BENCH_SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(8);
    let (c1, cpu1, steal1) = campaign_seconds(&fmus, n, 1);
    let (c2, cpu2, steal2) = campaign_seconds(&fmus, n, 2);
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    println!(
        "  campaign, {n} full runs, 1 worker : {c1:8.3} s wall, {:.3} runs/s; CPU {cpu1:.2} s; host steal {steal1:.2} s",
        n as f64 / c1
    );
    println!(
        "  campaign, {n} full runs, 2 workers: {c2:8.3} s wall, {:.3} runs/s; CPU {cpu2:.2} s; host steal {steal2:.2} s; speed-up {:.2}x (target >= 1.8x), parallel efficiency {:.0} % ({cores} cores visible)",
        n as f64 / c2,
        c1 / c2,
        50.0 * c1 / c2
    );
    println!(
        "    (CPU per run: {:.3} s on 1 worker, {:.3} s on 2: the work does not grow with the workers; the wall-time speed-up needs 2 idle cores. The 2 workers kept {:.0} % of the CPU time the host left them busy: 2 x {c2:.3} s minus {steal2:.2} s of steal)",
        cpu1 / n as f64,
        cpu2 / n as f64,
        100.0 * cpu2 / (2.0 * c2 - steal2)
    );
}
