//! A product of powers of six lognormal inputs (the campaign's Table 1 marginals), whose Sobol'
//! indices are known in closed form: sparse PCE indices (analytic) and Monte Carlo indices on
//! the PCE within 0.02 of exact; the Monte Carlo estimator converges with the sample size.

use srths_uq::pce::{Pce, PceOptions};
use srths_uq::sobol_mc::{SobolMcOptions, sobol_indices};
use srths_uq::testfns::PowerProduct;

fn fitted() -> (PowerProduct, Pce) {
    let f = PowerProduct::campaign_like();
    let x = f.inputs.sample_lhs(200, 5);
    let y: Vec<f64> = x.iter().map(|r| f.eval(r)).collect();
    let pce = Pce::fit(&f.inputs, &x, &y, &PceOptions::default()).unwrap();
    (f, pce)
}

#[test]
fn pce_and_monte_carlo_indices_match_the_closed_form() {
    let (f, pce) = fitted();
    let (s1, st) = (f.first_order(), f.total());
    let s = pce.sobol();
    println!(
        "PCE degree {} terms {}: total {:?} exact {:?}",
        pce.degree,
        pce.terms(),
        s.total,
        st
    );
    for i in 0..6 {
        assert!(
            (s.first[i] - s1[i]).abs() < 0.02,
            "PCE S_{i}: {} vs {}",
            s.first[i],
            s1[i]
        );
        assert!(
            (s.total[i] - st[i]).abs() < 0.02,
            "PCE S_T{i}: {} vs {}",
            s.total[i],
            st[i]
        );
    }
    let (_, _, v12) = s
        .second
        .iter()
        .copied()
        .find(|(i, j, _)| (*i, *j) == (1, 2))
        .unwrap();
    assert!((v12 - f.second_order(1, 2)).abs() < 0.02);

    let opts = SobolMcOptions {
        n: 20_000,
        bootstrap: 50,
        ..SobolMcOptions::default()
    };
    let mc = sobol_indices(&f.inputs, |x| pce.eval_many(x), &opts).unwrap();
    for i in 0..6 {
        assert!(
            (mc.first[i].value - s1[i]).abs() < 0.02,
            "MC S_{i}: {:?} vs {}",
            mc.first[i],
            s1[i]
        );
        assert!(
            (mc.total[i].value - st[i]).abs() < 0.02,
            "MC S_T{i}: {:?} vs {}",
            mc.total[i],
            st[i]
        );
        assert!(mc.total[i].low <= mc.total[i].value && mc.total[i].value <= mc.total[i].high);
    }
    let (_, _, m12) = mc
        .second
        .iter()
        .copied()
        .find(|(i, j, _)| (*i, *j) == (1, 2))
        .unwrap();
    assert!(
        (m12.value - f.second_order(1, 2)).abs() < 0.02,
        "MC S_23 {:?}",
        m12
    );
}

#[test]
fn monte_carlo_error_shrinks_with_four_times_the_samples() {
    // the exact model itself (no surrogate error): RMS error over replicates at N and 4N
    let f = PowerProduct::campaign_like();
    let (s1, st) = (f.first_order(), f.total());
    let rms = |n: usize| {
        let mut s = 0.0;
        let reps = 12;
        for r in 0..reps {
            let opts = SobolMcOptions {
                n,
                bootstrap: 0,
                second_order: false,
                seed: 1000 + r,
                ..SobolMcOptions::default()
            };
            let mc =
                sobol_indices(&f.inputs, |x| x.iter().map(|p| f.eval(p)).collect(), &opts).unwrap();
            for i in 0..6 {
                s += (mc.first[i].value - s1[i]).powi(2) + (mc.total[i].value - st[i]).powi(2);
            }
        }
        (s / (12.0 * reps as f64)).sqrt()
    };
    let (e1, e4) = (rms(2000), rms(8000));
    println!("Monte Carlo Sobol' RMS error: N = 2000: {e1:.4}, 4N: {e4:.4}");
    // the error of a Monte Carlo estimator falls as N^-1/2: about half at 4N
    assert!(e4 < 0.7 * e1, "{e4} vs {e1}");
}
