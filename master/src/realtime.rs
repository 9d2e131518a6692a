//! The real-time mode: the hybrid loop paced to the wall clock, as in a laboratory where the
//! physical substructure moves at wall-clock speed, with the statistics that tell whether the
//! numerical side, the controller and the communication meet every deadline.
//!
//! Pacing. Step k is released at t0 + k h on CLOCK_MONOTONIC. The loop sleeps with an
//! absolute-time `clock_nanosleep` until [`SPIN`] before the release, then spins on the clock
//! for the rest: on an ordinary (not PREEMPT_RT) kernel a sleep wakes 50 to 100 us late, while
//! the spin releases the step within a fraction of a microsecond, at the cost of one busy core,
//! which a real-time test gives its loop anyway. Releases never drift: a late step does not
//! move the schedule, and the steps after it run at once until the loop has caught up.
//!
//! Measured per step, with no allocation and no I/O inside the loop (everything is written
//! after the run): the release lateness (wake-up minus release), the compute time of each
//! unit's calls (get, set, step) and of the whole step, and whether the step finished before
//! the next release (else a deadline miss).
//!
//! Set-up, best effort, each with a warning when the process may not do it: `mlockall`
//! (no page faults in the loop), SCHED_FIFO at a priority (no preemption by ordinary
//! processes), and pinning to one CPU (`--cpu N`).

use crate::coupling::StepTimer;
use anyhow::{Result, bail};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The SCHED_FIFO priority the real-time mode asks for unless told otherwise (1 to 99: above
/// ordinary kernel threads' 50, below the watchdogs' 99).
pub const DEFAULT_PRIORITY: i32 = 80;

/// How long before a release the loop stops sleeping and spins (ns).
pub const SPIN: u64 = 100_000;

/// What to do on a deadline miss.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OnMiss {
    /// Count it and go on (the default).
    #[default]
    Count,
    /// Stop the run at the first miss, naming the step and its time.
    Stop,
}

/// The real-time options.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RealtimeOptions {
    /// Pin the loop's thread to this CPU.
    pub cpu: Option<usize>,
    /// SCHED_FIFO priority (1 to 99); `None`: do not ask for a real-time policy.
    pub priority: Option<i32>,
    /// The miss policy.
    pub on_miss: OnMiss,
    /// Units that do their work once every N steps (the controller's MPC every 4 steps at
    /// 1/1024 s): their compute per interval is reported too.
    pub intervals: Vec<(String, usize)>,
}

/// CLOCK_MONOTONIC now (ns).
#[inline]
pub fn monotonic_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes the timespec it is given; CLOCK_MONOTONIC always exists.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Sleeps until `until` (CLOCK_MONOTONIC, ns), absolute.
fn sleep_until(until: u64) {
    let ts = libc::timespec {
        tv_sec: (until / 1_000_000_000) as libc::time_t,
        tv_nsec: (until % 1_000_000_000) as libc::c_long,
    };
    // SAFETY: clock_nanosleep only reads the timespec; a null remainder is allowed with
    // TIMER_ABSTIME. An interruption (EINTR) only wakes the loop early: it spins the rest.
    unsafe {
        libc::clock_nanosleep(
            libc::CLOCK_MONOTONIC,
            libc::TIMER_ABSTIME,
            &ts,
            std::ptr::null_mut(),
        )
    };
}

/// The best-effort set-up; returns what was done and a warning for what was not.
pub fn setup(o: &RealtimeOptions) -> (Vec<String>, Vec<String>) {
    let (mut done, mut warnings) = (Vec::new(), Vec::new());
    let os_error = || std::io::Error::last_os_error();
    // SAFETY: mlockall takes flags only.
    if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } == 0 {
        done.push("mlockall: memory locked".to_string());
    } else {
        warnings.push(format!(
            "mlockall failed ({}): page faults may delay steps (needs CAP_IPC_LOCK or a higher RLIMIT_MEMLOCK)",
            os_error()
        ));
    }
    if let Some(p) = o.priority {
        let param = libc::sched_param { sched_priority: p };
        // SAFETY: sched_setscheduler reads the parameter it is given; 0 is this thread.
        if unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } == 0 {
            done.push(format!("SCHED_FIFO at priority {p}"));
        } else {
            warnings.push(format!(
                "SCHED_FIFO at priority {p} refused ({}): ordinary processes may preempt the loop (needs CAP_SYS_NICE or an rtprio limit)",
                os_error()
            ));
        }
    }
    if let Some(cpu) = o.cpu {
        // SAFETY: a zeroed cpu_set_t is an empty set; CPU_SET writes inside it; the size
        // passed is its own.
        let ok = unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            libc::CPU_SET(cpu, &mut set);
            libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) == 0
        };
        if ok {
            done.push(format!("pinned to CPU {cpu}"));
        } else {
            warnings.push(format!("pinning to CPU {cpu} failed ({})", os_error()));
        }
    }
    (done, warnings)
}

/// The pacing timer: releases steps on the wall clock and records their timing in buffers
/// allocated before the loop.
pub struct Pacer {
    h_ns: f64,
    t0: u64,
    last: u64,
    step_start: u64,
    units: usize,
    on_miss: OnMiss,
    /// Per step: lateness (ns).
    pub lateness: Vec<u32>,
    /// Per step: compute of the whole step (ns).
    pub compute: Vec<u32>,
    /// Per step and unit (`k * units + u`): compute of the unit's calls (ns).
    pub unit_compute: Vec<u32>,
    /// Per step: true when it finished after the next release.
    pub missed: Vec<bool>,
    /// The first miss, for the stop policy: (step, overrun ns).
    pub first_miss: Option<(usize, u64)>,
}

fn ns(d: u64) -> u32 {
    d.min(u32::MAX as u64) as u32
}

impl Pacer {
    /// A pacer for `steps` steps of `h` seconds over `units` units; the first release is one
    /// step after the loop starts.
    pub fn new(steps: usize, h: f64, units: usize, on_miss: OnMiss) -> Pacer {
        let h_ns = h * 1e9;
        Pacer {
            h_ns,
            t0: 0,
            last: 0,
            step_start: 0,
            units,
            on_miss,
            lateness: Vec::with_capacity(steps),
            compute: Vec::with_capacity(steps),
            unit_compute: vec![0; steps * units],
            missed: Vec::with_capacity(steps),
            first_miss: None,
        }
    }

    fn release(&self, k: usize) -> u64 {
        self.t0 + (k as f64 * self.h_ns).round() as u64
    }
}

impl StepTimer for Pacer {
    fn begin(&mut self, k: usize) -> Result<()> {
        if k == 0 {
            // The schedule starts when the loop does (after the units are built), one step ahead.
            self.t0 = monotonic_ns() + self.h_ns as u64;
        }
        let release = self.release(k);
        let mut now = monotonic_ns();
        if now + SPIN < release {
            sleep_until(release - SPIN);
        }
        while now < release {
            now = monotonic_ns();
        }
        self.lateness.push(ns(now - release));
        self.step_start = now;
        self.last = now;
        Ok(())
    }

    #[inline]
    fn unit(&mut self, u: usize) {
        let now = monotonic_ns();
        let k = self.lateness.len() - 1;
        let slot = &mut self.unit_compute[k * self.units + u];
        *slot = slot.saturating_add(ns(now - self.last));
        self.last = now;
    }

    #[inline]
    fn master(&mut self) {
        self.last = monotonic_ns();
    }

    fn end(&mut self, k: usize) -> Result<()> {
        let now = monotonic_ns();
        self.compute.push(ns(now - self.step_start));
        let deadline = self.release(k + 1);
        let missed = now > deadline;
        self.missed.push(missed);
        if missed && self.first_miss.is_none() {
            self.first_miss = Some((k, now - deadline));
        }
        if missed && self.on_miss == OnMiss::Stop {
            bail!(
                "deadline missed at step {k} (t = {} s): the step finished {:.1} us after the next release (step compute {:.1} us, release lateness {:.1} us; budget {:.1} us)",
                k as f64 * self.h_ns * 1e-9,
                (now - deadline) as f64 * 1e-3,
                *self.compute.last().expect("pushed") as f64 * 1e-3,
                *self.lateness.last().expect("pushed") as f64 * 1e-3,
                self.h_ns * 1e-3
            );
        }
        Ok(())
    }
}

/// p50 / p99 / p99.9 / max of a distribution (us).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Percentiles {
    /// Median (us).
    pub p50: f64,
    /// 99th percentile (us).
    pub p99: f64,
    /// 99.9th percentile (us).
    pub p99_9: f64,
    /// Maximum (us).
    pub max: f64,
}

impl Percentiles {
    /// Of values in ns (nearest-rank percentiles).
    pub fn of(values_ns: impl Iterator<Item = u32>) -> Percentiles {
        let mut v: Vec<u32> = values_ns.collect();
        v.sort_unstable();
        let at = |q: f64| {
            if v.is_empty() {
                return 0.0;
            }
            let i = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1;
            v[i] as f64 * 1e-3
        };
        Percentiles {
            p50: at(0.5),
            p99: at(0.99),
            p99_9: at(0.999),
            max: at(1.0),
        }
    }
}

/// The statistics of a paced run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RealtimeReport {
    /// Steps run.
    pub steps: usize,
    /// The step budget (us): the communication step.
    pub budget_us: f64,
    /// Steps that finished after the next release.
    pub misses: usize,
    /// The longest run of consecutive misses.
    pub longest_miss_run: usize,
    /// The first missed step and its time (s).
    pub first_miss: Option<(usize, f64)>,
    /// Release lateness (us).
    pub lateness_us: Percentiles,
    /// Compute time of the whole step (us).
    pub step_compute_us: Percentiles,
    /// Budget minus the longest step compute (us); negative when a step overran.
    pub margin_us: f64,
    /// Per unit: compute time of its calls per step (us).
    pub units: Vec<(String, Percentiles)>,
    /// Per interval unit: (name, steps per interval, compute per interval (us)).
    pub intervals: Vec<(String, usize, Percentiles)>,
    /// The set-up done, and what could not be done.
    pub setup: Vec<String>,
    /// Warnings of the set-up.
    pub warnings: Vec<String>,
    /// The host's load average at the end (1, 5, 15 min).
    pub load_average: String,
    /// Wall time of the paced loop (s).
    pub wall_time_s: f64,
}

impl RealtimeReport {
    /// The report of a finished pacer over `names` units.
    pub fn new(
        p: &Pacer,
        names: &[String],
        h: f64,
        o: &RealtimeOptions,
        setup: (Vec<String>, Vec<String>),
        wall_time_s: f64,
    ) -> Result<RealtimeReport> {
        let n = p.compute.len();
        let mut longest = 0;
        let mut run = 0;
        for &m in &p.missed {
            run = if m { run + 1 } else { 0 };
            longest = longest.max(run);
        }
        let step_compute = Percentiles::of(p.compute.iter().copied());
        let units = names
            .iter()
            .enumerate()
            .map(|(u, name)| {
                (
                    name.clone(),
                    Percentiles::of((0..n).map(|k| p.unit_compute[k * p.units + u])),
                )
            })
            .collect();
        let mut intervals = Vec::new();
        for (name, every) in &o.intervals {
            let Some(u) = names.iter().position(|x| x == name) else {
                bail!("real-time interval of unit {name:?}: no such unit (units: {names:?})");
            };
            if *every == 0 {
                bail!("real-time interval of unit {name:?} must be at least 1 step");
            }
            let per = (0..n / every).map(|i| {
                (i * every..(i + 1) * every)
                    .map(|k| p.unit_compute[k * p.units + u])
                    .fold(0u32, u32::saturating_add)
            });
            intervals.push((name.clone(), *every, Percentiles::of(per)));
        }
        let budget_us = h * 1e6;
        Ok(RealtimeReport {
            steps: n,
            budget_us,
            misses: p.missed.iter().filter(|m| **m).count(),
            longest_miss_run: longest,
            first_miss: p.first_miss.map(|(k, _)| (k, k as f64 * h)),
            lateness_us: Percentiles::of(p.lateness.iter().copied()),
            step_compute_us: step_compute,
            margin_us: budget_us - step_compute.max,
            units,
            intervals,
            setup: setup.0,
            warnings: setup.1,
            load_average: std::fs::read_to_string("/proc/loadavg")
                .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
                .unwrap_or_default(),
            wall_time_s,
        })
    }

    /// The console summary.
    pub fn summary(&self) -> String {
        let row = |name: &str, p: &Percentiles| {
            format!(
                "  {name:<28} {:>9.2} {:>9.2} {:>9.2} {:>9.2}\n",
                p.p50, p.p99, p.p99_9, p.max
            )
        };
        let mut s = format!(
            "real time: {} steps of {:.1} us in {:.3} s wall; {} deadline misses (longest run {}){}; margin {:.1} us; load average {}\n",
            self.steps,
            self.budget_us,
            self.wall_time_s,
            self.misses,
            self.longest_miss_run,
            self.first_miss
                .map(|(k, t)| format!(", first at step {k} (t = {t} s)"))
                .unwrap_or_default(),
            self.margin_us,
            self.load_average
        );
        s += &format!(
            "  {:<28} {:>9} {:>9} {:>9} {:>9}\n",
            "(us)", "p50", "p99", "p99.9", "max"
        );
        s += &row("release lateness", &self.lateness_us);
        s += &row("step compute", &self.step_compute_us);
        for (name, p) in &self.units {
            s += &row(&format!("  {name}, per step"), p);
        }
        for (name, every, p) in &self.intervals {
            s += &row(&format!("  {name}, per {every}-step interval"), p);
        }
        for d in &self.setup {
            s += &format!("  set-up: {d}\n");
        }
        for w in &self.warnings {
            s += &format!("  warning: {w}\n");
        }
        s
    }
}

struct Hist {
    counts: Vec<u64>,
    edges: Vec<f64>,
    hi: f64,
    top: f64,
    budget_us: f64,
    caption: String,
}

fn draw_hist<DB: plotters::prelude::DrawingBackend>(
    area: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    h: &Hist,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    let e = |e: &dyn std::fmt::Debug| anyhow::anyhow!("{e:?}");
    area.fill(&WHITE).map_err(|x| e(&x))?;
    let mut ch = ChartBuilder::on(&area)
        .caption(&h.caption, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((0.1f64..h.hi).log_scale(), (0.5f64..h.top).log_scale())
        .map_err(|x| e(&x))?;
    ch.configure_mesh()
        .x_desc("step compute time (us)")
        .y_desc("steps")
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|x| e(&x))?;
    ch.draw_series((0..h.counts.len()).filter(|&i| h.counts[i] > 0).map(|i| {
        Rectangle::new(
            [(h.edges[i], 0.5), (h.edges[i + 1], h.counts[i] as f64)],
            BLUE.mix(0.6).filled(),
        )
    }))
    .map_err(|x| e(&x))?;
    ch.draw_series(LineSeries::new(
        [(h.budget_us, 0.5), (h.budget_us, h.top)],
        RED.stroke_width(2),
    ))
    .map_err(|x| e(&x))?
    .label(format!("budget {:.1} us", h.budget_us))
    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED.stroke_width(2)));
    ch.configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(|x| e(&x))?;
    area.present().map_err(|x| e(&x))?;
    Ok(())
}

/// The histogram of step compute times (log-spaced bins from 0.1 us, log counts) with the
/// budget marked, as `<stem>.png` and `<stem>.svg`.
pub fn histogram(p: &Pacer, budget_us: f64, stem: &Path) -> Result<Vec<PathBuf>> {
    use plotters::prelude::*;
    srths_uq::plots::ensure_font().map_err(|e| anyhow::anyhow!(e))?;
    let us: Vec<f64> = p
        .compute
        .iter()
        .map(|&c| (c as f64 * 1e-3).max(0.1))
        .collect();
    let hi = us.iter().fold(budget_us * 1.5, |m, x| m.max(*x * 1.2));
    let bins = 60;
    let (lo_l, hi_l) = (0.1f64.log10(), hi.log10());
    let edges: Vec<f64> = (0..=bins)
        .map(|i| 10f64.powf(lo_l + (hi_l - lo_l) * i as f64 / bins as f64))
        .collect();
    let mut counts = vec![0u64; bins];
    for x in &us {
        let i = (((x.log10() - lo_l) / (hi_l - lo_l)) * bins as f64).floor() as usize;
        counts[i.min(bins - 1)] += 1;
    }
    let h = Hist {
        top: counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 2.0,
        counts,
        edges,
        hi,
        budget_us,
        caption: format!(
            "Step compute time, {} steps ({} misses); budget {:.1} us",
            us.len(),
            p.missed.iter().filter(|m| **m).count(),
            budget_us
        ),
    };
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    draw_hist(
        BitMapBackend::new(&png, (1000, 500)).into_drawing_area(),
        &h,
    )?;
    draw_hist(SVGBackend::new(&svg, (1000, 500)).into_drawing_area(), &h)?;
    Ok(vec![png, svg])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let p = Percentiles::of((1..=1000).map(|x| x * 1000));
        assert_eq!(
            (p.p50, p.p99, p.p99_9, p.max),
            (500.0, 990.0, 999.0, 1000.0)
        );
    }
}
