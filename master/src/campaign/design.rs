//! The campaign design: seeded Latin Hypercube (`srths_uq::latin_hypercube`) or plain Monte
//! Carlo (`srths_uq::lhs::monte_carlo`) points of the unit cube, mapped through each input's
//! inverse CDF.

use crate::study::{CampaignStudy, Design};
use srths_uq::Distribution;

/// The design of a campaign: `samples` rows of the inputs (SI, in study order).
pub fn design(c: &CampaignStudy) -> Vec<Vec<f64>> {
    let d: Vec<Distribution> = c.inputs.iter().map(|i| i.distribution).collect();
    design_of(c.design, c.samples, c.seed, &d)
}

/// `samples` rows of inputs with the distributions `d`, from the unit-cube points of `kind`.
pub fn design_of(kind: Design, samples: usize, seed: u64, d: &[Distribution]) -> Vec<Vec<f64>> {
    let unit = match kind {
        Design::Lhs => srths_uq::latin_hypercube(samples, d.len(), seed),
        Design::MonteCarlo => srths_uq::lhs::monte_carlo(samples, d.len(), seed),
    };
    unit.iter()
        .map(|p| d.iter().zip(p).map(|(d, &p)| d.inv_cdf(p)).collect())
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
