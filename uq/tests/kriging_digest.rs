//! Kriging results bit for bit: digests of the fitted hyperparameters, the likelihood and its
//! gradient, the predictions (mean and variance) and the Monte Carlo Sobol' indices of the mean
//! predictor on fixed inputs, for every kernel, compared with `tests/data/kriging_digest.txt`
//! (made on the code before the declared-once rewrite of issue 17, W10). A digest is FNV-1a of
//! the IEEE bits, so any change in the last bit of any value shows. `SRTHS_BLESS=1` rewrites
//! the file (only for a change that is meant to alter results).

use srths_uq::kriging::{
    Anisotropy, Kernel, Kriging, KrigingData, KrigingOptions, MaternFamily, log_likelihood,
    log_likelihood_gradient,
};
use srths_uq::sobol_mc::{SobolMcOptions, sobol_indices};
use srths_uq::testfns::{PowerProduct, ishigami, ishigami_inputs};
use std::fmt::Write;

fn fnv(values: &[f64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        for b in v.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

fn line(out: &mut String, name: &str, values: &[f64]) {
    writeln!(
        out,
        "{name} n={} fnv={:016x} first={:e}",
        values.len(),
        fnv(values),
        values.first().copied().unwrap_or(f64::NAN)
    )
    .unwrap();
}

fn kernels() -> Vec<Kernel> {
    let mut k = Vec::new();
    for family in [MaternFamily::Matern52, MaternFamily::Matern32] {
        for anisotropy in [Anisotropy::Separable, Anisotropy::Ellipsoidal] {
            k.push(Kernel { family, anisotropy });
        }
    }
    k
}

/// The fitted model's own numbers (hyperparameters, trend, variance, nugget, likelihood, LOO,
/// every candidate).
fn model_numbers(m: &Kriging) -> Vec<(String, Vec<f64>)> {
    let mut cands = Vec::new();
    for (_, ll, loo) in m.candidates() {
        cands.extend([*ll, *loo]);
    }
    vec![
        ("theta".into(), m.theta().to_vec()),
        ("beta".into(), m.beta().to_vec()),
        (
            "sigma2 nugget loglik".into(),
            vec![m.sigma2(), m.nugget(), m.log_likelihood()],
        ),
        ("loo".into(), vec![m.loo()]),
        (format!("candidates {}", m.kernel().name()), cands),
    ]
}

fn digest_problem(
    out: &mut String,
    tag: &str,
    inputs: &srths_uq::input::Inputs,
    y: &dyn Fn(&[f64]) -> f64,
    n: usize,
) {
    let x = inputs.sample_lhs(n, 11);
    let yv: Vec<f64> = x.iter().map(|r| y(r)).collect();
    let probe = inputs.sample_lhs(300, 12);
    let data = KrigingData::new(&x, &yv).unwrap();
    let d = inputs.dim();
    // likelihood and gradient at fixed theta, every kernel
    for k in kernels() {
        let z: Vec<f64> = (0..d).map(|i| 0.4 - 0.15 * i as f64).collect();
        let theta: Vec<f64> = z.iter().map(|v| v.exp()).collect();
        let ll = log_likelihood(&data, &k, &theta, 1e-10).unwrap();
        let (l2, g) = log_likelihood_gradient(&data, &k, &z, 1e-10, 1e-4).unwrap();
        line(out, &format!("{tag} {} loglik", k.name()), &[ll, l2]);
        line(out, &format!("{tag} {} gradient", k.name()), &g);
        let m = Kriging::with_theta(data.clone(), k, theta, 1e-10, 1e-4).unwrap();
        for (name, v) in model_numbers(&m) {
            line(out, &format!("{tag} {} with_theta {name}", k.name()), &v);
        }
        let pm: Vec<f64> = m.predict_mean_many(&probe);
        line(out, &format!("{tag} {} with_theta mean", k.name()), &pm);
        let pv: Vec<f64> = m
            .predict_many(&probe)
            .iter()
            .flat_map(|(a, b)| [*a, *b])
            .collect();
        line(
            out,
            &format!("{tag} {} with_theta mean+variance", k.name()),
            &pv,
        );
    }
    // the maximum-likelihood fit with kernel selection, as the surrogate command runs it
    let opts = KrigingOptions {
        kernels: kernels(),
        seed: 2024 + 17,
        ..KrigingOptions::default()
    };
    let m = Kriging::fit(&x, &yv, &opts).unwrap();
    for (name, v) in model_numbers(&m) {
        line(out, &format!("{tag} fit {name}"), &v);
    }
    line(
        out,
        &format!("{tag} fit mean"),
        &m.predict_mean_many(&probe),
    );
    let single: Vec<f64> = probe.iter().take(20).map(|p| m.predict_mean(p)).collect();
    line(out, &format!("{tag} fit predict_mean"), &single);
    let pv: Vec<f64> = m
        .predict_many(&probe)
        .iter()
        .flat_map(|(a, b)| [*a, *b])
        .collect();
    line(out, &format!("{tag} fit mean+variance"), &pv);
    let mc = sobol_indices(
        inputs,
        |p| m.predict_mean_many(p),
        &SobolMcOptions {
            n: 2000,
            second_order: true,
            bootstrap: 20,
            confidence: 0.95,
            seed: 2024 + 101,
        },
    )
    .unwrap();
    let mut s = Vec::new();
    for e in mc.first.iter().chain(&mc.total) {
        s.extend([e.value, e.low, e.high]);
    }
    for (_, _, e) in &mc.second {
        s.extend([e.value, e.low, e.high]);
    }
    line(out, &format!("{tag} fit sobol"), &s);
}

#[test]
fn kriging_results_are_unchanged_bit_for_bit() {
    let mut out = String::new();
    let ish = ishigami_inputs();
    digest_problem(&mut out, "ishigami", &ish, &|r| ishigami(r, 7.0, 0.1), 40);
    let pp = PowerProduct::campaign_like();
    digest_problem(&mut out, "power", &pp.inputs, &|r| pp.eval(r), 50);
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/kriging_digest.txt");
    if std::env::var_os("SRTHS_BLESS").is_some() {
        std::fs::write(&path, &out).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path).unwrap();
    let diff: Vec<String> = want
        .lines()
        .zip(out.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, b)| format!("  want {a}\n  got  {b}"))
        .collect();
    assert!(
        diff.is_empty() && want.lines().count() == out.lines().count(),
        "Kriging results changed:\n{}",
        diff.join("\n")
    );
}
