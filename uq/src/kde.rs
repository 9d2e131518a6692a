//! Gaussian kernel density estimate on a regular grid by linear binning and FFT convolution
//! (Silverman 1982; Wand and Jones 1995, ch. 3): O(n + m log m) for n samples and m grid points.
//!
//! Bandwidth: Silverman's rule of thumb h = 0.9 min(sd, IQR / 1.34) n^(-1/5) unless given.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use serde::Serialize;

/// A density evaluated on a regular grid.
#[derive(Debug, Clone, Serialize)]
pub struct Density {
    /// Grid points (units of the samples).
    pub x: Vec<f64>,
    /// Density values (1 / units of the samples).
    pub pdf: Vec<f64>,
    /// Bandwidth used.
    pub bandwidth: f64,
}

/// Silverman's rule-of-thumb bandwidth 0.9 min(sd, IQR / 1.34) n^(-1/5) (sd if the IQR is 0).
pub fn silverman_bandwidth(samples: &[f64]) -> f64 {
    let n = samples.len() as f64;
    let m = samples.iter().sum::<f64>() / n;
    let sd = (samples.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let mut s = samples.to_vec();
    let k1 = ((samples.len() - 1) as f64 * 0.25).round() as usize;
    let k3 = ((samples.len() - 1) as f64 * 0.75).round() as usize;
    let q1 = *s.select_nth_unstable_by(k1, f64::total_cmp).1;
    let q3 = *s.select_nth_unstable_by(k3, f64::total_cmp).1;
    let iqr = q3 - q1;
    let spread = if iqr > 0.0 { sd.min(iqr / 1.34) } else { sd };
    0.9 * spread * n.powf(-0.2)
}

/// Fewest grid points of a density.
pub const MIN_GRID_POINTS: usize = 16;
/// Most grid points of a density (2^20: the FFT's buffers stay below 50 MB).
pub const MAX_GRID_POINTS: usize = 1 << 20;

/// Checks a number of grid points against [`MIN_GRID_POINTS`] and [`MAX_GRID_POINTS`].
pub fn check_grid_points(grid_points: usize) -> Result<(), String> {
    if !(MIN_GRID_POINTS..=MAX_GRID_POINTS).contains(&grid_points) {
        return Err(format!(
            "kde: grid_points must be in [{MIN_GRID_POINTS}, {MAX_GRID_POINTS}], got {grid_points}"
        ));
    }
    Ok(())
}

/// Gaussian KDE of `samples` on `grid_points` (see [`check_grid_points`]) points spanning
/// [min - 4h, max + 4h].
pub fn kde(samples: &[f64], grid_points: usize, bandwidth: Option<f64>) -> Result<Density, String> {
    check_grid_points(grid_points)?;
    kde_grid(samples, grid_points, bandwidth)
}

/// [`kde`] without the bound on the grid (the mirrored grid of [`kde_nonnegative`] has
/// 2 m - 1 points).
fn kde_grid(
    samples: &[f64],
    grid_points: usize,
    bandwidth: Option<f64>,
) -> Result<Density, String> {
    if samples.len() < 2 {
        return Err(format!(
            "kde: at least 2 samples are needed, got {}",
            samples.len()
        ));
    }
    if samples.iter().any(|v| !v.is_finite()) {
        return Err("kde: the samples contain non-finite values".into());
    }
    let h = bandwidth.unwrap_or_else(|| silverman_bandwidth(samples));
    if !(h > 0.0 && h.is_finite()) {
        return Err(format!(
            "kde: the bandwidth must be positive and finite, got {h}"
        ));
    }
    let (lo, hi) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (a, b) = (lo - 4.0 * h, hi + 4.0 * h);
    let m = grid_points;
    let dx = (b - a) / (m - 1) as f64;
    // linear binning
    let mut counts = vec![0.0; m];
    for &v in samples {
        let t = (v - a) / dx;
        let k = (t.floor() as usize).min(m - 2);
        let w = t - k as f64;
        counts[k] += 1.0 - w;
        counts[k + 1] += w;
    }
    // kernel on the grid out to 5 bandwidths (beyond: < 4e-6 of the peak), zero padded
    let l = ((5.0 * h / dx).ceil() as usize).min(m - 1);
    let size = (m + l + 1).next_power_of_two();
    let norm = 1.0 / (samples.len() as f64 * h * (2.0 * std::f64::consts::PI).sqrt());
    let mut kern = vec![Complex::new(0.0, 0.0); size];
    for j in 0..=l {
        let z = j as f64 * dx / h;
        let v = (-0.5 * z * z).exp() * norm;
        kern[j].re = v;
        if j > 0 {
            kern[size - j].re = v;
        }
    }
    let mut data: Vec<Complex<f64>> = counts.iter().map(|&c| Complex::new(c, 0.0)).collect();
    data.resize(size, Complex::new(0.0, 0.0));
    let mut planner = FftPlanner::new();
    let fwd = planner.plan_fft_forward(size);
    let inv = planner.plan_fft_inverse(size);
    fwd.process(&mut data);
    fwd.process(&mut kern);
    for (d, k) in data.iter_mut().zip(&kern) {
        *d *= *k;
    }
    inv.process(&mut data);
    let scale = 1.0 / size as f64;
    Ok(Density {
        x: (0..m).map(|i| a + i as f64 * dx).collect(),
        pdf: data[..m].iter().map(|c| (c.re * scale).max(0.0)).collect(),
        bandwidth: h,
    })
}

/// The density of a quantity that cannot be negative (a mean |x|, an RMS, a peak): the
/// Gaussian KDE with reflection at 0 (Schuster 1985), so that no probability spills below 0
/// and the density near 0 is not halved, on `grid_points` points spanning [0, max + 4h].
/// Values below 0 (a surrogate's extrapolation) count at their absolute value. The bandwidth
/// is Silverman's of the samples unless given.
pub fn kde_nonnegative(
    samples: &[f64],
    grid_points: usize,
    bandwidth: Option<f64>,
) -> Result<Density, String> {
    check_grid_points(grid_points)?;
    let abs: Vec<f64> = samples.iter().map(|v| v.abs()).collect();
    let h = match bandwidth {
        Some(h) => h,
        None if abs.len() >= 2 => silverman_bandwidth(&abs),
        None => f64::NAN,
    };
    // The samples and their mirror images: a grid symmetric about 0, whose middle point is 0.
    let mirrored: Vec<f64> = abs.iter().flat_map(|&v| [v, -v]).collect();
    let d = kde_grid(&mirrored, 2 * grid_points - 1, Some(h))?;
    let mid = grid_points - 1;
    Ok(Density {
        x: d.x[mid..].iter().map(|&x| x.max(0.0)).collect(),
        pdf: d.pdf[mid..].iter().map(|p| 2.0 * p).collect(),
        bandwidth: d.bandwidth,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflected_kde_keeps_the_mass_above_zero() {
        // Exponential(1) samples: density 1 at 0, where a plain KDE gives about 1/2 and spills
        // a quarter of a bandwidth's worth of mass below 0.
        let s: Vec<f64> = crate::lhs::latin_hypercube(100_000, 1, 5)
            .iter()
            .map(|r| -(1.0 - r[0]).ln())
            .collect();
        let d = kde_nonnegative(&s, 1024, None).unwrap();
        assert_eq!(d.x[0], 0.0);
        let dx = d.x[1] - d.x[0];
        // The trapezoid rule: the reflected density has zero slope at 0.
        let area = (d.pdf.iter().sum::<f64>() - 0.5 * (d.pdf[0] + d.pdf[d.pdf.len() - 1])) * dx;
        assert!((area - 1.0).abs() < 2e-3, "area {area}");
        // Reflection leaves a bias of order h at the boundary (the density's slope is -1).
        assert!(
            (d.pdf[0] - 1.0).abs() < 3.0 * d.bandwidth,
            "pdf(0) = {}",
            d.pdf[0]
        );
        let plain = kde(&s, 1024, None).unwrap();
        let at0 = plain.x.iter().position(|&x| x >= 0.0).unwrap();
        assert!(
            plain.pdf[at0] < 0.6,
            "the plain KDE halves the density at 0"
        );
        // Away from 0 it agrees with the exponential density.
        let k = d.x.iter().position(|&x| x >= 2.0).unwrap();
        assert!((d.pdf[k] - (-d.x[k]).exp()).abs() < 0.01, "{}", d.pdf[k]);
    }

    #[test]
    fn binned_kde_matches_the_direct_sum() {
        let s: Vec<f64> = crate::lhs::monte_carlo(3000, 1, 4)
            .iter()
            .map(|r| crate::input::std_normal_inv_cdf(r[0]).exp())
            .collect();
        let d = kde(&s, 2048, None).unwrap();
        let h = d.bandwidth;
        let c = 1.0 / (s.len() as f64 * h * (2.0 * std::f64::consts::PI).sqrt());
        let peak = d.pdf.iter().cloned().fold(0.0, f64::max);
        for i in (0..d.x.len()).step_by(37) {
            let direct: f64 = s
                .iter()
                .map(|v| (-0.5 * ((d.x[i] - v) / h).powi(2)).exp())
                .sum::<f64>()
                * c;
            assert!(
                (direct - d.pdf[i]).abs() < 2e-3 * peak,
                "at {}: {} vs {}",
                d.x[i],
                direct,
                d.pdf[i]
            );
        }
        let dx = d.x[1] - d.x[0];
        let area: f64 = d.pdf.iter().sum::<f64>() * dx;
        assert!((area - 1.0).abs() < 1e-6, "area {area}");
    }

    #[test]
    fn kde_of_a_large_normal_sample_is_close_to_the_normal_density() {
        let s: Vec<f64> = crate::lhs::latin_hypercube(100_000, 1, 9)
            .iter()
            .map(|r| crate::input::std_normal_inv_cdf(r[0]))
            .collect();
        let d = kde(&s, 512, None).unwrap();
        for (x, p) in d.x.iter().zip(&d.pdf) {
            let exact = (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
            // smoothing bias is about h^2/2 f'' ~ 3e-3 at the mode
            assert!((p - exact).abs() < 5e-3, "at {x}: {p} vs {exact}");
        }
    }

    #[test]
    fn bad_input_is_rejected() {
        assert!(kde(&[1.0], 64, None).is_err());
        assert!(kde(&[1.0, f64::NAN], 64, None).is_err());
        assert!(
            kde(&[1.0, 1.0], 64, None)
                .unwrap_err()
                .contains("bandwidth")
        );
    }
}
