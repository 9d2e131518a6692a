//! Seeded Latin Hypercube sampling on the unit cube.
//!
//! Generator: `rand_chacha::ChaCha8Rng::seed_from_u64(seed)`. For each dimension in turn
//! (0, 1, ..., dims-1) the sampler shuffles the strata 0..n (Fisher-Yates, `SliceRandom::shuffle`)
//! and then draws one jitter `U ~ Open01` per sample i = 0..n; sample i of that dimension is
//! `(stratum_i + U) / n`, strictly inside (0, 1). Exactly one sample falls in each of the n
//! equal strata of every dimension. The same (n, dims, seed) always gives the same design.

use rand::SeedableRng;
use rand::distr::{Distribution as _, Open01};
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

/// `n` Latin Hypercube samples of dimension `dims` in the open unit cube (0, 1)^dims,
/// returned as `n` rows of `dims` probabilities. Map them to physical inputs with
/// [`crate::input::Inputs::from_unit`] (inverse CDFs).
pub fn latin_hypercube(n: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = vec![vec![0.0; dims]; n];
    let mut strata: Vec<usize> = (0..n).collect();
    for d in 0..dims {
        for (i, s) in strata.iter_mut().enumerate() {
            *s = i;
        }
        strata.shuffle(&mut rng);
        for (i, row) in out.iter_mut().enumerate() {
            let u: f64 = Open01.sample(&mut rng);
            row[d] =
                ((strata[i] as f64 + u) / n as f64).clamp(f64::MIN_POSITIVE, 1.0 - f64::EPSILON);
        }
    }
    out
}

/// Plain Monte Carlo samples in the open unit cube (same generator family), used where
/// independent draws are required (Sobol' estimators, densities).
pub fn monte_carlo(n: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| (0..dims).map(|_| Open01.sample(&mut rng)).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_sample_per_stratum_and_seeded() {
        let n = 200;
        let x = latin_hypercube(n, 6, 42);
        assert_eq!(x.len(), n);
        for d in 0..6 {
            let mut seen = vec![false; n];
            for row in &x {
                assert!(row[d] > 0.0 && row[d] < 1.0);
                let k = (row[d] * n as f64).floor() as usize;
                assert!(!seen[k], "stratum {k} of dimension {d} hit twice");
                seen[k] = true;
            }
        }
        assert_eq!(x, latin_hypercube(n, 6, 42));
        assert_ne!(x, latin_hypercube(n, 6, 43));
    }

    #[test]
    fn dimensions_are_not_correlated() {
        let x = latin_hypercube(2000, 2, 7);
        let m = 0.5;
        let c: f64 = x.iter().map(|r| (r[0] - m) * (r[1] - m)).sum::<f64>() / 2000.0;
        // variance of a uniform is 1/12; the sample correlation of independent columns is O(1/sqrt(n))
        assert!((c * 12.0).abs() < 0.1, "correlation {}", c * 12.0);
    }

    #[test]
    fn empty_designs_are_empty() {
        assert!(latin_hypercube(0, 3, 1).is_empty());
        assert_eq!(latin_hypercube(4, 0, 1), vec![Vec::<f64>::new(); 4]);
    }
}
