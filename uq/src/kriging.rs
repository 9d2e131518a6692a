//! Universal Kriging (as in UQLab): full quadratic trend in the standardised inputs, Matern 5/2
//! or 3/2 correlation with separable (product) or ellipsoidal anisotropy, a small nugget only
//! where the correlation matrix is numerically singular, hyperparameters by maximum likelihood,
//! and batched, parallel predictions of the mean and variance.
//!
//! The optimiser of the correlation lengths works on z = ln(theta) in the box of
//! [`KrigingOptions::theta_bounds`]: a global search by differential evolution (DE/rand/1/bin,
//! population seeded by a Latin hypercube, evaluated in parallel), then BFGS with the analytic
//! gradient of the concentrated log-likelihood and Armijo backtracking from the best
//! population points, on the unconstrained map z = lo + (hi - lo) sigmoid(w) of the box.
//!
//! Each fact is declared once: the kernel family ([`MaternFamily`] and the compile-time
//! `Matern` shapes the hot loops are generic over), the trend ([`Trend`]) and the
//! standardisation ([`Standardiser`]) serve the fit, the likelihood (`kriging_likelihood`) and
//! the mean predictor (`kriging_mean`) alike. A [`Kriging`] model is built by one constructor,
//! [`Kriging::with_theta`], and read through accessors, so its caches cannot drift from its
//! hyperparameters.

use crate::dense::inverse_from_cholesky;
use crate::fastmath::exp_neg;
use crate::kriging_likelihood as likelihood;
use crate::kriging_mean::MeanPredictor;
use crate::validation::relative_error;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

/// Why a Kriging model could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum KrigingError {
    /// The number of input rows and of responses differ.
    LengthMismatch {
        /// Input rows given.
        rows: usize,
        /// Responses given.
        responses: usize,
    },
    /// Fewer than 3 samples.
    TooFewSamples(usize),
    /// Input rows of different or zero length.
    RaggedRows,
    /// A non-finite input or response (row index, from 0).
    NonFinite {
        /// Row of the first non-finite value.
        row: usize,
    },
    /// An input that takes a single value over the training set (its index, from 0).
    ConstantInput(usize),
    /// A given standardisation of the wrong length or with a scale that is not positive.
    InvalidStandardisation,
    /// The trend has at least as many terms as there are samples.
    TrendTooLarge {
        /// Terms of the trend.
        terms: usize,
        /// Samples given.
        samples: usize,
    },
    /// The fit's buffers would exceed [`MAX_FIT_BYTES`] (an estimate made before allocating).
    TooLarge {
        /// Samples given.
        samples: usize,
        /// Estimated bytes (saturating).
        bytes: u64,
    },
    /// [`KrigingOptions::kernels`] is empty.
    NoKernel,
    /// [`KrigingOptions::theta_bounds`] is not 0 < lower < upper.
    InvalidThetaBounds(f64, f64),
    /// The correlation matrix is singular for every correlation length tried (kernel name).
    SingularEverywhere(String),
    /// The correlation matrix is singular at the given correlation lengths, even with the
    /// largest nugget.
    SingularAtTheta,
    /// F^T R^-1 F is not positive definite (the trend columns are linearly dependent).
    RankDeficientTrend,
}

impl std::fmt::Display for KrigingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            KrigingError::LengthMismatch { rows, responses } => {
                write!(f, "kriging: {rows} input rows but {responses} responses")
            }
            KrigingError::TooFewSamples(n) => {
                write!(f, "kriging: at least 3 samples are needed, got {n}")
            }
            KrigingError::RaggedRows => write!(
                f,
                "kriging: all input rows must have the same, non-zero length"
            ),
            KrigingError::NonFinite { row } => {
                write!(f, "kriging: the data contain non-finite values (row {row})")
            }
            KrigingError::ConstantInput(k) => {
                write!(f, "kriging: input {k} is constant over the training set")
            }
            KrigingError::InvalidStandardisation => write!(f, "kriging: invalid standardisation"),
            KrigingError::TrendTooLarge { terms, samples } => write!(
                f,
                "kriging: the quadratic trend has {terms} terms but only {samples} samples are given"
            ),
            KrigingError::TooLarge { samples, bytes } => write!(
                f,
                "kriging: {samples} samples need about {:.1} GB of buffers (pair differences and n x n matrices; at most {:.1} GB): fit on a subsample",
                *bytes as f64 / 1e9,
                MAX_FIT_BYTES as f64 / 1e9
            ),
            KrigingError::NoKernel => write!(f, "kriging: no candidate kernel"),
            KrigingError::InvalidThetaBounds(lo, hi) => {
                write!(f, "kriging: invalid theta_bounds ({lo}, {hi})")
            }
            KrigingError::SingularEverywhere(k) => write!(
                f,
                "kriging: the correlation matrix of kernel {k} is singular for every tried theta"
            ),
            KrigingError::SingularAtTheta => {
                write!(f, "kriging: singular correlation matrix at the given theta")
            }
            KrigingError::RankDeficientTrend => {
                write!(f, "kriging: the trend matrix is rank deficient")
            }
        }
    }
}

impl std::error::Error for KrigingError {}

impl From<KrigingError> for String {
    fn from(e: KrigingError) -> String {
        e.to_string()
    }
}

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
            MaternFamily::Matern52 => Nu52::c(),
            MaternFamily::Matern32 => Nu32::c(),
        }
    }

    /// One-dimensional correlation r = poly(s) e^-s at s = c h (h >= 0, the distance over
    /// the correlation length), with the exponential of the hot loops.
    pub fn correlation(self, s: f64) -> f64 {
        match self {
            MaternFamily::Matern52 => Nu52::poly(s) * exp_neg(-s),
            MaternFamily::Matern32 => Nu32::poly(s) * exp_neg(-s),
        }
    }
}

/// A Matern family as a compile-time parameter of the hot loops (likelihood, gradient, mean
/// predictor): the correlation at scaled distance s = c h is poly(s) e^-s. A new family is one
/// more implementation and one more arm where [`MaternFamily`] is matched.
pub(crate) trait Matern {
    /// c of s = c h.
    fn c() -> f64;
    /// The polynomial factor.
    fn poly(s: f64) -> f64;
    /// Ellipsoidal gradient: -(d r / d h) / h at s, times 1 / c^2 folded into c2 = c^2,
    /// given e = e^-s: c^2 (1 + s) / 3 e^-s (5/2) or c^2 e^-s (3/2).
    fn ellipsoidal_factor(c2: f64, s: f64, e: f64) -> f64;
    /// Separable gradient: d ln r / d ln theta of the 1-D factor at s:
    /// s^2 (1 + s) / (3 + 3 s + s^2) (5/2) or s^2 / (1 + s) (3/2).
    fn log_derivative(s: f64) -> f64;
}

/// Matern 5/2 at compile time.
pub(crate) struct Nu52;
/// Matern 3/2 at compile time.
pub(crate) struct Nu32;

impl Matern for Nu52 {
    #[inline(always)]
    fn c() -> f64 {
        5f64.sqrt()
    }
    #[inline(always)]
    fn poly(s: f64) -> f64 {
        1.0 + s + s * s * (1.0 / 3.0)
    }
    #[inline(always)]
    fn ellipsoidal_factor(c2: f64, s: f64, e: f64) -> f64 {
        c2 * (1.0 + s) * (1.0 / 3.0) * e
    }
    #[inline(always)]
    fn log_derivative(s: f64) -> f64 {
        s * s * (1.0 + s) / (3.0 + 3.0 * s + s * s)
    }
}

impl Matern for Nu32 {
    #[inline(always)]
    fn c() -> f64 {
        3f64.sqrt()
    }
    #[inline(always)]
    fn poly(s: f64) -> f64 {
        1.0 + s
    }
    #[inline(always)]
    fn ellipsoidal_factor(c2: f64, _s: f64, e: f64) -> f64 {
        c2 * e
    }
    #[inline(always)]
    fn log_derivative(s: f64) -> f64 {
        s * s / (1.0 + s)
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

/// The regression trend of universal Kriging in standardised inputs: the full quadratic
/// 1, x_i, x_i x_j (i <= j), in this order. Each term is a product a b of two factors (1 or an
/// input), so that the trend matrix (a b) and the mean predictor's f(x)^T beta (beta a b,
/// left to right) come from one list of terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Trend {
    dims: usize,
}

impl Trend {
    /// The full quadratic trend in `dims` inputs.
    pub fn quadratic(dims: usize) -> Self {
        Trend { dims }
    }

    /// Number of terms, 1 + d + d (d + 1) / 2.
    pub fn len(&self) -> usize {
        1 + self.dims + self.dims * (self.dims + 1) / 2
    }

    /// Never empty (the constant term).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Calls `g(term, a, b)` for every term a b at the standardised point `x`, in order.
    #[inline(always)]
    fn for_each_term(&self, x: &[f64], mut g: impl FnMut(usize, f64, f64)) {
        let d = self.dims;
        g(0, 1.0, 1.0);
        for (i, &v) in x[..d].iter().enumerate() {
            g(1 + i, v, 1.0);
        }
        let mut t = 1 + d;
        for i in 0..d {
            for j in i..d {
                g(t, x[i], x[j]);
                t += 1;
            }
        }
    }

    /// The trend values f(x) at a standardised point into `out` (length [`Trend::len`]).
    #[inline(always)]
    pub fn eval_into(&self, x: &[f64], out: &mut [f64]) {
        self.for_each_term(x, |t, a, b| out[t] = a * b);
    }

    /// f(x)^T beta at a standardised point (the terms added in order, from beta_0).
    #[inline(always)]
    pub fn dot(&self, beta: &[f64], x: &[f64]) -> f64 {
        let mut m = beta[0];
        self.for_each_term(x, |t, a, b| {
            if t > 0 {
                m += beta[t] * a * b;
            }
        });
        m
    }
}

/// The affine map of the physical inputs to the standardised ones, x_std = (x - shift) / scale,
/// one shift (the QoI's input unit) and one positive scale per input.
#[derive(Debug, Clone, PartialEq)]
pub struct Standardiser {
    shift: Vec<f64>,
    scale: Vec<f64>,
}

impl Standardiser {
    /// The sample mean and standard deviation (n - 1 denominator) of each input of `x`
    /// (rows of equal length, at least two).
    pub fn from_sample(x: &[Vec<f64>]) -> Result<Self, KrigingError> {
        let n = x.len();
        let d = x.first().map_or(0, |r| r.len());
        let mut shift = vec![0.0; d];
        let mut scale = vec![0.0; d];
        for k in 0..d {
            let m = x.iter().map(|r| r[k]).sum::<f64>() / n as f64;
            let v = x.iter().map(|r| (r[k] - m).powi(2)).sum::<f64>() / (n as f64 - 1.0);
            if v.is_nan() || v <= 0.0 {
                return Err(KrigingError::ConstantInput(k));
            }
            shift[k] = m;
            scale[k] = v.sqrt();
        }
        Ok(Standardiser { shift, scale })
    }

    /// A given shift and scale per input (every scale finite and positive).
    pub fn new(shift: &[f64], scale: &[f64]) -> Result<Self, KrigingError> {
        if shift.len() != scale.len()
            || shift.iter().any(|v| !v.is_finite())
            || scale.iter().any(|v| !(v.is_finite() && *v > 0.0))
        {
            return Err(KrigingError::InvalidStandardisation);
        }
        Ok(Standardiser {
            shift: shift.to_vec(),
            scale: scale.to_vec(),
        })
    }

    /// Number of inputs.
    pub fn dims(&self) -> usize {
        self.shift.len()
    }

    /// The shifts (input means for [`Standardiser::from_sample`]), physical units.
    pub fn shift(&self) -> &[f64] {
        &self.shift
    }

    /// The scales (input standard deviations), physical units.
    pub fn scale(&self) -> &[f64] {
        &self.scale
    }

    /// The standardised point of the physical point `x` into `out`.
    #[inline(always)]
    pub fn apply_into(&self, x: &[f64], out: &mut [f64]) {
        for ((o, &v), (&shift, &scale)) in out
            .iter_mut()
            .zip(x)
            .zip(self.shift.iter().zip(&self.scale))
        {
            *o = (v - shift) / scale;
        }
    }

    /// The standardised point of the physical point `x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.dims()];
        self.apply_into(x, &mut out);
        out
    }

    /// The physical point of the standardised point `z`.
    pub fn restore(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .enumerate()
            .map(|(k, v)| v * self.scale[k] + self.shift[k])
            .collect()
    }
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

/// Largest memory a fit may take for its data and one thread's likelihood buffers (bytes).
pub const MAX_FIT_BYTES: u64 = 4_000_000_000;

/// Estimated bytes of a fit to `n` samples in `d` inputs: the pair differences and their
/// squares (2 d n (n - 1) / 2 values) and the factor, scratch and inverse of one likelihood
/// evaluation (about 4 n^2), 8 bytes each, saturating.
pub fn fit_bytes(n: usize, d: usize) -> u64 {
    let (n, d) = (n as u64, d as u64);
    let pairs = n.saturating_mul(n.saturating_sub(1)) / 2;
    pairs
        .saturating_mul(2 * d)
        .saturating_add(n.saturating_mul(n).saturating_mul(4))
        .saturating_mul(8)
}

/// Training data in standardised coordinates, with the pair differences and the trend
/// matrix the likelihood reads, all built by one constructor.
#[derive(Debug, Clone)]
pub struct KrigingData {
    /// Standardised inputs (rows).
    x: Vec<Vec<f64>>,
    /// Observations, not standardised (the QoI's unit).
    y: DVector<f64>,
    /// Trend matrix (n x p).
    f: DMatrix<f64>,
    standardiser: Standardiser,
    trend: Trend,
    /// Coordinate differences of all pairs j < i (pairs row by row), input by input
    /// (`diffs_by_input[k * pairs + pair]`), and their squares.
    pub(crate) diffs_by_input: Vec<f64>,
    pub(crate) diff2_by_input: Vec<f64>,
    /// [F | y] (n x (p + 1)).
    pub(crate) fy: DMatrix<f64>,
}

impl KrigingData {
    /// Standardises `x` (physical rows) by their sample mean and standard deviation.
    pub fn new(x: &[Vec<f64>], y: &[f64]) -> Result<Self, KrigingError> {
        Self::build(x, y, None)
    }

    /// Standardises `x` with a given standardisation (e.g. another data set's).
    pub fn new_standardised(
        x: &[Vec<f64>],
        y: &[f64],
        standardiser: &Standardiser,
    ) -> Result<Self, KrigingError> {
        Self::build(x, y, Some(standardiser))
    }

    fn build(
        x: &[Vec<f64>],
        y: &[f64],
        given: Option<&Standardiser>,
    ) -> Result<Self, KrigingError> {
        let n = x.len();
        if n != y.len() {
            return Err(KrigingError::LengthMismatch {
                rows: n,
                responses: y.len(),
            });
        }
        if n < 3 {
            return Err(KrigingError::TooFewSamples(n));
        }
        let d = x[0].len();
        if x.iter().any(|r| r.len() != d) || d == 0 {
            return Err(KrigingError::RaggedRows);
        }
        let bytes = fit_bytes(n, d);
        if bytes > MAX_FIT_BYTES {
            return Err(KrigingError::TooLarge { samples: n, bytes });
        }
        if let Some(row) =
            (0..n).find(|&i| !(y[i].is_finite() && x[i].iter().all(|v| v.is_finite())))
        {
            return Err(KrigingError::NonFinite { row });
        }
        let own = Standardiser::from_sample(x)?;
        let standardiser = match given {
            Some(s) if s.dims() != d => return Err(KrigingError::InvalidStandardisation),
            Some(s) => s.clone(),
            None => own,
        };
        let xs: Vec<Vec<f64>> = x.iter().map(|r| standardiser.apply(r)).collect();
        let trend = Trend::quadratic(d);
        let p = trend.len();
        let mut f = DMatrix::zeros(n, p);
        let mut row = vec![0.0; p];
        for (i, r) in xs.iter().enumerate() {
            trend.eval_into(r, &mut row);
            for (j, &v) in row.iter().enumerate() {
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
            standardiser,
            trend,
        })
    }

    /// Number of inputs.
    pub fn dims(&self) -> usize {
        self.standardiser.dims()
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Never empty (at least 3 samples).
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The standardised inputs (rows).
    pub fn x(&self) -> &[Vec<f64>] {
        &self.x
    }

    /// The observations (the QoI's unit).
    pub fn y(&self) -> &[f64] {
        self.y.as_slice()
    }

    /// The trend matrix (n x p).
    pub fn f(&self) -> &DMatrix<f64> {
        &self.f
    }

    /// The standardisation of the inputs.
    pub fn standardiser(&self) -> &Standardiser {
        &self.standardiser
    }

    /// The trend.
    pub fn trend(&self) -> Trend {
        self.trend
    }
}

/// Generalised least squares quantities at fixed hyperparameters.
struct Gls {
    /// Cholesky factor of R + nugget I, flat row-major lower (the likelihood's layout).
    l: Vec<f64>,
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
        let n = data.len();
        let l = DMatrix::from_fn(n, n, |i, j| if j <= i { w.l[i * n + j] } else { 0.0 });
        Some(Gls {
            l: w.l[..n * n].to_vec(),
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
    lo: &[f64],
    hi: &[f64],
    opts: &KrigingOptions,
) -> Option<(Vec<f64>, f64)> {
    let d = z0.len();
    let span: Vec<f64> = hi.iter().zip(lo).map(|(h, l)| h - l).collect();
    let sig = |w: f64| 1.0 / (1.0 + (-w).exp());
    let to_z = |w: &[f64]| -> Vec<f64> {
        w.iter()
            .enumerate()
            .map(|(k, &v)| lo[k] + span[k] * sig(v))
            .collect()
    };
    // objective (negative log-likelihood) and gradient in w
    let eval = |w: &[f64]| -> Option<(f64, Vec<f64>)> {
        let z = to_z(w);
        let (ll, gz) = log_likelihood_gradient(data, kernel, &z, opts.nugget, opts.max_nugget)?;
        let g = w
            .iter()
            .zip(&gz)
            .enumerate()
            .map(|(k, (&v, &gk))| {
                let sv = sig(v);
                -gk * span[k] * sv * (1.0 - sv)
            })
            .collect();
        Some((-ll, g))
    };
    let mut w: Vec<f64> = z0
        .iter()
        .enumerate()
        .map(|(k, &z)| {
            let p = ((z - lo[k]) / span[k]).clamp(1e-4, 1.0 - 1e-4);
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

/// A fitted universal Kriging model, built by [`Kriging::with_theta`] (which
/// [`Kriging::fit`] calls) and read through accessors.
#[derive(Debug, Clone)]
pub struct Kriging {
    data: KrigingData,
    kernel: Kernel,
    theta: Vec<f64>,
    beta: Vec<f64>,
    sigma2: f64,
    nugget: f64,
    log_likelihood: f64,
    loo: f64,
    candidates: Vec<(String, f64, f64)>,
    /// Cholesky factor of R + nugget I.
    chol_l: DMatrix<f64>,
    /// Cholesky factor of F^T R^-1 F (for the variance).
    chol_ftrf: DMatrix<f64>,
    /// R^-1 F (n x p).
    rinv_f: DMatrix<f64>,
    /// the mean predictor in its fast layout, with gamma = R^-1 (y - F beta)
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
) -> Result<(Vec<f64>, f64), KrigingError> {
    let d = data.dims();
    let (lo, hi) = opts.theta_bounds;
    if !(lo > 0.0 && hi > lo) {
        return Err(KrigingError::InvalidThetaBounds(lo, hi));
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
    let start = vec![
        vec![0.0; d],
        upper.iter().map(|u| 3f64.ln().min(*u)).collect(),
    ];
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
        .map(|z| bfgs_local(data, kernel, z, &lower, &upper, opts))
        .collect();
    let (mut z, mut v) = (z0, v0);
    for (zl, ll) in locals.into_iter().flatten() {
        if -ll < v {
            z = zl;
            v = -ll;
        }
    }
    if v >= 1e299 {
        return Err(KrigingError::SingularEverywhere(kernel.name()));
    }
    Ok((z.iter().map(|v| v.exp()).collect(), -v))
}

impl Kriging {
    /// Fits universal Kriging to physical inputs `x` (rows) and responses `y`, trying every
    /// kernel of `opts` and keeping the one with the smallest leave-one-out error.
    pub fn fit(x: &[Vec<f64>], y: &[f64], opts: &KrigingOptions) -> Result<Kriging, KrigingError> {
        let data = KrigingData::new(x, y)?;
        if data.trend.len() >= data.len() {
            return Err(KrigingError::TrendTooLarge {
                terms: data.trend.len(),
                samples: data.len(),
            });
        }
        if opts.kernels.is_empty() {
            return Err(KrigingError::NoKernel);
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

    /// Builds the predictor at given correlation lengths (standardised units): the GLS trend,
    /// the ML variance, the weights of the mean predictor, the factors of the variance and the
    /// leave-one-out error.
    pub fn with_theta(
        data: KrigingData,
        kernel: Kernel,
        theta: Vec<f64>,
        nugget: f64,
        max_nugget: f64,
    ) -> Result<Kriging, KrigingError> {
        let g =
            gls(&data, &kernel, &theta, nugget, max_nugget).ok_or(KrigingError::SingularAtTheta)?;
        let resid = &data.y - &data.f * &g.beta;
        let gamma = g.chol.solve(&resid);
        let rinv_f = g.chol.solve(&data.f);
        let ftrf = nalgebra::Cholesky::new(data.f.transpose() * &rinv_f)
            .ok_or(KrigingError::RankDeficientTrend)?;
        // leave-one-out residuals (Dubrule 1983): e = Q y / diag(Q),
        // Q = R^-1 - R^-1 F (F^T R^-1 F)^-1 F^T R^-1, R^-1 from the likelihood's factor
        let n = data.len();
        let mut scratch = vec![0.0; n * n];
        let mut lower = vec![0.0; n * n];
        inverse_from_cholesky(&g.l, n, &mut scratch, &mut lower);
        let rinv = DMatrix::from_fn(n, n, |i, j| {
            if j <= i {
                lower[i * n + j]
            } else {
                lower[j * n + i]
            }
        });
        let q = &rinv - &rinv_f * ftrf.solve(&rinv_f.transpose());
        let qy = &q * &data.y;
        let ym = data.y.mean();
        let mut num = 0.0;
        let mut den = 0.0;
        for i in 0..n {
            num += (qy[i] / q[(i, i)]).powi(2);
            den += (data.y[i] - ym).powi(2);
        }
        let loo = num / den;
        let mean = MeanPredictor::new(&kernel, &data, &theta, g.beta.as_slice(), gamma.as_slice());
        Ok(Kriging {
            kernel,
            beta: g.beta.iter().copied().collect(),
            sigma2: g.sigma2,
            nugget: g.nugget,
            log_likelihood: g.log_likelihood,
            loo,
            candidates: vec![(kernel.name(), g.log_likelihood, loo)],
            chol_l: g.chol.l(),
            chol_ftrf: ftrf.l(),
            rinv_f,
            mean,
            theta,
            data,
        })
    }

    /// The training data, in standardised coordinates.
    pub fn data(&self) -> &KrigingData {
        &self.data
    }

    /// The selected kernel (smallest LOO error among the candidates).
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Correlation lengths in standardised input units.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// Trend coefficients (in the order of [`Trend`], the QoI's unit).
    pub fn beta(&self) -> &[f64] {
        &self.beta
    }

    /// Process variance (units of y squared).
    pub fn sigma2(&self) -> f64 {
        self.sigma2
    }

    /// Nugget actually used (relative to the process variance).
    pub fn nugget(&self) -> f64 {
        self.nugget
    }

    /// Maximised concentrated log-likelihood.
    pub fn log_likelihood(&self) -> f64 {
        self.log_likelihood
    }

    /// Leave-one-out error (sum of squared LOO residuals / sum of squared deviations of y).
    pub fn loo(&self) -> f64 {
        self.loo
    }

    /// For every candidate kernel tried: (name, log-likelihood, LOO error).
    pub fn candidates(&self) -> &[(String, f64, f64)] {
        &self.candidates
    }

    /// Prediction mean at one physical point.
    pub fn predict_mean(&self, x: &[f64]) -> f64 {
        self.mean.predict(x)
    }

    /// Prediction mean and variance (units of y and y^2) at one physical point, including the
    /// trend-estimation term of universal Kriging; the mean is [`Kriging::predict_mean`]'s.
    pub fn predict(&self, x: &[f64]) -> (f64, f64) {
        let n = self.data.len();
        let mut r = vec![0.0; n];
        let mean = self.mean.predict_with_correlations(x, &mut r);
        let r = DVector::from_vec(r);
        let xs = self.data.standardiser.apply(x);
        let mut f = DVector::zeros(self.data.trend.len());
        self.data.trend.eval_into(&xs, f.as_mut_slice());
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
        let phys = |r: &[f64]| d.standardiser().restore(r);
        for (i, r) in d.x.iter().enumerate().take(5) {
            let (mu, var) = m.predict(&phys(r));
            assert!(
                (mu - d.y[i]).abs() < 1e-6 * d.y.amax(),
                "{mu} vs {}",
                d.y[i]
            );
            assert!(var < 1e-6 * m.sigma2);
            // one mean predictor: predict's mean is predict_mean's, bit for bit
            assert_eq!(m.predict_mean(&phys(r)).to_bits(), mu.to_bits());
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
            dk = KrigingData::new_standardised(&xk, &yk, d.standardiser()).unwrap_or(dk);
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
