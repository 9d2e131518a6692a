//! `surrogate_command` on campaigns that are not the paper's: any number of inputs of any
//! family, any QoIs, names, units and labels taken from the arguments.
//!
//! 1. Three inputs of three families, X1 ~ Normal(mean 1, std 0.5), X2 ~ Uniform(0, 2),
//!    X3 ~ Lognormal(mean 1, std 0.3), and Y = X1 + X2 + X1 (ln X3 - lambda3): in the standard
//!    variables (X1 = 1 + U1 / 2, X2 = 1 + U2, ln X3 - lambda3 = zeta3 U3) an exact degree-2
//!    polynomial, 2 + U1 / 2 + U2 + zeta U3 + zeta U1 U3 / 2, with V = 1/4 + 1/3 + 5/4 zeta^2,
//!    S1 = (1/4) / V, S2 = (1/3) / V, S3 = zeta^2 / V, ST1 = (1/4)(1 + zeta^2) / V, ST2 = S2,
//!    ST3 = (5/4) zeta^2 / V.
//! 2. A truncated normal and a uniform input, X1 ~ N(1, 1) truncated to [0, 1.5],
//!    X2 ~ Uniform(0, 1), Y = X1 + 2 X2: additive, S1 = ST1 = Var1 / (Var1 + 4 Var2),
//!    S2 = ST2 = 4 Var2 / (Var1 + 4 Var2), with the truncated normal's exact variance.

use srths_uq::input::{Distribution, Inputs, Marginal};
use srths_uq::results::write_results;
use srths_uq::{QoiSpec, SurrogateArgs, SurrogateReport, surrogate_command};
use std::path::Path;

/// Writes 200 seeded LHS runs of `f` and runs the command on them (small density and Monte
/// Carlo samples: the analytic PCE indices are what is checked).
fn run(
    dir: &Path,
    inputs: &Inputs,
    qois: &[QoiSpec],
    f: impl Fn(&[f64]) -> Vec<f64>,
) -> SurrogateReport {
    let csv = dir.join("results.csv");
    let rows: Vec<(Vec<f64>, Vec<f64>)> = inputs
        .sample_lhs(200, 11)
        .into_iter()
        .map(|x| {
            let y = f(&x);
            (x, y)
        })
        .collect();
    let cols: Vec<&str> = qois.iter().map(|q| q.column.as_str()).collect();
    write_results(&csv, &inputs.names(), &cols, &rows).unwrap();
    let args = SurrogateArgs {
        density_samples: 5_000,
        sobol_samples: 1_000,
        bootstrap: 10,
        print: false,
        ..SurrogateArgs::new(csv, dir.join("out"), inputs.clone(), qois.to_vec())
    };
    surrogate_command(&args).unwrap()
}

#[test]
fn three_families_match_the_analytic_indices() {
    let inputs = Inputs::new(vec![
        Marginal::new("X1", Distribution::normal(1.0, 0.5).unwrap(), "m")
            .unwrap()
            .with_label("offset"),
        Marginal::new("X2", Distribution::uniform(0.0, 2.0).unwrap(), "s")
            .unwrap()
            .with_label("delay"),
        Marginal::new("X3", Distribution::lognormal(1.0, 0.3).unwrap(), "-")
            .unwrap()
            .with_label("gain"),
    ])
    .unwrap();
    let (lambda3, zeta3) = inputs.marginals[2]
        .distribution
        .lognormal_parameters()
        .unwrap();
    let z2 = (1.0f64 + 0.09).ln();
    assert!((zeta3 * zeta3 - z2).abs() < 1e-15);
    let qois = [QoiSpec::new("y", "J", "response")];
    let dir = tempfile::tempdir().unwrap();
    let rep = run(dir.path(), &inputs, &qois, |x| {
        vec![x[0] + x[1] + x[0] * (x[2].ln() - lambda3)]
    });

    let v = 0.25 + 1.0 / 3.0 + 1.25 * z2;
    let first = [0.25 / v, (1.0 / 3.0) / v, z2 / v];
    let total = [0.25 * (1.0 + z2) / v, (1.0 / 3.0) / v, 1.25 * z2 / v];
    let q = &rep.qois[0];
    let s = &q.pce.sobol;
    let err = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    println!(
        "PCE degree {} q {} terms {} LOO {:e} validation {:e}: first {:?} (exact {first:?}, max error {:e}), total {:?} (exact {total:?}, max error {:e}); variance {} (exact {v})",
        q.pce.degree,
        q.pce.q_norm,
        q.pce.terms,
        q.pce.loo_corrected,
        q.pce.validation_error,
        s.first,
        err(&s.first, &first),
        s.total,
        err(&s.total, &total),
        q.pce.std * q.pce.std,
    );
    // the expansion is exact (5 terms, LOO error 3e-31): the indices come out to rounding
    // (2.8e-16 measured); 1e-12 leaves room for rounding in the least squares, nothing more
    assert!(err(&s.first, &first) < 1e-12);
    assert!(err(&s.total, &total) < 1e-12);
    assert!((q.pce.std * q.pce.std / v - 1.0).abs() < 1e-12);

    // names, units and labels come from the arguments
    assert_eq!(rep.inputs, ["X1", "X2", "X3"]);
    assert_eq!(rep.marginals, inputs.marginals);
    assert_eq!(
        (q.name.as_str(), q.unit.as_str(), q.label.as_str()),
        ("y", "J", "response")
    );
    assert!(rep.reference_totals.is_none());
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/surrogate_report.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(json["marginals"][1]["label"], "delay");
    assert_eq!(json["marginals"][1]["unit"], "s");
    assert_eq!(json["marginals"][1]["distribution"]["kind"], "uniform");
    assert_eq!(json["qois"][0]["label"], "response");
    assert_eq!(
        json["qois"][0]["pce"]["sobol"]["total"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    let svg = std::fs::read_to_string(dir.path().join("out/fig8_histograms.svg")).unwrap();
    for label in [
        "X1, offset (m)",
        "X2, delay (s)",
        "X3, gain (-)",
        "response (J)",
    ] {
        assert!(svg.contains(label), "{label} missing from Fig. 8");
    }
    let svg = std::fs::read_to_string(dir.path().join("out/fig10_sobol_total.svg")).unwrap();
    // the bars are named by the inputs, the series by the QoI's label and the chosen surrogate
    assert!(
        svg.contains("\nX3\n") && svg.contains(&format!("\nresponse ({})\n", q.chosen)),
        "Fig. 10 labels"
    );
}

#[test]
fn truncated_normal_input_through_the_pce() {
    let t = Distribution::truncated_normal(1.0, 1.0, 0.0, 1.5).unwrap();
    let inputs = Inputs::new(vec![
        Marginal::new("a", t, "m").unwrap(),
        Marginal::new("b", Distribution::uniform(0.0, 1.0).unwrap(), "m").unwrap(),
    ])
    .unwrap();
    let qois = [QoiSpec::new("y", "m", "")];
    let dir = tempfile::tempdir().unwrap();
    let rep = run(dir.path(), &inputs, &qois, |x| vec![x[0] + 2.0 * x[1]]);
    let (v1, v2) = (t.std().powi(2), 4.0 / 12.0);
    let exact = [v1 / (v1 + v2), v2 / (v1 + v2)];
    let q = &rep.qois[0];
    let s = &q.pce.sobol;
    let err = |a: &[f64]| {
        a.iter()
            .zip(&exact)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    println!(
        "PCE degree {} q {} terms {} LOO {:e} validation {:e}: first {:?} total {:?} exact {exact:?}: errors {:e} / {:e}; mean {} (exact {}), variance {} (exact {})",
        q.pce.degree,
        q.pce.q_norm,
        q.pce.terms,
        q.pce.loo_corrected,
        q.pce.validation_error,
        s.first,
        s.total,
        err(&s.first),
        err(&s.total),
        q.pce.mean,
        t.mean() + 1.0,
        q.pce.std * q.pce.std,
        v1 + v2,
    );
    // X1 = F^-1(Phi(U1)) is smooth but not a polynomial in U1: the additive expansion
    // (degree 8, 9 terms, validation error 5.8e-8) gives the indices to 1.6e-5 (its variance
    // 2e-5 short of the exact one) and the mean to 5e-5 m (measured); the bounds leave a
    // factor 3 to 4
    assert!(err(&s.first) < 5e-5 && err(&s.total) < 5e-5);
    assert!(
        s.second.iter().all(|&(_, _, v)| v.abs() < 5e-5),
        "{:?}",
        s.second
    );
    assert!((q.pce.mean - (t.mean() + 1.0)).abs() < 2e-4);
    assert_eq!(q.unit, "m");
}
