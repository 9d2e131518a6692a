//! The Kriging mean predictor m(x) = f(x)^T beta + sum_j gamma_j r(x, x_j) on its own, laid
//! out for speed: training inputs stored input by input and pre-multiplied by c / theta_k
//! (c = sqrt 5 or sqrt 3), so that a kernel value costs one square root (ellipsoidal) and one
//! vectorised exponential per training point, without a division; no allocation per point.

use crate::fastmath::{dot_lanes, exp_neg};
use crate::kriging::{
    Anisotropy, Kernel, KrigingData, Matern, MaternFamily, Nu32, Nu52, Standardiser, Trend,
};
use multiversion::multiversion;

/// What the mean predictor needs from a fitted Kriging model.
#[derive(Debug, Clone)]
pub(crate) struct MeanPredictor {
    family: MaternFamily,
    ellipsoidal: bool,
    /// standardisation of the physical inputs (the training data's)
    standardiser: Standardiser,
    trend: Trend,
    /// c / theta_k
    w: Vec<f64>,
    /// training inputs in kernel units: input k at cols[k * n..(k + 1) * n]
    cols: Vec<f64>,
    beta: Vec<f64>,
    gamma: Vec<f64>,
}

impl MeanPredictor {
    /// From the training data, the correlation lengths, the trend coefficients and the
    /// weights gamma = R^-1 (y - F beta).
    pub(crate) fn new(
        kernel: &Kernel,
        data: &KrigingData,
        theta: &[f64],
        beta: &[f64],
        gamma: &[f64],
    ) -> Self {
        let x = data.x();
        let c = kernel.family.constant();
        let w: Vec<f64> = theta.iter().map(|t| c / t).collect();
        let cols = (0..w.len())
            .flat_map(|k| x.iter().map(move |r| r[k]))
            .enumerate()
            .map(|(i, v)| v * w[i / x.len()])
            .collect();
        MeanPredictor {
            family: kernel.family,
            ellipsoidal: kernel.anisotropy == Anisotropy::Ellipsoidal,
            standardiser: data.standardiser().clone(),
            trend: data.trend(),
            w,
            cols,
            beta: beta.to_vec(),
            gamma: gamma.to_vec(),
        }
    }

    /// Scratch length `predict_into` needs.
    fn scratch_len(&self) -> usize {
        2 * self.gamma.len() + 2 * self.w.len()
    }

    /// Means at physical points `x` written into `out` (same length).
    pub(crate) fn predict_into(&self, x: &[Vec<f64>], out: &mut [f64], scratch: &mut Vec<f64>) {
        scratch.resize(self.scratch_len(), 0.0);
        predict_block(self, x, out, scratch);
    }

    /// Mean at one physical point.
    pub(crate) fn predict(&self, x: &[f64]) -> f64 {
        let mut out = [0.0];
        self.predict_into(&[x.to_vec()], &mut out, &mut Vec::new());
        out[0]
    }

    /// Mean at one physical point, and the correlations r(x, x_j) with every training point
    /// into `r` (length n), as the mean used them.
    pub(crate) fn predict_with_correlations(&self, x: &[f64], r: &mut [f64]) -> f64 {
        let mut scratch = vec![0.0; self.scratch_len()];
        let mut out = [0.0];
        predict_block(self, &[x.to_vec()], &mut out, &mut scratch);
        r.copy_from_slice(&scratch[..self.gamma.len()]);
        out[0]
    }
}

#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
fn predict_block(m: &MeanPredictor, x: &[Vec<f64>], out: &mut [f64], scratch: &mut [f64]) {
    match (m.ellipsoidal, m.family) {
        (true, MaternFamily::Matern52) => predict_points::<true, Nu52>(m, x, out, scratch),
        (true, MaternFamily::Matern32) => predict_points::<true, Nu32>(m, x, out, scratch),
        (false, MaternFamily::Matern52) => predict_points::<false, Nu52>(m, x, out, scratch),
        (false, MaternFamily::Matern32) => predict_points::<false, Nu32>(m, x, out, scratch),
    }
}

#[inline(always)]
fn predict_points<const ELL: bool, M: Matern>(
    m: &MeanPredictor,
    x: &[Vec<f64>],
    out: &mut [f64],
    scratch: &mut [f64],
) {
    let n = m.gamma.len();
    let d = m.w.len();
    let (acc, rest) = scratch.split_at_mut(n);
    let (poly, rest) = rest.split_at_mut(n);
    let (xs, p) = rest.split_at_mut(d);
    for (o, r) in out.iter_mut().zip(x) {
        m.standardiser.apply_into(r, xs);
        for k in 0..d {
            p[k] = xs[k] * m.w[k];
        }
        let mean = m.trend.dot(&m.beta, xs);
        kernel_values::<ELL, M>(&m.cols, p, acc, poly);
        *o = mean + dot_lanes(&m.gamma, acc);
    }
}

/// acc[j] = r(p, x_j) for every training point (p and `cols` in kernel units).
#[inline(always)]
fn kernel_values<const ELL: bool, M: Matern>(
    cols: &[f64],
    p: &[f64],
    acc: &mut [f64],
    poly: &mut [f64],
) {
    let n = acc.len();
    acc.fill(0.0);
    if ELL {
        for (k, &pk) in p.iter().enumerate() {
            for (a, &xj) in acc.iter_mut().zip(&cols[k * n..(k + 1) * n]) {
                let v = pk - xj;
                *a += v * v;
            }
        }
        for a in acc.iter_mut() {
            let s = a.sqrt();
            *a = M::poly(s) * exp_neg(-s);
        }
    } else {
        poly.fill(1.0);
        for (k, &pk) in p.iter().enumerate() {
            for ((a, q), &xj) in acc
                .iter_mut()
                .zip(poly.iter_mut())
                .zip(&cols[k * n..(k + 1) * n])
            {
                let s = (pk - xj).abs();
                *q *= M::poly(s);
                *a += s;
            }
        }
        for (a, q) in acc.iter_mut().zip(poly.iter()) {
            *a = q * exp_neg(-*a);
        }
    }
}
