//! Universal Kriging (as in UQLab): full quadratic trend in the standardised inputs, Matern 5/2
//! or 3/2 correlation with separable (product) or ellipsoidal anisotropy, a small nugget only
//! where the correlation matrix is numerically singular, hyperparameters by maximum likelihood
//! with a hybrid global (differential evolution) plus local (COBYLA) optimiser, and batched,
//! parallel predictions of the mean and variance.

use crate::kriging_likelihood as likelihood;
use crate::kriging_mean::MeanPredictor;
use crate::validation::relative_error;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

/// Matern smoothness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum MaternFamily {
    /// nu = 5/2: r(h) = (1 + sqrt5 h + 5 h^2 / 3) exp(-sqrt5 h).
    Matern52,
    /// nu = 3/2: r(h) = (1 + sqrt3 h) exp(-sqrt3 h).
    Matern32,
}

impl MaternFamily {
    /// The constant c of r in terms of s = c h: sqrt 5 (5/2) or sqrt 3 (3/2).
    pub fn constant(self) -> f64 {
        match self {
            MaternFamily::Matern52 => 5f64.sqrt(),
            MaternFamily::Matern32 => 3f64.sqrt(),
        }
    }
}

/// How the correlation lengths combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Anisotropy {
    /// Product of one-dimensional correlations r(|x_i - x'_i| / theta_i).
    Separable,
    /// r(h) with h = sqrt(sum ((x_i - x'_i) / theta_i)^2) (UQLab's default, OpenTURNS' MaternModel).
    Ellipsoidal,
}

/// A correlation kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Kernel {
    /// Matern smoothness.
    pub family: MaternFamily,
    /// How the correlation lengths combine.
    pub anisotropy: Anisotropy,
}

impl Kernel {
    /// One-dimensional Matern correlation at scaled distance h >= 0.
    #[inline]
    pub fn matern(&self, h: f64) -> f64 {
        let s = self.family.constant() * h;
        match self.family {
            MaternFamily::Matern52 => (1.0 + s + s * s / 3.0) * (-s).exp(),
            MaternFamily::Matern32 => (1.0 + s) * (-s).exp(),
        }
    }

    /// Correlation from the coordinate differences and the inverse correlation lengths. The
    /// separable product needs a single exponential: prod_i poly(s_i) * exp(-sum_i s_i).
    #[inline]
    pub fn correlation_scaled<I: Iterator<Item = f64>>(&self, diffs: I, inv_theta: &[f64]) -> f64 {
        let (c, five) = (
            self.family.constant(),
            self.family == MaternFamily::Matern52,
        );
        match self.anisotropy {
            Anisotropy::Separable => {
                let mut poly = 1.0;
                let mut sum = 0.0;
                for (d, it) in diffs.zip(inv_theta) {
                    let s = c * d.abs() * it;
                    poly *= if five { 1.0 + s + s * s / 3.0 } else { 1.0 + s };
                    sum += s;
                }
                poly * (-sum).exp()
            }
            Anisotropy::Ellipsoidal => {
                let mut h2 = 0.0;
                for (d, it) in diffs.zip(inv_theta) {
                    let v = d * it;
                    h2 += v * v;
                }
                self.matern(h2.sqrt())
            }
        }
    }

    /// Short name, e.g. "Matern 5/2 separable".
    pub fn name(&self) -> String {
        format!(
            "Matern {} {}",
            match self.family {
                MaternFamily::Matern52 => "5/2",
                MaternFamily::Matern32 => "3/2",
            },
            match self.anisotropy {
                Anisotropy::Separable => "separable",
                Anisotropy::Ellipsoidal => "ellipsoidal",
            }
        )
    }
}

/// Full quadratic trend in standardised inputs: 1, x_i, x_i x_j (i <= j).
pub fn quadratic_trend(x: &[f64]) -> Vec<f64> {
    let d = x.len();
    let mut f = Vec::with_capacity(1 + d + d * (d + 1) / 2);
    f.push(1.0);
    f.extend_from_slice(x);
    for i in 0..d {
        for j in i..d {
            f.push(x[i] * x[j]);
        }
    }
    f
}

/// Options of the Kriging fit.
#[derive(Debug, Clone)]
pub struct KrigingOptions {
    /// Candidate kernels; the one with the smallest leave-one-out error is kept.
    pub kernels: Vec<Kernel>,
    /// Bounds of the correlation lengths in standardised input units.
    pub theta_bounds: (f64, f64),
    /// Initial nugget (relative to the unit process variance), raised tenfold while the
    /// correlation matrix is not positive definite, up to `max_nugget`.
    pub nugget: f64,
    /// Largest nugget tried (relative to the unit process variance) before the fit fails.
    pub max_nugget: f64,
    /// Differential evolution: population size (0: 2 x dims, at least 12).
    pub population: usize,
    /// Differential evolution: number of generations.
    pub generations: usize,
    /// BFGS iterations of each local refinement.
    pub local_iterations: usize,
    /// How many of the best differential-evolution points start a local refinement.
    pub local_starts: usize,
    /// Seed of the global optimiser.
    pub seed: u64,
}

impl Default for KrigingOptions {
    fn default() -> Self {
        KrigingOptions {
            kernels: vec![
                Kernel {
                    family: MaternFamily::Matern52,
                    anisotropy: Anisotropy::Ellipsoidal,
                },
                Kernel {
                    family: MaternFamily::Matern52,
                    anisotropy: Anisotropy::Separable,
                },
            ],
            theta_bounds: (1e-2, 1e3),
            nugget: 1e-10,
            max_nugget: 1e-4,
            population: 0,
            generations: 5,
            local_iterations: 60,
            local_starts: 2,
            seed: 20_240_501,
        }
    }
}

/// Training data in standardised coordinates.
#[derive(Debug, Clone)]
pub struct KrigingData {
    /// Standardised inputs (rows).
    pub x: Vec<Vec<f64>>,
    /// Observations, not standardised (the QoI's unit).
    pub y: DVector<f64>,
    /// Trend matrix (n x p).
    pub f: DMatrix<f64>,
    /// Input means used for standardisation (x_std = (x - shift) / scale), one per input.
    pub shift: Vec<f64>,
    /// Input standard deviations used for standardisation, one per input.
    pub scale: Vec<f64>,
    /// Coordinate differences of all pairs j < i (pairs row by row), input by input
    /// (`diffs_by_input[k * pairs + pair]`), and their squares.
    pub(crate) diffs_by_input: Vec<f64>,
    pub(crate) diff2_by_input: Vec<f64>,
    /// [F | y] (n x (p + 1)).
    pub(crate) fy: DMatrix<f64>,
}

impl KrigingData {
    /// Standardises `x` (physical rows) by their sample mean and standard deviation.
    pub fn new(x: &[Vec<f64>], y: &[f64]) -> Result<Self, String> {
        Self::build(x, y, None)
    }

    /// Standardises `x` with a given shift and scale per input.
    pub fn new_standardised(
        x: &[Vec<f64>],
        y: &[f64],
        shift: &[f64],
        scale: &[f64],
    ) -> Result<Self, String> {
        Self::build(x, y, Some((shift, scale)))
    }

    fn build(x: &[Vec<f64>], y: &[f64], given: Option<(&[f64], &[f64])>) -> Result<Self, String> {
        let n = x.len();
        if n != y.len() {
            return Err(format!(
                "kriging: {} input rows but {} responses",
                n,
                y.len()
            ));
        }
        if n < 3 {
            return Err(format!("kriging: at least 3 samples are needed, got {n}"));
        }
        let d = x[0].len();
        if x.iter().any(|r| r.len() != d) || d == 0 {
            return Err("kriging: all input rows must have the same, non-zero length".into());
        }
        if x.iter().flatten().chain(y).any(|v| !v.is_finite()) {
            return Err("kriging: the data contain non-finite values".into());
        }
        let mut shift = vec![0.0; d];
        let mut scale = vec![0.0; d];
        for k in 0..d {
            let m = x.iter().map(|r| r[k]).sum::<f64>() / n as f64;
            let v = x.iter().map(|r| (r[k] - m).powi(2)).sum::<f64>() / (n as f64 - 1.0);
            if v.is_nan() || v <= 0.0 {
                return Err(format!(
                    "kriging: input {k} is constant over the training set"
                ));
            }
            shift[k] = m;
            scale[k] = v.sqrt();
        }
        if let Some((s0, s1)) = given {
            if s0.len() != d || s1.len() != d || s1.iter().any(|v| v.is_nan() || *v <= 0.0) {
                return Err("kriging: invalid standardisation".into());
            }
            shift.copy_from_slice(s0);
            scale.copy_from_slice(s1);
        }
        let xs: Vec<Vec<f64>> = x
            .iter()
            .map(|r| {
                r.iter()
                    .enumerate()
                    .map(|(k, v)| (v - shift[k]) / scale[k])
                    .collect()
            })
            .collect();
        let p = quadratic_trend(&xs[0]).len();
        let mut f = DMatrix::zeros(n, p);
        for (i, r) in xs.iter().enumerate() {
            for (j, v) in quadratic_trend(r).into_iter().enumerate() {
                f[(i, j)] = v;
            }
        }
        let mut diffs = Vec::with_capacity(n * (n - 1) / 2 * d);
        for i in 0..n {
            for j in 0..i {
                diffs.extend(xs[i].iter().zip(&xs[j]).map(|(a, b)| a - b));
            }
        }
        let pairs = n * (n - 1) / 2;
        let diffs_by_input: Vec<f64> = (0..d)
            .flat_map(|k| (0..pairs).map(move |q| (q, k)))
            .map(|(q, k)| diffs[q * d + k])
            .collect();
        let diff2_by_input = diffs_by_input.iter().map(|v| v * v).collect();
        let mut fy = DMatrix::zeros(n, p + 1);
        fy.columns_mut(0, p).copy_from(&f);
        fy.column_mut(p).copy_from(&DVector::from_column_slice(y));
        Ok(KrigingData {
            diffs_by_input,
            diff2_by_input,
            fy,
            x: xs,
            y: DVector::from_column_slice(y),
            f,
            shift,
            scale,
        })
    }

    fn dims(&self) -> usize {
        self.shift.len()
    }
}

/// Generalised least squares quantities at fixed hyperparameters.
struct Gls {
    chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    beta: DVector<f64>,
    sigma2: f64,
    log_likelihood: f64,
    nugget: f64,
}

fn gls(
    data: &KrigingData,
    kernel: &Kernel,
    theta: &[f64],
    nugget0: f64,
    max_nugget: f64,
) -> Option<Gls> {
    likelihood::with_workspace(|w| {
        if !likelihood::evaluate(data, kernel, theta, nugget0, max_nugget, w) {
            return None;
        }
        let n = data.x.len();
        let l = DMatrix::from_fn(n, n, |i, j| if j <= i { w.l[i * n + j] } else { 0.0 });
        Some(Gls {
            chol: nalgebra::Cholesky::pack_dirty(l),
            beta: DVector::from_column_slice(&w.beta),
            sigma2: w.sigma2,
            log_likelihood: w.log_likelihood,
            nugget: w.nugget,
        })
    })
}

/// Concentrated (profile) log-likelihood of the Gaussian process at correlation lengths
/// `theta` (standardised units), with the trend coefficients and the process variance at
/// their GLS / ML values: -n/2 ln(2 pi sigma^2) - 1/2 ln det R - n/2. None if R is singular
/// even with the largest nugget.
pub fn log_likelihood(
    data: &KrigingData,
    kernel: &Kernel,
    theta: &[f64],
    nugget: f64,
) -> Option<f64> {
    likelihood::with_workspace(|w| {
        likelihood::evaluate(data, kernel, theta, nugget, nugget.max(1e-4), w)
            .then_some(w.log_likelihood)
    })
}

/// Concentrated log-likelihood and its gradient with respect to z = ln(theta):
/// d l / d z_k = 1/2 [alpha^T dR alpha / sigma^2 - tr(R^-1 dR)], alpha = R^-1 (y - F beta)
/// (the GLS trend and the ML variance make their own derivatives vanish).
pub fn log_likelihood_gradient(
    data: &KrigingData,
    kernel: &Kernel,
    z: &[f64],
    nugget: f64,
    max_nugget: f64,
) -> Option<(f64, Vec<f64>)> {
    let theta: Vec<f64> = z.iter().map(|v| v.exp()).collect();
    likelihood::with_workspace(|w| {
        if !likelihood::evaluate(data, kernel, &theta, nugget, max_nugget, w) {
            return None;
        }
        let g = likelihood::gradient(data, kernel, &theta, w);
        Some((w.log_likelihood, g))
    })
}

/// BFGS on an unconstrained reparametrisation of the box (z = lo + (hi - lo) sigmoid(w)) with
/// Armijo backtracking; maximises the log-likelihood from `z0`. Returns (z, log-likelihood).
fn bfgs_local(
    data: &KrigingData,
    kernel: &Kernel,
    z0: &[f64],
    lo: f64,
    hi: f64,
    opts: &KrigingOptions,
) -> Option<(Vec<f64>, f64)> {
    let d = z0.len();
    let span = hi - lo;
    let sig = |w: f64| 1.0 / (1.0 + (-w).exp());
    let to_z = |w: &[f64]| -> Vec<f64> { w.iter().map(|&v| lo + span * sig(v)).collect() };
    // objective (negative log-likelihood) and gradient in w
    let eval = |w: &[f64]| -> Option<(f64, Vec<f64>)> {
        let z = to_z(w);
        let (ll, gz) = log_likelihood_gradient(data, kernel, &z, opts.nugget, opts.max_nugget)?;
        let g = w
            .iter()
            .zip(&gz)
            .map(|(&v, &gk)| {
                let sv = sig(v);
                -gk * span * sv * (1.0 - sv)
            })
            .collect();
        Some((-ll, g))
    };
    let mut w: Vec<f64> = z0
        .iter()
        .map(|&z| {
            let p = ((z - lo) / span).clamp(1e-4, 1.0 - 1e-4);
            (p / (1.0 - p)).ln()
        })
        .collect();
    let (mut f, mut g) = eval(&w)?;
    let mut h = vec![vec![0.0; d]; d];
    for (k, row) in h.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    let mut first_step = true;
    for _ in 0..opts.local_iterations {
        let mut p: Vec<f64> = (0..d)
            .map(|i| -(0..d).map(|j| h[i][j] * g[j]).sum::<f64>())
            .collect();
        let mut slope: f64 = p.iter().zip(&g).map(|(a, b)| a * b).sum();
        if slope >= 0.0 {
            // not a descent direction: restart from steepest descent
            for (i, row) in h.iter_mut().enumerate() {
                row.iter_mut().for_each(|v| *v = 0.0);
                row[i] = 1.0;
            }
            p = g.iter().map(|v| -v).collect();
            slope = -g.iter().map(|v| v * v).sum::<f64>();
        }
        let pn = p.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut step = if pn > 3.0 { 3.0 / pn } else { 1.0 };
        let mut accepted = None;
        for _ in 0..30 {
            let wn: Vec<f64> = w.iter().zip(&p).map(|(a, b)| a + step * b).collect();
            if let Some((fn_, gn)) = eval(&wn)
                && fn_ <= f + 1e-4 * step * slope
            {
                accepted = Some((wn, fn_, gn));
                break;
            }
            step *= 0.5;
        }
        let Some((wn, fn_, gn)) = accepted else { break };
        let sv: Vec<f64> = wn.iter().zip(&w).map(|(a, b)| a - b).collect();
        let yv: Vec<f64> = gn.iter().zip(&g).map(|(a, b)| a - b).collect();
        let sy: f64 = sv.iter().zip(&yv).map(|(a, b)| a * b).sum();
        let df = f - fn_;
        w = wn;
        f = fn_;
        g = gn;
        if sy > 1e-12 {
            if first_step {
                // Shanno-Phua scaling of the initial inverse Hessian
                let yy: f64 = yv.iter().map(|v| v * v).sum();
                for (i, row) in h.iter_mut().enumerate() {
                    row.iter_mut().for_each(|v| *v = 0.0);
                    row[i] = sy / yy;
                }
                first_step = false;
            }
            // H <- (I - rho s y^T) H (I - rho y s^T) + rho s s^T
            let rho = 1.0 / sy;
            let hy: Vec<f64> = (0..d)
                .map(|i| (0..d).map(|j| h[i][j] * yv[j]).sum())
                .collect();
            let yhy: f64 = yv.iter().zip(&hy).map(|(a, b)| a * b).sum();
            for i in 0..d {
                for j in 0..d {
                    h[i][j] += -rho * (hy[i] * sv[j] + sv[i] * hy[j])
                        + (rho * rho * yhy + rho) * sv[i] * sv[j];
                }
            }
        }
        let gmax = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if gmax < 1e-4 || df.abs() < 1e-8 * f.abs().max(1.0) {
            break;
        }
    }
    Some((to_z(&w), -f))
}

/// A fitted universal Kriging model.
#[derive(Debug, Clone)]
pub struct Kriging {
    /// The training data, in standardised coordinates.
    pub data: KrigingData,
    /// The selected kernel (smallest LOO error among the candidates).
    pub kernel: Kernel,
    /// Correlation lengths in standardised input units.
    pub theta: Vec<f64>,
    /// Trend coefficients (quadratic trend in standardised inputs).
    pub beta: Vec<f64>,
    /// Process variance (units of y squared).
    pub sigma2: f64,
    /// Nugget actually used (relative to the process variance).
    pub nugget: f64,
    /// Maximised concentrated log-likelihood.
    pub log_likelihood: f64,
    /// Leave-one-out error (sum of squared LOO residuals / sum of squared deviations of y).
    pub loo: f64,
    /// For every candidate kernel tried: (name, log-likelihood, LOO error).
    pub candidates: Vec<(String, f64, f64)>,
    gamma: DVector<f64>,
    chol_l: DMatrix<f64>,
    /// Cholesky factor of F^T R^-1 F (for the variance).
    chol_ftrf: DMatrix<f64>,
    /// R^-1 F (n x p).
    rinv_f: DMatrix<f64>,
    /// the mean predictor in its fast layout
    mean: MeanPredictor,
}

/// Differential evolution (DE/rand/1/bin) in a box, population evaluated in parallel;
/// returns the final population and its values (minimisation).
fn differential_evolution<F>(
    f: &F,
    lower: &[f64],
    upper: &[f64],
    pop_size: usize,
    generations: usize,
    seed: u64,
    seeds: &[Vec<f64>],
) -> (Vec<Vec<f64>>, Vec<f64>)
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let d = lower.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let unit = crate::lhs::latin_hypercube(pop_size, d, seed ^ 0x5eed);
    let mut pop: Vec<Vec<f64>> = unit
        .iter()
        .map(|u| {
            (0..d)
                .map(|k| lower[k] + u[k] * (upper[k] - lower[k]))
                .collect()
        })
        .collect();
    for (slot, s) in pop.iter_mut().zip(seeds) {
        *slot = s.clone();
    }
    let mut val: Vec<f64> = pop.par_iter().map(|p| f(p)).collect();
    for _ in 0..generations {
        let trials: Vec<Vec<f64>> = (0..pop_size)
            .map(|i| {
                let pick = |rng: &mut ChaCha8Rng, not: &[usize]| loop {
                    let k = rng.random_range(0..pop_size);
                    if !not.contains(&k) {
                        break k;
                    }
                };
                let a = pick(&mut rng, &[i]);
                let b = pick(&mut rng, &[i, a]);
                let c = pick(&mut rng, &[i, a, b]);
                let fw = rng.random_range(0.5..1.0);
                let jr = rng.random_range(0..d);
                (0..d)
                    .map(|k| {
                        if k == jr || rng.random::<f64>() < 0.9 {
                            let v = pop[a][k] + fw * (pop[b][k] - pop[c][k]);
                            // bounce back into the box
                            if v < lower[k] {
                                lower[k] + rng.random::<f64>() * (pop[a][k] - lower[k])
                            } else if v > upper[k] {
                                upper[k] - rng.random::<f64>() * (upper[k] - pop[a][k])
                            } else {
                                v
                            }
                        } else {
                            pop[i][k]
                        }
                    })
                    .collect()
            })
            .collect();
        let tv: Vec<f64> = trials.par_iter().map(|p| f(p)).collect();
        for i in 0..pop_size {
            if tv[i] <= val[i] {
                pop[i] = trials[i].clone();
                val[i] = tv[i];
            }
        }
    }
    (pop, val)
}

/// Maximum-likelihood correlation lengths for one kernel: differential evolution on
/// ln(theta) followed by BFGS (analytic gradient) from the best points. Returns (theta, log-likelihood).
pub fn optimise_theta(
    data: &KrigingData,
    kernel: &Kernel,
    opts: &KrigingOptions,
) -> Result<(Vec<f64>, f64), String> {
    let d = data.dims();
    let (lo, hi) = opts.theta_bounds;
    if !(lo > 0.0 && hi > lo) {
        return Err(format!("kriging: invalid theta_bounds ({lo}, {hi})"));
    }
    let lower = vec![lo.ln(); d];
    let upper = vec![hi.ln(); d];
    let cost = |z: &[f64]| -> f64 {
        let theta: Vec<f64> = z.iter().map(|v| v.exp()).collect();
        likelihood::with_workspace(|w| {
            if likelihood::evaluate(data, kernel, &theta, opts.nugget, opts.max_nugget, w) {
                -w.log_likelihood
            } else {
                1e300
            }
        })
    };
    let pop = if opts.population == 0 {
        (2 * d).max(12)
    } else {
        opts.population
    };
    let start = vec![vec![0.0; d], vec![3f64.ln().min(upper[0]); d]];
    let (pop_all, val_all) = differential_evolution(
        &cost,
        &lower,
        &upper,
        pop,
        opts.generations,
        opts.seed,
        &start,
    );
    let best = (0..val_all.len())
        .min_by(|&a, &b| val_all[a].total_cmp(&val_all[b]))
        .expect("non-empty population");
    let (z0, v0) = (pop_all[best].clone(), val_all[best]);
    // local refinement by BFGS with the analytic gradient from the best DE points (in parallel)
    let mut order: Vec<usize> = (0..pop_all.len()).collect();
    order.sort_by(|&a, &b| val_all[a].total_cmp(&val_all[b]));
    let starts: Vec<Vec<f64>> = order
        .iter()
        .take(opts.local_starts.max(1))
        .map(|&i| pop_all[i].clone())
        .collect();
    let locals: Vec<Option<(Vec<f64>, f64)>> = starts
        .par_iter()
        .map(|z| bfgs_local(data, kernel, z, lower[0], upper[0], opts))
        .collect();
    let (mut z, mut v) = (z0, v0);
    for (zl, ll) in locals.into_iter().flatten() {
        if -ll < v {
            z = zl;
            v = -ll;
        }
    }
    if v >= 1e299 {
        return Err(format!(
            "kriging: the correlation matrix of kernel {} is singular for every tried theta",
            kernel.name()
        ));
    }
    Ok((z.iter().map(|v| v.exp()).collect(), -v))
}

impl Kriging {
    /// Fits universal Kriging to physical inputs `x` (rows) and responses `y`, trying every
    /// kernel of `opts` and keeping the one with the smallest leave-one-out error.
    pub fn fit(x: &[Vec<f64>], y: &[f64], opts: &KrigingOptions) -> Result<Kriging, String> {
        let data = KrigingData::new(x, y)?;
        if data.f.ncols() >= data.x.len() {
            return Err(format!(
                "kriging: the quadratic trend has {} terms but only {} samples are given",
                data.f.ncols(),
                data.x.len()
            ));
        }
        if opts.kernels.is_empty() {
            return Err("kriging: no candidate kernel".into());
        }
        let mut best: Option<Kriging> = None;
        let mut cands = Vec::new();
        for k in &opts.kernels {
            let (theta, _) = optimise_theta(&data, k, opts)?;
            let m = Kriging::with_theta(data.clone(), *k, theta, opts.nugget, opts.max_nugget)?;
            cands.push((k.name(), m.log_likelihood, m.loo));
            if best.as_ref().is_none_or(|b| m.loo < b.loo) {
                best = Some(m);
            }
        }
        let mut b = best.expect("at least one kernel");
        b.candidates = cands;
        Ok(b)
    }

    /// Builds the predictor at given correlation lengths (standardised units).
    pub fn with_theta(
        data: KrigingData,
        kernel: Kernel,
        theta: Vec<f64>,
        nugget: f64,
        max_nugget: f64,
    ) -> Result<Kriging, String> {
        let g = gls(&data, &kernel, &theta, nugget, max_nugget)
            .ok_or_else(|| "kriging: singular correlation matrix at the given theta".to_string())?;
        let resid = &data.y - &data.f * &g.beta;
        let gamma = g.chol.solve(&resid);
        let rinv_f = g.chol.solve(&data.f);
        let ftrf = data.f.transpose() * &rinv_f;
        let chol_ftrf = ftrf
            .cholesky()
            .ok_or_else(|| "kriging: the trend matrix is rank deficient".to_string())?
            .l();
        // leave-one-out residuals (Dubrule 1983): e = Q y / diag(Q),
        // Q = R^-1 - R^-1 F (F^T R^-1 F)^-1 F^T R^-1
        let n = data.x.len();
        let rinv = g.chol.inverse();
        let ftrf_chol = nalgebra::Cholesky::new(data.f.transpose() * &rinv_f)
            .ok_or_else(|| "kriging: the trend matrix is rank deficient".to_string())?;
        let q = &rinv - &rinv_f * ftrf_chol.solve(&rinv_f.transpose());
        let qy = &q * &data.y;
        let ym = data.y.mean();
        let mut num = 0.0;
        let mut den = 0.0;
        for i in 0..n {
            num += (qy[i] / q[(i, i)]).powi(2);
            den += (data.y[i] - ym).powi(2);
        }
        Ok(Kriging {
            kernel,
            beta: g.beta.iter().copied().collect(),
            sigma2: g.sigma2,
            nugget: g.nugget,
            log_likelihood: g.log_likelihood,
            loo: num / den,
            candidates: vec![(kernel.name(), g.log_likelihood, num / den)],
            chol_l: g.chol.l(),
            chol_ftrf,
            rinv_f,
            mean: MeanPredictor::new(
                &kernel,
                &data.x,
                &data.shift,
                &data.scale,
                &theta,
                g.beta.as_slice(),
                gamma.as_slice(),
            ),
            gamma,
            theta,
            data,
        })
    }

    fn standardise(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .enumerate()
            .map(|(k, v)| (v - self.data.shift[k]) / self.data.scale[k])
            .collect()
    }

    /// Prediction mean at one physical point.
    pub fn predict_mean(&self, x: &[f64]) -> f64 {
        self.mean.predict(x)
    }

    /// Prediction mean and variance (units of y and y^2) at one physical point, including the
    /// trend-estimation term of universal Kriging.
    pub fn predict(&self, x: &[f64]) -> (f64, f64) {
        let xs = self.standardise(x);
        let f = DVector::from_vec(quadratic_trend(&xs));
        let inv: Vec<f64> = self.theta.iter().map(|t| 1.0 / t).collect();
        let r = DVector::from_iterator(
            self.data.x.len(),
            self.data.x.iter().map(|xi| {
                self.kernel
                    .correlation_scaled(xs.iter().zip(xi).map(|(a, b)| a - b), &inv)
            }),
        );
        let mean = f.dot(&DVector::from_column_slice(&self.beta)) + r.dot(&self.gamma);
        let v = self
            .chol_l
            .solve_lower_triangular(&r)
            .expect("non-singular Cholesky factor");
        let u = self.rinv_f.transpose() * &r - &f;
        let w = self
            .chol_ftrf
            .solve_lower_triangular(&u)
            .expect("non-singular Cholesky factor");
        let var = self.sigma2 * (1.0 + self.nugget - v.norm_squared() + w.norm_squared());
        (mean, var.max(0.0))
    }

    /// Prediction means at many points, in parallel (blocks of 512 points per task).
    pub fn predict_mean_many(&self, x: &[Vec<f64>]) -> Vec<f64> {
        let mut out = vec![0.0; x.len()];
        out.par_chunks_mut(512)
            .zip(x.par_chunks(512))
            .for_each_init(Vec::new, |scratch, (o, rows)| {
                self.mean.predict_into(rows, o, scratch)
            });
        out
    }

    /// Prediction means and variances at many points, in parallel.
    pub fn predict_many(&self, x: &[Vec<f64>]) -> Vec<(f64, f64)> {
        x.par_iter()
            .with_min_len(64)
            .map(|r| self.predict(r))
            .collect()
    }

    /// Relative error of the predictions on a held-out set.
    pub fn validation_error(&self, x: &[Vec<f64>], y: &[f64]) -> f64 {
        relative_error(y, &self.predict_mean_many(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data() -> KrigingData {
        let inputs = crate::testfns::ishigami_inputs();
        let x = inputs.sample_lhs(30, 2);
        let y: Vec<f64> = x
            .iter()
            .map(|r| crate::testfns::ishigami(r, 7.0, 0.1))
            .collect();
        // a linear trend would be enough; the quadratic one (10 terms) still fits 30 points
        KrigingData::new(&x, &y).unwrap()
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

    #[test]
    fn analytic_gradient_matches_finite_differences() {
        let d = data();
        for k in kernels() {
            let z = [0.3, -0.2, 0.5];
            let (_, g) = log_likelihood_gradient(&d, &k, &z, 1e-10, 1e-10).unwrap();
            for l in 0..3 {
                let h = 1e-5;
                let mut zp = z;
                let mut zm = z;
                zp[l] += h;
                zm[l] -= h;
                let th = |z: &[f64]| z.iter().map(|v| v.exp()).collect::<Vec<_>>();
                let fd = (log_likelihood(&d, &k, &th(&zp), 1e-10).unwrap()
                    - log_likelihood(&d, &k, &th(&zm), 1e-10).unwrap())
                    / (2.0 * h);
                assert!(
                    (fd - g[l]).abs() < 1e-5 * fd.abs().max(1.0),
                    "{}: {l}: {fd} vs {}",
                    k.name(),
                    g[l]
                );
            }
        }
    }

    #[test]
    fn predictor_interpolates_and_loo_matches_refits() {
        let d = data();
        let k = kernels()[0];
        let theta = vec![1.5, 0.8, 2.0];
        let m = Kriging::with_theta(d.clone(), k, theta.clone(), 1e-10, 1e-10).unwrap();
        let phys = |r: &[f64]| -> Vec<f64> {
            r.iter()
                .enumerate()
                .map(|(j, v)| v * d.scale[j] + d.shift[j])
                .collect()
        };
        for (i, r) in d.x.iter().enumerate().take(5) {
            let (mu, var) = m.predict(&phys(r));
            assert!(
                (mu - d.y[i]).abs() < 1e-6 * d.y.amax(),
                "{mu} vs {}",
                d.y[i]
            );
            assert!(var < 1e-6 * m.sigma2);
            assert!((m.predict_mean(&phys(r)) - mu).abs() < 1e-9 * d.y.amax());
        }
        // brute-force leave-one-out with the same theta (trend re-estimated each time)
        let n = d.x.len();
        let mut num = 0.0;
        for out in 0..n {
            let keep: Vec<usize> = (0..n).filter(|&i| i != out).collect();
            let xk: Vec<Vec<f64>> = keep.iter().map(|&i| phys(&d.x[i])).collect();
            let yk: Vec<f64> = keep.iter().map(|&i| d.y[i]).collect();
            let mut dk = KrigingData::new(&xk, &yk).unwrap();
            // keep the full-data standardisation so that theta means the same
            dk = KrigingData::new_standardised(&xk, &yk, &d.shift, &d.scale).unwrap_or(dk);
            let mk = Kriging::with_theta(dk, k, theta.clone(), 1e-10, 1e-10).unwrap();
            num += (mk.predict_mean(&phys(&d.x[out])) - d.y[out]).powi(2);
        }
        let ym = d.y.mean();
        let den: f64 = d.y.iter().map(|v| (v - ym).powi(2)).sum();
        assert!(
            (num / den - m.loo).abs() < 1e-6 * m.loo,
            "{} vs {}",
            num / den,
            m.loo
        );
    }
}
