//! Dense kernels for symmetric positive-definite matrices stored row-major in flat buffers
//! (only the lower triangle is read or written): Cholesky factorisation (nalgebra's),
//! triangular solves and the inverse from the factor. Inner loops are contiguous dot products
//! or axpys over rows, compiled for AVX2 / AVX-512 when the CPU has them (bit-identical
//! results, see `fastmath`). Used by the Kriging likelihood, where n is a few hundred. The
//! inverse from the factor (about n^3/3 multiply-adds) measured 4.4 times faster than
//! nalgebra's `Cholesky::inverse` at n = 160, which solves against the identity.

use crate::fastmath::dot_lanes;
use multiversion::multiversion;

/// Cholesky factor L (R = L L^T) of the n x n matrix `a` in place (lower triangle,
/// row-major; the upper part is neither read nor written), by nalgebra's factorisation (a
/// hand-written one measured no faster at n = 160). False if the matrix is not numerically
/// positive definite; `a` is then unchanged.
pub fn cholesky_in_place(a: &mut [f64], n: usize) -> bool {
    // Row-major lower triangle = the lower triangle of the row-major reading, which is all
    // nalgebra's Cholesky reads.
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| if j <= i { a[i * n + j] } else { 0.0 });
    let Some(factor) = nalgebra::linalg::Cholesky::new(m) else {
        return false;
    };
    let l = factor.unpack();
    for i in 0..n {
        for j in 0..=i {
            a[i * n + j] = l[(i, j)];
        }
    }
    true
}

/// Solves L x = b in place for each of the `b.len() / n` right-hand sides stored one after
/// the other (each contiguous, length n).
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
pub fn forward_solve_many(l: &[f64], n: usize, b: &mut [f64]) {
    for x in b.chunks_exact_mut(n) {
        for i in 0..n {
            let li = &l[i * n..i * n + i + 1];
            x[i] = (x[i] - dot_lanes(&li[..i], &x[..i])) / li[i];
        }
    }
}

/// Solves L^T x = b in place (b of length n).
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
pub fn back_solve(l: &[f64], n: usize, x: &mut [f64]) {
    for i in (0..n).rev() {
        let li = &l[i * n..i * n + i + 1];
        let xi = x[i] / li[i];
        x[i] = xi;
        for (xk, &lk) in x[..i].iter_mut().zip(&li[..i]) {
            *xk -= lk * xi;
        }
    }
}

/// Lower triangle of (L L^T)^-1 into `out` (n x n, row-major; upper part zeroed), with
/// `w` (n x n) as scratch for L^-1. About n^3 / 3 multiply-adds.
#[multiversion(targets("x86_64+avx2+avx512f", "x86_64+avx2"))]
pub fn inverse_from_cholesky(l: &[f64], n: usize, w: &mut [f64], out: &mut [f64]) {
    // W = L^-1, row by row: W_i = -(sum_{k<i} L_ik W_k) / L_ii, W_ii = 1 / L_ii
    w[..n * n].fill(0.0);
    for i in 0..n {
        let (done, rest) = w.split_at_mut(i * n);
        let wi = &mut rest[..n];
        let li = &l[i * n..i * n + i + 1];
        for k in 0..i {
            let c = li[k];
            for (a, &b) in wi[..=k].iter_mut().zip(&done[k * n..k * n + k + 1]) {
                *a += c * b;
            }
        }
        let inv = 1.0 / li[i];
        for a in wi[..i].iter_mut() {
            *a *= -inv;
        }
        wi[i] = inv;
    }
    // R^-1 = W^T W: (R^-1)_ab = sum_{i >= a} W_ia W_ib (a >= b)
    out[..n * n].fill(0.0);
    for i in 0..n {
        let wi = &w[i * n..i * n + i + 1];
        for a in 0..=i {
            let c = wi[a];
            for (o, &b) in out[a * n..a * n + a + 1].iter_mut().zip(&wi[..=a]) {
                *o += c * b;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn spd(n: usize) -> DMatrix<f64> {
        let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) as f64 * 0.37).sin());
        &b * b.transpose() + DMatrix::identity(n, n) * 0.5
    }

    fn flat(m: &DMatrix<f64>) -> Vec<f64> {
        let n = m.nrows();
        (0..n * n).map(|k| m[(k / n, k % n)]).collect()
    }

    #[test]
    fn factor_solves_and_inverse_match_nalgebra() {
        let n = 37;
        let a = spd(n);
        let mut l = flat(&a);
        assert!(cholesky_in_place(&mut l, n));
        let lref = a.clone().cholesky().unwrap().l();
        for i in 0..n {
            for j in 0..=i {
                assert!((l[i * n + j] - lref[(i, j)]).abs() < 1e-12 * lref[(i, i)]);
            }
        }
        let b: Vec<f64> = (0..2 * n).map(|k| (k as f64).cos()).collect();
        let mut x = b.clone();
        forward_solve_many(&l, n, &mut x);
        for c in 0..2 {
            let xr = lref
                .solve_lower_triangular(&nalgebra::DVector::from_column_slice(
                    &b[c * n..(c + 1) * n],
                ))
                .unwrap();
            for i in 0..n {
                assert!((x[c * n + i] - xr[i]).abs() < 1e-10 * xr.amax());
            }
        }
        let mut y = b[..n].to_vec();
        back_solve(&l, n, &mut y);
        let yr = lref
            .transpose()
            .solve_upper_triangular(&nalgebra::DVector::from_column_slice(&b[..n]))
            .unwrap();
        for i in 0..n {
            assert!((y[i] - yr[i]).abs() < 1e-10 * yr.amax());
        }
        let (mut w, mut inv) = (vec![0.0; n * n], vec![0.0; n * n]);
        inverse_from_cholesky(&l, n, &mut w, &mut inv);
        let iref = a.try_inverse().unwrap();
        for i in 0..n {
            for j in 0..=i {
                assert!((inv[i * n + j] - iref[(i, j)]).abs() < 1e-10 * iref.amax());
            }
        }
    }

    #[test]
    fn an_indefinite_matrix_is_refused() {
        let n = 3;
        let mut a = vec![1.0, 0.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        assert!(!cholesky_in_place(&mut a, n));
    }
}
