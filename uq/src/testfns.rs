//! Analytic test functions with exactly known Sobol' indices (used by tests, examples and the
//! benchmark): the Ishigami function and a product of powers of lognormal inputs.

use crate::input::{Distribution, Inputs};

/// Ishigami function sin x1 + a sin^2 x2 + b x3^4 sin x1.
pub fn ishigami(x: &[f64], a: f64, b: f64) -> f64 {
    x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
}

/// Inputs of the Ishigami function: three uniforms on [-pi, pi].
pub fn ishigami_inputs() -> Inputs {
    let pi = std::f64::consts::PI;
    Inputs::from_distributions(
        &[Distribution::Uniform {
            lower: -pi,
            upper: pi,
        }; 3],
    )
    .expect("valid")
}

/// Exact (first-order, total) Sobol' indices and variance of the Ishigami function.
pub fn ishigami_indices(a: f64, b: f64) -> (Vec<f64>, Vec<f64>, f64) {
    let pi = std::f64::consts::PI;
    let v1 = 0.5 * (1.0 + b * pi.powi(4) / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = b * b * pi.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
    let v = v1 + v2 + v13;
    (
        vec![v1 / v, v2 / v, 0.0],
        vec![(v1 + v13) / v, v2 / v, v13 / v],
        v,
    )
}

/// A product of powers of independent lognormal inputs, y = c prod x_i^a_i, whose logarithm
/// is linear in the standard normal variables: y = exp(c0 + sum b_i U_i), b_i = a_i zeta_i.
#[derive(Debug, Clone)]
pub struct PowerProduct {
    /// The lognormal inputs x_i.
    pub inputs: Inputs,
    /// The exponents a_i, one per input.
    pub exponents: Vec<f64>,
    /// The factor c (the unit of y).
    pub scale: f64,
}

impl PowerProduct {
    /// Six lognormal inputs with CV 20 % (the paper's Table 1, the fixture
    /// [`crate::synthetic::paper_table1_inputs`]) and exponents chosen so that the second one
    /// dominates, as L_c does in the paper.
    pub fn campaign_like() -> Self {
        PowerProduct {
            inputs: crate::synthetic::paper_table1_inputs(),
            exponents: vec![0.5, -2.5, 1.0, -0.3, -0.2, 0.1],
            scale: 1.0,
        }
    }

    /// Value at a physical point.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.scale
            * x.iter()
                .zip(&self.exponents)
                .map(|(v, a)| v.powf(*a))
                .product::<f64>()
    }

    fn b(&self) -> Vec<f64> {
        self.inputs
            .marginals
            .iter()
            .zip(&self.exponents)
            .map(|(m, a)| a * m.distribution.lognormal_parameters().expect("lognormal").1)
            .collect()
    }

    /// Exact first-order indices S_i = (e^{b_i^2} - 1) / (e^B - 1), B = sum b_j^2.
    pub fn first_order(&self) -> Vec<f64> {
        let b = self.b();
        let bb: f64 = b.iter().map(|v| v * v).sum();
        b.iter().map(|v| (v * v).exp_m1() / bb.exp_m1()).collect()
    }

    /// Exact total indices S_Ti = e^B (1 - e^{-b_i^2}) / (e^B - 1).
    pub fn total(&self) -> Vec<f64> {
        let b = self.b();
        let bb: f64 = b.iter().map(|v| v * v).sum();
        b.iter()
            .map(|v| bb.exp() * -(-v * v).exp_m1() / bb.exp_m1())
            .collect()
    }

    /// Exact second-order index S_ij = (e^{b_i^2} - 1)(e^{b_j^2} - 1) / (e^B - 1).
    pub fn second_order(&self, i: usize, j: usize) -> f64 {
        let b = self.b();
        let bb: f64 = b.iter().map(|v| v * v).sum();
        (b[i] * b[i]).exp_m1() * (b[j] * b[j]).exp_m1() / bb.exp_m1()
    }
}
