//! Adaptive sparse polynomial chaos expansion (Blatman and Sudret 2011, as in UQLab):
//! isoprobabilistic map of each input to its standard space, orthonormal Hermite / Legendre
//! basis, hyperbolic (q-norm) truncation, degree and q-norm adaptivity, hybrid LARS-OLS with
//! selection by the corrected leave-one-out error. Moments and Sobol' indices follow
//! analytically from the coefficients.

use crate::basis::{Basis, hyperbolic_index_set};
use crate::input::{Inputs, StandardMap};
use crate::lars::{LarsFit, LarsOptions, hybrid_lars_columns};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::{Arc, Mutex, OnceLock};

thread_local! {
    static DESIGN: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Early stop of a search: true once `patience` candidates in a row are not better than the
/// best so far.
struct EarlyStop {
    best: f64,
    worse: usize,
    patience: usize,
}

impl EarlyStop {
    fn new(patience: usize) -> Self {
        EarlyStop {
            best: f64::INFINITY,
            worse: 0,
            patience,
        }
    }

    /// Records a candidate's error; true if the search should stop.
    fn worse_again(&mut self, err: f64) -> bool {
        if err < self.best {
            self.best = err;
            self.worse = 0;
            false
        } else {
            self.worse += 1;
            self.worse >= self.patience
        }
    }
}

/// Options of the adaptive sparse PCE.
#[derive(Debug, Clone)]
pub struct PceOptions {
    /// Candidate maximal total degrees, tried in increasing order (default 1..=20).
    pub degrees: Vec<u32>,
    /// Candidate q-norms of the hyperbolic truncation, tried in increasing order
    /// (default 0.5, 0.6, ..., 1.0).
    pub q_norms: Vec<f64>,
    /// Stop a search direction after this many consecutive candidates worse than the best (2).
    pub patience: usize,
    /// Skip candidate bases larger than this many terms (default 6000).
    pub max_basis_size: usize,
    /// LARS options.
    pub lars: LarsOptions,
}

impl Default for PceOptions {
    fn default() -> Self {
        PceOptions {
            degrees: (1..=20).collect(),
            q_norms: vec![0.5, 0.6, 0.7, 0.8, 0.9, 1.0],
            patience: 2,
            max_basis_size: 6000,
            lars: LarsOptions::default(),
        }
    }
}

/// A fitted sparse PCE.
#[derive(Debug, Clone)]
pub struct Pce {
    /// The joint input the expansion is built on.
    pub inputs: Inputs,
    /// The retained basis functions (multi-indices) ...
    pub basis: Basis,
    /// ... and their coefficients (the first multi-index is the constant).
    pub coefficients: Vec<f64>,
    /// Selected maximal total degree.
    pub degree: u32,
    /// Selected q-norm of the hyperbolic truncation.
    pub q_norm: f64,
    /// Corrected leave-one-out error of the selected expansion (relative to Var y).
    pub loo_corrected: f64,
    /// Plain leave-one-out error of the selected expansion.
    pub loo: f64,
}

/// Sobol' indices of a model with `dim` inputs.
#[derive(Debug, Clone, Serialize)]
pub struct SobolIndices {
    /// First-order indices S_i.
    pub first: Vec<f64>,
    /// Total indices S_Ti.
    pub total: Vec<f64>,
    /// Second-order indices S_ij (i < j), as (i, j, value).
    pub second: Vec<(usize, usize, f64)>,
}

impl Pce {
    /// Fits an adaptive sparse PCE to physical inputs `x` (rows) and responses `y`.
    pub fn fit(
        inputs: &Inputs,
        x: &[Vec<f64>],
        y: &[f64],
        opts: &PceOptions,
    ) -> Result<Pce, String> {
        let n = x.len();
        if n != y.len() {
            return Err(format!("pce: {} input rows but {} responses", n, y.len()));
        }
        if n < 5 {
            return Err(format!("pce: at least 5 samples are needed, got {n}"));
        }
        let dims = inputs.dim();
        for (i, r) in x.iter().enumerate() {
            if r.len() != dims {
                return Err(format!(
                    "pce: row {i} has {} inputs, expected {dims}",
                    r.len()
                ));
            }
        }
        if y.iter().any(|v| !v.is_finite()) {
            return Err("pce: the responses contain non-finite values".into());
        }
        let u: Vec<Vec<f64>> = x.iter().map(|r| inputs.to_standard(r)).collect();
        if u.iter().flatten().any(|v| !v.is_finite()) {
            return Err("pce: an input lies outside the support of its distribution".into());
        }
        let spaces: Vec<_> = inputs
            .marginals
            .iter()
            .map(|m| m.distribution.standard_space())
            .collect();
        // every q-norm runs its own degree search (in parallel), stopped after `patience`
        // degrees in a row worse than its best; a candidate basis met by several searches
        // (for a given degree the sets grow with q and often coincide, e.g. all q at degree
        // 1) is fitted once, by the first search that needs it, and shared
        type Fit = Result<(Basis, LarsFit), String>;
        type Cell = Arc<OnceLock<Fit>>;
        let cache: Mutex<Vec<(Vec<Vec<u32>>, Cell)>> = Mutex::new(Vec::new());
        let shared_cell = |idx: &[Vec<u32>]| -> Cell {
            let mut c = cache.lock().unwrap_or_else(|e| e.into_inner());
            if let Some((_, cell)) = c.iter().find(|(k, _)| k.as_slice() == idx) {
                return cell.clone();
            }
            let cell = Arc::new(OnceLock::new());
            c.push((idx.to_vec(), cell.clone()));
            cell
        };
        let fit_of = |idx: &[Vec<u32>]| -> Fit {
            let full = Basis::new(spaces.clone(), idx.to_vec());
            // the design buffer is reused by the thread (no page faults per candidate)
            let fit = DESIGN.with(|buf| {
                let psi = &mut buf.borrow_mut();
                full.design_columns_into(&u, psi);
                hybrid_lars_columns(psi, n, full.len(), y, opts.lars)
            })?;
            let indices = fit
                .support
                .iter()
                .map(|&j| full.indices[j].clone())
                .collect();
            Ok((Basis::new(spaces.clone(), indices), fit))
        };
        let runs: Vec<Result<Vec<Pce>, String>> = opts
            .q_norms
            .par_iter()
            .map(|&q| {
                let mut out: Vec<Pce> = Vec::new();
                let mut stop = EarlyStop::new(opts.patience);
                for &p in &opts.degrees {
                    let idx = hyperbolic_index_set(dims, p, q);
                    if idx.len() > opts.max_basis_size {
                        break;
                    }
                    let cell = shared_cell(&idx);
                    let (basis, fit) = cell
                        .get_or_init(|| fit_of(&idx))
                        .as_ref()
                        .map_err(|e| e.clone())?;
                    let err = fit.loo_corrected;
                    out.push(Pce {
                        inputs: inputs.clone(),
                        basis: basis.clone(),
                        coefficients: fit.coefficients.clone(),
                        degree: p,
                        q_norm: q,
                        loo_corrected: err,
                        loo: fit.loo,
                    });
                    if stop.worse_again(err) {
                        break;
                    }
                }
                Ok(out)
            })
            .collect();
        // the q-norm search then stops, as a sequential one would, after `patience` q-norms in
        // a row worse than the best
        let mut best: Option<Pce> = None;
        let mut q_stop = EarlyStop::new(opts.patience);
        for run in runs {
            let run = run?;
            let here = run
                .iter()
                .map(|p| p.loo_corrected)
                .fold(f64::INFINITY, f64::min);
            for cand in run {
                if best
                    .as_ref()
                    .is_none_or(|b| cand.loo_corrected < b.loo_corrected)
                {
                    best = Some(cand);
                }
            }
            if q_stop.worse_again(here) {
                break;
            }
        }
        best.ok_or_else(|| "pce: no candidate basis could be fitted".to_string())
    }

    /// Mean of the expansion (the constant coefficient).
    pub fn mean(&self) -> f64 {
        self.basis
            .indices
            .iter()
            .zip(&self.coefficients)
            .filter(|(a, _)| a.iter().all(|&v| v == 0))
            .map(|(_, c)| *c)
            .sum()
    }

    /// Variance of the expansion (sum of the squared non-constant coefficients).
    pub fn variance(&self) -> f64 {
        self.basis
            .indices
            .iter()
            .zip(&self.coefficients)
            .filter(|(a, _)| a.iter().any(|&v| v > 0))
            .map(|(_, c)| c * c)
            .sum()
    }

    /// First-, second-order and total Sobol' indices from the coefficients.
    pub fn sobol(&self) -> SobolIndices {
        let d = self.inputs.dim();
        let var = self.variance();
        let mut first = vec![0.0; d];
        let mut total = vec![0.0; d];
        let mut second = vec![vec![0.0; d]; d];
        for (a, c) in self.basis.indices.iter().zip(&self.coefficients) {
            let nz: Vec<usize> = (0..d).filter(|&i| a[i] > 0).collect();
            let c2 = c * c;
            for &i in &nz {
                total[i] += c2;
            }
            match nz.len() {
                1 => first[nz[0]] += c2,
                2 => second[nz[0]][nz[1]] += c2,
                _ => {}
            }
        }
        let scale = if var > 0.0 { 1.0 / var } else { 0.0 };
        let mut sec = Vec::new();
        for (i, row) in second.iter().enumerate() {
            for (j, v) in row.iter().enumerate().skip(i + 1) {
                sec.push((i, j, v * scale));
            }
        }
        SobolIndices {
            first: first.iter().map(|v| v * scale).collect(),
            total: total.iter().map(|v| v * scale).collect(),
            second: sec,
        }
    }

    fn eval_with(
        &self,
        maps: &[StandardMap],
        x: &[f64],
        u: &mut [f64],
        table: &mut Vec<f64>,
    ) -> f64 {
        for ((ui, m), &xi) in u.iter_mut().zip(maps).zip(x) {
            *ui = m.apply(xi);
        }
        self.basis.eval_sum(u, &self.coefficients, table)
    }

    fn maps(&self) -> Vec<StandardMap> {
        self.inputs
            .marginals
            .iter()
            .map(|m| m.distribution.standard_map())
            .collect()
    }

    /// Evaluates the expansion at one physical point.
    pub fn eval(&self, x: &[f64]) -> f64 {
        let mut u = vec![0.0; x.len()];
        self.eval_with(&self.maps(), x, &mut u, &mut Vec::new())
    }

    /// Evaluates the expansion at many physical points, in parallel, in vectorised blocks.
    pub fn eval_many(&self, x: &[Vec<f64>]) -> Vec<f64> {
        const B: usize = 32;
        let maps = self.maps();
        let d = self.inputs.dim();
        let mut out = vec![0.0; x.len()];
        out.par_chunks_mut(B)
            .zip(x.par_chunks(B))
            .with_min_len(32)
            .for_each_init(
                || (vec![0.0; d * B], Vec::new()),
                |(u, table), (o, rows)| {
                    for (b, r) in rows.iter().enumerate() {
                        for (i, m) in maps.iter().enumerate() {
                            u[i * B + b] = m.apply(r[i]);
                        }
                    }
                    // pad a partial block with the origin (results discarded)
                    for b in rows.len()..B {
                        for i in 0..d {
                            u[i * B + b] = 0.0;
                        }
                    }
                    let mut acc = [0.0; B];
                    self.basis
                        .eval_sum_block::<B>(u, &self.coefficients, table, &mut acc);
                    o.copy_from_slice(&acc[..rows.len()]);
                },
            );
        out
    }

    /// Number of retained terms.
    pub fn terms(&self) -> usize {
        self.coefficients.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_evaluation_matches_pointwise_evaluation() {
        let f = crate::testfns::PowerProduct::campaign_like();
        let x = f.inputs.sample_lhs(60, 3);
        let y: Vec<f64> = x.iter().map(|r| f.eval(r)).collect();
        let opts = PceOptions {
            degrees: vec![1, 2, 3],
            q_norms: vec![1.0],
            ..PceOptions::default()
        };
        let p = Pce::fit(&f.inputs, &x, &y, &opts).unwrap();
        let xt = f.inputs.sample_lhs(77, 4);
        let many = p.eval_many(&xt);
        for (r, m) in xt.iter().zip(&many) {
            assert!((p.eval(r) - m).abs() < 1e-12 * m.abs().max(1.0));
        }
    }
}
