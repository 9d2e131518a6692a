//! Test fixtures: the paper's campaign (Table 1's six lognormal inputs, its two QoIs and its
//! total Sobol' indices) and synthetic campaign results from analytic stand-ins for the two
//! QoIs (tests, examples and the benchmark): smooth power laws in the six Table 1 inputs,
//! dominated by L_c and M as in the paper, with a mild non-polynomial term. Not the physics:
//! only data in the campaign format.
//!
//! Fixture for tests and benches; the product reads the study file (inputs, distributions and
//! QoIs are passed to [`crate::results::read_results`] and [`crate::SurrogateArgs`]).

use crate::input::{Distribution, Inputs, Marginal};
use crate::results::{QoiSpec, write_results};
use std::path::Path;

/// One lognormal input of the fixture table (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixtureInput {
    /// Column name in the campaign CSV.
    pub name: &'static str,
    /// Meaning ("column length").
    pub label: &'static str,
    /// Mean of the variable, in `unit`.
    pub mean: f64,
    /// Standard deviation of the variable, in `unit`.
    pub std: f64,
    /// SI unit.
    pub unit: &'static str,
}

/// One QoI of the fixture campaign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixtureQoi {
    /// Column name in the campaign CSV.
    pub column: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// Meaning, for figures.
    pub label: &'static str,
}

/// The paper's Table 1 (docs/model.md section 8) in SI units and CSV order: L_b, L_c (m), M (kg),
/// Z (-), K_xa (Ns/m; 9.78 Ns/cm in the paper), K_wa (N), all lognormal with CV 20 %.
/// Fixture for tests and benches; the product reads the study file.
pub const PAPER_TABLE1: [FixtureInput; 6] = [
    FixtureInput {
        name: "L_b",
        label: "beam length",
        mean: 0.762,
        std: 0.1524,
        unit: "m",
    },
    FixtureInput {
        name: "L_c",
        label: "column length",
        mean: 0.635,
        std: 0.127,
        unit: "m",
    },
    FixtureInput {
        name: "M",
        label: "floor mass",
        mean: 1000.0,
        std: 200.0,
        unit: "kg",
    },
    FixtureInput {
        name: "Z",
        label: "damping ratio",
        mean: 0.05,
        std: 0.01,
        unit: "-",
    },
    FixtureInput {
        name: "K_xa",
        label: "damper viscous coefficient",
        mean: 978.0,
        std: 195.6,
        unit: "Ns/m",
    },
    FixtureInput {
        name: "K_wa",
        label: "damper dry-friction coefficient",
        mean: 60.11,
        std: 12.022,
        unit: "N",
    },
];

/// The paper's two QoIs (docs/model.md sections 5 to 7): mean over time of |x1(t)| (m) and of |f(t)| (N).
/// Fixture for tests and benches; the product reads the study file.
pub const PAPER_QOIS: [FixtureQoi; 2] = [
    FixtureQoi {
        column: "qoi_mean_abs_x1",
        unit: "m",
        label: "mean |x1|",
    },
    FixtureQoi {
        column: "qoi_mean_abs_f",
        unit: "N",
        label: "mean |f|",
    },
];

/// The paper's joint input: six independent lognormals of [`PAPER_TABLE1`], labelled.
/// Fixture for tests and benches; the product reads the study file.
pub fn paper_table1_inputs() -> Inputs {
    Inputs::new(
        PAPER_TABLE1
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
                .map(|m| m.with_label(c.label))
            })
            .collect::<Result<_, _>>()
            .expect("Table 1 is valid"),
    )
    .expect("Table 1 is valid")
}

/// The paper's two QoIs of [`PAPER_QOIS`]. Fixture for tests and benches.
pub fn paper_qois() -> Vec<QoiSpec> {
    PAPER_QOIS
        .iter()
        .map(|q| QoiSpec::new(q.column, q.unit, q.label))
        .collect()
}

/// The paper's total indices, both QoIs alike (docs/paper-comparison.md): L_c 85.13 %, M 13.76 %,
/// as (label, [(input, total index)]) for [`crate::SurrogateArgs::reference_totals`].
pub fn paper_reference_totals() -> (String, Vec<(String, f64)>) {
    (
        "paper (both QoIs)".into(),
        vec![("L_c".into(), 0.8513), ("M".into(), 0.1376)],
    )
}

/// Stand-in for mean |x1| (m), inputs in [`PAPER_TABLE1`] order.
pub fn synthetic_x1(x: &[f64]) -> f64 {
    let (lb, lc, m, z, kx, kw) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    1.5e-4
        * (lc / 0.635).powf(2.4)
        * (m / 1000.0).powf(0.9)
        * (lb / 0.762).powf(0.25)
        * (z / 0.05).powf(-0.1)
        * (kx / 978.0).powf(-0.05)
        * (1.0 + 0.05 * ((kw / 60.11) * 3.0).sin())
}

/// Stand-in for mean |f| (N), inputs in [`PAPER_TABLE1`] order.
pub fn synthetic_f(x: &[f64]) -> f64 {
    let (lb, lc, m, z, kx, kw) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    200.0
        * (lc / 0.635).powf(1.8)
        * (m / 1000.0).powf(0.7)
        * (lb / 0.762).powf(0.15)
        * (z / 0.05).powf(-0.05)
        * (kx / 978.0).powf(0.2)
        * (kw / 60.11).powf(0.1)
}

/// Writes `n` LHS runs (seeded) of the stand-ins over [`paper_table1_inputs`] in the campaign
/// results format (columns of [`paper_table1_inputs`] and [`paper_qois`]).
pub fn write_synthetic_campaign(path: &Path, n: usize, seed: u64) -> Result<(), String> {
    let inputs = paper_table1_inputs();
    let rows: Vec<(Vec<f64>, Vec<f64>)> = inputs
        .sample_lhs(n, seed)
        .into_iter()
        .map(|x| {
            let q = vec![synthetic_x1(&x), synthetic_f(&x)];
            (x, q)
        })
        .collect();
    let qois: Vec<String> = paper_qois().into_iter().map(|q| q.column).collect();
    write_results(path, &inputs.names(), &qois, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_table_is_in_si() {
        let c = paper_table1_inputs();
        assert_eq!(c.names(), ["L_b", "L_c", "M", "Z", "K_xa", "K_wa"]);
        assert_eq!(
            c.marginals[4].distribution,
            Distribution::Lognormal {
                mean: 978.0,
                std: 195.6
            }
        );
        assert_eq!(c.marginals[1].axis_label(), "L_c, column length (m)");
        for m in &c.marginals {
            assert!((m.distribution.std() / m.distribution.mean() - 0.2).abs() < 1e-12);
        }
    }
}
