//! Validation of surrogates: the seeded 80/20 split of docs/paper-comparison.md and the relative
//! generalisation error sum (y - y_hat)^2 / sum (y - mean y)^2.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

/// Relative generalisation error of predictions `y_hat` against observations `y`:
/// sum (y - y_hat)^2 / sum (y - mean y)^2 (the mean taken over `y`). NaN if `y` is constant.
pub fn relative_error(y: &[f64], y_hat: &[f64]) -> f64 {
    let n = y.len() as f64;
    let m = y.iter().sum::<f64>() / n;
    let num: f64 = y.iter().zip(y_hat).map(|(a, b)| (a - b).powi(2)).sum();
    let den: f64 = y.iter().map(|a| (a - m).powi(2)).sum();
    if den > 0.0 { num / den } else { f64::NAN }
}

/// Seeded split of `n` sample indices into training and validation sets: the indices are
/// shuffled with `ChaCha8Rng::seed_from_u64(seed)` and the first round(train_fraction * n)
/// form the training set (both sets returned sorted).
pub fn split_indices(n: usize, train_fraction: f64, seed: u64) -> (Vec<usize>, Vec<usize>) {
    let mut idx: Vec<usize> = (0..n).collect();
    idx.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let k = ((train_fraction * n as f64).round() as usize).min(n);
    let mut train = idx[..k].to_vec();
    let mut valid = idx[k..].to_vec();
    train.sort_unstable();
    valid.sort_unstable();
    (train, valid)
}

/// Picks the rows of `x` at `idx`.
pub fn take<T: Clone>(x: &[T], idx: &[usize]) -> Vec<T> {
    idx.iter().map(|&i| x[i].clone()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_is_a_seeded_partition() {
        let (t, v) = split_indices(200, 0.8, 11);
        assert_eq!((t.len(), v.len()), (160, 40));
        let mut all: Vec<usize> = t.iter().chain(&v).copied().collect();
        all.sort_unstable();
        assert_eq!(all, (0..200).collect::<Vec<_>>());
        assert_eq!(split_indices(200, 0.8, 11), (t, v));
    }

    #[test]
    fn relative_error_of_the_mean_predictor_is_one() {
        let y = [1.0, 2.0, 4.0, 7.0];
        assert_eq!(relative_error(&y, &y), 0.0);
        assert!((relative_error(&y, &[3.5; 4]) - 1.0).abs() < 1e-15);
    }
}
