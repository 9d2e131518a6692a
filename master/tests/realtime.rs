//! The real-time mode: a paced run takes its simulated time in wall time, records one row per
//! step and gives the unpaced run's numbers bit for bit; deliberately slow steps are exactly the
//! deadline misses; `--on-miss stop` stops at the first, naming it; the paced loop allocates
//! nothing (a counting global allocator around it).

use anyhow::Result;
use srths::coupling::Coupling;
use srths::fmu_backend::default_fmu_dir;
use srths::realtime::{OnMiss, Pacer, RealtimeOptions};
use srths::study::{Connection, Port, Study};
use srths::substructure::{GroundMotionUnit, Substructure, VarHandle, resolve};
use srths::{BackendKind, Session};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Counts the allocations of each thread (the test harness allocates on its own threads while
/// a test runs).
struct Counting;
thread_local! {
    static ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

fn count() {
    // try_with: a thread being torn down has no counter left, and is not counted.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

// SAFETY: forwards to the system allocator and only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        // SAFETY: as above.
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The allocations of the tests that count are not mixed with another test's.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn paper(sets: &[&str]) -> Session {
    let mut study = Study::default_study(&default_fmu_dir()).unwrap();
    study
        .apply_sets(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>())
        .unwrap();
    Session::open(study, BackendKind::Fmu).unwrap_or_else(|e| {
        panic!("{e:#}\n(these tests need the FMUs: run `bash scripts/build-fmus` first)")
    })
}

#[test]
fn a_paced_run_takes_its_time_and_gives_the_unpaced_numbers() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let s = paper(&["excitation.duration=2", "excitation.tail=0"]);
    let unpaced = s.nominal_run().unwrap();
    let (paced, report, pacer) = srths::run::realtime_run(
        &s.system,
        s.backend.as_ref(),
        &s.record,
        &s.system.study.signals,
        &RealtimeOptions {
            priority: None,
            ..RealtimeOptions::default()
        },
    )
    .unwrap();
    let steps = unpaced.series.time.len() - 1;
    assert_eq!(steps, 8192);
    // 8192 steps of 1/4096 s: 2 s of wall time, within a few percent.
    assert!(
        (paced.wall_time_s / 2.0 - 1.0).abs() < 0.03,
        "paced run took {} s",
        paced.wall_time_s
    );
    assert!(unpaced.wall_time_s < 0.5, "the unpaced run is not paced");
    // One statistics row per step.
    assert_eq!(
        (
            pacer.lateness.len(),
            pacer.compute.len(),
            pacer.missed.len()
        ),
        (steps, steps, steps)
    );
    assert_eq!(pacer.unit_compute.len(), steps * 4);
    assert_eq!(report.steps, steps);
    assert!(report.step_compute_us.max > 0.0 && report.lateness_us.p50 >= 0.0);
    // Pacing changes timing, never numbers.
    assert_eq!(paced.series, unpaced.series);
    assert_eq!(
        paced.qois.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        unpaced.qois.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
}

/// A unit that sleeps `nap` on chosen steps (else copies its input to its output).
struct Slow {
    steps: Vec<usize>,
    nap: Duration,
    k: usize,
    y: f64,
    u: f64,
}

impl Substructure for Slow {
    fn name(&self) -> &str {
        "slow"
    }
    fn input(&self, var: &str) -> Result<VarHandle> {
        resolve("slow", "input", &["u"], var)
    }
    fn output(&self, var: &str) -> Result<VarHandle> {
        resolve("slow", "output", &["y"], var)
    }
    fn set_inputs(&mut self, _: &[VarHandle], v: &[f64]) -> Result<()> {
        self.u = v[0];
        Ok(())
    }
    fn get_outputs(&mut self, _: &[VarHandle], v: &mut [f64]) -> Result<()> {
        if let Some(y) = v.first_mut() {
            *y = self.y;
        }
        Ok(())
    }
    fn step(&mut self, _: f64, _: f64) -> Result<()> {
        if self.steps.contains(&self.k) {
            std::thread::sleep(self.nap);
        }
        self.k += 1;
        self.y = self.u;
        Ok(())
    }
}

const H: f64 = 1.0 / 4096.0;

/// A coupling of the slow unit fed by a ground motion of `n + 1` samples.
fn slow_coupling(steps: &[usize], n: usize) -> Coupling {
    let units: Vec<Box<dyn Substructure>> = vec![
        Box::new(Slow {
            steps: steps.to_vec(),
            // 1.3 steps: the step misses its deadline, the next is released late but in time.
            nap: Duration::from_micros(320),
            k: 0,
            y: 0.0,
            u: 0.0,
        }),
        Box::new(GroundMotionUnit::new(Arc::new(vec![0.5; n + 1]))),
    ];
    let conns = [Connection {
        from: Port::new("excitation", "a_g"),
        to: Port::new("slow", "u"),
    }];
    Coupling::new(units, &conns, &[]).unwrap()
}

fn misses(p: &Pacer) -> Vec<usize> {
    (0..p.missed.len()).filter(|&k| p.missed[k]).collect()
}

#[test]
fn slow_steps_are_exactly_the_misses_and_stop_names_the_first() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let chosen = [40, 90, 150];
    let n = 200;
    // A shared machine can steal a millisecond now and then, which makes an extra miss: the
    // chosen steps must miss every time; a run with any other miss is repeated (at most 5).
    let mut extra = Vec::new();
    for _ in 0..5 {
        let mut p = Pacer::new(n, H, 2, OnMiss::Count);
        slow_coupling(&chosen, n).run_timed(n, H, &mut p).unwrap();
        let m = misses(&p);
        for c in chosen {
            assert!(
                m.contains(&c),
                "step {c} slept past its deadline, misses {m:?}"
            );
            // The step after a miss is released late, by about the overrun.
            assert!(
                p.lateness[c + 1] > 50_000,
                "lateness after {c}: {}",
                p.lateness[c + 1]
            );
        }
        if m == chosen {
            extra.clear();
            break;
        }
        extra = m;
    }
    assert!(
        extra.is_empty(),
        "misses other than the slow steps in every try: {extra:?}"
    );

    // The stop names the first miss. A millisecond stolen by the host before step 40 makes an
    // earlier miss, which stops the run there: such a try is repeated (at most 5), as above.
    let mut stops = Vec::new();
    for _ in 0..5 {
        let mut p = Pacer::new(n, H, 2, OnMiss::Stop);
        let e = slow_coupling(&chosen, n)
            .run_timed(n, H, &mut p)
            .unwrap_err()
            .to_string();
        let first = misses(&p).first().copied();
        assert!(
            e.starts_with(&format!("deadline missed at step {}", p.compute.len() - 1)),
            "the stop names the step it stopped at: {e}"
        );
        assert_eq!(
            first,
            Some(p.compute.len() - 1),
            "the run stopped at the first miss"
        );
        if e.starts_with("deadline missed at step 40 (t = 0.009765625 s): the step finished") {
            assert_eq!(p.compute.len(), 41);
            stops.clear();
            break;
        }
        assert!(p.compute.len() < 41, "step 40 slept past its deadline: {e}");
        stops.push(e);
    }
    assert!(
        stops.is_empty(),
        "an earlier stop than step 40 in every try: {stops:?}"
    );
}

#[test]
fn the_paced_loop_allocates_nothing() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let n = 2000;
    let mut c = slow_coupling(&[], n);
    let mut p = Pacer::new(n, H, 2, OnMiss::Count);
    let mut t = Counted {
        inner: &mut p,
        n,
        at_start: 0,
        at_end: usize::MAX,
    };
    let start = Instant::now();
    c.run_timed(n, H, &mut t).unwrap();
    assert!(
        start.elapsed() > Duration::from_millis(400),
        "the loop was paced"
    );
    assert_eq!(
        t.at_end - t.at_start,
        0,
        "allocations inside the paced loop of {n} steps"
    );
}

/// A pacer that counts this thread's allocations from the first step's start to the last
/// step's end.
struct Counted<'a> {
    inner: &'a mut Pacer,
    n: usize,
    at_start: usize,
    at_end: usize,
}

impl srths::coupling::StepTimer for Counted<'_> {
    fn begin(&mut self, k: usize) -> Result<()> {
        if k == 0 {
            self.at_start = allocations();
        }
        self.inner.begin(k)
    }
    fn unit(&mut self, u: usize) {
        self.inner.unit(u)
    }
    fn master(&mut self) {
        self.inner.master()
    }
    fn end(&mut self, k: usize) -> Result<()> {
        let r = self.inner.end(k);
        if k + 1 == self.n {
            self.at_end = allocations();
        }
        r
    }
}

#[test]
fn the_paced_loop_through_the_fmus_allocates_nothing() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let s = paper(&["excitation.duration=0.5", "excitation.tail=0"]);
    let e = srths::excitation::Excitation::new(&s.record, &s.system.excitation_for(None)).unwrap();
    let n = e.n_steps();
    let mut units = s
        .backend
        .factory()
        .unwrap()
        .build(&s.system.parameters)
        .unwrap();
    units.push(Box::new(GroundMotionUnit::new(Arc::new(e.accel.clone()))));
    let mut c = Coupling::new(units, &s.system.study.connections, &s.system.study.signals).unwrap();
    let mut p = Pacer::new(n, H, 4, OnMiss::Count);
    let mut t = Counted {
        inner: &mut p,
        n,
        at_start: 0,
        at_end: usize::MAX,
    };
    c.run_timed(n, H, &mut t).unwrap();
    assert_eq!(
        t.at_end - t.at_start,
        0,
        "allocations inside the paced loop of {n} steps through the three FMUs"
    );
}
