//! Sparse PCE on the Ishigami function (a = 7, b = 0.1, inputs uniform on [-pi, pi]) from 200
//! seeded LHS points: total Sobol' indices within 0.01 of the analytic values and a relative
//! validation error below 1e-3 on 10,000 independent points.

use srths_uq::pce::{Pce, PceOptions};
use srths_uq::testfns::{ishigami, ishigami_indices, ishigami_inputs};
use srths_uq::validation::relative_error;

#[test]
fn ishigami_total_indices_and_validation_error() {
    let inputs = ishigami_inputs();
    let x = inputs.sample_lhs(200, 1);
    let y: Vec<f64> = x.iter().map(|r| ishigami(r, 7.0, 0.1)).collect();
    let pce = Pce::fit(&inputs, &x, &y, &PceOptions::default()).unwrap();
    let xv = srths_uq::lhs::monte_carlo(10_000, 3, 99)
        .iter()
        .map(|p| inputs.from_unit(p))
        .collect::<Vec<_>>();
    let yv: Vec<f64> = xv.iter().map(|r| ishigami(r, 7.0, 0.1)).collect();
    let err = relative_error(&yv, &pce.eval_many(&xv));
    let (first, total, var) = ishigami_indices(7.0, 0.1);
    let s = pce.sobol();
    println!(
        "Ishigami: degree {} q {} terms {} corrected LOO {:.2e} validation {:.2e}; total {:?} (exact {:?})",
        pce.degree,
        pce.q_norm,
        pce.terms(),
        pce.loo_corrected,
        err,
        s.total,
        total
    );
    assert!(err < 1e-3, "validation error {err}");
    for i in 0..3 {
        assert!(
            (s.total[i] - total[i]).abs() < 0.01,
            "S_T{} = {} vs {}",
            i + 1,
            s.total[i],
            total[i]
        );
        assert!(
            (s.first[i] - first[i]).abs() < 0.01,
            "S_{} = {} vs {}",
            i + 1,
            s.first[i],
            first[i]
        );
    }
    // analytic exact mean a/2 and variance
    assert!((pce.mean() - 3.5).abs() < 0.01);
    assert!((pce.variance() / var - 1.0).abs() < 0.01);
    // the only second-order interaction is (x1, x3), S_13 = S_T3
    let s13 = s
        .second
        .iter()
        .find(|(i, j, _)| (*i, *j) == (0, 2))
        .unwrap()
        .2;
    assert!((s13 - total[2]).abs() < 0.01, "S_13 = {s13}");
}
