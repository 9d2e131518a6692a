//! Synthetic campaign results from analytic stand-ins for the two QoIs (tests, examples and the
//! benchmark): smooth power laws in the six Table 1 inputs, dominated by L_c and M as in the
//! paper, with a mild non-polynomial term. Not the physics: only data in the campaign format.

use crate::input::campaign_inputs;
use crate::results::write_results;
use std::path::Path;

/// Stand-in for mean |x1| (m).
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

/// Stand-in for mean |f| (N).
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

/// Writes `n` LHS runs (seeded) of the stand-ins in the campaign results format.
pub fn write_synthetic_campaign(path: &Path, n: usize, seed: u64) -> Result<(), String> {
    let rows: Vec<(Vec<f64>, [f64; 2])> = campaign_inputs()
        .sample_lhs(n, seed)
        .into_iter()
        .map(|x| {
            let q = [synthetic_x1(&x), synthetic_f(&x)];
            (x, q)
        })
        .collect();
    write_results(path, &rows)
}
