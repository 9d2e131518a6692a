//! Marginal input distributions of a campaign (docs/model.md section 8): lognormal from mean and
//! standard deviation, normal, uniform and truncated normal, with PDF, CDF, inverse CDF and the
//! exact isoprobabilistic map to the standard variable of each family's orthonormal polynomials
//! (standard normal for lognormal, normal and truncated normal inputs, uniform on [-1, 1] for
//! uniform inputs).
//!
//! The inputs of a campaign are not constants of this crate: the product reads them from the
//! study file (the paper's Table 1 is kept only as a test fixture,
//! [`crate::synthetic::paper_table1_inputs`]).

use crate::special::{erf, normal_cdf, normal_inv_cdf, normal_pdf};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, Normal as StdNormalDist};
use std::f64::consts::FRAC_1_SQRT_2;

/// A one-dimensional input distribution. All parameters are in the input's own SI unit.
///
/// In JSON (study files, reports) the family is the `kind` field: `{"kind": "lognormal",
/// "mean": 0.635, "std": 0.127}`, `{"kind": "normal", "mean": .., "std": ..}`,
/// `{"kind": "uniform", "lower": .., "upper": ..}`, `{"kind": "truncated_normal", "mean": ..,
/// "std": .., "lower": .., "upper": ..}`; unknown fields are rejected. Deserialising does not
/// validate: call [`Distribution::validate`] (or build an [`Inputs`]) afterwards.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Lognormal with the given mean and standard deviation of the variable itself (not of its
    /// logarithm): sigma_ln^2 = ln(1 + (std/mean)^2), mu_ln = ln(mean) - sigma_ln^2 / 2.
    /// Support x > 0.
    Lognormal {
        /// Mean of the variable (its unit; > 0).
        mean: f64,
        /// Standard deviation of the variable (its unit; > 0).
        std: f64,
    },
    /// Normal (Gaussian) with mean and standard deviation. Support: every finite x.
    Normal {
        /// Mean (the variable's unit).
        mean: f64,
        /// Standard deviation (the variable's unit; > 0).
        std: f64,
    },
    /// Uniform on [lower, upper] (lower < upper, both finite).
    Uniform {
        /// Lower bound (the variable's unit).
        lower: f64,
        /// Upper bound (the variable's unit).
        upper: f64,
    },
    /// Normal truncated to [lower, upper]. **`mean` and `std` are those of the parent
    /// (untruncated) normal N(mean, std^2), not of the truncated variable**; the truncated
    /// variable's own moments are [`Distribution::mean`] and [`Distribution::std`]. Both bounds
    /// are finite, lower < upper, and the interval must carry a probability
    /// Phi(beta) - Phi(alpha) > 1e-12 of the parent (alpha = (lower - mean) / std,
    /// beta = (upper - mean) / std). Support: lower < x < upper (the bounds themselves have
    /// probability zero and map to -inf / +inf in the standard space).
    TruncatedNormal {
        /// Mean of the parent normal (the variable's unit).
        mean: f64,
        /// Standard deviation of the parent normal (the variable's unit; > 0).
        std: f64,
        /// Lower truncation bound (the variable's unit).
        lower: f64,
        /// Upper truncation bound (the variable's unit).
        upper: f64,
    },
}

/// Smallest probability of the parent normal a truncated normal's interval may carry.
pub const TRUNCATED_NORMAL_MIN_MASS: f64 = 1e-12;

/// Phi(t) - Phi(s) for s <= t without cancellation: from the CDF when both are in the lower
/// half, from the survival function when both are in the upper half, from erf (a sum of two
/// positive terms) when the interval contains 0.
fn normal_mass(s: f64, t: f64) -> f64 {
    if t <= 0.0 {
        normal_cdf(t) - normal_cdf(s)
    } else if s >= 0.0 {
        normal_cdf(-s) - normal_cdf(-t)
    } else {
        0.5 * (erf(t * FRAC_1_SQRT_2) - erf(s * FRAC_1_SQRT_2))
    }
}

/// Precomputed constants of a truncated normal (see [`Distribution::TruncatedNormal`]): the
/// CDF, the survival function, the quantile and the isoprobabilistic map u = Phi^-1(F(x)),
/// each evaluated from whichever tail keeps full relative accuracy (the survival function for
/// bounds in the upper tail), with erf / erfc accurate to about one ulp (not statrs', which
/// the other families use, accurate to about 1e-10).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruncatedNormalMap {
    mean: f64,
    std: f64,
    lower: f64,
    upper: f64,
    /// Standardised bounds (lower - mean) / std and (upper - mean) / std.
    alpha: f64,
    beta: f64,
    /// Phi(alpha) and 1 - Phi(beta), each from its own tail.
    cdf_alpha: f64,
    sf_beta: f64,
    /// Phi(beta) - Phi(alpha): the parent's probability of [lower, upper].
    mass: f64,
}

impl TruncatedNormalMap {
    /// Constants of the truncated normal N(mean, std^2) on [lower, upper] (not validated).
    pub fn new(mean: f64, std: f64, lower: f64, upper: f64) -> Self {
        let alpha = (lower - mean) / std;
        let beta = (upper - mean) / std;
        TruncatedNormalMap {
            mean,
            std,
            lower,
            upper,
            alpha,
            beta,
            cdf_alpha: normal_cdf(alpha),
            sf_beta: normal_cdf(-beta),
            mass: normal_mass(alpha, beta),
        }
    }

    /// Probability Phi(beta) - Phi(alpha) of [lower, upper] under the parent normal.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    fn standardise(&self, x: f64) -> f64 {
        (x - self.mean) / self.std
    }

    /// Density at x (in 1 / the input's unit).
    pub fn pdf(&self, x: f64) -> f64 {
        if (self.lower..=self.upper).contains(&x) {
            normal_pdf(self.standardise(x)) / (self.std * self.mass)
        } else {
            0.0
        }
    }

    /// CDF F(x).
    pub fn cdf(&self, x: f64) -> f64 {
        if x <= self.lower {
            0.0
        } else if x >= self.upper {
            1.0
        } else {
            (normal_mass(self.alpha, self.standardise(x)) / self.mass).clamp(0.0, 1.0)
        }
    }

    /// Survival function 1 - F(x), computed directly (accurate where F is close to 1).
    pub fn sf(&self, x: f64) -> f64 {
        if x <= self.lower {
            1.0
        } else if x >= self.upper {
            0.0
        } else {
            (normal_mass(self.standardise(x), self.beta) / self.mass).clamp(0.0, 1.0)
        }
    }

    /// The x with F(x) = p and 1 - F(x) = q (the caller passes both, p + q = 1, so that each
    /// keeps its relative accuracy): Phi(t) = Phi(alpha) + p mass when that is at most 1/2,
    /// else 1 - Phi(t) = (1 - Phi(beta)) + q mass; x = mean + std t, within [lower, upper].
    fn quantile(&self, p: f64, q: f64) -> f64 {
        if p <= 0.0 {
            return self.lower;
        }
        if q <= 0.0 {
            return self.upper;
        }
        let below = self.cdf_alpha + p * self.mass;
        let above = self.sf_beta + q * self.mass;
        let t = if below <= above {
            normal_inv_cdf(below)
        } else {
            -normal_inv_cdf(above)
        };
        (self.mean + self.std * t).clamp(self.lower, self.upper)
    }

    /// Inverse CDF at p in [0, 1]; p = 0 and 1 give the bounds.
    pub fn inv_cdf(&self, p: f64) -> f64 {
        let p = p.clamp(0.0, 1.0);
        self.quantile(p, 1.0 - p)
    }

    /// Isoprobabilistic map u = Phi^-1(F(x)) (from the survival function where F > 1/2);
    /// -inf / +inf at and beyond the bounds.
    pub fn to_standard(&self, x: f64) -> f64 {
        let f = self.cdf(x);
        if f <= 0.5 {
            normal_inv_cdf(f)
        } else {
            -normal_inv_cdf(self.sf(x))
        }
    }

    /// Inverse map x = F^-1(Phi(u)).
    pub fn from_standard(&self, u: f64) -> f64 {
        self.quantile(normal_cdf(u), normal_cdf(-u))
    }

    /// Mean of the truncated variable: mean + std (phi(alpha) - phi(beta)) / mass.
    pub fn truncated_mean(&self) -> f64 {
        let (pa, pb) = (normal_pdf(self.alpha), normal_pdf(self.beta));
        self.mean + self.std * (pa - pb) / self.mass
    }

    /// Standard deviation of the truncated variable: std sqrt(1 + (alpha phi(alpha) -
    /// beta phi(beta)) / mass - ((phi(alpha) - phi(beta)) / mass)^2). The closed form cancels
    /// for intervals far in a tail or much narrower than std: about 1e-12 relative error in
    /// the variance at alpha = 6.5 or a width of std / 30.
    pub fn truncated_std(&self) -> f64 {
        let (pa, pb) = (normal_pdf(self.alpha), normal_pdf(self.beta));
        let d = (pa - pb) / self.mass;
        let v = 1.0 + (self.alpha * pa - self.beta * pb) / self.mass - d * d;
        self.std * v.max(0.0).sqrt()
    }
}

/// The standard variable a distribution is mapped to, and hence its orthonormal polynomial family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StandardSpace {
    /// Standard normal N(0, 1): probabilists' Hermite polynomials.
    Gaussian,
    /// Uniform on [-1, 1]: Legendre polynomials.
    Uniform,
}

fn std_normal() -> StdNormalDist {
    StdNormalDist::new(0.0, 1.0).expect("N(0,1) is valid")
}

/// Standard normal CDF Phi(u), from statrs (relative error up to about 1e-10: statrs 0.18's
/// erfc). Used by the lognormal and normal families, whose numbers it fixes; the truncated
/// normal uses an erfc accurate to about one ulp.
pub fn std_normal_cdf(u: f64) -> f64 {
    std_normal().cdf(u)
}

/// Standard normal inverse CDF Phi^-1(p), p in (0, 1): statrs' inverse CDF refined by one
/// Newton step on [`std_normal_cdf`]`(u) = p`, so exact for statrs' Phi (itself about 1e-10
/// accurate, relative). Used by the lognormal and normal families.
pub fn std_normal_inv_cdf(p: f64) -> f64 {
    let n = std_normal();
    let u = n.inverse_cdf(p);
    if !u.is_finite() {
        return u;
    }
    let phi = (-0.5 * u * u).exp() / (2.0 * std::f64::consts::PI).sqrt();
    if phi > 0.0 {
        u - (n.cdf(u) - p) / phi
    } else {
        u
    }
}

impl Distribution {
    /// Lognormal from mean and standard deviation, validated.
    pub fn lognormal(mean: f64, std: f64) -> Result<Self, String> {
        let d = Distribution::Lognormal { mean, std };
        d.validate()?;
        Ok(d)
    }

    /// Normal from mean and standard deviation, validated.
    pub fn normal(mean: f64, std: f64) -> Result<Self, String> {
        let d = Distribution::Normal { mean, std };
        d.validate()?;
        Ok(d)
    }

    /// Uniform on [lower, upper], validated.
    pub fn uniform(lower: f64, upper: f64) -> Result<Self, String> {
        let d = Distribution::Uniform { lower, upper };
        d.validate()?;
        Ok(d)
    }

    /// Normal N(mean, std^2) truncated to [lower, upper], validated; `mean` and `std` are the
    /// parent's (see [`Distribution::TruncatedNormal`]).
    pub fn truncated_normal(mean: f64, std: f64, lower: f64, upper: f64) -> Result<Self, String> {
        let d = Distribution::TruncatedNormal {
            mean,
            std,
            lower,
            upper,
        };
        d.validate()?;
        Ok(d)
    }

    /// Checks the parameters; the message names the offending one.
    pub fn validate(&self) -> Result<(), String> {
        match *self {
            Distribution::Lognormal { mean, std } => {
                if !(mean.is_finite() && mean > 0.0) {
                    return Err(format!("lognormal mean must be finite and > 0, got {mean}"));
                }
                if !(std.is_finite() && std > 0.0) {
                    return Err(format!("lognormal std must be finite and > 0, got {std}"));
                }
            }
            Distribution::Normal { mean, std } => {
                if !mean.is_finite() {
                    return Err(format!("normal mean must be finite, got {mean}"));
                }
                if !(std.is_finite() && std > 0.0) {
                    return Err(format!("normal std must be finite and > 0, got {std}"));
                }
            }
            Distribution::Uniform { lower, upper } => {
                if !(lower.is_finite() && upper.is_finite() && upper > lower) {
                    return Err(format!(
                        "uniform bounds must be finite with upper > lower, got [{lower}, {upper}]"
                    ));
                }
            }
            Distribution::TruncatedNormal {
                mean,
                std,
                lower,
                upper,
            } => {
                if !mean.is_finite() {
                    return Err(format!(
                        "truncated normal mean (of the parent normal) must be finite, got {mean}"
                    ));
                }
                if !(std.is_finite() && std > 0.0) {
                    return Err(format!(
                        "truncated normal std (of the parent normal) must be finite and > 0, got {std}"
                    ));
                }
                if !lower.is_finite() {
                    return Err(format!(
                        "truncated normal lower must be finite, got {lower}"
                    ));
                }
                if !upper.is_finite() {
                    return Err(format!(
                        "truncated normal upper must be finite, got {upper}"
                    ));
                }
                if upper <= lower {
                    return Err(format!(
                        "truncated normal bounds need lower < upper, got lower {lower}, upper {upper}"
                    ));
                }
                let mass = TruncatedNormalMap::new(mean, std, lower, upper).mass();
                if mass.is_nan() || mass <= TRUNCATED_NORMAL_MIN_MASS {
                    return Err(format!(
                        "truncated normal bounds lower {lower}, upper {upper} carry probability {mass:e} of the parent N(mean {mean}, std {std}); it must exceed {TRUNCATED_NORMAL_MIN_MASS:e}"
                    ));
                }
            }
        }
        Ok(())
    }

    /// The truncated normal's precomputed constants; None for the other families.
    pub fn truncated_normal_map(&self) -> Option<TruncatedNormalMap> {
        match *self {
            Distribution::TruncatedNormal {
                mean,
                std,
                lower,
                upper,
            } => Some(TruncatedNormalMap::new(mean, std, lower, upper)),
            _ => None,
        }
    }

    /// Whether x lies in the support: lognormal x > 0, normal any finite x, uniform
    /// lower <= x <= upper, truncated normal lower < x < upper (x finite in every case): the
    /// values the map to the standard space sends to a finite u (into [-1, 1] for a uniform).
    pub fn in_support(&self, x: f64) -> bool {
        if !x.is_finite() {
            return false;
        }
        match *self {
            Distribution::Lognormal { .. } => x > 0.0,
            Distribution::Normal { .. } => true,
            Distribution::Uniform { lower, upper } => lower <= x && x <= upper,
            Distribution::TruncatedNormal { lower, upper, .. } => lower < x && x < upper,
        }
    }

    /// The support in words, for messages: "must be > 0", "must be in [0, 2]", ...
    pub fn support_description(&self) -> String {
        match *self {
            Distribution::Lognormal { .. } => "must be > 0".into(),
            Distribution::Normal { .. } => "must be finite".into(),
            Distribution::Uniform { lower, upper } => format!("must be in [{lower}, {upper}]"),
            Distribution::TruncatedNormal { lower, upper, .. } => {
                format!("must be in ({lower}, {upper})")
            }
        }
    }

    /// Parameters (lambda, zeta) of ln X ~ N(lambda, zeta^2) for a lognormal; None otherwise.
    pub fn lognormal_parameters(&self) -> Option<(f64, f64)> {
        match *self {
            Distribution::Lognormal { mean, std } => {
                let zeta2 = (1.0 + (std / mean).powi(2)).ln();
                Some((mean.ln() - 0.5 * zeta2, zeta2.sqrt()))
            }
            _ => None,
        }
    }

    /// Mean of the distribution (for a truncated normal: of the truncated variable, see
    /// [`TruncatedNormalMap::truncated_mean`]), in the input's unit.
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Lognormal { mean, .. } | Distribution::Normal { mean, .. } => mean,
            Distribution::Uniform { lower, upper } => 0.5 * (lower + upper),
            Distribution::TruncatedNormal { .. } => self
                .truncated_normal_map()
                .expect("truncated normal")
                .truncated_mean(),
        }
    }

    /// Standard deviation of the distribution (for a truncated normal: of the truncated
    /// variable, see [`TruncatedNormalMap::truncated_std`]), in the input's unit.
    pub fn std(&self) -> f64 {
        match *self {
            Distribution::Lognormal { std, .. } | Distribution::Normal { std, .. } => std,
            Distribution::Uniform { lower, upper } => (upper - lower) / 12f64.sqrt(),
            Distribution::TruncatedNormal { .. } => self
                .truncated_normal_map()
                .expect("truncated normal")
                .truncated_std(),
        }
    }

    /// The standard space of the isoprobabilistic map (and of the polynomial family).
    pub fn standard_space(&self) -> StandardSpace {
        match self {
            Distribution::Uniform { .. } => StandardSpace::Uniform,
            _ => StandardSpace::Gaussian,
        }
    }

    /// Probability density at x.
    pub fn pdf(&self, x: f64) -> f64 {
        match *self {
            Distribution::Lognormal { .. } => {
                if x <= 0.0 {
                    return 0.0;
                }
                let (l, z) = self.lognormal_parameters().expect("lognormal");
                let u = (x.ln() - l) / z;
                (-0.5 * u * u).exp() / (x * z * (2.0 * std::f64::consts::PI).sqrt())
            }
            Distribution::Normal { mean, std } => {
                let u = (x - mean) / std;
                (-0.5 * u * u).exp() / (std * (2.0 * std::f64::consts::PI).sqrt())
            }
            Distribution::Uniform { lower, upper } => {
                if (lower..=upper).contains(&x) {
                    1.0 / (upper - lower)
                } else {
                    0.0
                }
            }
            Distribution::TruncatedNormal { .. } => self
                .truncated_normal_map()
                .expect("truncated normal")
                .pdf(x),
        }
    }

    /// Cumulative distribution function at x.
    pub fn cdf(&self, x: f64) -> f64 {
        match *self {
            Distribution::Lognormal { .. } => {
                if x <= 0.0 {
                    0.0
                } else {
                    std_normal_cdf(self.to_standard(x))
                }
            }
            Distribution::Normal { .. } => std_normal_cdf(self.to_standard(x)),
            Distribution::Uniform { lower, upper } => {
                ((x - lower) / (upper - lower)).clamp(0.0, 1.0)
            }
            Distribution::TruncatedNormal { .. } => self
                .truncated_normal_map()
                .expect("truncated normal")
                .cdf(x),
        }
    }

    /// Inverse CDF (quantile) at probability p in (0, 1); p = 0 or 1 give the support bounds.
    pub fn inv_cdf(&self, p: f64) -> f64 {
        match *self {
            Distribution::Uniform { lower, upper } => lower + p.clamp(0.0, 1.0) * (upper - lower),
            Distribution::TruncatedNormal { .. } => self
                .truncated_normal_map()
                .expect("truncated normal")
                .inv_cdf(p),
            _ => self.from_standard(std_normal_inv_cdf(p)),
        }
    }

    /// Exact isoprobabilistic map to the standard space: U = (ln x - lambda) / zeta for a
    /// lognormal, (x - mean) / std for a normal, 2 (x - lower) / (upper - lower) - 1 for a
    /// uniform, Phi^-1(F(x)) for a truncated normal (see [`TruncatedNormalMap::to_standard`]).
    pub fn to_standard(&self, x: f64) -> f64 {
        match *self {
            Distribution::Lognormal { .. } => {
                let (l, z) = self.lognormal_parameters().expect("lognormal");
                (x.ln() - l) / z
            }
            Distribution::Normal { mean, std } => (x - mean) / std,
            Distribution::Uniform { lower, upper } => 2.0 * (x - lower) / (upper - lower) - 1.0,
            Distribution::TruncatedNormal { .. } => self
                .truncated_normal_map()
                .expect("truncated normal")
                .to_standard(x),
        }
    }

    /// Inverse of [`Distribution::to_standard`].
    pub fn from_standard(&self, u: f64) -> f64 {
        match *self {
            Distribution::Lognormal { .. } => {
                let (l, z) = self.lognormal_parameters().expect("lognormal");
                (l + z * u).exp()
            }
            Distribution::Normal { mean, std } => mean + std * u,
            Distribution::Uniform { lower, upper } => lower + 0.5 * (u + 1.0) * (upper - lower),
            Distribution::TruncatedNormal { .. } => self
                .truncated_normal_map()
                .expect("truncated normal")
                .from_standard(u),
        }
    }

    /// Maps a standard-space value to a probability in (0,1) (Phi or the uniform CDF on [-1, 1]).
    pub fn standard_to_probability(&self, u: f64) -> f64 {
        if let Distribution::TruncatedNormal { .. } = self {
            return normal_cdf(u);
        }
        match self.standard_space() {
            StandardSpace::Gaussian => std_normal_cdf(u),
            StandardSpace::Uniform => 0.5 * (u + 1.0),
        }
    }
}

impl std::fmt::Display for Distribution {
    /// "lognormal(mean 0.635, std 0.127)", "uniform(lower 0, upper 2)", ...
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Distribution::Lognormal { mean, std } => write!(f, "lognormal(mean {mean}, std {std})"),
            Distribution::Normal { mean, std } => write!(f, "normal(mean {mean}, std {std})"),
            Distribution::Uniform { lower, upper } => {
                write!(f, "uniform(lower {lower}, upper {upper})")
            }
            Distribution::TruncatedNormal {
                mean,
                std,
                lower,
                upper,
            } => write!(
                f,
                "truncated_normal(parent mean {mean}, parent std {std}, lower {lower}, upper {upper})"
            ),
        }
    }
}

/// Precomputed isoprobabilistic map of one marginal (see [`Distribution::to_standard`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StandardMap {
    /// u = (ln x - lambda) / zeta
    Log {
        /// lambda: mean of ln x.
        lambda: f64,
        /// 1 / zeta, zeta the standard deviation of ln x.
        inv_zeta: f64,
    },
    /// u = (x - shift) * inv_scale
    Affine {
        /// Subtracted first (the variable's unit).
        shift: f64,
        /// Then multiplied by (1 / the variable's unit).
        inv_scale: f64,
    },
    /// u = Phi^-1(F(x)) of a truncated normal
    TruncatedNormal(TruncatedNormalMap),
}

impl StandardMap {
    /// Applies the map to a physical value.
    #[inline]
    pub fn apply(&self, x: f64) -> f64 {
        match *self {
            StandardMap::Log { lambda, inv_zeta } => (x.ln() - lambda) * inv_zeta,
            StandardMap::Affine { shift, inv_scale } => (x - shift) * inv_scale,
            StandardMap::TruncatedNormal(m) => m.to_standard(x),
        }
    }
}

impl Distribution {
    /// The map to the standard space with its constants precomputed.
    pub fn standard_map(&self) -> StandardMap {
        match *self {
            Distribution::Lognormal { .. } => {
                let (lambda, zeta) = self.lognormal_parameters().expect("lognormal");
                StandardMap::Log {
                    lambda,
                    inv_zeta: 1.0 / zeta,
                }
            }
            Distribution::Normal { mean, std } => StandardMap::Affine {
                shift: mean,
                inv_scale: 1.0 / std,
            },
            Distribution::Uniform { lower, upper } => StandardMap::Affine {
                shift: 0.5 * (lower + upper),
                inv_scale: 2.0 / (upper - lower),
            },
            Distribution::TruncatedNormal {
                mean,
                std,
                lower,
                upper,
            } => StandardMap::TruncatedNormal(TruncatedNormalMap::new(mean, std, lower, upper)),
        }
    }
}

/// A named marginal (one uncertain input).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Marginal {
    /// Name of the input (as in the campaign CSV header, e.g. "L_c").
    pub name: String,
    /// Its distribution, parameters in `unit`.
    pub distribution: Distribution,
    /// SI unit of the input ("m", "kg", "-", "Ns/m", "N").
    pub unit: String,
    /// Human-readable meaning ("column length"); may be empty. Shown in figures and reports.
    #[serde(default)]
    pub label: String,
}

impl Marginal {
    /// A validated marginal without a label.
    pub fn new(name: &str, distribution: Distribution, unit: &str) -> Result<Self, String> {
        distribution
            .validate()
            .map_err(|e| format!("input {name}: {e}"))?;
        Ok(Marginal {
            name: name.to_string(),
            distribution,
            unit: unit.to_string(),
            label: String::new(),
        })
    }

    /// The same marginal with a human-readable label ("column length").
    pub fn with_label(mut self, label: &str) -> Self {
        self.label = label.to_string();
        self
    }

    /// Axis label of figures: "L_c, column length (m)", or "L_c (m)" without a label.
    pub fn axis_label(&self) -> String {
        if self.label.is_empty() {
            format!("{} ({})", self.name, self.unit)
        } else {
            format!("{}, {} ({})", self.name, self.label, self.unit)
        }
    }
}

/// Independent joint input: a list of marginals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// The marginals, in the order of every input vector (a design row, a sample).
    pub marginals: Vec<Marginal>,
}

impl Inputs {
    /// Builds and validates the joint input (at least one marginal, each distribution valid).
    pub fn new(marginals: Vec<Marginal>) -> Result<Self, String> {
        let inputs = Inputs { marginals };
        inputs.validate()?;
        Ok(inputs)
    }

    /// Checks what [`Inputs::new`] checks (for inputs built field by field or deserialised):
    /// at least one marginal, non-empty distinct names, valid distributions.
    pub fn validate(&self) -> Result<(), String> {
        if self.marginals.is_empty() {
            return Err("inputs: at least one marginal is needed".into());
        }
        for (i, m) in self.marginals.iter().enumerate() {
            if m.name.is_empty() {
                return Err(format!("inputs: input {} has an empty name", i + 1));
            }
            if self.marginals[..i].iter().any(|o| o.name == m.name) {
                return Err(format!("inputs: input name `{}` appears twice", m.name));
            }
            m.distribution
                .validate()
                .map_err(|e| format!("input {}: {e}", m.name))?;
        }
        Ok(())
    }

    /// Independent marginals from distributions, named x1, x2, ... (unit "-").
    pub fn from_distributions(d: &[Distribution]) -> Result<Self, String> {
        Inputs::new(
            d.iter()
                .enumerate()
                .map(|(i, &d)| Marginal::new(&format!("x{}", i + 1), d, "-"))
                .collect::<Result<_, _>>()?,
        )
    }

    /// Number of inputs.
    pub fn dim(&self) -> usize {
        self.marginals.len()
    }

    /// Names of the inputs.
    pub fn names(&self) -> Vec<String> {
        self.marginals.iter().map(|m| m.name.clone()).collect()
    }

    /// Maps a point of the unit cube (probabilities) to physical inputs by inverse CDFs.
    pub fn from_unit(&self, p: &[f64]) -> Vec<f64> {
        self.marginals
            .iter()
            .zip(p)
            .map(|(m, &p)| m.distribution.inv_cdf(p))
            .collect()
    }

    /// Maps a physical point to the standard space (componentwise isoprobabilistic map).
    pub fn to_standard(&self, x: &[f64]) -> Vec<f64> {
        self.marginals
            .iter()
            .zip(x)
            .map(|(m, &x)| m.distribution.to_standard(x))
            .collect()
    }

    /// Maps a standard-space point back to physical inputs.
    pub fn from_standard(&self, u: &[f64]) -> Vec<f64> {
        self.marginals
            .iter()
            .zip(u)
            .map(|(m, &u)| m.distribution.from_standard(u))
            .collect()
    }

    /// `n` seeded Latin Hypercube samples of the physical inputs (see [`crate::lhs`]).
    pub fn sample_lhs(&self, n: usize, seed: u64) -> Vec<Vec<f64>> {
        crate::lhs::latin_hypercube(n, self.dim(), seed)
            .iter()
            .map(|p| self.from_unit(p))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lognormal_parameters_follow_model_md() {
        let d = Distribution::lognormal(978.0, 195.6).unwrap();
        let (l, z) = d.lognormal_parameters().unwrap();
        let z2 = (1.0f64 + 0.04).ln();
        assert!((z * z - z2).abs() < 1e-15);
        assert!((l - (978f64.ln() - z2 / 2.0)).abs() < 1e-12);
        // mean and variance of exp(N(l, z^2)) reproduce the given moments
        let m = (l + z * z / 2.0).exp();
        let v = (z * z).exp_m1() * (2.0 * l + z * z).exp();
        assert!((m - 978.0).abs() < 1e-9);
        assert!((v.sqrt() - 195.6).abs() < 1e-9);
    }

    #[test]
    fn cdf_and_inverse_are_consistent() {
        for d in [
            Distribution::lognormal(0.635, 0.127).unwrap(),
            Distribution::normal(-2.0, 3.0).unwrap(),
            Distribution::uniform(-3.0, 5.0).unwrap(),
        ] {
            for &p in &[1e-6, 0.01, 0.3, 0.5, 0.77, 0.999] {
                let x = d.inv_cdf(p);
                assert!((d.cdf(x) - p).abs() < 1e-12, "{d:?} p={p} cdf={}", d.cdf(x));
                let u = d.to_standard(x);
                assert!((d.from_standard(u) - x).abs() < 1e-12 * x.abs().max(1.0));
                assert!((d.standard_to_probability(u) - p).abs() < 1e-12);
            }
        }
        // the median of a lognormal is exp(lambda)
        let d = Distribution::lognormal(1000.0, 200.0).unwrap();
        let (l, _) = d.lognormal_parameters().unwrap();
        assert!((d.inv_cdf(0.5) - l.exp()).abs() < 1e-9);
    }

    #[test]
    fn pdf_integrates_to_cdf() {
        let d = Distribution::lognormal(0.05, 0.01).unwrap();
        let (a, b) = (0.03, 0.07);
        let n = 20000;
        let h = (b - a) / n as f64;
        let s: f64 = (0..n).map(|i| d.pdf(a + (i as f64 + 0.5) * h) * h).sum();
        assert!((s - (d.cdf(b) - d.cdf(a))).abs() < 1e-9);
    }

    #[test]
    fn bad_parameters_are_named() {
        assert!(
            Distribution::lognormal(-1.0, 1.0)
                .unwrap_err()
                .contains("mean")
        );
        assert!(Distribution::normal(0.0, 0.0).unwrap_err().contains("std"));
        assert!(Distribution::uniform(1.0, 1.0).is_err());
        let e = Marginal::new(
            "M",
            Distribution::Lognormal {
                mean: 1.0,
                std: -1.0,
            },
            "kg",
        );
        assert!(e.unwrap_err().contains("input M"));
    }

    /// Truncated normals: around the mean, one-sided, deep in the upper tail (a naive
    /// 1 - Phi formulation loses six digits there), deep in the lower tail, narrow.
    fn truncated() -> Vec<Distribution> {
        vec![
            Distribution::truncated_normal(1.0, 0.5, 0.2, 2.5).unwrap(),
            Distribution::truncated_normal(0.0, 1.0, -50.0, 0.5).unwrap(),
            Distribution::truncated_normal(10.0, 2.0, 23.0, 26.0).unwrap(),
            Distribution::truncated_normal(-10.0, 2.0, -26.0, -23.0).unwrap(),
            Distribution::truncated_normal(3.0, 1.0, 2.99, 3.02).unwrap(),
        ]
    }

    /// -1 for p < 1/2 (Phi^-1(p) = -Phi^-1(1 - p)), else 1, so that tests build the exact
    /// standard value of p from the smaller of p and 1 - p.
    fn p_sign(p: f64) -> f64 {
        if p > 0.5 { -1.0 } else { 1.0 }
    }

    #[test]
    fn truncated_normal_round_trips() {
        for d in truncated() {
            for &p in &[1e-9, 1e-6, 0.01, 0.3, 0.5, 0.77, 0.999, 1.0 - 1e-9] {
                let x = d.inv_cdf(p);
                assert!(d.in_support(x), "{d} p={p} x={x}");
                assert!((d.cdf(x) - p).abs() < 1e-12, "{d} p={p} cdf={}", d.cdf(x));
                let u = d.to_standard(x);
                // the standard-space value is as accurate as x's rounding allows, in both
                // tails: |du| <= f(x) |dx| / phi(u) with |dx| = ulp(x)
                let exact_u = crate::special::normal_inv_cdf(p.min(1.0 - p)) * p_sign(p);
                let cond = d.pdf(x) * f64::EPSILON * x.abs() / crate::special::normal_pdf(u);
                assert!(
                    (u - exact_u).abs() <= 2.0 * cond + 4e-15 * u.abs().max(1.0),
                    "{d} p={p} u={u} vs {exact_u} (cond {cond:e})"
                );
                let back = d.from_standard(u);
                let scale = match d {
                    Distribution::TruncatedNormal { lower, upper, .. } => upper - lower,
                    _ => unreachable!(),
                };
                assert!((back - x).abs() < 1e-12 * scale.max(x.abs()), "{d} p={p}");
                assert!((d.standard_to_probability(u) - p).abs() < 1e-12);
                assert_eq!(d.standard_map().apply(x), u);
            }
            let (lo, hi) = match d {
                Distribution::TruncatedNormal { lower, upper, .. } => (lower, upper),
                _ => unreachable!(),
            };
            assert_eq!((d.inv_cdf(0.0), d.inv_cdf(1.0)), (lo, hi));
            assert_eq!((d.cdf(lo), d.cdf(hi)), (0.0, 1.0));
            assert_eq!(d.standard_space(), StandardSpace::Gaussian);
        }
    }

    #[test]
    fn truncated_normal_tails_are_mirror_images() {
        // X ~ TN(10, 2, [23, 26]) and -X ~ TN(-10, 2, [-26, -23]): the upper-tail distribution
        // (survival-function formulas) must match the lower-tail one (CDF formulas) to the last
        // digits, F(x) = 1 - F'(-x) and u(x) = -u'(-x)
        let (d, m) = (truncated()[2], truncated()[3]);
        for k in 1..200 {
            let x = 23.0 + 3.0 * k as f64 / 200.0;
            let (u, v) = (d.to_standard(x), m.to_standard(-x));
            assert!(
                (u + v).abs() < 1e-12 * u.abs().max(1.0),
                "x={x}: {u} vs {v}"
            );
            let rel = (d.pdf(x) / m.pdf(-x) - 1.0).abs();
            assert!(rel < 1e-13, "x={x}: pdf {rel:e}");
            let p = k as f64 / 200.0;
            assert!(
                (d.inv_cdf(p) + m.inv_cdf(1.0 - p)).abs() < 1e-13 * 26.0,
                "p={p}"
            );
        }
        assert!((d.mean() + m.mean()).abs() < 1e-12 * 26.0);
        assert!((d.std() / m.std() - 1.0).abs() < 1e-12);
    }

    /// Composite Simpson's rule of f on [a, b] with n (even) intervals.
    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let s: f64 = (1..n)
            .map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (s + f(a) + f(b)) * h / 3.0
    }

    #[test]
    fn truncated_normal_moments_match_the_integrated_density() {
        for d in truncated() {
            let (lo, hi) = match d {
                Distribution::TruncatedNormal { lower, upper, .. } => (lower, upper),
                _ => unreachable!(),
            };
            // the density vanishes to 1e-300 well inside [-50, 0.5]: integrate where it lives
            let lo = lo.max(-40.0);
            let n = 20_000;
            let mass = simpson(|x| d.pdf(x), lo, hi, n);
            // Simpson's rule on 20,000 intervals reaches about 1e-13 here
            assert!((mass - 1.0).abs() < 2e-13, "{d}: mass {mass}");
            let mean = simpson(|x| x * d.pdf(x), lo, hi, n);
            let var = simpson(|x| (x - mean).powi(2) * d.pdf(x), lo, hi, n);
            assert!(
                (d.mean() - mean).abs() < 5e-15 * (hi - lo).max(mean.abs()),
                "{d}: mean {} vs {mean}",
                d.mean()
            );
            // the closed form loses about 2000 ulps to cancellation in the far tail (1 +
            // alpha lambda - lambda^2 with lambda ~ 6.6) and for narrow intervals (~ w^2 / 12)
            assert!(
                (d.std().powi(2) / var - 1.0).abs() < 2e-12,
                "{d}: variance {} vs {var}",
                d.std().powi(2)
            );
            // the CDF is the integral of the density
            let x = lo + 0.37 * (hi - lo);
            let c = simpson(|t| d.pdf(t), lo, x, n);
            assert!((d.cdf(x) - c).abs() < 2e-13, "{d}: cdf");
        }
        // known values: the standard normal truncated to [0, inf) has mean sqrt(2/pi) and
        // variance 1 - 2/pi (here [0, 40], the same to double precision)
        let d = Distribution::truncated_normal(0.0, 1.0, 0.0, 40.0).unwrap();
        assert!((d.mean() - (2.0 / std::f64::consts::PI).sqrt()).abs() < 1e-15);
        assert!((d.std().powi(2) - (1.0 - 2.0 / std::f64::consts::PI)).abs() < 1e-15);
        // the parent mean and std are not the truncated ones
        let d = Distribution::truncated_normal(1.0, 0.5, 0.2, 2.5).unwrap();
        assert!(d.mean() != 1.0 && d.std() < 0.5);
    }

    #[test]
    fn truncated_normal_parameters_are_checked() {
        let e = |m, s, a, b| Distribution::truncated_normal(m, s, a, b).unwrap_err();
        assert!(e(f64::NAN, 1.0, 0.0, 1.0).contains("mean"));
        assert!(e(0.0, 0.0, 0.0, 1.0).contains("std"));
        assert!(e(0.0, 1.0, f64::NEG_INFINITY, 1.0).contains("lower"));
        assert!(e(0.0, 1.0, 0.0, f64::INFINITY).contains("upper"));
        assert!(e(0.0, 1.0, 1.0, 1.0).contains("lower < upper"));
        // [8, 9] standard deviations above the mean: probability 6e-16
        let m = e(0.0, 1.0, 8.0, 9.0);
        assert!(m.contains("probability") && m.contains("1e-12"), "{m}");
        assert!(Distribution::truncated_normal(0.0, 1.0, 6.5, 9.0).is_ok());
    }

    #[test]
    fn support_checks() {
        let ln = Distribution::lognormal(1.0, 0.3).unwrap();
        assert!(ln.in_support(1e-300) && !ln.in_support(0.0) && !ln.in_support(-1.0));
        let n = Distribution::normal(0.0, 1.0).unwrap();
        assert!(n.in_support(-1e300) && !n.in_support(f64::INFINITY) && !n.in_support(f64::NAN));
        let u = Distribution::uniform(0.0, 2.0).unwrap();
        assert!(u.in_support(0.0) && u.in_support(2.0) && !u.in_support(2.0000001));
        let t = Distribution::truncated_normal(1.0, 1.0, 0.0, 2.0).unwrap();
        assert!(t.in_support(1e-12) && !t.in_support(0.0) && !t.in_support(2.0));
        // in the support exactly where the map to the standard space is finite (uniform:
        // inside [-1, 1])
        for d in [ln, n, u, t] {
            for x in [-1.0, 0.0, 1e-9, 1.0, 2.0, 3.0] {
                let v = d.to_standard(x);
                let inside = match d {
                    Distribution::Uniform { .. } => v.abs() <= 1.0,
                    _ => v.is_finite(),
                };
                assert_eq!(d.in_support(x), inside, "{d} x={x}");
            }
        }
    }

    #[test]
    fn json_kinds_and_unknown_fields() {
        let all = [
            Distribution::lognormal(0.635, 0.127).unwrap(),
            Distribution::normal(1.0, 0.5).unwrap(),
            Distribution::uniform(0.0, 2.0).unwrap(),
            Distribution::truncated_normal(1.0, 0.5, 0.2, 2.5).unwrap(),
        ];
        let kinds = ["lognormal", "normal", "uniform", "truncated_normal"];
        for (d, k) in all.iter().zip(kinds) {
            let v = serde_json::to_value(d).unwrap();
            assert_eq!(v["kind"], k);
            assert_eq!(serde_json::from_value::<Distribution>(v).unwrap(), *d);
        }
        // the representation of the existing kinds is unchanged
        let old: Distribution =
            serde_json::from_str(r#"{"kind": "lognormal", "mean": 978.0, "std": 195.6}"#).unwrap();
        assert_eq!(old, Distribution::lognormal(978.0, 195.6).unwrap());
        let t: Distribution = serde_json::from_str(
            r#"{"kind": "truncated_normal", "mean": 1, "std": 0.5, "lower": 0.2, "upper": 2.5}"#,
        )
        .unwrap();
        assert_eq!(t, all[3]);
        let e = serde_json::from_str::<Distribution>(
            r#"{"kind": "normal", "mean": 1, "std": 0.5, "cv": 0.2}"#,
        )
        .unwrap_err();
        assert!(e.to_string().contains("cv"), "{e}");
        assert!(serde_json::from_str::<Distribution>(r#"{"kind": "beta"}"#).is_err());
        // a marginal's label is optional
        let m: Marginal = serde_json::from_str(
            r#"{"name": "L_c", "distribution": {"kind": "lognormal", "mean": 0.635, "std": 0.127}, "unit": "m"}"#,
        )
        .unwrap();
        assert_eq!((m.label.as_str(), m.axis_label()), ("", "L_c (m)".into()));
        assert_eq!(
            m.with_label("column length").axis_label(),
            "L_c, column length (m)"
        );
    }

    #[test]
    fn input_names_are_checked() {
        let d = Distribution::normal(0.0, 1.0).unwrap();
        let a = Marginal::new("a", d, "m").unwrap();
        let e = Inputs::new(vec![a.clone(), a.clone()]).unwrap_err();
        assert!(e.contains("`a` appears twice"), "{e}");
        let mut empty = a;
        empty.name.clear();
        assert!(Inputs::new(vec![empty]).unwrap_err().contains("empty name"));
    }
}
