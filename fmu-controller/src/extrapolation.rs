//! Polynomial extrapolation of the reference (the paper's Eq. 10, docs/model.md section 4.3): the quartic through the last five
//! samples spaced Td apart, evaluated one Td ahead,
//!
//! r_hat = 5 r(t) - 10 r(t - Td) + 10 r(t - 2 Td) - 5 r(t - 3 Td) + r(t - 4 Td).

use serde::{Deserialize, Serialize};

/// Coefficients of Eq. 10, from the newest sample r(t) to the oldest r(t - 4 Td).
pub const QUARTIC_COEFFICIENTS: [f64; 5] = [5.0, -10.0, 10.0, -5.0, 1.0];

/// The reference sampled at every control instant, kept over the last 4 Td.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReferenceHistory {
    /// Td in control intervals.
    spacing: usize,
    /// Ring buffer of 4 spacing + 1 samples; `newest` indexes the latest one.
    samples: Vec<f64>,
    newest: usize,
    /// False until the first sample; the first sample then fills the whole buffer (a signal at
    /// rest before the start).
    started: bool,
}

impl ReferenceHistory {
    /// An empty history for samples `spacing` control intervals apart (spacing >= 1).
    pub fn new(spacing: usize) -> Self {
        ReferenceHistory {
            spacing,
            samples: vec![0.0; 4 * spacing + 1],
            newest: 0,
            started: false,
        }
    }

    /// Records the reference at the current control instant.
    pub fn push(&mut self, r: f64) {
        if !self.started {
            self.samples.fill(r);
            self.started = true;
        }
        self.newest = (self.newest + 1) % self.samples.len();
        self.samples[self.newest] = r;
    }

    /// The sample `intervals` control intervals before the newest one.
    fn back(&self, intervals: usize) -> f64 {
        let n = self.samples.len();
        self.samples[(self.newest + n - intervals) % n]
    }

    /// Eq. 10: the reference extrapolated one Td ahead of the newest sample.
    pub fn extrapolate(&self) -> f64 {
        QUARTIC_COEFFICIENTS
            .iter()
            .enumerate()
            .map(|(j, c)| c * self.back(j * self.spacing))
            .sum()
    }

    /// Checks the internal consistency of a deserialised history against the expected spacing.
    pub fn check(&self, spacing: usize) -> Result<(), String> {
        if self.spacing != spacing || self.samples.len() != 4 * spacing + 1 {
            return Err(format!(
                "reference history holds spacing {} with {} samples, expected spacing {spacing}",
                self.spacing,
                self.samples.len()
            ));
        }
        if self.newest >= self.samples.len() || self.samples.iter().any(|s| !s.is_finite()) {
            return Err("reference history is corrupt".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. 10 is exact for any polynomial of degree 4 or less.
    #[test]
    fn exact_on_quartics() {
        let p = |t: f64| 0.3 - 1.2 * t + 0.7 * t * t + 2.0 * t.powi(3) - 0.9 * t.powi(4);
        let spacing = 3;
        let dt = 0.1;
        let mut h = ReferenceHistory::new(spacing);
        for k in 0..40 {
            h.push(p(k as f64 * dt));
        }
        let ahead = p((39 + spacing) as f64 * dt);
        assert!((h.extrapolate() - ahead).abs() < 1e-9 * ahead.abs().max(1.0));
    }

    #[test]
    fn constant_from_the_first_sample() {
        let mut h = ReferenceHistory::new(2);
        h.push(0.01);
        assert!((h.extrapolate() - 0.01).abs() < 1e-17);
    }
}
