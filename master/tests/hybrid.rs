//! The coupled run through the three FMUs against the same coupling in-process, and the nominal
//! run's tracking quality. Needs the FMUs: `bash scripts/build-fmus` (or `$SRTHS_FMU_DIR`).

use srths::fmu_backend::default_fmu_dir;
use srths::study::Study;
use srths::{BackendKind, Session};

/// The paper's study with `sets` applied, through `kind`.
fn paper(kind: BackendKind, sets: &[&str]) -> Session {
    let mut study = Study::default_study(&default_fmu_dir()).unwrap();
    study
        .apply_sets(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>())
        .unwrap();
    Session::open(study, kind).unwrap_or_else(|e| {
        panic!("{e:#}\n(these tests need the FMUs: run `bash scripts/build-fmus` first)")
    })
}

fn qoi(s: &Session, out: &srths::run::RunOutput, column: &str) -> f64 {
    let i = s.system.qoi_index(column).unwrap();
    out.qois[i]
}

#[test]
fn fmu_coupling_equals_in_process_coupling_bit_for_bit() {
    // 5 s of the record (its PGA is at 4.3 s) plus 0.5 s of tail: 22528 steps, every signal.
    let sets = ["excitation.duration=5", "excitation.tail=0.5"];
    let (fmu, rust) = (
        paper(BackendKind::Fmu, &sets),
        paper(BackendKind::Rust, &sets),
    );
    let via_fmus = fmu.nominal_run().unwrap();
    let in_process = rust.nominal_run().unwrap();
    assert_eq!(via_fmus.series.names, in_process.series.names);
    assert_eq!(via_fmus.series.time.len(), 22529);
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
    assert_eq!(via_fmus.qois, in_process.qois);
}

#[test]
fn nominal_run_tracks_as_the_paper_reports() {
    // The whole record plus the 10 s tail, through the FMUs (release binaries, so fast).
    let s = paper(BackendKind::Fmu, &[]);
    let out = s.nominal_run().unwrap();
    let (j1, j2) = (qoi(&s, &out, "J1"), qoi(&s, &out, "J2"));
    assert!(j2 <= 1.9, "J2 = {j2} % exceeds the paper's 1.9 %");
    assert!(j1 <= s.system.study.step, "J1 = {j1} s exceeds one step");
    // The tracking is not vacuous: the structure moves by millimetres and the damper works.
    let x1 = out.series.column("x1_m").unwrap();
    let peak = srths::qoi::peak_abs(x1);
    assert!(peak > 1e-3 && peak < 5e-3, "peak x1 {peak}");
    let f = qoi(&s, &out, "qoi_mean_abs_f");
    assert!(f > 50.0, "mean |f| {f}");
}
