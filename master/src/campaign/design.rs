//! The campaign design: seeded Latin Hypercube samples (`srths_uq::latin_hypercube`) mapped
//! through the six lognormal marginals of MODEL.md Table 1 (`srths_uq::campaign_inputs`).

use crate::wiring::CAMPAIGN_PARAMETERS;
use anyhow::{Result, bail};

/// `n` rows of the six inputs (SI, in [`CAMPAIGN_PARAMETERS`] order) for `seed`.
pub fn lhs_design(n: usize, seed: u64) -> Result<Vec<[f64; 6]>> {
    if n == 0 {
        bail!("the number of samples must be at least 1");
    }
    let inputs = srths_uq::campaign_inputs();
    let names: Vec<&str> = srths_uq::CAMPAIGN_INPUTS.iter().map(|c| c.name).collect();
    let columns: Vec<&str> = CAMPAIGN_PARAMETERS.iter().map(|p| p.column).collect();
    if names != columns {
        bail!("srths_uq's campaign inputs {names:?} do not match the master's columns {columns:?}");
    }
    Ok(srths_uq::latin_hypercube(n, 6, seed)
        .iter()
        .map(|p| {
            let x = inputs.from_unit(p);
            [x[0], x[1], x[2], x[3], x[4], x[5]]
        })
        .collect())
}

/// The marginals, for the campaign settings.
pub fn marginals_json() -> serde_json::Value {
    serde_json::Value::Array(
        srths_uq::CAMPAIGN_INPUTS
            .iter()
            .map(|c| {
                serde_json::json!({
                    "name": c.name, "distribution": "lognormal", "mean": c.mean, "std": c.std,
                    "unit": c.unit,
                })
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeded_design_has_the_table_1_means() {
        let a = lhs_design(200, 7).unwrap();
        assert_eq!(a, lhs_design(200, 7).unwrap());
        assert_ne!(a, lhs_design(200, 8).unwrap());
        let means = crate::wiring::NOMINAL_INPUTS;
        for j in 0..6 {
            let m = a.iter().map(|r| r[j]).sum::<f64>() / a.len() as f64;
            // LHS with 200 strata: the sample mean is within 1 % of the lognormal mean.
            assert!(
                (m / means[j] - 1.0).abs() < 0.01,
                "input {j}: {m} vs {}",
                means[j]
            );
            assert!(a.iter().all(|r| r[j] > 0.0));
        }
    }
}
