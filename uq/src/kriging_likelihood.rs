//! The concentrated (profile) Gaussian-process log-likelihood of universal Kriging and its
//! gradient with respect to ln(theta), from one Cholesky factorisation of the correlation
//! matrix per evaluation: the trend is eliminated analytically (GLS on the whitened trend
//! L^-1 F), the process variance takes its ML value, and R^-1 for the gradient comes from the
//! same factor (about n^3 / 3 multiply-adds). Buffers live in a per-thread workspace, so an
//! evaluation allocates nothing once the thread has done one.

use crate::dense::{back_solve, cholesky_in_place, forward_solve_many, inverse_from_cholesky};
use crate::fastmath::{dot, exp_neg, sum_lanes};
use crate::kriging::{Anisotropy, Kernel, KrigingData, Matern, MaternFamily, Nu32, Nu52};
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

/// Correlation of every pair and, for the ellipsoidal kernel, the factor of its derivative
/// ([`Matern::ellipsoidal_factor`]).
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
fn pair_correlations(
    data: &KrigingData,
    kernel: &Kernel,
    theta: &[f64],
    corr: &mut [f64],
    aux: &mut [f64],
) {
    match kernel.family {
        MaternFamily::Matern52 => pair_correlations_of::<Nu52>(data, kernel, theta, corr, aux),
        MaternFamily::Matern32 => pair_correlations_of::<Nu32>(data, kernel, theta, corr, aux),
    }
}

#[inline(always)]
fn pair_correlations_of<M: Matern>(
    data: &KrigingData,
    kernel: &Kernel,
    theta: &[f64],
    corr: &mut [f64],
    aux: &mut [f64],
) {
    let pairs = corr.len();
    let c = M::c();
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
                *r = M::poly(s) * e;
                *x = M::ellipsoidal_factor(c2, s, e);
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
                    *p *= M::poly(s);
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
    let n = data.len();
    let p = data.trend().len();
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
    let n = data.len();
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
                        kernel.family,
                    )
                })
                .collect()
        }
    }
}

/// sum_q w_q f(s_q), s_q = ck |d_q|, f the relative derivative of the 1-D Matern factor
/// with respect to ln theta ([`Matern::log_derivative`]).
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
fn separable_term(w: &[f64], d: &[f64], ck: f64, family: MaternFamily) -> f64 {
    match family {
        MaternFamily::Matern52 => separable_term_of::<Nu52>(w, d, ck),
        MaternFamily::Matern32 => separable_term_of::<Nu32>(w, d, ck),
    }
}

#[inline(always)]
fn separable_term_of<M: Matern>(w: &[f64], d: &[f64], ck: f64) -> f64 {
    let mut lanes = [0.0; 8];
    let (wc, dc) = (w.chunks_exact(8), d.chunks_exact(8));
    let mut tail = 0.0;
    let f = |dq: f64| M::log_derivative(dq.abs() * ck);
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
