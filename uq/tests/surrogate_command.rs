//! `surrogate_command` end to end on a synthetic 200-run campaign (analytic stand-ins for the
//! QoIs), and its errors on malformed or too small results files.

use srths_uq::synthetic::{
    paper_qois, paper_reference_totals, paper_table1_inputs, synthetic_f, write_synthetic_campaign,
};
use srths_uq::{SurrogateArgs, surrogate_command};
use std::path::PathBuf;

fn paper_args(csv: PathBuf, out: PathBuf) -> SurrogateArgs {
    SurrogateArgs::new(csv, out, paper_table1_inputs(), paper_qois())
}

#[test]
fn synthetic_campaign_to_report_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("results.csv");
    write_synthetic_campaign(&csv, 200, 7).unwrap();
    let out = dir.path().join("out");
    let args = SurrogateArgs {
        density_samples: 20_000,
        sobol_samples: 2_000,
        bootstrap: 20,
        print: false,
        reference_totals: Some(paper_reference_totals()),
        ..paper_args(csv, out.clone())
    };
    let rep = surrogate_command(&args).unwrap();
    assert_eq!(
        (rep.ok_runs, rep.train_runs, rep.validation_runs),
        (200, 160, 40)
    );
    for q in &rep.qois {
        // docs/paper-comparison.md: both surrogates below 4 % on the held-out runs
        assert!(
            q.pce.validation_error < 0.04 && q.kriging.validation_error < 0.04,
            "{}",
            q.name
        );
        let best = q.pce.validation_error.min(q.kriging.validation_error);
        let chosen = if q.chosen == "pce" {
            q.pce.validation_error
        } else {
            q.kriging.validation_error
        };
        assert_eq!(chosen, best);
        // the stand-ins are dominated by L_c, then M
        let t = &q.total_indices;
        assert!(t[1] > 0.7 && t[2] > 0.05 && t[2] < t[1], "{:?}", t);
        let dx = q.density.x[1] - q.density.x[0];
        assert!((q.density.pdf.iter().sum::<f64>() * dx - 1.0).abs() < 1e-3);
    }
    // the analytic mean of the f stand-in is close to the surrogate mean
    let m: f64 = paper_table1_inputs()
        .sample_lhs(20_000, 3)
        .iter()
        .map(|x| synthetic_f(x))
        .sum::<f64>()
        / 20_000.0;
    assert!((rep.qois[1].surrogate_moments.mean / m - 1.0).abs() < 0.01);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("surrogate_report.json")).unwrap())
            .unwrap();
    assert_eq!(json["qois"].as_array().unwrap().len(), 2);
    assert_eq!(json["qois"][1]["unit"], "N");
    assert_eq!(json["qois"][0]["label"], "mean |x1|");
    assert_eq!(json["marginals"][1]["label"], "column length");
    assert_eq!(json["reference_totals"]["label"], "paper (both QoIs)");
    assert_eq!(json["reference_totals"]["total_indices"][0][0], "L_c");
    assert!(
        rep.summary()
            .contains("paper (both QoIs): L_c 85.13 %, M 13.76 %")
    );
    for stem in ["fig8_histograms", "fig9_densities", "fig10_sobol_total"] {
        for ext in ["png", "svg"] {
            let p = out.join(format!("{stem}.{ext}"));
            assert!(
                std::fs::metadata(&p)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{}",
                p.display()
            );
        }
    }
}

#[test]
fn bad_results_files_get_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("small.csv");
    write_synthetic_campaign(&csv, 12, 1).unwrap();
    let e = surrogate_command(&paper_args(csv.clone(), dir.path().join("o"))).unwrap_err();
    assert!(
        e.contains("small.csv") && e.contains("only 12 successful runs"),
        "{e}"
    );
    std::fs::write(&csv, "sample,L_b,L_c\n0,1,2\n").unwrap();
    let e = surrogate_command(&paper_args(csv.clone(), dir.path().join("o"))).unwrap_err();
    assert!(e.contains("missing column"), "{e}");
    let mut args = paper_args(csv.clone(), dir.path().join("o"));
    args.reference_totals = Some(("a study".into(), vec![("L_x".into(), 0.5)]));
    let e = surrogate_command(&args).unwrap_err();
    assert!(e.contains("a study") && e.contains("`L_x`"), "{e}");
    let mut args = paper_args(csv, dir.path().join("o"));
    args.qois.clear();
    let e = surrogate_command(&args).unwrap_err();
    assert!(e.contains("at least one QoI"), "{e}");
}
