//! The real-time mode on this machine (`cargo bench -p srths --bench realtime`): a 30 s paced
//! run of the paper's study through the FMUs (El Centro at 40 %, the first 30 s), with its
//! deadline misses, release lateness and compute percentiles per step, per unit and per
//! controller interval, and the host's load. Target: 0 misses on an idle machine (these are
//! shared machines: the figures say what the host's noise does).

use srths::fmu_backend::default_fmu_dir;
use srths::realtime::RealtimeOptions;
use srths::study::Study;
use srths::{BackendKind, Session};

fn main() {
    let mut study = Study::default_study(&default_fmu_dir()).expect("the built-in study");
    study
        .apply_sets(&["excitation.duration=30".into(), "excitation.tail=0".into()])
        .expect("settings");
    let s = Session::open(study, BackendKind::Fmu).unwrap_or_else(|e| {
        panic!("{e:#}\n(the benchmark needs the FMUs: run `bash scripts/build-fmus` first)")
    });
    let o = RealtimeOptions {
        cpu: std::env::var("SRTHS_RT_CPU")
            .ok()
            .and_then(|c| c.parse().ok()),
        ..s.system.study.realtime_options.clone()
    };
    let (_, report, _) = srths::run::realtime_run(
        &s.system,
        s.backend.as_ref(),
        &s.record,
        &s.system.study.signals,
        &o,
    )
    .expect("paced run");
    println!("paced run of the paper's study, 30 s of El Centro through the FMUs:");
    print!("{}", report.summary());
}
