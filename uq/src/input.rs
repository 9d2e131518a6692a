//! Marginal input distributions of a campaign (MODEL.md section 6): lognormal from mean and
//! standard deviation, normal and uniform, with PDF, CDF, inverse CDF and the exact
//! isoprobabilistic map to the standard variable of each family's orthonormal polynomials
//! (standard normal for lognormal and normal inputs, uniform on [-1, 1] for uniform inputs).

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, Normal as StdNormalDist};

/// A one-dimensional input distribution. All parameters are in the input's own SI unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Distribution {
    /// Lognormal with the given mean and standard deviation of the variable itself (not of its
    /// logarithm): sigma_ln^2 = ln(1 + (std/mean)^2), mu_ln = ln(mean) - sigma_ln^2 / 2.
    Lognormal { mean: f64, std: f64 },
    /// Normal (Gaussian) with mean and standard deviation.
    Normal { mean: f64, std: f64 },
    /// Uniform on [lower, upper].
    Uniform { lower: f64, upper: f64 },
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

/// Standard normal CDF Phi(u).
pub fn std_normal_cdf(u: f64) -> f64 {
    std_normal().cdf(u)
}

/// Standard normal inverse CDF Phi^-1(p), p in (0, 1): statrs' inverse CDF (about 1e-11
/// accurate) refined by one Newton step on Phi(u) = p to machine precision.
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
        }
        Ok(())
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

    /// Mean of the distribution.
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Lognormal { mean, .. } | Distribution::Normal { mean, .. } => mean,
            Distribution::Uniform { lower, upper } => 0.5 * (lower + upper),
        }
    }

    /// Standard deviation of the distribution.
    pub fn std(&self) -> f64 {
        match *self {
            Distribution::Lognormal { std, .. } | Distribution::Normal { std, .. } => std,
            Distribution::Uniform { lower, upper } => (upper - lower) / 12f64.sqrt(),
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
        }
    }

    /// Inverse CDF (quantile) at probability p in (0, 1); p = 0 or 1 give the support bounds.
    pub fn inv_cdf(&self, p: f64) -> f64 {
        match *self {
            Distribution::Uniform { lower, upper } => lower + p.clamp(0.0, 1.0) * (upper - lower),
            _ => self.from_standard(std_normal_inv_cdf(p)),
        }
    }

    /// Exact isoprobabilistic map to the standard space: U = (ln x - lambda) / zeta for a
    /// lognormal, (x - mean) / std for a normal, 2 (x - lower) / (upper - lower) - 1 for a uniform.
    pub fn to_standard(&self, x: f64) -> f64 {
        match *self {
            Distribution::Lognormal { .. } => {
                let (l, z) = self.lognormal_parameters().expect("lognormal");
                (x.ln() - l) / z
            }
            Distribution::Normal { mean, std } => (x - mean) / std,
            Distribution::Uniform { lower, upper } => 2.0 * (x - lower) / (upper - lower) - 1.0,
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
        }
    }

    /// Maps a standard-space value to a probability in (0,1) (Phi or the uniform CDF on [-1, 1]).
    pub fn standard_to_probability(&self, u: f64) -> f64 {
        match self.standard_space() {
            StandardSpace::Gaussian => std_normal_cdf(u),
            StandardSpace::Uniform => 0.5 * (u + 1.0),
        }
    }
}

/// Precomputed isoprobabilistic map of one marginal (see [`Distribution::to_standard`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StandardMap {
    /// u = (ln x - lambda) / zeta
    Log { lambda: f64, inv_zeta: f64 },
    /// u = (x - shift) * inv_scale
    Affine { shift: f64, inv_scale: f64 },
}

impl StandardMap {
    /// Applies the map to a physical value.
    #[inline]
    pub fn apply(&self, x: f64) -> f64 {
        match *self {
            StandardMap::Log { lambda, inv_zeta } => (x.ln() - lambda) * inv_zeta,
            StandardMap::Affine { shift, inv_scale } => (x - shift) * inv_scale,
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
        }
    }
}

/// A named marginal (one uncertain input).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Marginal {
    /// Name of the input (as in the campaign CSV header, e.g. "L_c").
    pub name: String,
    /// Its distribution.
    pub distribution: Distribution,
    /// SI unit of the input ("m", "kg", "-", "Ns/m", "N").
    pub unit: String,
}

impl Marginal {
    /// A validated marginal.
    pub fn new(name: &str, distribution: Distribution, unit: &str) -> Result<Self, String> {
        distribution
            .validate()
            .map_err(|e| format!("input {name}: {e}"))?;
        Ok(Marginal {
            name: name.to_string(),
            distribution,
            unit: unit.to_string(),
        })
    }
}

/// Independent joint input: a list of marginals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub marginals: Vec<Marginal>,
}

impl Inputs {
    /// Builds and validates the joint input (at least one marginal).
    pub fn new(marginals: Vec<Marginal>) -> Result<Self, String> {
        if marginals.is_empty() {
            return Err("inputs: at least one marginal is needed".into());
        }
        for m in &marginals {
            m.distribution
                .validate()
                .map_err(|e| format!("input {}: {e}", m.name))?;
        }
        Ok(Inputs { marginals })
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

/// One row of the paper's Table 1 (MODEL.md section 6), in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CampaignInput {
    /// Column name in the campaign CSV.
    pub name: &'static str,
    /// Mean in SI units.
    pub mean: f64,
    /// Standard deviation in SI units.
    pub std: f64,
    /// SI unit.
    pub unit: &'static str,
    /// Meaning.
    pub meaning: &'static str,
}

/// The six lognormal inputs of the paper's campaign (Table 1), in SI units and CSV order:
/// L_b, L_c (m), M (kg), Z (-), K_xa (Ns/m; 9.78 Ns/cm in the paper), K_wa (N). All CV 20 %.
pub const CAMPAIGN_INPUTS: [CampaignInput; 6] = [
    CampaignInput {
        name: "L_b",
        mean: 0.762,
        std: 0.1524,
        unit: "m",
        meaning: "beam length",
    },
    CampaignInput {
        name: "L_c",
        mean: 0.635,
        std: 0.127,
        unit: "m",
        meaning: "column length",
    },
    CampaignInput {
        name: "M",
        mean: 1000.0,
        std: 200.0,
        unit: "kg",
        meaning: "floor mass",
    },
    CampaignInput {
        name: "Z",
        mean: 0.05,
        std: 0.01,
        unit: "-",
        meaning: "damping ratio",
    },
    CampaignInput {
        name: "K_xa",
        mean: 978.0,
        std: 195.6,
        unit: "Ns/m",
        meaning: "damper viscous coefficient",
    },
    CampaignInput {
        name: "K_wa",
        mean: 60.11,
        std: 12.022,
        unit: "N",
        meaning: "damper dry-friction coefficient",
    },
];

/// The campaign's joint input: six independent lognormals of [`CAMPAIGN_INPUTS`].
pub fn campaign_inputs() -> Inputs {
    Inputs::new(
        CAMPAIGN_INPUTS
            .iter()
            .map(|c| {
                Marginal::new(
                    c.name,
                    Distribution::Lognormal {
                        mean: c.mean,
                        std: c.std,
                    },
                    c.unit,
                )
            })
            .collect::<Result<_, _>>()
            .expect("Table 1 is valid"),
    )
    .expect("Table 1 is valid")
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

    #[test]
    fn campaign_table_is_in_si() {
        let c = campaign_inputs();
        assert_eq!(c.names(), ["L_b", "L_c", "M", "Z", "K_xa", "K_wa"]);
        assert_eq!(
            c.marginals[4].distribution,
            Distribution::Lognormal {
                mean: 978.0,
                std: 195.6
            }
        );
        for m in &c.marginals {
            assert!((m.distribution.std() / m.distribution.mean() - 0.2).abs() < 1e-12);
        }
    }
}
