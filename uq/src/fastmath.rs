//! Vectorisable numerical kernels: an exponential written in plain arithmetic (so that loops
//! calling it compile to SIMD code), a dot product with eight independent lanes, and
//! `multiversion!`, which compiles a function a second time for AVX2 and picks that build at
//! run time when the CPU has it.
//!
//! Rust never contracts a multiply and an add into an FMA on its own, and every kernel here
//! fixes its summation order in the source (explicit lanes), so the AVX2 build performs the
//! same IEEE operations in the same order as the portable one: the results are bit-identical
//! on every x86-64 machine, with or without AVX2.

/// Defines `fn name(args) -> ret { body }` twice, once portable and once compiled with AVX2
/// enabled, and dispatches at run time (the CPU-feature test is a cached atomic load).
macro_rules! multiversion {
    ($(#[$m:meta])* $vis:vis fn $name:ident($($arg:ident : $ty:ty),* $(,)?) -> $ret:ty $body:block) => {
        $(#[$m])*
        $vis fn $name($($arg: $ty),*) -> $ret {
            #[inline(always)]
            fn imp($($arg: $ty),*) -> $ret $body
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                fn avx512($($arg: $ty),*) -> $ret {
                    imp($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU supports AVX-512F (tested just above).
                    return unsafe { avx512($($arg),*) };
                }
                #[target_feature(enable = "avx2")]
                fn avx2($($arg: $ty),*) -> $ret {
                    imp($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU supports AVX2 (tested just above).
                    return unsafe { avx2($($arg),*) };
                }
            }
            imp($($arg),*)
        }
    };
}
pub(crate) use multiversion;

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

/// Dot product with sixteen independent accumulators (element i goes to lane i mod 16),
/// summed lane by lane at the end: a fixed order that the compiler maps onto two AVX-512,
/// four AVX2 or eight SSE2 registers (independent dependency chains).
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
    let mut s = 0.0;
    for v in acc {
        s += v;
    }
    s + ra.iter().zip(rb).fold(0.0, |t, (x, y)| t + x * y)
}

multiversion! {
    /// out[j] = x_{idx_j} . u for columns of x of length n (x_k at x[k * n..(k + 1) * n]);
    /// idx = None means every column in order.
    pub fn columns_dot(x: &[f64], n: usize, idx: Option<&[usize]>, u: &[f64], out: &mut [f64]) -> () {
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

multiversion! {
    /// Dot product (eight lanes, AVX2 when available).
    pub fn dot(a: &[f64], b: &[f64]) -> f64 {
        dot_lanes(a, b)
    }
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
