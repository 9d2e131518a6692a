//! The campaign design: seeded Latin Hypercube (`srths_uq::latin_hypercube`) or plain Monte
//! Carlo (`srths_uq::lhs::monte_carlo`) points of the unit cube, mapped through each input's
//! inverse CDF.

use crate::study::{CampaignStudy, Design};

/// The design of a campaign: `samples` rows of the inputs (SI, in study order).
pub fn design(c: &CampaignStudy) -> Vec<Vec<f64>> {
    let d = c.inputs.len();
    let unit = match c.design {
        Design::Lhs => srths_uq::latin_hypercube(c.samples, d, c.seed),
        Design::MonteCarlo => srths_uq::lhs::monte_carlo(c.samples, d, c.seed),
    };
    unit.iter()
        .map(|p| {
            c.inputs
                .iter()
                .zip(p)
                .map(|(i, &p)| i.distribution.inv_cdf(p))
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::Study;
    use std::path::Path;

    #[test]
    fn seeded_design_has_the_table_1_means() {
        let mut c = Study::default_study(Path::new("."))
            .unwrap()
            .campaign
            .unwrap();
        let a = design(&c);
        assert_eq!(a.len(), 200);
        assert_eq!(a, design(&c));
        for (j, input) in c.inputs.iter().enumerate() {
            let m = a.iter().map(|r| r[j]).sum::<f64>() / a.len() as f64;
            // LHS with 200 strata: the sample mean is within 1 % of the lognormal mean.
            let mean = input.distribution.mean();
            assert!((m / mean - 1.0).abs() < 0.01, "input {j}: {m} vs {mean}");
            assert!(a.iter().all(|r| r[j] > 0.0));
        }
        c.seed += 1;
        assert_ne!(a, design(&c));
        c.design = Design::MonteCarlo;
        let mc = design(&c);
        assert_eq!(mc.len(), 200);
        assert_ne!(mc, a);
    }
}
