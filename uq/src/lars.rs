//! Least-angle regression (LAR, Efron et al. 2004) with the hybrid LARS-OLS selection of
//! Blatman and Sudret (2011): LAR only orders the regressors; every active set along the path
//! is refitted by ordinary least squares, scored by the corrected leave-one-out error, and the
//! best support is returned with its OLS coefficients.
//!
//! The design matrix holds an orthonormal polynomial basis whose column 0 is the constant,
//! which is always kept. LAR works on the other columns, centred and scaled to unit norm.

use crate::fastmath::{Panels, columns_dot, dot, dot_lanes, sum_lanes16};
use multiversion::multiversion;

/// Result of a hybrid LARS-OLS fit.
#[derive(Debug, Clone)]
pub struct LarsFit {
    /// Selected columns of the design (ascending; always contains 0, the constant).
    pub support: Vec<usize>,
    /// OLS coefficients of the selected columns (same order as `support`).
    pub coefficients: Vec<f64>,
    /// Corrected leave-one-out error (relative to the sample variance of y).
    pub loo_corrected: f64,
    /// Plain leave-one-out error (relative to the sample variance of y).
    pub loo: f64,
}

/// Incremental OLS fit by classical Gram-Schmidt with re-orthogonalisation (CGS2), tracking the
/// leave-one-out residuals (from the hat-matrix diagonal, updated column by column) and
/// tr((Psi^T Psi)^-1) of the current active set. Orthonormal columns stored one after the
/// other in one buffer.
struct IncrementalOls<'a> {
    y: &'a [f64],
    n: usize,
    /// orthonormal columns: column j at q[j * n..(j + 1) * n], and the same in panels
    q: Vec<f64>,
    qp: Panels,
    /// R^-1 (upper triangular) by columns, packed: column j (j + 1 entries) at j (j + 1) / 2
    rinv: Vec<f64>,
    fitted: Vec<f64>,
    leverage: Vec<f64>,
    trace_ginv: f64,
    /// scratch: the column being orthogonalised, its R column, the new R^-1 column
    v: Vec<f64>,
    rcol: Vec<f64>,
    newcol: Vec<f64>,
    proj: Vec<f64>,
}

impl<'a> IncrementalOls<'a> {
    fn new(y: &'a [f64]) -> Self {
        let n = y.len();
        IncrementalOls {
            y,
            n,
            q: Vec::new(),
            qp: Panels::new(n),
            rinv: Vec::new(),
            fitted: vec![0.0; n],
            leverage: vec![0.0; n],
            trace_ginv: 0.0,
            v: vec![0.0; n],
            rcol: Vec::new(),
            newcol: Vec::new(),
            proj: Vec::new(),
        }
    }

    /// Adds a column; returns false (and leaves the state unchanged) if it is numerically
    /// dependent on the current ones.
    fn add(&mut self, col: &[f64]) -> bool {
        let (n, k) = (self.n, self.size());
        self.v.copy_from_slice(col);
        let norm0 = dot(col, col).sqrt();
        self.rcol.clear();
        self.rcol.resize(k + 1, 0.0);
        // Gram-Schmidt, repeated once only if the first pass cancelled most of the column
        // ("twice is enough", Kahan / Parlett)
        for pass in 0..2 {
            // classical Gram-Schmidt pass: c = Q^T v, v -= Q c
            self.proj.resize(k, 0.0);
            self.qp.dot_all(&self.v, &mut self.proj);
            subtract_columns(&self.q, n, &self.proj, &mut self.v);
            for (r, c) in self.rcol.iter_mut().zip(&self.proj) {
                *r += c;
            }
            if pass == 0 && dot(&self.v, &self.v).sqrt() > 0.5 * norm0 {
                break;
            }
        }
        let rho = dot(&self.v, &self.v).sqrt();
        if rho.is_nan() || rho <= 1e-10 * norm0.max(1e-300) {
            return false;
        }
        self.rcol[k] = rho;
        let inv_rho = 1.0 / rho;
        self.v.iter_mut().for_each(|x| *x *= inv_rho);
        // new last column of R^-1: [-R^-1 r / rho ; 1 / rho]
        self.newcol.clear();
        self.newcol.resize(k + 1, 0.0);
        for j in 0..k {
            let f = self.rcol[j] * inv_rho;
            let rinv_j = &self.rinv[j * (j + 1) / 2..(j + 1) * (j + 2) / 2];
            for (nc, &val) in self.newcol.iter_mut().zip(rinv_j) {
                *nc -= val * f;
            }
        }
        self.newcol[k] = inv_rho;
        self.trace_ginv += dot(&self.newcol, &self.newcol);
        let qty = dot(&self.v, self.y);
        for ((f, l), vi) in self
            .fitted
            .iter_mut()
            .zip(self.leverage.iter_mut())
            .zip(&self.v)
        {
            *f += vi * qty;
            *l += vi * vi;
        }
        self.q.extend_from_slice(&self.v);
        self.qp.push(&self.v);
        self.rinv.extend_from_slice(&self.newcol);
        true
    }

    fn size(&self) -> usize {
        self.q.len() / self.n
    }

    /// (plain LOO, corrected LOO), both relative to the sample variance of y.
    fn loo(&self, var_y: f64) -> (f64, f64) {
        let n = self.n as f64;
        let p = self.size() as f64;
        let mut s = 0.0;
        for i in 0..self.n {
            let d = 1.0 - self.leverage[i];
            if d < 1e-12 {
                return (f64::INFINITY, f64::INFINITY);
            }
            let e = (self.y[i] - self.fitted[i]) / d;
            s += e * e;
        }
        let loo = s / n / var_y;
        if p >= n {
            return (loo, f64::INFINITY);
        }
        let t = n / (n - p) * (1.0 + self.trace_ginv);
        (loo, loo * t)
    }

    /// OLS coefficients of the columns added so far (in insertion order): R c = Q^T y.
    fn coefficients(&self) -> Vec<f64> {
        let k = self.size();
        let qty: Vec<f64> = self
            .q
            .chunks_exact(self.n)
            .map(|q| dot(q, self.y))
            .collect();
        // c = R^-1 qty ; rinv stored by columns: c_i = sum_j rinv[j][i] qty_j
        let mut c = vec![0.0; k];
        for (j, &t) in qty.iter().enumerate() {
            let col = &self.rinv[j * (j + 1) / 2..(j + 1) * (j + 2) / 2];
            for (ci, &v) in c.iter_mut().zip(col) {
                *ci += v * t;
            }
        }
        c
    }
}

/// v -= sum_k c_k q_k (columns of length n, one after the other).
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
fn subtract_columns(q: &[f64], n: usize, c: &[f64], v: &mut [f64]) {
    for (qk, &ck) in q.chunks_exact(n).zip(c) {
        for (vi, &qi) in v.iter_mut().zip(qk) {
            *vi -= ck * qi;
        }
    }
}

/// u = sum_k w_k x_{a_k} (columns of length n).
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
fn combine_columns(x: &[f64], n: usize, active: &[usize], w: &[f64], u: &mut [f64]) {
    u.fill(0.0);
    for (&a, &wk) in active.iter().zip(w) {
        for (ui, &xi) in u.iter_mut().zip(&x[a * n..(a + 1) * n]) {
            *ui += wk * xi;
        }
    }
}

/// Options of the hybrid LARS-OLS fit.
#[derive(Debug, Clone, Copy)]
pub struct LarsOptions {
    /// Stop the path once the corrected LOO error has not improved for this fraction of the
    /// maximal number of steps (and at least 10 steps); UQLab's "early stop".
    pub early_stop_fraction: f64,
}

impl Default for LarsOptions {
    fn default() -> Self {
        LarsOptions {
            early_stop_fraction: 0.1,
        }
    }
}

thread_local! {
    /// The centred design of the last fit on this thread, kept for its allocation.
    static CENTRED: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
    /// The same columns in panels (for X^T u).
    static PANELS: std::cell::RefCell<Panels> = std::cell::RefCell::new(Panels::new(0));
}

fn check_sizes(entries: usize, n: usize, p: usize, ny: usize) -> Result<(), String> {
    if entries != n * p || ny != n {
        return Err(format!(
            "lars: design has {entries} entries, expected {n} x {p}; y has {ny} entries"
        ));
    }
    Ok(())
}

/// Hybrid LARS-OLS on design `psi` (row-major, n rows x p columns, column 0 constant) and
/// responses `y`. Returns an error if the sizes disagree or y has no variance.
pub fn hybrid_lars(
    psi: &[f64],
    n: usize,
    p: usize,
    y: &[f64],
    opts: LarsOptions,
) -> Result<LarsFit, String> {
    check_sizes(psi.len(), n, p, y.len())?;
    let mut cols = vec![0.0; n * p];
    for (i, row) in psi.chunks_exact(p.max(1)).enumerate() {
        for (j, &v) in row.iter().enumerate() {
            cols[j * n + i] = v;
        }
    }
    hybrid_lars_columns(&cols, n, p, y, opts)
}

/// Hybrid LARS-OLS on a design given column by column (`cols[j * n + i]` = psi_j(x_i),
/// column 0 constant); otherwise as `hybrid_lars`.
pub fn hybrid_lars_columns(
    cols: &[f64],
    n: usize,
    p: usize,
    y: &[f64],
    opts: LarsOptions,
) -> Result<LarsFit, String> {
    check_sizes(cols.len(), n, p, y.len())?;
    if n < 3 || p == 0 {
        return Err(format!(
            "lars: need at least 3 samples and 1 regressor, got n={n}, p={p}"
        ));
    }
    let ymean = y.iter().sum::<f64>() / n as f64;
    let var_y = y.iter().map(|v| (v - ymean).powi(2)).sum::<f64>() / (n as f64 - 1.0);
    if !(var_y.is_finite() && var_y > 0.0) {
        return Err("lars: the responses have no (finite) variance".into());
    }
    let raw = |j: usize| &cols[j * n..(j + 1) * n];
    // columns 1..p, centred and normalised, one after the other
    let m = p - 1;
    let mut xs = CENTRED.with(|b| std::mem::take(&mut *b.borrow_mut()));
    xs.clear();
    xs.extend_from_slice(&cols[n..]);
    // columns that cannot enter: constant ones now, active and numerically dependent ones later
    let mut excluded = vec![false; m];
    for (j, v) in xs.chunks_exact_mut(n).enumerate() {
        let mean = sum_lanes16(v) / n as f64;
        v.iter_mut().for_each(|x| *x -= mean);
        let nrm = dot(v, v).sqrt();
        if nrm > 1e-12 {
            let inv = 1.0 / nrm;
            v.iter_mut().for_each(|x| *x *= inv);
        } else {
            excluded[j] = true;
        }
    }
    let col = |j: usize| &xs[j * n..(j + 1) * n];
    let mut panels = PANELS.with(|b| std::mem::take(&mut *b.borrow_mut()));
    panels.reset(n);
    for v in xs.chunks_exact(n) {
        panels.push(v);
    }
    let yc: Vec<f64> = y.iter().map(|v| v - ymean).collect();

    // OLS tracker with the constant first
    let mut ols = IncrementalOls::new(y);
    ols.add(raw(0));
    let mut best_len = 1usize;
    let (mut best_loo, mut best_corr) = ols.loo(var_y);
    let mut best_step = 0usize;
    let mut order = vec![0usize];

    let max_steps = m.min(n.saturating_sub(2));
    let patience = ((opts.early_stop_fraction * max_steps as f64).ceil() as usize).max(10);

    // LAR state
    let mut c = vec![0.0; m];
    panels.dot_all(&yc, &mut c);
    let mut active: Vec<usize> = Vec::new();
    let mut in_active = vec![false; m];
    // lower-triangular rows of chol(X_A^T X_A), packed: row i at i (i + 1) / 2
    let mut chol: Vec<f64> = Vec::new();
    let (mut xa, mut s, mut z, mut zt) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut u = vec![0.0; n];
    let mut a = vec![0.0; m];
    let mut gbuf = vec![0.0; m];
    let mut step = 0usize;
    let mut next = argmax_abs(&c, &excluded);
    while let Some(j) = next {
        if step >= max_steps {
            break;
        }
        // Cholesky update for column j
        xa.resize(active.len(), 0.0);
        columns_dot(&xs, n, Some(&active), col(j), &mut xa);
        forward_sub(&chol, &mut xa);
        let d2 = dot(col(j), col(j)) - dot(&xa, &xa);
        if d2 <= 1e-12 {
            excluded[j] = true;
            next = argmax_abs(&c, &excluded);
            continue;
        }
        chol.extend_from_slice(&xa);
        chol.push(d2.sqrt());
        active.push(j);
        in_active[j] = true;
        excluded[j] = true;
        step += 1;

        // hybrid OLS score of the new active set
        if ols.add(raw(j + 1)) {
            order.push(j + 1);
            let (loo, corr) = ols.loo(var_y);
            if corr < best_corr {
                best_corr = corr;
                best_loo = loo;
                best_step = step;
                best_len = order.len();
            }
        }
        if step >= best_step + patience || step >= max_steps {
            break;
        }

        // equiangular direction
        let cmax = active.iter().map(|&k| c[k].abs()).fold(0.0, f64::max);
        s.clear();
        s.extend(active.iter().map(|&k| c[k].signum()));
        z.clone_from(&s);
        chol_solve(&chol, &mut z, &mut zt);
        let sz = dot(&s, &z);
        if sz.is_nan() || sz <= 0.0 {
            break;
        }
        let aa = 1.0 / sz.sqrt();
        z.iter_mut().for_each(|v| *v *= aa);
        combine_columns(&xs, n, &active, &z, &mut u);
        panels.dot_all(&u, &mut a);
        step_lengths(&c, &a, &excluded, cmax, aa, &mut gbuf);
        let mut gamma = f64::INFINITY;
        let mut arg = None;
        for (jj, &g) in gbuf.iter().enumerate() {
            if g < gamma {
                gamma = g;
                arg = Some(jj);
            }
        }
        if arg.is_none() {
            break;
        }
        // c -= gamma X^T u (inactive columns from `a`; active ones shrink equally to cmax - gamma aa)
        for jj in 0..m {
            if in_active[jj] {
                c[jj] -= gamma * aa * c[jj].signum();
            } else if !excluded[jj] {
                c[jj] -= gamma * a[jj];
            }
        }
        next = arg;
    }

    // final OLS on the best support
    let mut fin = IncrementalOls::new(y);
    let mut kept = Vec::new();
    for &j in &order[..best_len] {
        if fin.add(raw(j)) {
            kept.push(j);
        }
    }
    let coef = fin.coefficients();
    CENTRED.with(|b| *b.borrow_mut() = xs);
    PANELS.with(|b| *b.borrow_mut() = panels);
    let mut pairs: Vec<(usize, f64)> = kept.into_iter().zip(coef).collect();
    pairs.sort_by_key(|p| p.0);
    Ok(LarsFit {
        support: pairs.iter().map(|p| p.0).collect(),
        coefficients: pairs.iter().map(|p| p.1).collect(),
        loo_corrected: best_corr,
        loo: best_loo,
    })
}

/// LAR step length at which each candidate column's correlation reaches the active ones':
/// the smallest of (cmax - c_j) / (aa - a_j) and (cmax + c_j) / (aa + a_j) above 1e-14,
/// infinity for excluded columns (branch-free, vectorised).
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
fn step_lengths(c: &[f64], a: &[f64], excluded: &[bool], cmax: f64, aa: f64, out: &mut [f64]) {
    for (((o, &cj), &aj), &ex) in out.iter_mut().zip(c).zip(a).zip(excluded) {
        let g1 = (cmax - cj) / (aa - aj);
        let g2 = (cmax + cj) / (aa + aj);
        let g1 = if g1 > 1e-14 { g1 } else { f64::INFINITY };
        let g2 = if g2 > 1e-14 { g2 } else { f64::INFINITY };
        let g = if g2 < g1 { g2 } else { g1 };
        *o = if ex { f64::INFINITY } else { g };
    }
}

/// The column of largest |c_j| among those not excluded.
fn argmax_abs(c: &[f64], excluded: &[bool]) -> Option<usize> {
    let mut best = None;
    let mut bv = -1.0;
    for j in 0..c.len() {
        if !excluded[j] && c[j].abs() > bv {
            bv = c[j].abs();
            best = Some(j);
        }
    }
    best
}

/// Solves L x = b in place for lower-triangular L given by packed rows (row i at i (i+1)/2).
fn forward_sub(l: &[f64], x: &mut [f64]) {
    for i in 0..x.len() {
        let row = &l[i * (i + 1) / 2..(i + 1) * (i + 2) / 2];
        let s = x[i] - dot_lanes(&row[..i], &x[..i]);
        x[i] = s / row[i];
    }
}

/// Solves L L^T x = b in place (`tmp` is scratch).
fn chol_solve(l: &[f64], x: &mut [f64], tmp: &mut Vec<f64>) {
    forward_sub(l, x);
    let n = x.len();
    // back substitution with L^T, row by row of L (axpy form)
    tmp.clear();
    tmp.extend_from_slice(x);
    for i in (0..n).rev() {
        let row = &l[i * (i + 1) / 2..(i + 1) * (i + 2) / 2];
        let xi = tmp[i] / row[i];
        x[i] = xi;
        for (t, &lk) in tmp[..i].iter_mut().zip(&row[..i]) {
            *t -= lk * xi;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn recovers_a_sparse_linear_model_exactly() {
        // y = 2 + 3 x3 - x7 with 20 candidate columns and 40 samples
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (n, p) = (40, 21);
        let mut psi = vec![0.0; n * p];
        let mut y = vec![0.0; n];
        for i in 0..n {
            psi[i * p] = 1.0;
            for j in 1..p {
                psi[i * p + j] = rng.random::<f64>() * 2.0 - 1.0;
            }
            y[i] = 2.0 + 3.0 * psi[i * p + 3] - psi[i * p + 7];
        }
        let fit = hybrid_lars(&psi, n, p, &y, LarsOptions::default()).unwrap();
        assert_eq!(fit.support, vec![0, 3, 7]);
        assert!((fit.coefficients[0] - 2.0).abs() < 1e-10);
        assert!((fit.coefficients[1] - 3.0).abs() < 1e-10);
        assert!((fit.coefficients[2] + 1.0).abs() < 1e-10);
        assert!(fit.loo_corrected < 1e-20);
    }

    #[test]
    fn loo_matches_brute_force_refits() {
        // the closed-form LOO of the incremental OLS equals refitting without each point
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let n = 15;
        let cols: Vec<Vec<f64>> = (0..3)
            .map(|j| {
                (0..n)
                    .map(|_| if j == 0 { 1.0 } else { rng.random::<f64>() })
                    .collect()
            })
            .collect();
        let y: Vec<f64> = (0..n)
            .map(|i| cols[1][i].sin() + rng.random::<f64>() * 0.1)
            .collect();
        let mut ols = IncrementalOls::new(&y);
        for c in &cols {
            assert!(ols.add(c));
        }
        let ym = y.iter().sum::<f64>() / n as f64;
        let var = y.iter().map(|v| (v - ym).powi(2)).sum::<f64>() / (n as f64 - 1.0);
        let (loo, _) = ols.loo(var);
        let mut s = 0.0;
        for out in 0..n {
            let keep: Vec<usize> = (0..n).filter(|&i| i != out).collect();
            let yk: Vec<f64> = keep.iter().map(|&i| y[i]).collect();
            let mut o = IncrementalOls::new(&yk);
            for c in &cols {
                let ck: Vec<f64> = keep.iter().map(|&i| c[i]).collect();
                o.add(&ck);
            }
            let b = o.coefficients();
            let pred: f64 = (0..3).map(|j| b[j] * cols[j][out]).sum();
            s += (y[out] - pred).powi(2);
        }
        assert!((loo - s / n as f64 / var).abs() < 1e-10 * loo.max(1e-30) + 1e-14);
        // trace of (Psi^T Psi)^-1 from the explicit inverse
        let mut g = nalgebra::DMatrix::<f64>::zeros(3, 3);
        for a in 0..3 {
            for b in 0..3 {
                g[(a, b)] = dot(&cols[a], &cols[b]);
            }
        }
        let tr = g.try_inverse().unwrap().trace();
        assert!((ols.trace_ginv - tr).abs() < 1e-9 * tr);
    }
}
