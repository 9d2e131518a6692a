//! Accurate standard normal CDF / inverse CDF (relative error about one ulp, in both tails),
//! for the truncated normal. statrs 0.18's erf / erfc are only about 1e-10 accurate
//! (relative), which the other families keep so that their numbers stay as they were; erf and
//! erfc here come from the `libm` crate (a port of FreeBSD's msun, about one ulp).

pub use libm::{erf, erfc};

/// 1 / sqrt(2 pi), correctly rounded.
const FRAC_1_SQRT_2PI: f64 = 0.3989422804014327;
/// 1 / sqrt(2) - FRAC_1_SQRT_2: the low part of 1 / sqrt(2).
const FRAC_1_SQRT_2_LO: f64 = -4.833646656726457e-17;

/// Standard normal density phi(t) = exp(-t^2 / 2) / sqrt(2 pi), with t^2 carried as a
/// double-double so that its rounding (t^2 / 2 ulp, relative, in the exponential) is not
/// amplified in the tails.
pub fn normal_pdf(t: f64) -> f64 {
    let hi = t * t;
    let lo = t.mul_add(t, -hi);
    (-0.5 * hi).exp() * (1.0 - 0.5 * lo) * FRAC_1_SQRT_2PI
}

/// Standard normal CDF Phi(t) = erfc(-t / sqrt 2) / 2: full relative accuracy in the lower
/// tail (the argument -t / sqrt 2 is carried as a double-double, its rounding corrected to
/// first order, since erfc amplifies it by 2 x^2); use `normal_cdf(-t)` for the survival
/// function 1 - Phi(t).
pub fn normal_cdf(t: f64) -> f64 {
    let x = -t * std::f64::consts::FRAC_1_SQRT_2;
    let x_lo = (-t).mul_add(std::f64::consts::FRAC_1_SQRT_2, -x) - t * FRAC_1_SQRT_2_LO;
    let c = erfc(x);
    if x_lo == 0.0 || !x.is_finite() {
        return 0.5 * c;
    }
    0.5 * (c - std::f64::consts::FRAC_2_SQRT_PI * (-x * x).exp() * x_lo)
}

/// Standard normal inverse CDF Phi^-1(p), p in [0, 1]: statrs' value refined by one Newton
/// step on the accurate [`normal_cdf`] (quadratic convergence from about 1e-10). Accurate in
/// relative terms for p <= 1/2; for p close to 1 use -normal_inv_cdf(1 - p) with 1 - p
/// computed without cancellation.
pub fn normal_inv_cdf(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let u = -std::f64::consts::SQRT_2 * statrs::function::erf::erfc_inv(2.0 * p);
    if !u.is_finite() {
        return u;
    }
    let phi = normal_pdf(u);
    if phi > 0.0 {
        // Newton on the CDF from whichever side is small, so that the residual keeps its digits
        if u <= 0.0 {
            u - (normal_cdf(u) - p) / phi
        } else {
            u + (normal_cdf(-u) - (1.0 - p)) / phi
        }
    } else {
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_values() {
        // (x, erfc(x), erf(x)) from mpmath at 40 digits, rounded to double
        let cases = [
            (0.1, 0.887537083981715, 0.1124629160182849),
            (0.3, 0.6713732405408726, 0.3286267594591274),
            (0.5, 0.4795001221869535, 0.5204998778130465),
            (0.9, 0.20309178757716786, 0.7969082124228322),
            (1.0, 0.15729920705028513, 0.8427007929497149),
            (1.3, 0.06599205505934755, 0.9340079449406524),
            (2.5, 0.0004069520174449589, 0.999593047982555),
            (3.0, 2.209049699858544e-05, 0.9999779095030014),
            (5.0, 1.537459794428035e-12, 0.9999999999984626),
            (4.596194077712559, 8.03200116771825e-11, 0.99999999991968),
            (10.0, 2.088487583762545e-45, 1.0),
            (26.0, 5.663192408856143e-296, 1.0),
        ];
        for (x, c, e) in cases {
            let (gc, ge) = (erfc(x), erf(x));
            // about one ulp (the original's documented accuracy)
            assert!(
                (gc / c - 1.0).abs() < 3e-16,
                "erfc({x}) = {gc:e}, want {c:e}"
            );
            assert!(
                (ge / e - 1.0).abs() < 3e-16,
                "erf({x}) = {ge:e}, want {e:e}"
            );
            assert_eq!(erf(-x), -ge);
            assert!((erfc(-x) - (2.0 - c)).abs() <= 4e-16);
        }
        assert_eq!((erf(0.0), erfc(0.0)), (0.0, 1.0));
        assert_eq!((erfc(f64::INFINITY), erfc(f64::NEG_INFINITY)), (0.0, 2.0));
        assert!(erf(f64::NAN).is_nan() && erfc(f64::NAN).is_nan());
    }

    #[test]
    fn normal_cdf_and_pdf_reference_values() {
        // (t, Phi(t), phi(t)) from mpmath at 40 digits, rounded to double
        let cases = [
            (-0.3, 0.3820885778110474, 0.3813878154605241),
            (-1.7, 0.04456546275854304, 0.09404907737688693),
            (-6.5, 4.016000583859118e-11, 2.669556614762852e-10),
            (-8.3, 5.205569744890254e-17, 4.3816394355093325e-16),
            (-12.1, 5.28055876743356e-34, 6.432540334635765e-33),
            (-25.7, 5.844410374380774e-146, 1.5042807213400902e-144),
            (-37.5, 4.605353009581955e-308, 1.7282337322841054e-306),
        ];
        for (t, c, p) in cases {
            let (gc, gp) = (normal_cdf(t), normal_pdf(t));
            assert!(
                (gc / c - 1.0).abs() < 6e-16,
                "Phi({t}) = {gc:e}, want {c:e}"
            );
            assert!(
                (gp / p - 1.0).abs() < 6e-16,
                "phi({t}) = {gp:e}, want {p:e}"
            );
            assert_eq!(normal_pdf(-t), gp);
        }
    }

    #[test]
    fn inverse_cdf_inverts_the_cdf() {
        // the rounding of u alone moves Phi(u) by |u| ulp(u) relative (phi / Phi ~ |u| in the
        // tail): the tolerance is a few times that
        let tol = |u: f64| 1e-15 + 4.0 * (u.abs() + 1.0) * u.abs().max(1.0) * f64::EPSILON;
        for &p in &[1e-300, 1e-100, 1e-20, 1e-9, 1e-3, 0.1, 0.3, 0.5] {
            let u = normal_inv_cdf(p);
            assert!((normal_cdf(u) / p - 1.0).abs() < tol(u), "p={p:e}: {u}");
            // upper half: the quantile of the double nearest 1 - p, whose complement is exact
            let q = 1.0 - (1.0 - p);
            let v = normal_inv_cdf(1.0 - p);
            if q > 0.0 {
                assert!((normal_cdf(-v) / q - 1.0).abs() < tol(v), "1 - {p:e}: {v}");
            }
        }
        assert_eq!(normal_inv_cdf(0.5), 0.0);
        assert_eq!(normal_inv_cdf(0.0), f64::NEG_INFINITY);
        assert_eq!(normal_inv_cdf(1.0), f64::INFINITY);
    }
}
