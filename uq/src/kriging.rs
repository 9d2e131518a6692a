//! Universal Kriging (as in UQLab): full quadratic trend in the standardised inputs, Matern 5/2
//! or 3/2 correlation with separable (product) or ellipsoidal anisotropy, a small nugget only
//! where the correlation matrix is numerically singular, hyperparameters by maximum likelihood
//! with a hybrid global (differential evolution) plus local (COBYLA) optimiser, and batched,
//! parallel predictions of the mean and variance.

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
    pub family: MaternFamily,
    pub anisotropy: Anisotropy,
}

impl Kernel {
    /// One-dimensional Matern correlation at scaled distance h >= 0.
    #[inline]
    pub fn matern(&self, h: f64) -> f64 {
        match self.family {
            MaternFamily::Matern52 => {
                let s = 5f64.sqrt() * h;
                (1.0 + s + s * s / 3.0) * (-s).exp()
            }
            MaternFamily::Matern32 => {
                let s = 3f64.sqrt() * h;
                (1.0 + s) * (-s).exp()
            }
        }
    }

    /// Correlation between two (standardised) points with correlation lengths `theta`.
    #[inline]
    pub fn correlation(&self, a: &[f64], b: &[f64], theta: &[f64]) -> f64 {
        let inv: Vec<f64> = theta.iter().map(|t| 1.0 / t).collect();
        self.correlation_scaled(a.iter().zip(b).map(|(x, y)| x - y), &inv)
    }

    /// Correlation from the coordinate differences and the inverse correlation lengths. The
    /// separable product needs a single exponential: prod_i poly(s_i) * exp(-sum_i s_i).
    #[inline]
    pub fn correlation_scaled<I: Iterator<Item = f64>>(&self, diffs: I, inv_theta: &[f64]) -> f64 {
        let (c, five) = match self.family {
            MaternFamily::Matern52 => (5f64.sqrt(), true),
            MaternFamily::Matern32 => (3f64.sqrt(), false),
        };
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
    pub max_nugget: f64,
    /// Differential evolution: population size (0: 5 x dims, at least 15) and generations.
    pub population: usize,
    pub generations: usize,
    /// COBYLA evaluations of the local refinement.
    pub local_evaluations: usize,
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
            theta_bounds: (1e-2, 1e2),
            nugget: 1e-10,
            max_nugget: 1e-4,
            population: 0,
            generations: 30,
            local_evaluations: 400,
            seed: 20_240_501,
        }
    }
}

/// Training data in standardised coordinates.
#[derive(Debug, Clone)]
pub struct KrigingData {
    /// Standardised inputs (rows).
    pub x: Vec<Vec<f64>>,
    pub y: DVector<f64>,
    /// Trend matrix (n x p).
    pub f: DMatrix<f64>,
    /// Input means and standard deviations used for standardisation.
    pub shift: Vec<f64>,
    pub scale: Vec<f64>,
    /// Coordinate differences of all pairs j < i (row-major by pair, then input).
    diffs: Vec<f64>,
}

impl KrigingData {
    /// Standardises `x` (physical rows) by their sample mean and standard deviation.
    pub fn new(x: &[Vec<f64>], y: &[f64]) -> Result<Self, String> {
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
            if !(v > 0.0) {
                return Err(format!(
                    "kriging: input {k} is constant over the training set"
                ));
            }
            shift[k] = m;
            scale[k] = v.sqrt();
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
        Ok(KrigingData {
            diffs,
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

    /// Correlation matrix plus nugget on the diagonal.
    pub fn correlation_matrix(&self, kernel: &Kernel, theta: &[f64], nugget: f64) -> DMatrix<f64> {
        let n = self.x.len();
        let d = self.dims();
        let inv: Vec<f64> = theta.iter().map(|t| 1.0 / t).collect();
        let mut r = DMatrix::zeros(n, n);
        let mut k = 0;
        for i in 0..n {
            r[(i, i)] = 1.0 + nugget;
            for j in 0..i {
                let v =
                    kernel.correlation_scaled(self.diffs[k * d..(k + 1) * d].iter().copied(), &inv);
                k += 1;
                r[(i, j)] = v;
                r[(j, i)] = v;
            }
        }
        r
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
    let n = data.x.len();
    let mut nugget = nugget0;
    let mut r = data.correlation_matrix(kernel, theta, nugget);
    let chol = loop {
        match r.clone().cholesky() {
            Some(c) => break c,
            None => {
                let next = if nugget > 0.0 { nugget * 10.0 } else { 1e-12 };
                if next > max_nugget {
                    return None;
                }
                for i in 0..n {
                    r[(i, i)] += next - nugget;
                }
                nugget = next;
            }
        }
    };
    let l = chol.l_dirty();
    let ft = l.solve_lower_triangular(&data.f)?;
    let yt = l.solve_lower_triangular(&data.y)?;
    let qr = ft.clone().qr();
    let qty = qr.q().transpose() * &yt;
    let beta = qr.r().solve_upper_triangular(&qty)?;
    let resid = &yt - &ft * &beta;
    let sigma2 = resid.norm_squared() / n as f64;
    if !(sigma2 > 0.0) || !sigma2.is_finite() {
        return None;
    }
    let logdet: f64 = (0..n).map(|i| l[(i, i)].ln()).sum::<f64>() * 2.0;
    let nf = n as f64;
    let ll = -0.5 * (nf * (2.0 * std::f64::consts::PI * sigma2).ln() + logdet + nf);
    Some(Gls {
        chol,
        beta,
        sigma2,
        log_likelihood: ll,
        nugget,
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
    gls(data, kernel, theta, nugget, nugget.max(1e-4)).map(|g| g.log_likelihood)
}

/// A fitted universal Kriging model.
#[derive(Debug, Clone)]
pub struct Kriging {
    pub data: KrigingData,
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
    /// standardised training inputs by column (input k at xt[k*n..(k+1)*n])
    xt: Vec<f64>,
}

/// Scratch space of the vectorised correlation sums.
#[derive(Default)]
struct CorrBuffers {
    acc: Vec<f64>,
    poly: Vec<f64>,
}

/// Differential evolution (DE/rand/1/bin) in a box, population evaluated in parallel;
/// returns the best point and value (minimisation).
fn differential_evolution<F>(
    f: &F,
    lower: &[f64],
    upper: &[f64],
    pop_size: usize,
    generations: usize,
    seed: u64,
    seeds: &[Vec<f64>],
) -> (Vec<f64>, f64)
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
    let (bi, bv) = val
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, v)| (i, *v))
        .expect("non-empty population");
    (pop[bi].clone(), bv)
}

/// Maximum-likelihood correlation lengths for one kernel: differential evolution on
/// ln(theta) followed by COBYLA from the best point. Returns (theta, log-likelihood).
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
        match gls(data, kernel, &theta, opts.nugget, opts.max_nugget) {
            Some(g) => -g.log_likelihood,
            None => 1e300,
        }
    };
    let pop = if opts.population == 0 {
        (5 * d).max(15)
    } else {
        opts.population
    };
    let start = vec![vec![0.0; d], vec![1f64.ln().max(lower[0]); d]];
    let (z0, v0) = differential_evolution(
        &cost,
        &lower,
        &upper,
        pop,
        opts.generations,
        opts.seed,
        &start,
    );
    let bounds: Vec<(f64, f64)> = lower.iter().copied().zip(upper.iter().copied()).collect();
    let local = cobyla::minimize(
        |z: &[f64], _: &mut ()| cost(z),
        &z0,
        &bounds,
        &[] as &[&dyn cobyla::Func<()>],
        (),
        opts.local_evaluations,
        cobyla::RhoBeg::All(0.3),
        Some(cobyla::StopTols {
            ftol_rel: 1e-12,
            xtol_rel: 1e-8,
            ..cobyla::StopTols::default()
        }),
    );
    let (z, v) = match local {
        Ok((_, z, v)) if v < v0 => (z, v),
        Err((_, z, v)) if v < v0 => (z, v),
        _ => (z0, v0),
    };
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
            gamma,
            chol_l: g.chol.l(),
            chol_ftrf,
            rinv_f,
            xt: (0..data.dims())
                .flat_map(|k| data.x.iter().map(move |r| r[k]))
                .collect(),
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

    fn mean_with(&self, x: &[f64], inv: &[f64], xs: &mut [f64], corr: &mut CorrBuffers) -> f64 {
        for (k, (s, v)) in xs.iter_mut().zip(x).enumerate() {
            *s = (v - self.data.shift[k]) / self.data.scale[k];
        }
        // quadratic trend 1, x_i, x_i x_j (i <= j), in the order of `quadratic_trend`
        let d = xs.len();
        let mut m = self.beta[0];
        let mut t = 1;
        for &v in xs.iter() {
            m += self.beta[t] * v;
            t += 1;
        }
        for i in 0..d {
            for j in i..d {
                m += self.beta[t] * xs[i] * xs[j];
                t += 1;
            }
        }
        m + self.correlation_dot(xs, inv, corr)
    }

    /// sum_j gamma_j r(x, x_j), vectorised over the training points (inputs stored by column).
    fn correlation_dot(&self, xs: &[f64], inv: &[f64], buf: &mut CorrBuffers) -> f64 {
        let n = self.data.x.len();
        let (c, five) = match self.kernel.family {
            MaternFamily::Matern52 => (5f64.sqrt(), true),
            MaternFamily::Matern32 => (3f64.sqrt(), false),
        };
        buf.acc.clear();
        buf.acc.resize(n, 0.0);
        buf.poly.clear();
        buf.poly.resize(n, 1.0);
        for (k, (&xk, &ik)) in xs.iter().zip(inv).enumerate() {
            let col = &self.xt[k * n..(k + 1) * n];
            match self.kernel.anisotropy {
                Anisotropy::Separable => {
                    let ck = c * ik;
                    for ((a, p), &xj) in buf.acc.iter_mut().zip(buf.poly.iter_mut()).zip(col) {
                        let s = (xk - xj).abs() * ck;
                        *p *= if five {
                            1.0 + s + s * s * (1.0 / 3.0)
                        } else {
                            1.0 + s
                        };
                        *a += s;
                    }
                }
                Anisotropy::Ellipsoidal => {
                    for (a, &xj) in buf.acc.iter_mut().zip(col) {
                        let v = (xk - xj) * ik;
                        *a += v * v;
                    }
                }
            }
        }
        let mut m = 0.0;
        match self.kernel.anisotropy {
            Anisotropy::Separable => {
                for ((a, p), g) in buf.acc.iter().zip(&buf.poly).zip(self.gamma.iter()) {
                    m += g * p * (-a).exp();
                }
            }
            Anisotropy::Ellipsoidal => {
                for (a, g) in buf.acc.iter().zip(self.gamma.iter()) {
                    m += g * self.kernel.matern(a.sqrt());
                }
            }
        }
        m
    }

    fn inv_theta(&self) -> Vec<f64> {
        self.theta.iter().map(|t| 1.0 / t).collect()
    }

    /// Prediction mean at one physical point.
    pub fn predict_mean(&self, x: &[f64]) -> f64 {
        let mut xs = vec![0.0; x.len()];
        self.mean_with(x, &self.inv_theta(), &mut xs, &mut CorrBuffers::default())
    }

    /// Prediction mean and variance (units of y and y^2) at one physical point, including the
    /// trend-estimation term of universal Kriging.
    pub fn predict(&self, x: &[f64]) -> (f64, f64) {
        let xs = self.standardise(x);
        let f = DVector::from_vec(quadratic_trend(&xs));
        let r = DVector::from_iterator(
            self.data.x.len(),
            self.data
                .x
                .iter()
                .map(|xi| self.kernel.correlation(&xs, xi, &self.theta)),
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

    /// Prediction means at many points, in parallel.
    pub fn predict_mean_many(&self, x: &[Vec<f64>]) -> Vec<f64> {
        let inv = self.inv_theta();
        let d = self.data.dims();
        x.par_iter()
            .with_min_len(256)
            .map_init(
                || (vec![0.0; d], CorrBuffers::default()),
                |(xs, buf), r| self.mean_with(r, &inv, xs, buf),
            )
            .collect()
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
