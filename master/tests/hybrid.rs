//! The coupled run through the three FMUs against the same coupling in-process, and the nominal
//! run's tracking quality. Needs the FMUs: `bash scripts/build-fmus` (or `$SRTHS_FMU_DIR`).

use srths::excitation::{Excitation, ExcitationSettings};
use srths::fmu_backend::{FmuBackend, default_fmu_dir};
use srths::record::Record;
use srths::run::nominal_run;
use srths::rust_backend::RustBackend;
use srths::wiring::{CAMPAIGN_PROBES, RUN_PROBES};

fn fmus() -> FmuBackend {
    FmuBackend::new(&default_fmu_dir()).unwrap_or_else(|e| {
        panic!("{e:#}\n(these tests need the FMUs: run `bash scripts/build-fmus` first)")
    })
}

fn excitation(duration: Option<f64>, tail: f64) -> Excitation {
    let s = ExcitationSettings {
        max_duration: duration,
        tail,
        ..Default::default()
    };
    Excitation::new(&Record::default_record(), &s).unwrap()
}

#[test]
fn fmu_coupling_equals_in_process_coupling_bit_for_bit() {
    // 5 s of the record (its PGA is at 4.3 s) plus 0.5 s of tail: 22528 steps, every signal.
    let e = excitation(Some(5.0), 0.5);
    let via_fmus = nominal_run(&fmus(), &e, RUN_PROBES).unwrap();
    let in_process = nominal_run(&RustBackend, &e, RUN_PROBES).unwrap();
    assert_eq!(via_fmus.series.names, in_process.series.names);
    assert_eq!(via_fmus.series.time.len(), e.n_steps() + 1);
    for (name, (a, b)) in via_fmus.series.names.iter().zip(
        via_fmus
            .series
            .columns
            .iter()
            .zip(&in_process.series.columns),
    ) {
        let peak = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            peak > 0.0,
            "{name} is identically zero: the coupling is not exercised"
        );
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                x.to_bits() == y.to_bits(),
                "{name} differs at step {k}: FMU {x:e} vs in-process {y:e}"
            );
        }
    }
    assert_eq!(via_fmus.metrics, in_process.metrics);
}

#[test]
fn nominal_run_tracks_as_the_paper_reports() {
    // The whole record plus the 10 s tail, through the FMUs (release binaries, so fast).
    let e = excitation(None, 10.0);
    let out = nominal_run(&fmus(), &e, CAMPAIGN_PROBES).unwrap();
    let m = out.metrics;
    assert!(m.j2 <= 1.9, "J2 = {} % exceeds the paper's 1.9 %", m.j2);
    assert!(m.j1 <= e.step, "J1 = {} s exceeds one step", m.j1);
    // The tracking is not vacuous: the structure moves by millimetres and the damper works.
    assert!(
        m.peak_abs_x1 > 1e-3 && m.peak_abs_x1 < 5e-3,
        "peak x1 {}",
        m.peak_abs_x1
    );
    assert!(m.qoi_mean_abs_f > 50.0, "mean |f| {}", m.qoi_mean_abs_f);
}
