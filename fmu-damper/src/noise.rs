//! Load-cell noise: white Gaussian noise n ~ N(0, sigma_f^2), one draw per communication step, from
//! a seeded ChaCha8 generator whose serde form keeps its stream position.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// A seeded white-noise source for the reported damper force.
///
/// The generator always advances, one standard-normal draw per [`LoadCellNoise::advance`],
/// whether the noise is on or off: its position depends only on the number of steps taken, so a
/// run with the noise off stays in step with the same run with the noise on. With the noise off
/// the current sample is exactly 0 N.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoadCellNoise {
    rng: ChaCha8Rng,
    sigma: f64,
    on: bool,
    sample: f64,
}

impl LoadCellNoise {
    /// A noise source with standard deviation `sigma` (N), seeded with `seed`; it draws its first
    /// sample at once, so the force reported at t = 0 is already noisy.
    pub fn new(seed: u64, sigma: f64, on: bool) -> Self {
        let mut noise = LoadCellNoise {
            rng: ChaCha8Rng::seed_from_u64(seed),
            sigma,
            on,
            sample: 0.0,
        };
        noise.advance();
        noise
    }

    /// Draws the next sample (N) and returns it (0 N, after still drawing, when the noise is off).
    #[inline]
    pub fn advance(&mut self) -> f64 {
        let z: f64 = self.rng.sample(StandardNormal);
        self.sample = if self.on { self.sigma * z } else { 0.0 };
        self.sample
    }

    /// The current sample (N).
    #[inline]
    pub fn sample(&self) -> f64 {
        self.sample
    }

    /// Whether the samples are added (true) or are all 0 N (false).
    pub fn is_on(&self) -> bool {
        self.on
    }
}
