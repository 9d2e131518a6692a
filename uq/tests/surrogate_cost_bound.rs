//! The surrogate's cost is bounded in the number of runs (issue 12, item 13): beyond
//! `max_kriging_runs` / `max_pce_runs` training runs the fits use a seeded subsample, decided
//! before anything is fitted, and the report says so.

use srths_uq::synthetic::{paper_qois, paper_table1_inputs, write_synthetic_campaign};
use srths_uq::{SurrogateArgs, surrogate_command};

#[test]
fn more_training_runs_than_the_bound_are_subsampled_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("results.csv");
    write_synthetic_campaign(&csv, 200, 7).unwrap();
    let args = SurrogateArgs {
        density_samples: 2_000,
        sobol_samples: 200,
        bootstrap: 20,
        figures: false,
        print: false,
        max_kriging_runs: 60,
        max_pce_runs: 100,
        ..SurrogateArgs::new(
            csv,
            dir.path().join("o"),
            paper_table1_inputs(),
            paper_qois(),
        )
    };
    let rep = surrogate_command(&args).unwrap();
    assert_eq!((rep.train_runs, rep.validation_runs), (160, 40));
    for q in &rep.qois {
        assert_eq!((q.kriging.train_runs, q.pce.train_runs), (60, 100));
        // still a usable surrogate of the stand-ins
        assert!(
            q.kriging.validation_error < 0.2,
            "{}",
            q.kriging.validation_error
        );
    }
    assert_eq!(rep.notes.len(), 2, "{:?}", rep.notes);
    assert!(rep.notes[1].contains("Kriging") && rep.notes[1].contains("60 of the 160"));
    assert!(
        rep.summary()
            .contains("note: the Kriging is fitted on a seeded subsample")
    );
    // the default bounds keep a 160-run campaign whole
    let rep = surrogate_command(&SurrogateArgs {
        max_kriging_runs: srths_uq::command::MAX_KRIGING_RUNS,
        max_pce_runs: srths_uq::command::MAX_PCE_RUNS,
        out_dir: dir.path().join("o2"),
        ..args
    })
    .unwrap();
    assert!(rep.notes.is_empty());
    assert_eq!(rep.qois[0].kriging.train_runs, 160);
}

#[test]
fn a_kriging_fit_too_large_for_memory_is_refused_before_allocating() {
    use srths_uq::kriging::{KrigingData, KrigingError, MAX_FIT_BYTES, fit_bytes};
    // 1e6 rows of 6 inputs would need 4.8e13 bytes of pair differences
    let n = 1_000_000;
    assert!(fit_bytes(n, 6) > 40_000_000_000_000);
    // 48 MB of rows; the fit would need 48 TB
    let row = vec![1.0; 6];
    let x: Vec<Vec<f64>> = std::iter::repeat_n(row, n).collect();
    let y = vec![0.0; n];
    match KrigingData::new(&x, &y) {
        Err(KrigingError::TooLarge { samples, bytes }) => {
            assert_eq!(samples, n);
            assert!(bytes > MAX_FIT_BYTES);
        }
        other => panic!("{other:?}"),
    }
}
