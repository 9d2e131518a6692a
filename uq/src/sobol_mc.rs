//! Monte Carlo Sobol' indices of any model (e.g. a surrogate): Saltelli-type pick-freeze
//! sampling with matrices A, B, A_B^(i) and B_A^(i); first-order indices by the Saltelli (2010)
//! estimator, total indices by the Jansen (1999) estimator, closed second-order indices from
//! f(B_A^(i)) f(A_B^(j)) (Saltelli 2002). Outputs are centred by their sample mean first (the
//! estimators are badly biased otherwise). Percentile bootstrap confidence intervals.

use crate::input::Inputs;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

/// Options of the Monte Carlo estimation.
#[derive(Debug, Clone, Copy)]
pub struct SobolMcOptions {
    /// Base sample size N (rows of A and B).
    pub n: usize,
    /// Also estimate second-order indices (N d more evaluations).
    pub second_order: bool,
    /// Bootstrap replicates for the confidence intervals (0: none).
    pub bootstrap: usize,
    /// Confidence level of the intervals (e.g. 0.95).
    pub confidence: f64,
    /// Seed of the sampling (ChaCha8) and of the bootstrap.
    pub seed: u64,
}

impl Default for SobolMcOptions {
    fn default() -> Self {
        SobolMcOptions {
            n: 20_000,
            second_order: true,
            bootstrap: 200,
            confidence: 0.95,
            seed: 1,
        }
    }
}

/// An estimate with its bootstrap interval.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Estimate {
    /// The point estimate.
    pub value: f64,
    /// Lower bound of the bootstrap interval (at [`SobolMcOptions::confidence`]).
    pub low: f64,
    /// Upper bound of the bootstrap interval.
    pub high: f64,
}

/// Monte Carlo Sobol' indices.
#[derive(Debug, Clone, Serialize)]
pub struct SobolMc {
    /// First-order indices S_i, one per input in the order of the inputs.
    pub first: Vec<Estimate>,
    /// Total indices S_Ti, one per input in the order of the inputs.
    pub total: Vec<Estimate>,
    /// (i, j, S_ij) for i < j (empty unless requested).
    pub second: Vec<(usize, usize, Estimate)>,
    /// Model evaluations used.
    pub evaluations: usize,
}

/// Point estimates of one (bootstrap) replicate: first-order, total, second-order.
type Replicate = (Vec<f64>, Vec<f64>, Vec<f64>);

struct Outputs {
    a: Vec<f64>,
    b: Vec<f64>,
    ab: Vec<Vec<f64>>,
    ba: Vec<Vec<f64>>,
}

/// Point estimates from the outputs restricted to rows `rows`.
fn estimate(o: &Outputs, rows: &[usize], second: bool) -> Replicate {
    let n = rows.len() as f64;
    let d = o.ab.len();
    let mean = rows.iter().map(|&r| o.a[r] + o.b[r]).sum::<f64>() / (2.0 * n);
    let var = rows
        .iter()
        .map(|&r| (o.a[r] - mean).powi(2) + (o.b[r] - mean).powi(2))
        .sum::<f64>()
        / (2.0 * n - 1.0);
    let mut first = vec![0.0; d];
    let mut total = vec![0.0; d];
    for i in 0..d {
        let (mut s1, mut st) = (0.0, 0.0);
        for &r in rows {
            let (fa, fb, fab) = (o.a[r] - mean, o.b[r] - mean, o.ab[i][r] - mean);
            s1 += fb * (fab - fa);
            st += (fa - fab).powi(2);
        }
        first[i] = s1 / n / var;
        total[i] = st / (2.0 * n) / var;
    }
    let mut sec = Vec::new();
    if second {
        let c0 = rows
            .iter()
            .map(|&r| (o.a[r] - mean) * (o.b[r] - mean))
            .sum::<f64>()
            / n;
        for i in 0..d {
            for j in i + 1..d {
                let vc = rows
                    .iter()
                    .map(|&r| (o.ba[i][r] - mean) * (o.ab[j][r] - mean))
                    .sum::<f64>()
                    / n
                    - c0;
                sec.push(vc / var - first[i] - first[j]);
            }
        }
    }
    (first, total, sec)
}

/// Monte Carlo Sobol' indices of `model` (a batch evaluator of physical points) under `inputs`.
pub fn sobol_indices<F>(inputs: &Inputs, model: F, opts: &SobolMcOptions) -> Result<SobolMc, String>
where
    F: Fn(&[Vec<f64>]) -> Vec<f64>,
{
    let d = inputs.dim();
    let n = opts.n;
    if n < 10 {
        return Err(format!("sobol: base sample size must be >= 10, got {n}"));
    }
    if !(opts.confidence > 0.0 && opts.confidence < 1.0) {
        return Err(format!(
            "sobol: confidence must be in (0, 1), got {}",
            opts.confidence
        ));
    }
    let unit = crate::lhs::monte_carlo(n, 2 * d, opts.seed);
    let a: Vec<Vec<f64>> = unit.iter().map(|r| inputs.from_unit(&r[..d])).collect();
    let b: Vec<Vec<f64>> = unit.iter().map(|r| inputs.from_unit(&r[d..])).collect();
    let mut all: Vec<Vec<f64>> = Vec::with_capacity(n * (2 + d * (1 + opts.second_order as usize)));
    all.extend(a.iter().cloned());
    all.extend(b.iter().cloned());
    for i in 0..d {
        all.extend(a.iter().zip(&b).map(|(ra, rb)| {
            let mut r = ra.clone();
            r[i] = rb[i];
            r
        }));
    }
    if opts.second_order {
        for i in 0..d {
            all.extend(a.iter().zip(&b).map(|(ra, rb)| {
                let mut r = rb.clone();
                r[i] = ra[i];
                r
            }));
        }
    }
    let y = model(&all);
    if y.len() != all.len() {
        return Err(format!(
            "sobol: the model returned {} values for {} points",
            y.len(),
            all.len()
        ));
    }
    if y.iter().any(|v| !v.is_finite()) {
        return Err("sobol: the model returned non-finite values".into());
    }
    let chunk = |k: usize| y[k * n..(k + 1) * n].to_vec();
    let o = Outputs {
        a: chunk(0),
        b: chunk(1),
        ab: (0..d).map(|i| chunk(2 + i)).collect(),
        ba: if opts.second_order {
            (0..d).map(|i| chunk(2 + d + i)).collect()
        } else {
            Vec::new()
        },
    };
    let rows: Vec<usize> = (0..n).collect();
    let (f, t, s) = estimate(&o, &rows, opts.second_order);
    let reps: Vec<Replicate> = (0..opts.bootstrap)
        .into_par_iter()
        .map(|k| {
            let mut rng = ChaCha8Rng::seed_from_u64(
                opts.seed.wrapping_add(0x9e37_79b9).wrapping_add(k as u64),
            );
            let rows: Vec<usize> = (0..n).map(|_| rng.random_range(0..n)).collect();
            estimate(&o, &rows, opts.second_order)
        })
        .collect();
    let alpha = 0.5 * (1.0 - opts.confidence);
    let interval = |value: f64, pick: &dyn Fn(&Replicate) -> f64| {
        if reps.is_empty() {
            return Estimate {
                value,
                low: value,
                high: value,
            };
        }
        let mut v: Vec<f64> = reps.iter().map(pick).collect();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((p * (v.len() - 1) as f64).round() as usize).min(v.len() - 1)];
        Estimate {
            value,
            low: q(alpha),
            high: q(1.0 - alpha),
        }
    };
    let first = (0..d).map(|i| interval(f[i], &|r| r.0[i])).collect();
    let total = (0..d).map(|i| interval(t[i], &|r| r.1[i])).collect();
    let mut second = Vec::new();
    let mut k = 0;
    if opts.second_order {
        for i in 0..d {
            for j in i + 1..d {
                let kk = k;
                second.push((i, j, interval(s[kk], &|r| r.2[kk])));
                k += 1;
            }
        }
    }
    Ok(SobolMc {
        first,
        total,
        second,
        evaluations: y.len(),
    })
}
