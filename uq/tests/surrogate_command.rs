//! `surrogate_command` end to end on a synthetic 200-run campaign (analytic stand-ins for the
//! QoIs), and its errors on malformed or too small results files.

use srths_uq::synthetic::{synthetic_f, write_synthetic_campaign};
use srths_uq::{SurrogateArgs, surrogate_command};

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
        ..SurrogateArgs::new(csv, out.clone())
    };
    let rep = surrogate_command(&args).unwrap();
    assert_eq!(
        (rep.ok_runs, rep.train_runs, rep.validation_runs),
        (200, 160, 40)
    );
    for q in &rep.qois {
        // MODEL.md section 7: both surrogates below 4 % on the held-out runs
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
    let m: f64 = srths_uq::campaign_inputs()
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
    let e = surrogate_command(&SurrogateArgs::new(csv.clone(), dir.path().join("o"))).unwrap_err();
    assert!(
        e.contains("small.csv") && e.contains("only 12 successful runs"),
        "{e}"
    );
    std::fs::write(&csv, "sample,L_b,L_c\n0,1,2\n").unwrap();
    let e = surrogate_command(&SurrogateArgs::new(csv, dir.path().join("o"))).unwrap_err();
    assert!(e.contains("missing column"), "{e}");
}
