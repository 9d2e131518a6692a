//! The concentrated (profile) Gaussian-process log-likelihood of universal Kriging and its
//! gradient with respect to ln(theta), from one Cholesky factorisation of the correlation
//! matrix per evaluation: the trend is eliminated analytically (GLS on the whitened trend
//! L^-1 F), the process variance takes its ML value, and R^-1 for the gradient comes from the
//! same factor (about n^3 / 3 multiply-adds). Buffers live in a per-thread workspace, so an
//! evaluation allocates nothing once the thread has done one.

use crate::dense::{back_solve, cholesky_in_place, forward_solve_many, inverse_from_cholesky};
use crate::fastmath::{dot, exp_neg, sum_lanes};
use crate::kriging::{Anisotropy, Kernel, KrigingData, MaternFamily};
use multiversion::multiversion;
use std::cell::RefCell;

/// Buffers and results of the last evaluation on this thread.
#[derive(Default)]
pub(crate) struct Workspace {
    /// per pair (i > j, row by row): correlation, and the pair factor of the gradient
    corr: Vec<f64>,
    aux: Vec<f64>,
    /// Cholesky factor of R + nugget I (n x n, row-major lower)
    pub(crate) l: Vec<f64>,
    /// L^-1 [F | y], column by column
    fy: Vec<f64>,
    /// whitened residual L^-1 (y - F beta)
    resid: Vec<f64>,
    pub(crate) beta: Vec<f64>,
    pub(crate) sigma2: f64,
    pub(crate) log_likelihood: f64,
    pub(crate) nugget: f64,
    gram: Vec<f64>,
    w: Vec<f64>,
    rinv: Vec<f64>,
    alpha: Vec<f64>,
}

thread_local! {
    static WORK: RefCell<Workspace> = RefCell::new(Workspace::default());
}

/// Runs `f` with this thread's workspace.
pub(crate) fn with_workspace<T>(f: impl FnOnce(&mut Workspace) -> T) -> T {
    WORK.with(|w| f(&mut w.borrow_mut()))
}

/// Correlation of every pair and, for the ellipsoidal kernel, the factor
/// c^2 (1 + s) / 3 e^-s (5/2) or c^2 e^-s (3/2) of its derivative.
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
fn pair_correlations(
    data: &KrigingData,
    kernel: &Kernel,
    theta: &[f64],
    corr: &mut [f64],
    aux: &mut [f64],
) {
    let pairs = corr.len();
    let c = kernel.family.constant();
    let five = kernel.family == MaternFamily::Matern52;
    corr.fill(0.0);
    match kernel.anisotropy {
        Anisotropy::Ellipsoidal => {
            for (k, t) in theta.iter().enumerate() {
                let ik = c * c / (t * t);
                let col = &data.diff2_by_input[k * pairs..(k + 1) * pairs];
                for (a, &d2) in corr.iter_mut().zip(col) {
                    *a += d2 * ik;
                }
            }
            let c2 = c * c;
            for (r, x) in corr.iter_mut().zip(aux.iter_mut()) {
                let s = r.sqrt();
                let e = exp_neg(-s);
                if five {
                    *r = (1.0 + s + s * s * (1.0 / 3.0)) * e;
                    *x = c2 * (1.0 + s) * (1.0 / 3.0) * e;
                } else {
                    *r = (1.0 + s) * e;
                    *x = c2 * e;
                }
            }
        }
        Anisotropy::Separable => {
            // aux holds the polynomial product, corr the sum of the scaled distances
            aux.fill(1.0);
            for (k, t) in theta.iter().enumerate() {
                let ck = c / t;
                let col = &data.diffs_by_input[k * pairs..(k + 1) * pairs];
                for ((a, p), &dk) in corr.iter_mut().zip(aux.iter_mut()).zip(col) {
                    let s = dk.abs() * ck;
                    *p *= if five {
                        1.0 + s + s * s * (1.0 / 3.0)
                    } else {
                        1.0 + s
                    };
                    *a += s;
                }
            }
            for (r, p) in corr.iter_mut().zip(aux.iter()) {
                *r = p * exp_neg(-*r);
            }
        }
    }
}

/// Evaluates the concentrated log-likelihood at `theta` into `work` (factor, trend, variance,
/// nugget actually used). False if R is not positive definite even with `max_nugget`, or the
/// trend is rank deficient, or the variance is not positive.
pub(crate) fn evaluate(
    data: &KrigingData,
    kernel: &Kernel,
    theta: &[f64],
    nugget0: f64,
    max_nugget: f64,
    work: &mut Workspace,
) -> bool {
    let n = data.x.len();
    let p = data.f.ncols();
    let pairs = n * (n - 1) / 2;
    work.corr.resize(pairs, 0.0);
    work.aux.resize(pairs, 0.0);
    pair_correlations(data, kernel, theta, &mut work.corr, &mut work.aux);
    work.l.resize(n * n, 0.0);
    let mut nugget = nugget0;
    loop {
        for i in 0..n {
            let q = i * i.saturating_sub(1) / 2;
            work.l[i * n..i * n + i].copy_from_slice(&work.corr[q..q + i]);
            work.l[i * n + i] = 1.0 + nugget;
        }
        if cholesky_in_place(&mut work.l, n) {
            break;
        }
        let next = if nugget > 0.0 { nugget * 10.0 } else { 1e-12 };
        if next > max_nugget {
            return false;
        }
        nugget = next;
    }
    // [F~ | y~] = L^-1 [F | y]; GLS by the normal equations of the whitened trend (p x p,
    // well conditioned for a trend in standardised inputs)
    work.fy.clear();
    work.fy.extend_from_slice(data.fy.as_slice());
    forward_solve_many(&work.l, n, &mut work.fy);
    let (ft, yt) = work.fy.split_at(p * n);
    work.gram.resize(p * p, 0.0);
    work.beta.resize(p, 0.0);
    for a in 0..p {
        let fa = &ft[a * n..(a + 1) * n];
        for b in 0..=a {
            work.gram[a * p + b] = dot(fa, &ft[b * n..(b + 1) * n]);
        }
        work.beta[a] = dot(fa, yt);
    }
    if !cholesky_in_place(&mut work.gram, p) {
        return false;
    }
    forward_solve_many(&work.gram, p, &mut work.beta);
    back_solve(&work.gram, p, &mut work.beta);
    work.resid.clear();
    work.resid.extend_from_slice(yt);
    for (a, &b) in work.beta.iter().enumerate() {
        for (r, &f) in work.resid.iter_mut().zip(&ft[a * n..(a + 1) * n]) {
            *r -= b * f;
        }
    }
    let sigma2 = dot(&work.resid, &work.resid) / n as f64;
    if !(sigma2.is_finite() && sigma2 > 0.0) {
        return false;
    }
    let logdet: f64 = (0..n).map(|i| work.l[i * n + i].ln()).sum::<f64>() * 2.0;
    let nf = n as f64;
    work.sigma2 = sigma2;
    work.nugget = nugget;
    work.log_likelihood = -0.5 * (nf * (2.0 * std::f64::consts::PI * sigma2).ln() + logdet + nf);
    true
}

/// Gradient of the log-likelihood of the last `evaluate` with respect to z = ln(theta):
/// d l / d z_k = sum_{i > j} (alpha_i alpha_j / sigma^2 - (R^-1)_ij) dR_ij / dz_k,
/// alpha = R^-1 (y - F beta) (the GLS trend and the ML variance make their own derivatives
/// vanish).
pub(crate) fn gradient(
    data: &KrigingData,
    kernel: &Kernel,
    theta: &[f64],
    work: &mut Workspace,
) -> Vec<f64> {
    let n = data.x.len();
    let pairs = n * (n - 1) / 2;
    work.alpha.clear();
    work.alpha.extend_from_slice(&work.resid);
    back_solve(&work.l, n, &mut work.alpha);
    work.w.resize(n * n, 0.0);
    work.rinv.resize(n * n, 0.0);
    inverse_from_cholesky(&work.l, n, &mut work.w, &mut work.rinv);
    // pair weights, into `w` (reused)
    let wq = &mut work.w[..pairs];
    let mut q = 0;
    for i in 1..n {
        let ai = work.alpha[i] / work.sigma2;
        for j in 0..i {
            wq[q] = ai * work.alpha[j] - work.rinv[i * n + j];
            q += 1;
        }
    }
    let c = kernel.family.constant();
    let five = kernel.family == MaternFamily::Matern52;
    match kernel.anisotropy {
        Anisotropy::Ellipsoidal => {
            for (w, &x) in wq.iter_mut().zip(&work.aux) {
                *w *= x;
            }
            theta
                .iter()
                .enumerate()
                .map(|(k, t)| dot(wq, &data.diff2_by_input[k * pairs..(k + 1) * pairs]) / (t * t))
                .collect()
        }
        Anisotropy::Separable => {
            for (w, &r) in wq.iter_mut().zip(&work.corr) {
                *w *= r;
            }
            theta
                .iter()
                .enumerate()
                .map(|(k, t)| {
                    separable_term(
                        wq,
                        &data.diffs_by_input[k * pairs..(k + 1) * pairs],
                        c / t,
                        five,
                    )
                })
                .collect()
        }
    }
}

/// sum_q w_q f(s_q), s_q = ck |d_q|, f the relative derivative of the 1-D Matern factor
/// with respect to ln theta: s^2 (1 + s) / (3 + 3 s + s^2) (5/2) or s^2 / (1 + s) (3/2).
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
fn separable_term(w: &[f64], d: &[f64], ck: f64, five: bool) -> f64 {
    let mut lanes = [0.0; 8];
    let (wc, dc) = (w.chunks_exact(8), d.chunks_exact(8));
    let mut tail = 0.0;
    let f = |dq: f64| {
        let s = dq.abs() * ck;
        if five {
            s * s * (1.0 + s) / (3.0 + 3.0 * s + s * s)
        } else {
            s * s / (1.0 + s)
        }
    };
    for (&wq, &dq) in wc.remainder().iter().zip(dc.remainder()) {
        tail += wq * f(dq);
    }
    for (a, b) in wc.zip(dc) {
        for l in 0..8 {
            lanes[l] += a[l] * f(b[l]);
        }
    }
    sum_lanes(lanes) + tail
}
