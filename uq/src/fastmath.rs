//! Vectorisable numerical kernels: an exponential written in plain arithmetic (so that loops
//! calling it compile to SIMD code) and dot products with independent lanes. The hot kernels
//! here and in the Kriging and LARS modules are compiled for AVX-512 and AVX2 as well as for
//! baseline x86-64 by the `multiversion` crate, which picks a build at run time.
//!
//! Rust never contracts a multiply and an add into an FMA on its own (and the targets do not
//! enable `fma`), and every kernel here fixes its summation order in the source (explicit
//! lanes), so every build performs the same IEEE operations in the same order: the results are
//! bit-identical on every x86-64 machine, whatever its vector extensions.

use multiversion::multiversion;

/// e^x for x <= 0, to within a few units in the last place; 0 below -708 (where e^x is
/// below 3.4e-308). Cody-Waite reduction x = k ln2 + r, |r| <= ln2/2, degree-13 Taylor
/// polynomial of e^r (truncation error below 5e-18), 2^k assembled from its bits. Branch-free,
/// so that loops over it vectorise.
#[inline(always)]
pub fn exp_neg(x: f64) -> f64 {
    const LOG2E: f64 = std::f64::consts::LOG2_E;
    // ln 2 split so that k * LN2_HI is exact for |k| < 2^11 (fdlibm's constants)
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    // 1.5 * 2^52: adding it rounds to an integer, which then sits in the low mantissa bits
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    const C: [f64; 14] = [
        1.0,
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40320.0,
        1.0 / 362_880.0,
        1.0 / 3_628_800.0,
        1.0 / 39_916_800.0,
        1.0 / 479_001_600.0,
        1.0 / 6_227_020_800.0,
    ];
    let xc = x.max(-708.0);
    let t = xc * LOG2E + SHIFT;
    let k = t - SHIFT;
    let r = (xc - k * LN2_HI) - k * LN2_LO;
    let mut p = C[13];
    for &c in C[..13].iter().rev() {
        p = p * r + c;
    }
    // low bits of t hold k (two's complement); shifting k + 1023 into the exponent field
    let scale = f64::from_bits(t.to_bits().wrapping_add(1023) << 52);
    if x < -708.0 { 0.0 } else { p * scale }
}

/// Dot product with sixteen independent accumulators (element i goes to lane i mod 16; the
/// main loop maps onto two AVX-512, four AVX2 or eight SSE2 registers), lanes reduced by a
/// fixed pairwise tree, then the tail added in order.
#[inline(always)]
pub fn dot_lanes(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (ca, ra) = a[..n].as_chunks::<16>();
    let (cb, rb) = b[..n].as_chunks::<16>();
    let mut acc = [0.0f64; 16];
    for (x, y) in ca.iter().zip(cb) {
        for k in 0..16 {
            acc[k] += x[k] * y[k];
        }
    }
    reduce16(&acc) + ra.iter().zip(rb).fold(0.0, |t, (x, y)| t + x * y)
}

/// Sum with the lanes and order of `dot_lanes`.
#[inline(always)]
pub fn sum_lanes16(a: &[f64]) -> f64 {
    let (ca, ra) = a.as_chunks::<16>();
    let mut acc = [0.0f64; 16];
    for x in ca {
        for k in 0..16 {
            acc[k] += x[k];
        }
    }
    reduce16(&acc) + ra.iter().fold(0.0, |t, x| t + x)
}

/// Pairwise sum of sixteen lanes: (k, k + 8), then (k, k + 4), (k, k + 2), (0, 1). Kept out of
/// line: inlined, it makes the compiler pick narrow registers for the loops that feed it.
#[inline(never)]
fn reduce16(acc: &[f64; 16]) -> f64 {
    let mut v8 = [0.0f64; 8];
    for k in 0..8 {
        v8[k] = acc[k] + acc[k + 8];
    }
    let mut v4 = [0.0f64; 4];
    for k in 0..4 {
        v4[k] = v8[k] + v8[k + 4];
    }
    (v4[0] + v4[2]) + (v4[1] + v4[3])
}

/// out[j] = x_{idx_j} . u for columns of x of length n (x_k at x[k * n..(k + 1) * n]);
/// idx = None means every column in order.
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
pub fn columns_dot(x: &[f64], n: usize, idx: Option<&[usize]>, u: &[f64], out: &mut [f64]) {
    match idx {
        None => {
            for (o, col) in out.iter_mut().zip(x.chunks_exact(n)) {
                *o = dot_lanes(col, u);
            }
        }
        Some(ix) => {
            for (o, &k) in out.iter_mut().zip(ix) {
                *o = dot_lanes(&x[k * n..(k + 1) * n], u);
            }
        }
    }
}

/// Sum of eight lanes, in lane order.
#[inline(always)]
pub fn sum_lanes(acc: [f64; 8]) -> f64 {
    let mut s = 0.0;
    for v in acc {
        s += v;
    }
    s
}

/// Dot product with the lanes of [`dot_lanes`], in the AVX-512 / AVX2 build the CPU has.
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    dot_lanes(a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_matches_the_library_exponential() {
        let mut worst: f64 = 0.0;
        let mut x = 0.0;
        while x > -707.0 {
            let (e, f) = (exp_neg(x), x.exp());
            worst = worst.max(((e - f) / f).abs());
            x -= 0.001_237;
        }
        assert!(worst < 4e-16, "worst relative error {worst:e}");
        assert_eq!(exp_neg(0.0), 1.0);
        assert_eq!(exp_neg(-800.0), 0.0);
        assert_eq!(exp_neg(f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn panel_dots_match_column_dots() {
        for (n, m) in [(1usize, 1usize), (7, 9), (160, 17), (13, 8)] {
            let mut p = Panels::new(n);
            let cols: Vec<Vec<f64>> = (0..m)
                .map(|j| {
                    (0..n)
                        .map(|i| ((i * 3 + j * 5) as f64 * 0.21).sin())
                        .collect()
                })
                .collect();
            for c in &cols {
                p.push(c);
            }
            let u: Vec<f64> = (0..n).map(|i| (i as f64 * 0.13).cos()).collect();
            let mut out = vec![0.0; m];
            p.dot_all(&u, &mut out);
            for (c, o) in cols.iter().zip(&out) {
                let plain: f64 = c.iter().zip(&u).map(|(a, b)| a * b).sum();
                assert!((o - plain).abs() < 1e-13 * (1.0 + plain.abs()));
            }
        }
    }

    #[test]
    fn lane_dot_matches_a_plain_sum() {
        for n in [0usize, 1, 7, 8, 9, 31, 160] {
            let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.11).cos()).collect();
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!((dot(&a, &b) - plain).abs() < 1e-13 * (1.0 + plain.abs()));
            assert_eq!(dot(&a, &b), dot_lanes(&a, &b));
        }
    }
}

/// Columns of equal length n stored in panels of eight: panel b holds columns 8b..8b+8 row by
/// row (`data[(b * n + i) * 8 + l]` = element i of column 8b + l; missing columns are zero).
/// Dot products of all columns with one vector then vectorise across the columns, with no
/// horizontal reduction.
#[derive(Debug, Clone, Default)]
pub struct Panels {
    n: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Panels {
    /// Empty, for columns of length n.
    pub fn new(n: usize) -> Self {
        Panels {
            n,
            cols: 0,
            data: Vec::new(),
        }
    }

    /// Removes every column (keeps the allocation) and sets the column length.
    pub fn reset(&mut self, n: usize) {
        self.n = n;
        self.cols = 0;
        self.data.clear();
    }

    /// Appends a column (length n).
    pub fn push(&mut self, col: &[f64]) {
        let (n, l) = (self.n, self.cols % 8);
        if l == 0 {
            self.data.resize(self.data.len() + 8 * n, 0.0);
        }
        let base = (self.cols / 8) * 8 * n;
        for (i, &v) in col[..n].iter().enumerate() {
            self.data[base + i * 8 + l] = v;
        }
        self.cols += 1;
    }

    /// out[j] = column_j . u for every column j (out has `len()` entries).
    pub fn dot_all(&self, u: &[f64], out: &mut [f64]) {
        panel_dots(&self.data, self.n, u, out);
    }
}

/// Dot products of panel columns with u: per column, four partial sums over i mod 4
/// combined as (s0 + s1) + (s2 + s3), the rows past the last multiple of four added to s0.
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
fn panel_dots(data: &[f64], n: usize, u: &[f64], out: &mut [f64]) {
    let u = &u[..n];
    let full = n - n % 4;
    for (panel, o) in data.chunks_exact(8 * n).zip(out.chunks_mut(8)) {
        let (rows, _) = panel.as_chunks::<8>();
        let mut acc = [[0.0f64; 8]; 4];
        for (g, ug) in rows[..full].chunks_exact(4).zip(u[..full].chunks_exact(4)) {
            for r in 0..4 {
                for l in 0..8 {
                    acc[r][l] += ug[r] * g[r][l];
                }
            }
        }
        for (row, &ui) in rows[full..].iter().zip(&u[full..]) {
            for l in 0..8 {
                acc[0][l] += ui * row[l];
            }
        }
        let mut s = [0.0f64; 8];
        for l in 0..8 {
            s[l] = (acc[0][l] + acc[1][l]) + (acc[2][l] + acc[3][l]);
        }
        let k = o.len();
        o.copy_from_slice(&s[..k]);
    }
}
