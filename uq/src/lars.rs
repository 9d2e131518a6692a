//! Least-angle regression (LAR, Efron et al. 2004) with the hybrid LARS-OLS selection of
//! Blatman and Sudret (2011): LAR only orders the regressors; every active set along the path
//! is refitted by ordinary least squares, scored by the corrected leave-one-out error, and the
//! best support is returned with its OLS coefficients.
//!
//! The design matrix holds an orthonormal polynomial basis whose column 0 is the constant,
//! which is always kept. LAR works on the other columns, centred and scaled to unit norm.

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
/// leave-one-out residuals and tr((Psi^T Psi)^-1) of the current active set.
struct IncrementalOls<'a> {
    y: &'a [f64],
    n: usize,
    /// orthonormal columns, each of length n
    q: Vec<Vec<f64>>,
    /// R^-1 (upper triangular), column-major jagged: rinv[j] has j+1 entries
    rinv: Vec<Vec<f64>>,
    /// R columns: r[j] has j+1 entries
    r: Vec<Vec<f64>>,
    fitted: Vec<f64>,
    leverage: Vec<f64>,
    trace_ginv: f64,
}

impl<'a> IncrementalOls<'a> {
    fn new(y: &'a [f64]) -> Self {
        let n = y.len();
        IncrementalOls {
            y,
            n,
            q: Vec::new(),
            rinv: Vec::new(),
            r: Vec::new(),
            fitted: vec![0.0; n],
            leverage: vec![0.0; n],
            trace_ginv: 0.0,
        }
    }

    /// Adds a column; returns false (and leaves the state unchanged) if it is numerically
    /// dependent on the current ones.
    fn add(&mut self, col: &[f64]) -> bool {
        let k = self.q.len();
        let mut v = col.to_vec();
        let norm0 = dot(col, col).sqrt();
        let mut rcol = vec![0.0; k + 1];
        // classical Gram-Schmidt, repeated once only if the first pass cancelled most of the
        // column ("twice is enough", Kahan / Parlett)
        for pass in 0..2 {
            for (j, qj) in self.q.iter().enumerate() {
                let c = dot(qj, &v);
                rcol[j] += c;
                axpy(-c, qj, &mut v);
            }
            if pass == 0 && dot(&v, &v).sqrt() > 0.5 * norm0 {
                break;
            }
        }
        let rho = dot(&v, &v).sqrt();
        if rho.is_nan() || rho <= 1e-10 * norm0.max(1e-300) {
            return false;
        }
        rcol[k] = rho;
        v.iter_mut().for_each(|x| *x /= rho);
        // new last column of R^-1: [-R^-1 r / rho ; 1 / rho]
        let mut newcol = vec![0.0; k + 1];
        for (j, rinv_j) in self.rinv.iter().enumerate() {
            // (R^-1 r)_i = sum_j rinv[i][j] r_j over j >= i ; rinv stored by columns
            let f = rcol[j] / rho;
            for (nc, &val) in newcol.iter_mut().zip(rinv_j) {
                *nc -= val * f;
            }
        }
        newcol[k] = 1.0 / rho;
        self.trace_ginv += dot(&newcol, &newcol);
        let qty = dot(&v, self.y);
        for ((f, l), vi) in self.fitted.iter_mut().zip(self.leverage.iter_mut()).zip(&v) {
            *f += vi * qty;
            *l += vi * vi;
        }
        self.q.push(v);
        self.rinv.push(newcol);
        self.r.push(rcol);
        true
    }

    fn size(&self) -> usize {
        self.q.len()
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
        let qty: Vec<f64> = self.q.iter().map(|q| dot(q, self.y)).collect();
        // c = R^-1 qty ; rinv stored by columns: c_i = sum_j rinv[j][i] qty_j
        let mut c = vec![0.0; k];
        for (j, col) in self.rinv.iter().enumerate() {
            for (i, &v) in col.iter().enumerate() {
                c[i] += v * qty[j];
            }
        }
        c
    }
}

/// Dot product with four independent accumulators (lets the compiler vectorise).
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 4];
    let ca = a.chunks_exact(4);
    let cb = b.chunks_exact(4);
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    acc[0] + acc[1] + acc[2] + acc[3] + tail
}

fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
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

/// Hybrid LARS-OLS on design `psi` (row-major, n rows x p columns, column 0 constant) and
/// responses `y`. Returns an error if the sizes disagree or y has no variance.
pub fn hybrid_lars(
    psi: &[f64],
    n: usize,
    p: usize,
    y: &[f64],
    opts: LarsOptions,
) -> Result<LarsFit, String> {
    if psi.len() != n * p || y.len() != n {
        return Err(format!(
            "lars: design has {} entries, expected {} x {}; y has {} entries",
            psi.len(),
            n,
            p,
            y.len()
        ));
    }
    if n < 3 || p == 0 {
        return Err(format!(
            "lars: need at least 3 samples and 1 regressor, got n={n}, p={p}"
        ));
    }
    let ymean = y.iter().sum::<f64>() / n as f64;
    let var_y = y.iter().map(|v| (v - ymean).powi(2)).sum::<f64>() / (n as f64 - 1.0);
    if var_y.is_nan() || var_y <= 0.0 || !var_y.is_finite() {
        return Err("lars: the responses have no (finite) variance".into());
    }
    // columns 1..p, centred and normalised
    let m = p - 1;
    let mut cols: Vec<Vec<f64>> = Vec::with_capacity(m);
    let mut raw: Vec<Vec<f64>> = Vec::with_capacity(p);
    for j in 0..p {
        raw.push((0..n).map(|i| psi[i * p + j]).collect());
    }
    let mut usable = vec![true; m];
    for j in 1..p {
        let c = &raw[j];
        let mean = c.iter().sum::<f64>() / n as f64;
        let mut v: Vec<f64> = c.iter().map(|x| x - mean).collect();
        let nrm = dot(&v, &v).sqrt();
        if nrm > 1e-12 {
            v.iter_mut().for_each(|x| *x /= nrm);
        } else {
            usable[j - 1] = false;
        }
        cols.push(v);
    }
    let yc: Vec<f64> = y.iter().map(|v| v - ymean).collect();

    // OLS tracker with the constant first
    let mut ols = IncrementalOls::new(y);
    ols.add(&raw[0]);
    let mut best_support = vec![0usize];
    let (mut best_loo, mut best_corr) = ols.loo(var_y);
    let mut best_step = 0usize;
    let mut order = vec![0usize];

    let max_steps = m.min(n.saturating_sub(2));
    let patience = ((opts.early_stop_fraction * max_steps as f64).ceil() as usize).max(10);

    // LAR state
    let mut c: Vec<f64> = cols.iter().map(|x| dot(x, &yc)).collect();
    let mut active: Vec<usize> = Vec::new();
    let mut in_active = vec![false; m];
    let mut chol: Vec<Vec<f64>> = Vec::new(); // lower-triangular rows of chol(X_A^T X_A)
    let mut step = 0usize;
    let mut next = argmax_abs(&c, &in_active, &usable);
    while let Some(j) = next {
        if step >= max_steps {
            break;
        }
        // Cholesky update for column j
        let xa: Vec<f64> = active.iter().map(|&a| dot(&cols[a], &cols[j])).collect();
        let l = forward_sub(&chol, &xa);
        let d2 = dot(&cols[j], &cols[j]) - dot(&l, &l);
        if d2 <= 1e-12 {
            usable[j] = false;
            next = argmax_abs(&c, &in_active, &usable);
            continue;
        }
        let mut row = l;
        row.push(d2.sqrt());
        chol.push(row);
        active.push(j);
        in_active[j] = true;
        step += 1;

        // hybrid OLS score of the new active set
        if ols.add(&raw[j + 1]) {
            order.push(j + 1);
            let (loo, corr) = ols.loo(var_y);
            if corr < best_corr {
                best_corr = corr;
                best_loo = loo;
                best_step = step;
                best_support = order.clone();
            }
        }
        if step >= best_step + patience || step >= max_steps {
            break;
        }

        // equiangular direction
        let cmax = active.iter().map(|&a| c[a].abs()).fold(0.0, f64::max);
        let s: Vec<f64> = active.iter().map(|&a| c[a].signum()).collect();
        let z = chol_solve(&chol, &s);
        let sz = dot(&s, &z);
        if sz.is_nan() || sz <= 0.0 {
            break;
        }
        let aa = 1.0 / sz.sqrt();
        let mut u = vec![0.0; n];
        for (k, &a) in active.iter().enumerate() {
            axpy(aa * z[k], &cols[a], &mut u);
        }
        let a: Vec<f64> = cols
            .iter()
            .enumerate()
            .map(|(jj, col)| {
                if in_active[jj] || !usable[jj] {
                    0.0
                } else {
                    dot(col, &u)
                }
            })
            .collect();
        let mut gamma = f64::INFINITY;
        let mut arg = None;
        for jj in 0..m {
            if in_active[jj] || !usable[jj] {
                continue;
            }
            for g in [(cmax - c[jj]) / (aa - a[jj]), (cmax + c[jj]) / (aa + a[jj])] {
                if g > 1e-14 && g < gamma {
                    gamma = g;
                    arg = Some(jj);
                }
            }
        }
        if arg.is_none() {
            break;
        }
        // c -= gamma X^T u (inactive columns from `a`; active ones shrink equally to cmax - gamma aa)
        for jj in 0..m {
            if in_active[jj] {
                c[jj] -= gamma * aa * c[jj].signum();
            } else if usable[jj] {
                c[jj] -= gamma * a[jj];
            }
        }
        next = arg;
    }

    // final OLS on the best support
    let mut fin = IncrementalOls::new(y);
    let mut kept = Vec::new();
    for &j in &best_support {
        if fin.add(&raw[j]) {
            kept.push(j);
        }
    }
    let coef = fin.coefficients();
    let mut pairs: Vec<(usize, f64)> = kept.into_iter().zip(coef).collect();
    pairs.sort_by_key(|p| p.0);
    Ok(LarsFit {
        support: pairs.iter().map(|p| p.0).collect(),
        coefficients: pairs.iter().map(|p| p.1).collect(),
        loo_corrected: best_corr,
        loo: best_loo,
    })
}

fn argmax_abs(c: &[f64], in_active: &[bool], usable: &[bool]) -> Option<usize> {
    let mut best = None;
    let mut bv = -1.0;
    for j in 0..c.len() {
        if !in_active[j] && usable[j] && c[j].abs() > bv {
            bv = c[j].abs();
            best = Some(j);
        }
    }
    best
}

/// Solves L x = b for lower-triangular L given by rows.
fn forward_sub(l: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let mut x = vec![0.0; b.len()];
    for i in 0..b.len() {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x
}

/// Solves L L^T x = b.
fn chol_solve(l: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let y = forward_sub(l, b);
    let n = y.len();
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x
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
